//! `dual-euler`: one-shot decompositions from the shell and a JSON Lines batch protocol over the
//! dual-euler library. No mathematics lives here: each subcommand is a module of `cmd` with its
//! own arguments; the one-shot subcommands build a protocol request (`docs/batch-protocol.md`)
//! and print its typed answer. This file only dispatches.

mod cmd;

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "dual-euler",
    version,
    about = "Euler, Davenport and screw decompositions, and 3C robot kinematics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's two worked examples (Sections 2 and 4).
    Paper,
    /// Euler angles in one of the 24 conventions ("ZXZ" intrinsic, "zxz" extrinsic).
    Euler(cmd::euler::Args),
    /// Generalized (Davenport) Euler angles about three axes.
    Davenport(cmd::davenport::Args),
    /// Dual ZXZ Euler angles: three screws about z, the new x and the new z.
    DualZxz(cmd::dual_zxz::Args),
    /// Generalized dual Euler angles: three screws about three lines.
    Screw(cmd::screw::Args),
    /// Any problem of the library's registry, described as data (`--problem '{"problem":
    /// "kappa", "alpha": 0.8727}'` or a file), for one rotation or rigid motion.
    Decompose(cmd::decompose::Args),
    /// Angles to a rotation: the matrix and the quaternion (x,y,z,w; w first with
    /// --scalar-first), from a convention (--convention) or three axes (--axes).
    Compose(cmd::compose::Args),
    /// Kappa goniometer settings (omega, kappa, phi) of a rotation.
    Kappa(cmd::kappa::Args),
    /// Inverse kinematics of a 3C robot: every solution.
    Ik3c(cmd::ik3c::Args),
    /// Forward kinematics of a 3C robot.
    Fk3c(cmd::fk3c::Args),
    /// Answer JSON Lines requests from standard input, one answer line per request line.
    #[command(after_long_help = dual_euler_cli::protocol::ops_help())]
    Batch(cmd::batch::Args),
    /// Decompose a CSV of poses frame by frame, following the solution without jumps.
    ///
    /// Input columns: `t,qx,qy,qz,qw` or `t,qx,qy,qz,qw,x,y,z` (quaternion, translation),
    /// `t` and a row-major 3x3 matrix (10 columns) or 3x4 `[R|t]` (13 columns). A header row
    /// (`t,...`) names the quaternion's columns `qx,qy,qz,qw` in any order (`t,qw,qx,qy,qz` is
    /// read w first); without one the quaternion is `x,y,z,w` (SciPy's order) or with
    /// --scalar-first `w,x,y,z`. A 5- or 8-column header without those names is an error. Output
    /// columns: `t,a1,a2,a3[,d1,d2,d3],kind,residual`; a bad row gets kind `invalid` (its
    /// message on standard error) and the run goes on. With --robot, angles (output, --start,
    /// --plot) are in the robot file's unit.
    Series(cmd::series::Args),
    /// Joint angles from a C3D trial (ISB joint coordinate systems): angles, translations and
    /// each frame's status as CSV, and optionally a plot.
    ///
    /// CSV columns: `frame`, `time` (seconds), then for each joint and side
    /// `{side}_{joint}_{angle}` (degrees) for its three angles, `{side}_{joint}_e1`, `_e2`,
    /// `_e3` (the translations, in the capture's length unit) and `{side}_{joint}_status`.
    Joints(cmd::joints::Args),
    /// Draw a 3C robot in every inverse-kinematics configuration of a pose (or in one
    /// configuration) side by side, as SVG.
    Render(cmd::render::Args),
    /// Print the shell completion script: `dual-euler completions bash > dual-euler.bash`.
    Completions(cmd::completions::Args),
    /// Print the manual page dual-euler(1) in roff: `dual-euler man | man -l -`.
    Man(cmd::man::Args),
}

/// A closed pipe (`| head`) ends the output quietly; any other failure is reported.
fn quiet_pipe(result: std::io::Result<()>) -> Result<(), String> {
    match result {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.to_string()),
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let result = match &Cli::parse().command {
        Command::Paper => cmd::paper::run().map_err(|e| e.to_string()),
        Command::Euler(a) => cmd::euler::run(a),
        Command::Davenport(a) => cmd::davenport::run(a),
        Command::DualZxz(a) => cmd::dual_zxz::run(a),
        Command::Kappa(a) => cmd::kappa::run(a),
        Command::Decompose(a) => cmd::decompose::run(a),
        Command::Screw(a) => cmd::screw::run(a),
        Command::Compose(a) => cmd::compose::run(a),
        Command::Ik3c(a) => cmd::ik3c::run(a),
        Command::Fk3c(a) => cmd::fk3c::run(a),
        Command::Batch(a) => cmd::batch::run(a),
        Command::Series(a) => cmd::series::run(a),
        Command::Joints(a) => cmd::joints::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Completions(a) => quiet_pipe(cmd::completions::run(a.shell, Cli::command())),
        Command::Man(a) => quiet_pipe(cmd::man::run(Cli::command(), a.dir.as_deref())),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}
