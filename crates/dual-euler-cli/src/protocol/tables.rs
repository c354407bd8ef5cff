//! The one-shot subcommands' text tables ([`Answer::table`]).

use super::answers::{Angle, Answer, Body, Degenerate, json_text};
use dual_euler::Kind;

fn cells(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter()
        .map(|x| format!("{x:>12.6}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn table_row(label: &str, unit: &str, angles: &[Angle; 3], slides: Option<&[f64; 3]>) -> String {
    let a = cells(angles.iter().map(|x| x.0));
    match slides {
        Some(d) => format!("{label:<10} angles ({unit}) {a}   slides {}\n", cells(*d)),
        None => format!("{label:<10} angles ({unit}) {a}\n"),
    }
}

impl Answer<'_> {
    /// The one-shot subcommands' table, angles labelled `deg` or `rad`.
    pub fn table(&self) -> String {
        let unit = if self.degrees { "deg" } else { "rad" };
        let mut out = String::new();
        let kind = |k: Kind| format!("kind: {}\n", k.name().replace('_', " "));
        if let Some(n) = &self.normalized {
            out.push_str(&match n.input {
                "quaternion" => format!(
                    "normalized: the quaternion was {:e} from a unit quaternion (|norm - 1|)\n",
                    n.distance
                ),
                _ => format!(
                    "normalized: the matrix was {:e} from its nearest rotation (largest entry \
                     of M - R)\n",
                    n.distance
                ),
            });
        }
        match &self.body {
            Body::Composed { matrix, quaternion } => {
                out.push_str("matrix (3x3, row-major):\n");
                for r in matrix {
                    let row: Vec<String> = r.iter().map(|x| format!("{x:>14.9}")).collect();
                    out.push_str(&format!("  {}\n", row.join(" ")));
                }
                let q: Vec<String> = quaternion.iter().map(|x| format!("{x:.9}")).collect();
                out.push_str(&format!("quaternion {}\n", q.join(" ")));
            }
            Body::Pose { pose } => {
                out.push_str("pose (4x4, row-major):\n");
                for r in pose {
                    let row: Vec<String> = r.iter().map(|x| format!("{x:>14.9}")).collect();
                    out.push_str(&format!("  {}\n", row.join(" ")));
                }
            }
            Body::Error { error } => out.push_str(&format!("error: {error}\n")),
            Body::Unreachable { nearest, residual } => {
                out.push_str(&kind(Kind::Unreachable));
                out.push_str(&table_row(
                    "nearest",
                    unit,
                    &nearest.angles,
                    nearest.slides.as_ref(),
                ));
                out.push_str(&format!("residual   {residual:e}\n"));
            }
            Body::Exact {
                solutions,
                degenerate,
                dropped,
                ..
            } => {
                out.push_str(&kind(self.kind()));
                for (i, s) in solutions.iter().enumerate() {
                    let label = format!("solution {}", i + 1);
                    out.push_str(&table_row(&label, unit, &s.angles, s.slides.as_ref()));
                    if let Some(u) = &s.uncertainty {
                        out.push_str(&format!("  jacobian: {}\n", json_text(&u.jacobian)));
                        if let Some(c) = &u.covariance {
                            out.push_str(&format!("  covariance: {}\n", json_text(c)));
                        }
                        out.push_str(&format!("  conditioning: {}\n", u.conditioning));
                        if let Some(a) = u.adequate {
                            out.push_str(&format!("  first order adequate: {a}\n"));
                        }
                    }
                }
                match degenerate {
                    Some(Degenerate::GimbalLock(l)) => {
                        out.push_str(&format!("  cause: {}\n", l.cause));
                        out.push_str(&format!("  determined: {}\n", l.determined));
                        out.push_str(&format!("  value: {} {unit}\n", l.value.0));
                        out.push_str(&format!("  free: {}\n", l.free));
                        out.push_str(&format!("  residual: {:e}\n", l.residual));
                        if let Some(f) = l.free_slides {
                            out.push_str(&format!("  free_slides: {}\n", json_text(&f)));
                        }
                    }
                    Some(Degenerate::DoubleRoot(d)) => {
                        out.push_str(&format!("  cause: {}\n", d.cause));
                        out.push_str(&format!("  free: {}\n", d.free));
                        if let Some(f) = d.free_slides {
                            out.push_str(&format!("  free_slides: {}\n", json_text(&f)));
                        }
                    }
                    Some(Degenerate::Single(s)) => {
                        out.push_str(&format!("  cause: {}\n", s.cause));
                        out.push_str(&table_row(
                            "  other",
                            unit,
                            &s.other.angles,
                            s.other.slides.as_ref(),
                        ));
                        out.push_str(&format!("  other_residual: {:e}\n", s.other_residual));
                    }
                    None => {}
                }
                for d in dropped {
                    out.push_str(&table_row("dropped", unit, &d.angles, Some(&d.slides)));
                    out.push_str(&format!("  reason: {}\n", d.reason.0));
                }
            }
        }
        out
    }
}
