//! `dual-euler ik3c`: inverse kinematics of a 3C robot.

use super::args::{
    Output, UncertaintyArgs, file_degrees, numbers, print_answer, read_robot, robot_degrees, rows,
    uncertainty_fields,
};
use serde_json::json;

/// Inverse kinematics of a 3C robot: every solution.
#[derive(clap::Args)]
pub struct Args {
    /// Robot file, TOML or JSON (by extension).
    #[arg(long)]
    robot: std::path::PathBuf,
    /// The pose, 16 numbers of the 4x4 matrix, row-major, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// Accept a rotation block that is not quite a rotation (typed to a few decimals): it is
    /// projected onto the nearest rotation (the SVD polar factor) and the distance reported.
    #[arg(long)]
    normalize: bool,
    #[command(flatten)]
    uncertainty: UncertaintyArgs,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: &Args) -> Result<(), String> {
    // The answer is in the robot's unit.
    let robot = read_robot(&a.robot)?;
    robot_degrees(&a.robot, file_degrees(&robot), a.out.degrees)?;
    let pose = rows(&numbers(&a.pose, 16, "--pose")?, 4);
    let mut req = json!({"op": "ik3c", "robot": robot, "pose": pose});
    if a.normalize {
        req["normalize"] = json!(true);
    }
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
