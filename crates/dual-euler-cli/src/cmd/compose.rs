//! `dual-euler compose`: angles to a rotation, the matrix and the quaternion.

use super::args::{Output, angles_in, axes_parts, numbers, print_answer};
use serde_json::json;

/// Angles to a rotation: the matrix and the quaternion ("x,y,z,w", SciPy's order).
#[derive(clap::Args)]
pub struct Args {
    /// Euler angles in this convention, SciPy style ("ZXZ" intrinsic, "zxz" extrinsic).
    #[arg(long, required_unless_present = "axes", conflicts_with = "axes")]
    convention: Option<String>,
    /// Davenport angles about three axes "x,y,z;x,y,z;x,y,z" (normalized by the tool).
    #[arg(long, allow_hyphen_values = true)]
    axes: Option<String>,
    /// With --axes: rotations about fixed axes (R = R_n3 R_n2 R_n1).
    #[arg(long)]
    extrinsic: bool,
    /// The three angles "a1,a2,a3".
    #[arg(long, allow_hyphen_values = true)]
    angles: String,
    /// Print the quaternion "w,x,y,z" (SciPy's `as_quat(scalar_first=True)`).
    #[arg(long)]
    scalar_first: bool,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: &Args) -> Result<(), String> {
    if a.extrinsic && a.axes.is_none() {
        return Err(
            "--extrinsic goes with --axes; a convention says its frame by its case \
                    (\"ZXZ\" intrinsic, \"zxz\" extrinsic)"
                .into(),
        );
    }
    let mut angles = numbers(&a.angles, 3, "--angles")?;
    angles_in(&mut angles, a.out.degrees);
    let mut req = json!({"op": "compose", "angles": angles});
    if let Some(c) = &a.convention {
        req["convention"] = json!(c);
    }
    if let Some(axes) = &a.axes {
        req["axes"] = json!(axes_parts(axes)?);
        req["extrinsic"] = json!(a.extrinsic);
    }
    if a.scalar_first {
        req["scalar_first"] = json!(true);
    }
    print_answer(req, &a.out)
}
