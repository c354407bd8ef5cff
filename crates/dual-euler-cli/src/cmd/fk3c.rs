//! `dual-euler fk3c`: forward kinematics of a 3C robot.

use super::args::{Output, file_degrees, numbers, print_answer, read_robot, robot_degrees};
use serde_json::json;

/// Forward kinematics of a 3C robot.
#[derive(clap::Args)]
pub struct Args {
    /// Robot file, TOML or JSON (by extension).
    #[arg(long)]
    robot: std::path::PathBuf,
    /// Joint angles "t1,t2,t3", in the robot file's unit (degrees with `degrees = true`).
    #[arg(long, allow_hyphen_values = true)]
    angles: String,
    /// Joint slides "d1,d2,d3".
    #[arg(long, allow_hyphen_values = true)]
    slides: String,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: &Args) -> Result<(), String> {
    // The protocol reads the angles in the robot's unit.
    let angles = numbers(&a.angles, 3, "--angles")?;
    let slides = numbers(&a.slides, 3, "--slides")?;
    let robot = read_robot(&a.robot)?;
    robot_degrees(&a.robot, file_degrees(&robot), a.out.degrees)?;
    print_answer(
        json!({"op": "fk3c", "robot": robot, "joints": {"angles": angles, "slides": slides}}),
        &a.out,
    )
}
