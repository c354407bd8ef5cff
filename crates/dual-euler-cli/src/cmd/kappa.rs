//! `dual-euler kappa`: kappa goniometer settings (omega, kappa, phi) of a rotation.

use super::args::{
    Output, RotationInput, RotationOptions, UncertaintyArgs, print_answer, rotation_fields,
    uncertainty_fields,
};
use serde_json::json;

/// Kappa goniometer settings (omega, kappa, phi): R = R_z(omega) R_k(kappa) R_z(phi), the
/// kappa axis k inclined by alpha to z.
#[derive(clap::Args)]
pub struct Args {
    /// The kappa axis's inclination to the omega axis (degrees with --degrees; 50 degrees on
    /// most instruments).
    #[arg(long, allow_hyphen_values = true)]
    alpha: f64,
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
    let alpha = dual_euler_cli::units::angle_in(a.alpha, a.out.degrees);
    let mut req = json!({"op": "kappa", "alpha": alpha});
    rotation_fields(&mut req, &a.rotation, &a.options, a.out.degrees)?;
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
