//! `dual-euler dual-zxz`: dual ZXZ Euler angles, three screws about z, x and z.

use super::args::{Output, UncertaintyArgs, numbers, print_answer, rows, uncertainty_fields};
use serde_json::json;

/// Dual ZXZ Euler angles: three screws about z, the new x and the new z.
#[derive(clap::Args)]
pub struct Args {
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
    let transform = rows(&numbers(&a.transform, 16, "--transform")?, 4);
    let mut req = json!({"op": "dual_zxz", "transform": transform});
    if a.normalize {
        req["normalize"] = json!(true);
    }
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
