//! `dual-euler screw`: generalized dual Euler angles, three screws about three lines.

use super::args::{
    Output, UncertaintyArgs, line_parts, numbers, print_answer, rows, uncertainty_fields,
};
use serde_json::json;

/// Generalized dual Euler angles: three screws about three lines.
#[derive(clap::Args)]
pub struct Args {
    /// A line "dx,dy,dz;px,py,pz" (direction; point); give it three times.
    #[arg(
        long = "line",
        num_args = 1,
        required = true,
        allow_hyphen_values = true
    )]
    lines: Vec<String>,
    /// The rigid motion, 16 numbers of the 4x4 matrix, row-major, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    transform: String,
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
    let lines: Vec<_> = line_parts(&a.lines)?
        .iter()
        .map(|(d, p)| json!({"direction": d, "point": p}))
        .collect();
    let transform = rows(&numbers(&a.transform, 16, "--transform")?, 4);
    let mut req = json!({"op": "screw", "lines": lines, "transform": transform});
    if a.normalize {
        req["normalize"] = json!(true);
    }
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
