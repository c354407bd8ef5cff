//! `dual-euler series`: a CSV of poses decomposed frame by frame (`dual_euler_cli::series`).
//! Rows are treated as `batch` treats lines: a bad row gets its own output row (kind `invalid`)
//! and its message on standard error, and the run goes on.

use super::args::{angles_in, axes_parts, line_parts, numbers, robot_degrees, robot_description};
use dual_euler::problem::{Description, Solver};
use dual_euler_cli::series::{Columns, Follower, Row, header, is_header, pose, record};
use nalgebra::Vector3;
use std::io::{BufWriter, IsTerminal};

/// Decompose a CSV of poses frame by frame, following the solution without jumps.
///
/// Input columns: `t,qx,qy,qz,qw` or `t,qx,qy,qz,qw,x,y,z` (quaternion, translation),
/// `t` and a row-major 3x3 matrix (10 columns) or 3x4 `[R|t]` (13 columns). A header row
/// (`t,...`) names the quaternion's columns `qx,qy,qz,qw` in any order (`t,qw,qx,qy,qz` is read
/// w first); without one the quaternion is `x,y,z,w` (SciPy's order) or with --scalar-first
/// `w,x,y,z`. A 5- or 8-column header without those names is an error. Output columns:
/// `t,a1,a2,a3[,d1,d2,d3],kind,residual`; a bad row gets kind `invalid` (its message on
/// standard error) and the run goes on. With --robot, angles (output, --start, --plot) are in
/// the robot file's unit.
#[derive(clap::Args)]
pub struct Args {
    /// Standard Euler angles in this convention.
    #[arg(long, group = "target")]
    convention: Option<String>,
    /// Generalized Euler angles about three axes "x,y,z;x,y,z;x,y,z".
    #[arg(long, group = "target", allow_hyphen_values = true)]
    axes: Option<String>,
    /// With --axes: rotations about fixed axes.
    #[arg(long)]
    extrinsic: bool,
    /// Screws about three lines "dx,dy,dz;px,py,pz"; give it three times.
    #[arg(
        long = "line",
        num_args = 1,
        group = "target",
        allow_hyphen_values = true
    )]
    lines: Vec<String>,
    /// Dual ZXZ Euler angles: screws about z, the new x and the new z.
    #[arg(long, group = "target")]
    dual_zxz: bool,
    /// The joint values of this 3C robot (TOML or JSON) for end-effector poses.
    #[arg(long, group = "target")]
    robot: Option<std::path::PathBuf>,
    /// The solution before the first frame: "a1,a2,a3" (and ",d1,d2,d3" with slides).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// The CSV of poses (standard input when absent).
    #[arg(long)]
    input: Option<std::path::PathBuf>,
    /// Where to write the CSV of angles (standard output when absent).
    #[arg(long)]
    output: Option<std::path::PathBuf>,
    /// Also draw angles and slides against time into this SVG file.
    #[arg(long)]
    plot: Option<std::path::PathBuf>,
    /// Angles in degrees (output and --start). With --robot, its file's unit governs (this
    /// flag is refused for a robot in radians).
    #[arg(long)]
    degrees: bool,
    /// Quaternion columns without a header are "w,x,y,z" (a header's names govern).
    #[arg(long)]
    scalar_first: bool,
}

/// The problem the options describe, as the registry's description.
fn description(a: &Args) -> Result<(Description, &'static str), String> {
    use dual_euler::problem::{
        DavenportDescription, DualZxzDescription, EulerDescription, LineDescription,
        ScrewDescription, ThreeCDescription,
    };
    Ok(if let Some(c) = &a.convention {
        let convention =
            dual_euler::Convention::parse(c).map_err(|e| format!("--convention: {e}"))?;
        (
            Description::Euler(EulerDescription { convention }),
            "--convention",
        )
    } else if let Some(axes) = &a.axes {
        let v = axes_parts(axes)?;
        let axes = [v[0], v[1], v[2]];
        let extrinsic = a.extrinsic;
        (
            Description::Davenport(DavenportDescription { axes, extrinsic }),
            "--axes",
        )
    } else if !a.lines.is_empty() {
        let parts = line_parts(&a.lines)?;
        // Each line checked on its own, for a message naming it.
        for (i, (d, p)) in parts.iter().enumerate() {
            dual_euler::screw::Line::new(Vector3::from(*d), Vector3::from(*p))
                .map_err(|e| format!("--line {}: {e}", i + 1))?;
        }
        let lines = [0, 1, 2].map(|i| LineDescription {
            direction: parts[i].0,
            point: parts[i].1,
        });
        (Description::Screw(ScrewDescription { lines }), "--line")
    } else if a.dual_zxz {
        (Description::DualZxz(DualZxzDescription {}), "--dual-zxz")
    } else if let Some(r) = &a.robot {
        let robot = robot_description(r)?;
        (Description::Ik3c(ThreeCDescription { robot }), "")
    } else {
        return Err(
            "series: give one of --convention, --axes, --line (three times), --dual-zxz, --robot"
                .into(),
        );
    })
}

/// The problem the options describe, built.
fn solver(a: &Args) -> Result<Solver<f64>, String> {
    let (d, what) = description(a)?;
    d.build(&Default::default()).map_err(|e| match &a.robot {
        Some(r) => format!("--robot {}: {e}", r.display()),
        None => format!("{what}: {e}"),
    })
}

fn is_broken_pipe(e: &csv::Error) -> bool {
    matches!(e.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe)
}

pub fn run(a: &Args) -> Result<(), String> {
    let solver = solver(a)?;
    let slides = solver.input() == dual_euler::problem::InputKind::Motion;
    let degrees = match (&solver, &a.robot) {
        (Solver::Ik3c(r), Some(path)) => robot_degrees(path, r.degrees(), a.degrees)?,
        _ => a.degrees,
    };
    let mut columns = Columns::Positional {
        scalar_first: a.scalar_first,
    };
    let start = match &a.start {
        None => None,
        Some(s) => {
            let n = if slides { 6 } else { 3 };
            let mut v = numbers(s, n, "--start")?;
            angles_in(&mut v[..3], degrees);
            Some(v)
        }
    };
    let mut follower = Follower::new(solver, start.as_deref())?;
    let (reader, len): (Box<dyn std::io::Read>, Option<u64>) = match &a.input {
        Some(p) => {
            let f = std::fs::File::open(p).map_err(|e| format!("--input {}: {e}", p.display()))?;
            let len = f.metadata().ok().map(|m| m.len());
            (Box::new(f), len)
        }
        None => (Box::new(std::io::stdin().lock()), None),
    };
    // Long inputs get a progress bar on standard error (drawn only on a terminal).
    let progress = match len {
        Some(n) if n > 1 << 18 && std::io::stderr().is_terminal() => {
            let bar = indicatif::ProgressBar::new(n);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {bytes}/{total_bytes} {per_sec} eta {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar
        }
        _ => indicatif::ProgressBar::hidden(),
    };
    let mut csv_in = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(reader);
    let sink: Box<dyn std::io::Write> = match &a.output {
        Some(p) => Box::new(
            std::fs::File::create(p).map_err(|e| format!("--output {}: {e}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut csv_out = csv::Writer::from_writer(BufWriter::new(sink));
    match csv_out.write_record(header(slides)) {
        Err(e) if is_broken_pipe(&e) => return Ok(()),
        r => r.map_err(|e| format!("series: {e}"))?,
    }
    let mut plot = a.plot.as_ref().map(|_| Vec::new());
    let mut record_buf = csv::StringRecord::new();
    let mut first = true;
    let mut line = 0;
    loop {
        match csv_in.read_record(&mut record_buf) {
            Ok(false) => break,
            Ok(true) => {}
            // Not UTF-8, for example: the row is invalid, the next one is read.
            Err(e) => {
                line += 1;
                eprintln!(
                    "--input line {}: {e}",
                    e.position().map_or(line, |p| p.line())
                );
                if let Err(e) =
                    csv_out.write_record(record(&Row::invalid(f64::NAN, slides), degrees))
                {
                    return if is_broken_pipe(&e) {
                        Ok(())
                    } else {
                        Err(format!("series: {e}"))
                    };
                }
                continue;
            }
        }
        line = record_buf.position().map_or(line + 1, |p| p.line());
        progress.set_position(record_buf.position().map_or(0, |p| p.byte()));
        if std::mem::take(&mut first) && is_header(&record_buf) {
            columns = Columns::from_header(&record_buf, a.scalar_first)
                .map_err(|e| format!("--input line {line}: {e}"))?;
            continue;
        }
        let row = frame(&mut follower, &record_buf, columns).unwrap_or_else(|(t, e)| {
            eprintln!("--input line {line}: {e}");
            Row::invalid(t, slides)
        });
        match csv_out.write_record(record(&row, degrees)) {
            Ok(()) => {}
            Err(e) if is_broken_pipe(&e) => return Ok(()),
            Err(e) => return Err(format!("series: {e}")),
        }
        if let Some(p) = &mut plot {
            p.push(row);
        }
    }
    match csv_out.flush() {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
        r => r.map_err(|e| format!("series: {e}"))?,
    }
    progress.finish_and_clear();
    if let (Some(path), Some(p)) = (&a.plot, plot) {
        dual_euler_cli::plot::series_svg(&p, path, degrees)?;
    }
    Ok(())
}

/// One data row's output row, or its time (NaN when it has none) and what is wrong with it.
fn frame(
    follower: &mut Follower,
    record: &csv::StringRecord,
    columns: Columns,
) -> Result<Row, (f64, String)> {
    let t = record
        .get(0)
        .and_then(|f| f.trim().parse::<f64>().ok())
        .filter(|t| t.is_finite())
        .unwrap_or(f64::NAN);
    let values = dual_euler_cli::series::numbers(record).map_err(|e| (t, e))?;
    if !values[0].is_finite() {
        return Err((t, format!("the time {} is not finite", values[0])));
    }
    if let Some(x) = values[1..].iter().find(|x| !x.is_finite()) {
        return Err((t, format!("{x} is not a finite number")));
    }
    let m = pose(&values[1..], columns).map_err(|e| (t, e))?;
    follower.next(values[0], &m).map_err(|e| (t, e))
}
