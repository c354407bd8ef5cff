//! The marker map: the lab's labels for the descriptions' landmarks, per side.
//!
//! ```toml
//! [body]            # unpaired segments: pelvis, thorax
//! ASIS_right = "RASI"
//! [right]           # paired segments; [left] the same with the left labels
//! HJC = "harrington"  # or a label (a virtual marker)
//! LE = "RKNE"
//! CA = ["RHEE", "RHEL"]   # a list: the labels' midpoint
//! ```
//!
//! A landmark on a side is looked up in that side's section, then in `[body]`.
//!
//! # The Harrington hip centre
//! `HJC = "harrington"` places the hip centre by the regression of Harrington et al. 2007
//! (J. Biomech. 40:595-602, the equations from pelvic width and depth only) in the ISB pelvis
//! frame (origin the ASISs' midpoint; `Z` from the left ASIS to the right one; `X` the
//! direction from the PSISs' midpoint to the ASISs' made orthogonal to `Z`; `Y = Z x X`):
//!
//! ```text
//! x = -0.24 PD - 9.9 mm,   y = -0.30 PW - 10.9 mm,   z = +-(0.33 PW + 7.3 mm)  (+ right)
//! ```
//!
//! with `PW` the distance between the ASISs and `PD` the distance between the ASISs' and the
//! PSISs' midpoints; the constants are converted to the capture's length unit.

use crate::capture::Capture;
use crate::error::MocapError;
use dual_euler::jcs::{Joint, Side};
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The value of a landmark in a map: a label, the midpoint of labels, or `"harrington"`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Source {
    /// One label (or `"harrington"` for `HJC`).
    One(String),
    /// The midpoint of labels.
    Midpoint(Vec<String>),
}

/// The keyword of the Harrington regression.
pub const HARRINGTON: &str = "harrington";

/// The pelvis landmarks the regression reads.
const PELVIS: [&str; 4] = ["ASIS_right", "ASIS_left", "PSIS_right", "PSIS_left"];

/// A marker map: `[body]`, `[right]`, `[left]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerMap {
    /// Unpaired landmarks.
    #[serde(default)]
    pub body: BTreeMap<String, Source>,
    /// The right side's.
    #[serde(default)]
    pub right: BTreeMap<String, Source>,
    /// The left side's.
    #[serde(default)]
    pub left: BTreeMap<String, Source>,
}

/// One landmark bound to the capture.
#[derive(Clone, Debug, PartialEq)]
enum Bound {
    /// The midpoint of these markers (one: the marker).
    Markers(Vec<usize>),
    /// The Harrington regression on the pelvis markers.
    Harrington,
}

/// A map bound to a capture, checked for the joints and sides asked for: each landmark's
/// markers by index.
#[derive(Clone, Debug)]
pub struct Landmarks<'a> {
    capture: &'a Capture,
    right: BTreeMap<String, Bound>,
    left: BTreeMap<String, Bound>,
    body: BTreeMap<String, Bound>,
}

impl MarkerMap {
    /// A map from TOML text; `what` names it in errors.
    pub fn from_toml(text: &str, what: &str) -> Result<Self, MocapError> {
        let map: MarkerMap = toml::from_str(text).map_err(|e| MocapError::Map {
            what: what.to_string(),
            why: e.to_string(),
        })?;
        for (section, m) in [
            ("body", &map.body),
            ("right", &map.right),
            ("left", &map.left),
        ] {
            for (name, s) in m {
                let bad = |why: &str| MocapError::Map {
                    what: what.to_string(),
                    why: format!("[{section}] {name}: {why}"),
                };
                match s {
                    Source::Midpoint(v) if v.is_empty() => {
                        return Err(bad("a midpoint of no labels"));
                    }
                    Source::Midpoint(v) if v.iter().any(|l| l == HARRINGTON) => {
                        return Err(bad("\"harrington\" stands alone"));
                    }
                    Source::One(l) if l == HARRINGTON && name != "HJC" => {
                        return Err(bad("\"harrington\" is the hip centre's (HJC) regression"));
                    }
                    _ => {}
                }
            }
        }
        Ok(map)
    }

    /// A map from a TOML file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, MocapError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| MocapError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    fn section(&self, side: Side) -> &BTreeMap<String, Source> {
        match side {
            Side::Right => &self.right,
            Side::Left => &self.left,
        }
    }

    /// A landmark's source on a side and the section it came from: the side's, then `[body]`.
    fn find(&self, side: Side, name: &str) -> Option<(&Source, &'static str)> {
        self.section(side)
            .get(name)
            .map(|s| (s, side.name()))
            .or_else(|| self.body.get(name).map(|s| (s, "body")))
    }

    /// Checks the map for `joints` on `sides` against the capture's labels, before any frame
    /// is decomposed: a landmark a joint needs and the map lacks is an error naming the
    /// landmark and the joint; a label not in the capture is an error naming it. Returns the
    /// landmarks bound to the capture.
    pub fn check<'a>(
        &self,
        joints: &[Joint],
        sides: &[Side],
        capture: &'a Capture,
    ) -> Result<Landmarks<'a>, MocapError> {
        let mut out = Landmarks {
            capture,
            right: BTreeMap::new(),
            left: BTreeMap::new(),
            body: BTreeMap::new(),
        };
        for joint in joints {
            for &side in sides {
                for name in joint.landmarks() {
                    self.bind(joint.name(), side, name, "", &mut out)?;
                }
            }
        }
        Ok(out)
    }

    fn bind(
        &self,
        joint: &str,
        side: Side,
        name: &str,
        why: &str,
        out: &mut Landmarks<'_>,
    ) -> Result<(), MocapError> {
        let Some((source, section)) = self.find(side, name) else {
            return Err(MocapError::MissingLandmark {
                landmark: name.to_string(),
                joint: joint.to_string(),
                side: side.name(),
                section: format!("{}] or [body", side.name()),
                why: why.to_string(),
            });
        };
        let labels: Vec<&str> = match source {
            Source::One(l) if l == HARRINGTON => {
                for p in PELVIS {
                    self.bind(joint, side, p, " (for the Harrington hip centre)", out)?;
                }
                out.insert(side, section, name, Bound::Harrington);
                return Ok(());
            }
            Source::One(l) => vec![l.as_str()],
            Source::Midpoint(v) => v.iter().map(String::as_str).collect(),
        };
        let mut idx = Vec::with_capacity(labels.len());
        for l in labels {
            let i = out
                .capture
                .marker(l)
                .ok_or_else(|| MocapError::UnknownLabel {
                    label: l.to_string(),
                    landmark: name.to_string(),
                    section: section.to_string(),
                    have: out.capture.labels.join(", "),
                })?;
            idx.push(i);
        }
        out.insert(side, section, name, Bound::Markers(idx));
        Ok(())
    }
}

impl<'a> Landmarks<'a> {
    fn insert(&mut self, side: Side, section: &str, name: &str, b: Bound) {
        let m = match (section, side) {
            ("body", _) => &mut self.body,
            (_, Side::Right) => &mut self.right,
            (_, Side::Left) => &mut self.left,
        };
        m.insert(name.to_string(), b);
    }

    /// The capture.
    pub fn capture(&self) -> &'a Capture {
        self.capture
    }

    fn bound(&self, side: Side, name: &str) -> Option<&Bound> {
        let s = match side {
            Side::Right => &self.right,
            Side::Left => &self.left,
        };
        s.get(name).or_else(|| self.body.get(name))
    }

    /// A landmark's position in a frame; `None` when a marker it reads is missing (or the
    /// landmark was not checked).
    pub fn landmark(&self, frame: usize, side: Side, name: &str) -> Option<Vector3<f64>> {
        match self.bound(side, name)? {
            Bound::Markers(idx) => {
                let mut sum = Vector3::zeros();
                for &i in idx {
                    sum += self.capture.point(frame, i)?;
                }
                Some(sum / idx.len() as f64)
            }
            Bound::Harrington => {
                let at = |n: &str| self.landmark(frame, side, n);
                let [ar, al, pr, pl] = PELVIS.map(at);
                harrington(
                    side,
                    [ar?, al?, pr?, pl?],
                    self.capture.millimetres_per_unit(),
                )
            }
        }
    }
}

/// The Harrington et al. 2007 hip centre of `side` from the pelvis markers `[ASIS_right,
/// ASIS_left, PSIS_right, PSIS_left]` (lab frame, a unit of `mm_per_unit` millimetres);
/// `None` when they do not span a frame.
pub fn harrington(side: Side, pelvis: [Vector3<f64>; 4], mm_per_unit: f64) -> Option<Vector3<f64>> {
    let [ar, al, pr, pl] = pelvis;
    let asis = (ar + al) / 2.0;
    let psis = (pr + pl) / 2.0;
    let pw = (ar - al).norm();
    let depth = asis - psis;
    let pd = depth.norm();
    if !(pw > 0.0 && pd > 0.0) {
        return None;
    }
    let z = (ar - al) / pw;
    let x = depth - z * z.dot(&depth);
    let xn = x.norm();
    if xn <= 1e-6 * pd {
        return None;
    }
    let x = x / xn;
    let y = z.cross(&x);
    let mm = 1.0 / mm_per_unit;
    let hx = -0.24 * pd - 9.9 * mm;
    let hy = -0.30 * pw - 10.9 * mm;
    let hz = (0.33 * pw + 7.3 * mm) * if side == Side::Right { 1.0 } else { -1.0 };
    Some(asis + x * hx + y * hy + z * hz)
}
