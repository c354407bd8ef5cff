//! Segment and joint descriptions as data (TOML or JSON; the shipped ISB set is
//! `descriptions/isb.toml`).

use super::JcsError;
use crate::euler::Axis;
use alloc::collections::BTreeMap;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use nalgebra::Vector3;

/// A point from landmarks: one landmark, or the midpoint of several.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum Point {
    /// A landmark: `"HJC"`.
    One(String),
    /// The midpoint of landmarks: `["LE", "ME"]`.
    Midpoint(Vec<String>),
}

impl Point {
    /// The landmarks it reads.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        let v: Vec<&str> = match self {
            Point::One(n) => alloc::vec![n.as_str()],
            Point::Midpoint(ns) => ns.iter().map(String::as_str).collect(),
        };
        v.into_iter()
    }

    /// Its position; `None` when a landmark is missing.
    pub fn resolve(
        &self,
        landmark: &impl Fn(&str) -> Option<Vector3<f64>>,
    ) -> Option<Vector3<f64>> {
        match self {
            Point::One(n) => landmark(n),
            Point::Midpoint(ns) => {
                let mut sum = Vector3::zeros();
                for n in ns {
                    sum += landmark(n)?;
                }
                Some(sum / ns.len() as f64)
            }
        }
    }

    fn check(&self, what: &str) -> Result<(), JcsError> {
        if let Point::Midpoint(ns) = self
            && ns.is_empty()
        {
            return Err(JcsError::Malformed {
                what: what.to_string(),
                why: "a midpoint of no landmarks".to_string(),
            });
        }
        Ok(())
    }
}

/// One axis of a segment's construction: which axis, and its direction from landmarks: from
/// one point to another (`from`, `to`), or the normal of the plane through three points,
/// `(b - a) x (c - a)` (`normal = [a, b, c]`); `mirror` when the direction points laterally
/// on the right side (it is negated on the left, so that `Z` points to the body's right).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct AxisDefinition {
    /// `"X"`, `"Y"` or `"Z"`.
    pub axis: String,
    /// The tail of a direction from two points.
    #[cfg_attr(feature = "serde", serde(default))]
    pub from: Option<Point>,
    /// Its head.
    #[cfg_attr(feature = "serde", serde(default))]
    pub to: Option<Point>,
    /// Three points whose plane's normal is the direction.
    #[cfg_attr(feature = "serde", serde(default))]
    pub normal: Option<[Point; 3]>,
    /// Negated on the left side.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mirror: bool,
}

pub(super) fn axis_of(name: &str, what: &str) -> Result<Axis, JcsError> {
    match name {
        "X" => Ok(Axis::X),
        "Y" => Ok(Axis::Y),
        "Z" => Ok(Axis::Z),
        _ => Err(JcsError::Malformed {
            what: what.to_string(),
            why: alloc::format!("axis {name:?} is not X, Y or Z"),
        }),
    }
}

impl AxisDefinition {
    pub(super) fn check(&self, what: &str) -> Result<Axis, JcsError> {
        let axis = axis_of(&self.axis, what)?;
        let malformed = |why: &str| JcsError::Malformed {
            what: what.to_string(),
            why: why.to_string(),
        };
        match (&self.from, &self.to, &self.normal) {
            (Some(f), Some(t), None) => {
                f.check(what)?;
                t.check(what)?;
            }
            (None, None, Some(n)) => {
                for p in n {
                    p.check(what)?;
                }
            }
            _ => return Err(malformed("give `from` and `to`, or `normal`")),
        }
        Ok(axis)
    }

    pub(super) fn names(&self) -> impl Iterator<Item = &str> {
        self.from
            .iter()
            .chain(self.to.iter())
            .chain(self.normal.iter().flatten())
            .flat_map(Point::names)
    }

    /// Its direction (not normalized); `None` when a landmark is missing.
    pub(super) fn direction(
        &self,
        left: bool,
        landmark: &impl Fn(&str) -> Option<Vector3<f64>>,
    ) -> Option<Vector3<f64>> {
        let v = match (&self.from, &self.to, &self.normal) {
            (Some(f), Some(t), _) => t.resolve(landmark)? - f.resolve(landmark)?,
            (_, _, Some([a, b, c])) => {
                let a = a.resolve(landmark)?;
                (b.resolve(landmark)? - a).cross(&(c.resolve(landmark)? - a))
            }
            _ => return None,
        };
        Some(if left && self.mirror { -v } else { v })
    }
}

/// A segment's frame from landmarks: the origin; the `primary` axis along its direction; the
/// `secondary` along its direction made orthogonal to the primary (last, as the ISB texts
/// do); the third axis completing a right-handed frame.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SegmentDescription {
    /// Where the construction comes from (paper and section).
    pub source: String,
    /// The origin.
    pub origin: Point,
    /// The axis taken as it is.
    pub primary: AxisDefinition,
    /// The axis made orthogonal to the primary.
    pub secondary: AxisDefinition,
}

/// The name and sign of one clinical angle: `sign * ` the decomposition's angle (right side).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct AngleName {
    /// The clinical name (`"flexion"`).
    pub name: String,
    /// `+1` or `-1`.
    pub sign: f64,
}

/// A joint: its segments, its sequence (`e1`'s axis in the proximal segment, the floating
/// axis, `e3`'s in the distal), the reference points of its translations and its angles.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct JointDescription {
    /// Where the definition comes from.
    pub source: String,
    /// The proximal segment's name.
    pub proximal: String,
    /// The distal segment's name.
    pub distal: String,
    /// `"ZXY"`: the distal segment's rotation relative to the proximal `R_z(a) R_x(b) R_y(c)`.
    pub sequence: String,
    /// The translations' tail, fixed in the proximal segment.
    pub proximal_point: Point,
    /// Their head, fixed in the distal segment.
    pub distal_point: Point,
    /// The clinical angles `a`, `b`, `c` in order.
    pub angles: [AngleName; 3],
    /// The range of the clinical middle angle (degrees, sign applied) of the first frame's
    /// set; absent: SciPy's range of the decomposition's (`[-90, 90]` for `"ZXY"`, `[0, 180]`
    /// for `"YXY"`).
    #[cfg_attr(feature = "serde", serde(default))]
    pub first_middle: Option<[f64; 2]>,
}

/// Segments and joints by name (`[segment.femur]`, `[joint.knee]`).
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Descriptions {
    /// The segments.
    #[cfg_attr(feature = "serde", serde(default))]
    pub segment: BTreeMap<String, SegmentDescription>,
    /// The joints.
    #[cfg_attr(feature = "serde", serde(default))]
    pub joint: BTreeMap<String, JointDescription>,
}

fn names<V>(m: &BTreeMap<String, V>) -> String {
    m.keys().cloned().collect::<Vec<_>>().join(", ")
}

impl Descriptions {
    /// The segment `name`.
    pub fn segment(&self, name: &str) -> Result<&SegmentDescription, JcsError> {
        self.segment.get(name).ok_or_else(|| JcsError::Unknown {
            what: "segment",
            name: name.to_string(),
            have: names(&self.segment),
        })
    }

    /// The joint `name`.
    pub fn joint(&self, name: &str) -> Result<&JointDescription, JcsError> {
        self.joint.get(name).ok_or_else(|| JcsError::Unknown {
            what: "joint",
            name: name.to_string(),
            have: names(&self.joint),
        })
    }

    /// Adds (or replaces) the segments and joints of `other`: a lab's own file over the
    /// shipped set.
    pub fn extend(&mut self, other: Descriptions) {
        self.segment.extend(other.segment);
        self.joint.extend(other.joint);
    }
}
