//! `dual-euler davenport`: generalized (Davenport) Euler angles about three axes.

use super::args::{
    Output, RotationInput, RotationOptions, UncertaintyArgs, axes_parts, print_answer,
    rotation_fields, uncertainty_fields,
};
use serde_json::json;

/// Generalized (Davenport) Euler angles about three axes.
#[derive(clap::Args)]
pub struct Args {
    /// Three axes "x,y,z;x,y,z;x,y,z" (normalized by the tool).
    #[arg(long, allow_hyphen_values = true)]
    axes: String,
    /// Rotations about fixed axes (R = R_n3 R_n2 R_n1) instead of moving axes.
    #[arg(long)]
    extrinsic: bool,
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
    let axes = axes_parts(&a.axes)?;
    let mut req = json!({"op": "davenport", "axes": axes, "extrinsic": a.extrinsic});
    rotation_fields(&mut req, &a.rotation, &a.options, a.out.degrees)?;
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
