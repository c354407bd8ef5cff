//! `dual-euler euler`: Euler angles in one of the 24 conventions.

use super::args::{
    Output, RotationInput, RotationOptions, UncertaintyArgs, print_answer, rotation_fields,
    uncertainty_fields,
};
use serde_json::json;

/// Euler angles in one of the 24 conventions ("ZXZ" intrinsic, "zxz" extrinsic).
#[derive(clap::Args)]
pub struct Args {
    /// Convention, SciPy style.
    #[arg(long)]
    convention: String,
    #[command(flatten)]
    rotation: RotationInput,
    #[command(flatten)]
    options: RotationOptions,
    #[command(flatten)]
    uncertainty: UncertaintyArgs,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: &Args) -> Result<(), String> {
    let mut req = json!({"op": "euler", "convention": a.convention});
    rotation_fields(&mut req, &a.rotation, &a.options, a.out.degrees)?;
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
