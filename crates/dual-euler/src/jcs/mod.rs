//! Joint coordinate systems of biomechanics: segment frames from anatomical landmarks by the
//! ISB constructions, and each joint's angles and translations as the screws of the distal
//! segment's motion relative to the proximal one about the joint's three axes.
//!
//! # The equation
//! A joint with sequence `"ZXY"` (hip, knee, ankle, elbow; Grood and Suntay 1983, J. Biomech.
//! Eng. 105:136; Wu et al. 2002, J. Biomech. 35:543; Wu et al. 2005, J. Biomech. 38:981) has
//! `e1` the proximal segment's `Z`, `e3` the distal segment's `Y` and the floating axis
//! `e2 = e3 x e1 / |e3 x e1|`. With `P` and `D` the segments' poses moved to the joint's
//! reference points (the proximal and distal points of its description), the relative motion
//!
//! ```text
//! P^-1 D = Screw_z(a, t1) Screw_x(b, t2) Screw_y(c, t3)      (lines through the origin)
//! ```
//!
//! is a generalized dual decomposition ([`crate::generalized_dual`]) about the proximal frame's
//! `z`, `x`, `y` axes: its rotation is `R_z(a) R_x(b) R_y(c)`, and its translation, the vector
//! `H` from the proximal reference point to the distal one, is `t1 e1 + t2 e2 + t3 e3`
//! (Grood and Suntay's translations: each slide is along its axis as moved by the screws before
//! it). Other sequences (`"YXY"` for the shoulder) read the same way.
//!
//! # Degenerate frames
//! - A gimbal lock (`e1` parallel to `e3`: the shoulder's `"YXY"` at rest, `b = 0`): only
//!   `a +- c` is determined; the follower takes the member nearest the previous frame and the
//!   answer reports the combination ([`JointAngles::lock`], in the clinical angles).
//! - A frame missing a landmark (or whose landmarks do not span a frame) is
//!   [`Kind::Invalid`] with NaN values; the next valid frame follows the last valid one.
//!
//! # Sides
//! Frames are right-handed on both sides, `X` anterior, `Y` proximal, `Z` to the body's right:
//! a direction marked `mirror` (it points laterally on the right side) is negated on the left.
//! The left side then reports the mirrored motion with the right side's clinical meaning: an
//! angle about an `X` or `Y` axis changes sign, one about `Z` does not, and the translation
//! along a `Z` axis changes sign ([`Side::mirror`]).

mod description;
mod moment;
mod segment;

pub use description::{
    AngleName, AxisDefinition, Descriptions, JointDescription, Point, SegmentDescription,
};
pub use moment::{MomentComponents, moment_components};

use crate::continuity;
use crate::euler::Axis;
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use crate::outcome::{Combination, Kind, Outcome};
use crate::screw::{Line, Screw};
use crate::tolerance::Tolerances;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use nalgebra::{Isometry3, Translation3, Vector3};

/// The shipped ISB descriptions (`descriptions/isb.toml`): the segments pelvis, femur, tibia,
/// foot, thorax, humerus, forearm and the joints hip, knee, ankle, elbow, shoulder (Wu 2005's
/// Y-X-Y) and shoulder_xzy, each with its source. Parse it as [`Descriptions`] (TOML).
pub const ISB_TOML: &str = include_str!("../../descriptions/isb.toml");

/// A body side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Side {
    /// The right side (the ISB definitions as written).
    Right,
    /// The left side (mirrored).
    Left,
}

impl Side {
    /// Both sides.
    pub const ALL: [Side; 2] = [Side::Right, Side::Left];

    /// `"right"` or `"left"`.
    pub const fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }

    /// The factor of a value about (an angle) or along (a translation) an axis named `axis`
    /// on this side: `-1` on the left for an angle about `X` or `Y` and for a translation
    /// along `Z`, else `+1`. The one rule of mirroring.
    pub fn mirror(self, axis: Axis, angle: bool) -> f64 {
        let flips = match axis {
            Axis::X | Axis::Y => angle,
            Axis::Z => !angle,
        };
        if self == Side::Left && flips {
            -1.0
        } else {
            1.0
        }
    }
}

/// Why a joint or a segment description cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JcsError {
    /// The descriptions have no segment or joint of that name.
    #[error("no {what} named {name:?} in the descriptions (they have: {have})")]
    Unknown {
        /// `"segment"` or `"joint"`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names they have.
        have: String,
    },
    /// A description is malformed.
    #[error("{what}: {why}")]
    Malformed {
        /// Which description and field.
        what: String,
        /// What is wrong.
        why: String,
    },
}

/// One frame of a joint: the clinical angles (radians, signs and mirroring applied), the
/// translations (`H = t1 e1 + t2 e2 + t3 e3`, the capture's length unit, mirrored), the kind,
/// and at a lock the determined combination of the first and third clinical angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles {
    /// The three clinical angles of the description, in its order.
    pub angles: [f64; 3],
    /// `t1`, `t2`, `t3`.
    pub translations: [f64; 3],
    /// The frame's kind: the decomposition's, or [`Kind::Invalid`].
    pub kind: Kind,
    /// At a lock: `angles[0] + s angles[2] = value` (`s` the combination's sign).
    pub lock: Option<(Combination, f64)>,
    /// The joint axes `e1`, `e2`, `e3` in the lab frame (NaN for an invalid frame).
    pub axes: [Vector3<f64>; 3],
}

impl JointAngles {
    fn invalid() -> Self {
        let nan = f64::NAN;
        JointAngles {
            angles: [nan; 3],
            translations: [nan; 3],
            kind: Kind::Invalid,
            lock: None,
            axes: [Vector3::repeat(nan); 3],
        }
    }
}

/// A joint, built from its description: the segments' constructions and the solver of its
/// three axes.
#[derive(Clone, Debug)]
pub struct Joint {
    name: String,
    joint: JointDescription,
    proximal: SegmentDescription,
    distal: SegmentDescription,
    sequence: [Axis; 3],
    solver: GeneralizedDualSolver<f64>,
}

fn parse_sequence(s: &str, what: &str) -> Result<[Axis; 3], JcsError> {
    let bad = || JcsError::Malformed {
        what: what.to_string(),
        why: alloc::format!("sequence {s:?} is not three of X, Y, Z with no axis twice in a row"),
    };
    let b = s.as_bytes();
    if b.len() != 3 {
        return Err(bad());
    }
    let mut out = [Axis::X; 3];
    for (o, c) in out.iter_mut().zip(b) {
        *o = match c {
            b'X' => Axis::X,
            b'Y' => Axis::Y,
            b'Z' => Axis::Z,
            _ => return Err(bad()),
        };
    }
    if out[0] == out[1] || out[1] == out[2] {
        return Err(bad());
    }
    Ok(out)
}

fn unit(axis: Axis) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[axis.index()] = 1.0;
    v
}

impl Joint {
    /// The joint `name` of `descriptions`, checked: its segments exist, its sequence is
    /// three axes, its angle signs are `+-1`.
    pub fn new(name: &str, descriptions: &Descriptions) -> Result<Self, JcsError> {
        let joint = descriptions.joint(name)?.clone();
        let what = alloc::format!("joint {name}");
        let sequence = parse_sequence(&joint.sequence, &what)?;
        for a in &joint.angles {
            if a.sign != 1.0 && a.sign != -1.0 {
                return Err(JcsError::Malformed {
                    what: alloc::format!("{what}, angle {}", a.name),
                    why: alloc::format!("sign {} is not +1 or -1", a.sign),
                });
            }
        }
        // Not `lo >= hi`: a NaN end is refused too.
        if let Some([lo, hi]) = joint.first_middle
            && lo.partial_cmp(&hi) != Some(core::cmp::Ordering::Less)
        {
            return Err(JcsError::Malformed {
                what: alloc::format!("{what}, first_middle"),
                why: alloc::format!("[{lo}, {hi}] is empty"),
            });
        }
        let proximal = descriptions.segment(&joint.proximal)?.clone();
        let distal = descriptions.segment(&joint.distal)?.clone();
        proximal.check(&joint.proximal)?;
        distal.check(&joint.distal)?;
        let malformed = |e: crate::Error| JcsError::Malformed {
            what: what.clone(),
            why: e.to_string(),
        };
        let mut lines = [Line::z_axis(); 3];
        for (l, a) in lines.iter_mut().zip(sequence) {
            *l = Line::new(unit(a), Vector3::zeros()).map_err(malformed)?;
        }
        let solver = GeneralizedDualSolver::with_tolerances(lines, &Tolerances::default())
            .map_err(malformed)?;
        Ok(Joint {
            name: name.to_string(),
            joint,
            proximal,
            distal,
            sequence,
            solver,
        })
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its description.
    pub fn description(&self) -> &JointDescription {
        &self.joint
    }

    /// Its sequence of axes (`e1`'s letter in the proximal segment, `e2`'s, `e3`'s in the
    /// distal one).
    pub fn sequence(&self) -> [Axis; 3] {
        self.sequence
    }

    /// The solver of its axes.
    pub fn solver(&self) -> &GeneralizedDualSolver<f64> {
        &self.solver
    }

    /// Every landmark the joint reads (both segments and the reference points), each once.
    pub fn landmarks(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        let all = self
            .proximal
            .landmarks()
            .chain(self.distal.landmarks())
            .chain(self.joint.proximal_point.names())
            .chain(self.joint.distal_point.names());
        for l in all {
            if !out.contains(&l) {
                out.push(l);
            }
        }
        out
    }

    /// The relative motion `P^-1 D` of one frame (poses moved to the reference points), and
    /// the joint axes in the lab; `None` when a landmark is missing or a segment's landmarks
    /// do not span a frame.
    pub fn relative_motion(
        &self,
        side: Side,
        landmark: &impl Fn(&str) -> Option<Vector3<f64>>,
    ) -> Option<(Isometry3<f64>, [Vector3<f64>; 3])> {
        let p = self.proximal.pose(side, landmark)?;
        let d = self.distal.pose(side, landmark)?;
        let pp = self.joint.proximal_point.resolve(landmark)?;
        let dp = self.joint.distal_point.resolve(landmark)?;
        let p = Isometry3::from_parts(Translation3::from(pp), p.rotation);
        let d = Isometry3::from_parts(Translation3::from(dp), d.rotation);
        let e1 = p.rotation * unit(self.sequence[0]);
        let e3 = d.rotation * unit(self.sequence[2]);
        let e2 = e3.cross(&e1);
        let n = e2.norm();
        let e2 = if n > 0.0 {
            e2 / n
        } else {
            // At a lock the floating axis is the proximal frame's second axis moved by `a`;
            // reported as the proximal one (the decomposition names the family).
            p.rotation * unit(self.sequence[1])
        };
        Some((p.inverse() * d, [e1, e2, e3]))
    }

    /// The clinical reading of one decomposition: signs, mirroring, the lock's combination.
    fn clinical(
        &self,
        side: Side,
        set: &[Screw<f64>; 3],
        g: &GeneralizedDual<f64>,
        axes: [Vector3<f64>; 3],
    ) -> JointAngles {
        let factor = |k: usize| self.factor(side, k);
        let angles = core::array::from_fn(|k| factor(k) * set[k].angle);
        let translations =
            core::array::from_fn(|k| side.mirror(self.sequence[k], false) * set[k].slide);
        // a + s c = v  =>  A0 + s f0 f2 A2 = f0 v (A_k = f_k raw_k, f = +-1).
        let lock = g.lock().map(|(c, v)| {
            let s = c.sign::<f64>() * factor(0) * factor(2);
            let c = if s > 0.0 {
                Combination::Sum
            } else {
                Combination::Difference
            };
            (c, factor(0) * v)
        });
        JointAngles {
            angles,
            translations,
            kind: g.kind(),
            lock,
            axes,
        }
    }

    /// The first frame's set: the one whose clinical middle angle is in `first_middle`
    /// (degrees, on either side: the range is of the clinical angle, so the left side's raw
    /// range is mirrored with it), or the first slot (SciPy's range, symmetric).
    fn first_set(&self, side: Side, g: &GeneralizedDual<f64>) -> [Screw<f64>; 3] {
        let slots = g.slots();
        match self.joint.first_middle {
            Some([lo, hi]) if g.exact_count() == 2 && g.kind() == Kind::Regular => {
                let f = self.factor(side, 1);
                let (lo, hi) = (lo.to_radians(), hi.to_radians());
                slots
                    .into_iter()
                    .find(|s| (lo..=hi).contains(&(f * s[1].angle)))
                    .unwrap_or(slots[0])
            }
            _ => continuity::first(g),
        }
    }

    /// The factor of the clinical angle `k` on `side`: its sign and the side's mirroring.
    fn factor(&self, side: Side, k: usize) -> f64 {
        self.joint.angles[k].sign * side.mirror(self.sequence[k], true)
    }

    /// The joint's angles and translations over `frames` frames of one side, followed from
    /// frame to frame (no `2 pi` jumps; through a lock by the member nearest the previous
    /// frame). `landmark(frame, name)` gives a landmark's position, `None` (or a non-finite
    /// one) when it is missing: that frame is invalid and the next follows the last valid.
    pub fn trajectory(
        &self,
        side: Side,
        frames: usize,
        landmark: impl Fn(usize, &str) -> Option<Vector3<f64>>,
    ) -> Vec<JointAngles> {
        let mut out = Vec::with_capacity(frames);
        let mut prev: Option<[Screw<f64>; 3]> = None;
        for f in 0..frames {
            let at = |name: &str| landmark(f, name).filter(|p| p.iter().all(|x| x.is_finite()));
            let Some((m, axes)) = self.relative_motion(side, &at) else {
                out.push(JointAngles::invalid());
                continue;
            };
            let g = self.solver.decompose(&m);
            let set = match prev {
                None => self.first_set(side, &g),
                Some(p) => continuity::follow_dual(&self.solver, &m, p, &g),
            };
            prev = Some(set);
            out.push(self.clinical(side, &set, &g, axes));
        }
        out
    }
}
