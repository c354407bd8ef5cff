//! `dual-euler render`: a 3C robot drawn in every inverse-kinematics configuration of a pose (or
//! in one configuration), as SVG.

use super::args::{angles_in, build_robot, numbers, robot_degrees};
use dual_euler::Kind;
use dual_euler::generalized_dual::GeneralizedDual;
use dual_euler::three_c::{Checked, Joints};
use dual_euler_cli::render::{Figure, robot_svg};

/// Draw a 3C robot in every inverse-kinematics configuration of a pose (or in one
/// configuration) side by side, as SVG.
#[derive(clap::Args)]
pub struct Args {
    /// Robot file, TOML or JSON (by extension).
    #[arg(long)]
    robot: std::path::PathBuf,
    /// The pose, 16 numbers of the 4x4 matrix, row-major, comma-separated.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "joints")]
    pose: Option<String>,
    /// One configuration instead: "t1,t2,t3;d1,d2,d3", angles in the robot file's unit.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "pose")]
    joints: Option<String>,
    /// The SVG file to write.
    #[arg(long)]
    output: std::path::PathBuf,
    /// Joint angles in degrees (input and labels): a robot's angles are in its file's unit
    /// (`degrees = true` or radians) with or without this flag; with a robot in radians it is
    /// refused.
    #[arg(long)]
    degrees: bool,
}

pub fn run(a: &Args) -> Result<(), String> {
    let r = build_robot(&a.robot)?;
    let degrees = robot_degrees(&a.robot, r.degrees(), a.degrees)?;
    let figures = if let Some(j) = &a.joints {
        let Some((angles, slides)) = j.split_once(';') else {
            return Err("--joints: expected \"t1,t2,t3;d1,d2,d3\"".into());
        };
        let mut angles = numbers(angles, 3, "--joints angles")?;
        angles_in(&mut angles, degrees);
        let slides = numbers(slides, 3, "--joints slides")?;
        vec![Figure {
            joints: Joints {
                angles: [angles[0], angles[1], angles[2]],
                slides: [slides[0], slides[1], slides[2]],
            },
            title: "configuration".into(),
            notes: vec![],
        }]
    } else {
        let p = numbers(a.pose.as_deref().unwrap_or(""), 16, "--pose")?;
        let m = nalgebra::Matrix4::from_row_slice(&p);
        let ik = r.inverse_matrix(&m).map_err(|e| format!("--pose: {e}"))?;
        let kind = match ik.outcome.kind() {
            Kind::Regular | Kind::Unreachable => String::new(),
            k => format!(" ({})", k.name().replace('_', " ")),
        };
        match &ik.outcome {
            GeneralizedDual::Unreachable { nearest, residual } => vec![Figure {
                joints: Joints {
                    angles: nearest.map(|s| s.angle),
                    slides: nearest.map(|s| s.slide),
                },
                title: "unreachable: the nearest configuration".into(),
                notes: vec![format!("residual {residual:.3e}")],
            }],
            outcome => outcome
                .sets()
                .iter()
                .zip(ik.checked.iter())
                .enumerate()
                .map(|(k, (s, c))| {
                    let mut notes = vec![];
                    // An accepted solution is drawn as the library returns it (in the joint
                    // range, a family's member within the limits).
                    let joints = match c {
                        Some(Checked::Accepted(j)) => *j,
                        Some(Checked::Dropped { violation, .. }) => {
                            notes.push(format!("outside the limits: {violation}"));
                            Joints {
                                angles: s.map(|x| x.angle),
                                slides: s.map(|x| x.slide),
                            }
                        }
                        None => Joints {
                            angles: s.map(|x| x.angle),
                            slides: s.map(|x| x.slide),
                        },
                    };
                    Figure {
                        joints,
                        title: format!("solution {}{kind}", k + 1),
                        notes,
                    }
                })
                .collect(),
        }
    };
    robot_svg(&r, &figures, &a.output, degrees)
}
