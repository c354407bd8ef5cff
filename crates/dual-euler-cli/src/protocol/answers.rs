//! The answer types and their JSON ([`Answer`]'s `Serialize`, keys in sorted order), the unit
//! conversion of every [`Angle`] ([`Answer::in_degrees`]), and the one function building an
//! answer's body from any problem's answer ([`body`], read through [`Outcome`]).

use dual_euler::outcome::Outcome;
use dual_euler::problem::{self, InputKind, Set};
use dual_euler::three_c::{Checked, Joints, LimitViolation, Variable};
use dual_euler::{Combination, Kind};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};
use serde_json::Value;
use serde_json::value::RawValue;

/// An angle in radians. Its JSON is the number; [`Answer::in_degrees`] converts every `Angle`
/// of an answer and nothing else.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Angle(pub f64);

/// One solution: three angles, and the slides for screws and 3C robots.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// The angles (`theta_i` for ik3c).
    pub angles: [Angle; 3],
    /// The slides (`d_i` for ik3c), absent for rotations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slides: Option<[f64; 3]>,
    /// Its Jacobian (and the propagated covariance), when the request asked
    /// (`"covariance"`, `"jacobian": true`).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<Uncertainty>,
}

/// The Jacobian of one solution with respect to a perturbation of the input
/// (`dual_euler::jacobian`): rows the solution's variables (three angles, then three slides),
/// columns the tangent's (`omega`, then `v`); the propagated covariance `J S J^T`; the
/// conditioning (the smallest singular value of the axes at the solution); whether first order
/// is adequate. Angle rows (and the covariance's angle rows and columns) follow the answer's
/// unit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Uncertainty {
    /// `k x m`, row-major rows.
    pub jacobian: Vec<Vec<f64>>,
    /// `k x k`, when a covariance was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub covariance: Option<Vec<Vec<f64>>>,
    /// The conditioning.
    pub conditioning: f64,
    /// Whether first order is adequate, when a covariance was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adequate: Option<bool>,
}

impl Units for Uncertainty {
    fn degrees(&mut self) {
        let k = 180.0 / core::f64::consts::PI;
        for row in self.jacobian.iter_mut().take(3) {
            row.iter_mut().for_each(|x| *x *= k);
        }
        if let Some(c) = &mut self.covariance {
            for (r, row) in c.iter_mut().enumerate() {
                for (col, x) in row.iter_mut().enumerate() {
                    *x *= if r < 3 { k } else { 1.0 } * if col < 3 { k } else { 1.0 };
                }
            }
        }
    }
}

impl Solution {
    /// A solution of a problem: its slides only when the problem decomposes a rigid motion.
    fn of(set: &Set<f64>, motion: bool) -> Self {
        Self {
            angles: set.map(|x| Angle(x.angle)),
            slides: motion.then(|| set.map(|x| x.slide)),
            uncertainty: None,
        }
    }

    fn joints(j: &Joints<f64>) -> Self {
        Self {
            angles: j.angles.map(Angle),
            slides: Some(j.slides),
            uncertainty: None,
        }
    }
}

/// A kind, written as [`Kind::name`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KindName(pub Kind);

impl Serialize for KindName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.name())
    }
}

/// A gimbal lock, the same fields in every op: a one-parameter family of solutions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Lock {
    /// Whether the split of the first and third angles is free (always for rotations; for
    /// screws and 3C robots only when the translation does not fix it).
    pub angle_free: bool,
    /// Why the family exists.
    pub cause: &'static str,
    /// `"sum"` or `"difference"` of the first and third angles.
    pub combination: &'static str,
    /// What is determined, in words.
    pub determined: String,
    /// What is free, in words.
    pub free: &'static str,
    /// The unit direction in slide space along which the slides may move (screws, 3C).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_slides: Option<[f64; 3]>,
    /// Always [`Kind::GimbalLock`].
    pub kind: KindName,
    /// How far the family composes back from the input (`GimbalLock::residual`): rounding at
    /// the default `gimbal_lock`, about the distance to the lock with a loosened one.
    pub residual: f64,
    /// The determined combination's value.
    pub value: Angle,
}

/// The two solutions coincide.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DoubleRoot {
    /// Why.
    pub cause: &'static str,
    /// What is free, in words.
    pub free: &'static str,
    /// The free slide direction (screws, 3C: the joint axes are coplanar).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_slides: Option<[f64; 3]>,
    /// Always [`Kind::DoubleRoot`].
    pub kind: KindName,
}

/// One exact solution; the other root's nearest solution is reported.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Single {
    /// Why.
    pub cause: &'static str,
    /// Always [`Kind::Single`].
    pub kind: KindName,
    /// The other root's nearest solution.
    pub other: Solution,
    /// Its residual.
    pub other_residual: f64,
}

/// The `"degenerate"` object of an exact answer that is not regular.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Degenerate {
    /// A gimbal lock.
    GimbalLock(Lock),
    /// A double root.
    DoubleRoot(DoubleRoot),
    /// One exact solution.
    Single(Single),
}

impl Degenerate {
    /// Its kind.
    pub fn kind(&self) -> Kind {
        match self {
            Degenerate::GimbalLock(_) => Kind::GimbalLock,
            Degenerate::DoubleRoot(_) => Kind::DoubleRoot,
            Degenerate::Single(_) => Kind::Single,
        }
    }
}

/// A limit violation, written as the library writes it ([`LimitViolation`]'s `Display`: in the
/// robot's units, degrees when the output is in degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reason(pub LimitViolation);

impl Serialize for Reason {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

/// An exact solution outside the joint limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dropped {
    /// The angles.
    pub angles: [Angle; 3],
    /// The first limit it breaks.
    pub reason: Reason,
    /// The slides.
    pub slides: [f64; 3],
}

/// What an answer says.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    /// `"ok"` with exact solutions (every solution within the limits).
    Exact {
        /// The answer's kind: the degenerate case's, `regular`, or for ik3c the library's
        /// [`Inverse::kind`](dual_euler::three_c::Inverse::kind) (`outside_limits`).
        kind: Kind,
        /// The solutions.
        solutions: Vec<Solution>,
        /// Present when the kind is not regular.
        degenerate: Option<Degenerate>,
        /// Solutions outside the joint limits (ik3c).
        dropped: Vec<Dropped>,
    },
    /// `"unreachable"`: the nearest solution.
    Unreachable {
        /// The nearest solution.
        nearest: Solution,
        /// Its residual.
        residual: f64,
    },
    /// `"ok"` with a pose (fk3c).
    Pose {
        /// Row-major 4x4.
        pose: [[f64; 4]; 4],
    },
    /// `"ok"` with a rotation (compose).
    Composed {
        /// Row-major 3x3.
        matrix: [[f64; 3]; 3],
        /// The unit quaternion, `[x, y, z, w]` or with `scalar_first` `[w, x, y, z]`.
        quaternion: [f64; 4],
    },
    /// `"error"`.
    Error {
        /// The message.
        error: String,
    },
}

/// How far a typed input was from a unit quaternion or a rotation, when the request asked for
/// it to be normalized (`"normalize": true`, `--normalize`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Normalized {
    /// `|norm(q) - 1|` for a quaternion (divided by its norm); for a matrix, the largest entry
    /// of `M - R`, `R` its nearest rotation (the SVD polar factor,
    /// [`dual_euler::rotation::nearest_rotation`]).
    pub distance: f64,
    /// `"quaternion"` or `"rotation"`.
    pub input: &'static str,
}

/// One answer: the request's id, echoed byte for byte, and what the library said.
#[derive(Clone, Debug)]
pub struct Answer<'a> {
    /// The request's `"id"` as it was written (`null` when absent or unreadable).
    pub id: Option<&'a RawValue>,
    /// The answer.
    pub body: Body,
    /// The angles are in degrees already (a robot in degrees answers in its unit):
    /// [`Answer::in_degrees`] leaves them.
    pub degrees: bool,
    /// The normalization of the input, when asked for.
    pub normalized: Option<Normalized>,
}

impl PartialEq for Answer<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.id.map(RawValue::get) == other.id.map(RawValue::get)
            && self.body == other.body
            && self.degrees == other.degrees
            && self.normalized == other.normalized
    }
}

/// Keys in sorted order, as the protocol has always written them.
impl Serialize for Answer<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        let kind = KindName(self.kind());
        match &self.body {
            Body::Exact {
                solutions,
                degenerate,
                dropped,
                ..
            } => {
                if let Some(d) = degenerate {
                    m.serialize_entry("degenerate", d)?;
                }
                if !dropped.is_empty() {
                    m.serialize_entry("dropped", dropped)?;
                }
                m.serialize_entry("id", &self.id)?;
                m.serialize_entry("kind", &kind)?;
                if let Some(n) = &self.normalized {
                    m.serialize_entry("normalized", n)?;
                }
                m.serialize_entry("solutions", solutions)?;
                m.serialize_entry("status", "ok")?;
            }
            Body::Unreachable { nearest, residual } => {
                m.serialize_entry("id", &self.id)?;
                m.serialize_entry("kind", &kind)?;
                m.serialize_entry("nearest", nearest)?;
                if let Some(n) = &self.normalized {
                    m.serialize_entry("normalized", n)?;
                }
                m.serialize_entry("residual", residual)?;
                m.serialize_entry("status", Kind::Unreachable.name())?;
            }
            Body::Pose { pose } => {
                m.serialize_entry("id", &self.id)?;
                m.serialize_entry("kind", &kind)?;
                m.serialize_entry("pose", pose)?;
                m.serialize_entry("status", "ok")?;
            }
            Body::Composed { matrix, quaternion } => {
                m.serialize_entry("id", &self.id)?;
                m.serialize_entry("kind", &kind)?;
                m.serialize_entry("matrix", matrix)?;
                m.serialize_entry("quaternion", quaternion)?;
                m.serialize_entry("status", "ok")?;
            }
            Body::Error { error } => {
                m.serialize_entry("error", error)?;
                m.serialize_entry("id", &self.id)?;
                m.serialize_entry("kind", &kind)?;
                m.serialize_entry("status", "error")?;
            }
        }
        m.end()
    }
}

/// Conversion of every [`Angle`] inside a value to degrees.
trait Units {
    fn degrees(&mut self);
}

impl Units for Angle {
    fn degrees(&mut self) {
        self.0 = crate::units::angle_out(self.0, true);
    }
}

impl<T: Units> Units for [T] {
    fn degrees(&mut self) {
        self.iter_mut().for_each(T::degrees);
    }
}

impl<T: Units> Units for Option<T> {
    fn degrees(&mut self) {
        if let Some(x) = self {
            x.degrees();
        }
    }
}

impl Units for Solution {
    fn degrees(&mut self) {
        self.angles.degrees();
        if let Some(u) = &mut self.uncertainty {
            u.degrees();
        }
    }
}

impl Units for Reason {
    fn degrees(&mut self) {
        let v = &mut self.0;
        if v.variable == Variable::Angle && !v.degrees {
            v.value = crate::units::angle_out(v.value, true);
            v.range = v.range.map(|x| crate::units::angle_out(x, true));
            v.degrees = true;
        }
    }
}

impl Units for Dropped {
    fn degrees(&mut self) {
        self.angles.degrees();
        self.reason.degrees();
    }
}

impl Units for Degenerate {
    fn degrees(&mut self) {
        match self {
            Degenerate::GimbalLock(l) => l.value.degrees(),
            Degenerate::DoubleRoot(_) => {}
            Degenerate::Single(s) => s.other.degrees(),
        }
    }
}

impl Units for Body {
    fn degrees(&mut self) {
        match self {
            Body::Exact {
                solutions,
                degenerate,
                dropped,
                ..
            } => {
                solutions.degrees();
                degenerate.degrees();
                dropped.degrees();
            }
            Body::Unreachable { nearest, .. } => nearest.degrees(),
            Body::Pose { .. } | Body::Composed { .. } | Body::Error { .. } => {}
        }
    }
}

pub(super) fn json_text(v: &impl Serialize) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

impl<'a> Answer<'a> {
    /// An error answer.
    pub fn error(id: Option<&'a RawValue>, error: String) -> Self {
        Self::new(id, Body::Error { error })
    }

    /// An answer in radians, with no normalization.
    pub fn new(id: Option<&'a RawValue>, body: Body) -> Self {
        Self {
            id,
            body,
            degrees: false,
            normalized: None,
        }
    }

    /// The `"kind"` of every answer: the decomposition's kind, `regular` for a pose or a
    /// composed rotation (one answer, always), `invalid` for an error.
    pub fn kind(&self) -> Kind {
        match &self.body {
            Body::Exact { kind, .. } => *kind,
            Body::Unreachable { .. } => Kind::Unreachable,
            Body::Pose { .. } | Body::Composed { .. } => Kind::Regular,
            Body::Error { .. } => Kind::Invalid,
        }
    }

    /// The same answer with every angle in degrees (solutions, nearest, a lock's value, the
    /// other root of a single answer, dropped solutions and their reasons); an answer in
    /// degrees already (a robot's in degrees) is left as it is.
    pub fn in_degrees(mut self) -> Self {
        if !self.degrees {
            self.body.degrees();
            self.degrees = true;
        }
        self
    }

    /// The answer as one line of JSON.
    pub fn to_json(&self) -> String {
        json_text(self)
    }

    /// The answer as a JSON value (the id parsed as JSON numbers are, so not byte for byte; an
    /// id that is no `f64`, such as `1e999`, as the string of its text).
    pub fn to_value(&self) -> Value {
        let mut v = serde_json::to_value(Answer {
            id: None,
            ..self.clone()
        })
        .unwrap_or(Value::Null);
        if let (Some(id), Some(o)) = (self.id, v.as_object_mut()) {
            let parsed = serde_json::from_str(id.get()).unwrap_or_else(|_| id.get().into());
            o.insert("id".into(), parsed);
        }
        v
    }
}

fn combination(c: Combination) -> &'static str {
    match c {
        Combination::Sum => "sum",
        Combination::Difference => "difference",
    }
}

fn determined(c: Combination) -> String {
    format!("{} of the first and third angles", combination(c))
}

/// Why a lock, a double root, a single answer: chosen by the kind and whether the problem has
/// slides (it decomposes a rigid motion).
const ROTATION_LOCK_CAUSE: &str = "the first and third axes are aligned (R n3 = +-n1)";
const ROTATION_LOCK_FREE: &str =
    "the split of the first and third angles (the representative has the third angle zero)";
const MOTION_LOCK_CAUSE: &str = "joint axes 1 and 3 are parallel";
const MOTION_LOCK_FREE: &str = "slides along free_slides";
const MOTION_LOCK_ANGLE_FREE: &str =
    "slides along free_slides, and the split of the first and third angles";
const ROTATION_DOUBLE_CAUSE: &str = "the two solutions coincide (the reachability boundary)";
const ROTATION_DOUBLE_FREE: &str = "nothing: the two solutions coincide";
const MOTION_DOUBLE_CAUSE: &str = "double root: the joint axes are coplanar";
const MOTION_DOUBLE_FREE: &str = "slides + lambda * free_slides, for every lambda";
const SINGLE_CAUSE: &str = "the other root's slides do not compose back within the exactness \
                            bound (next to a gimbal lock they grow like 1 / distance)";

/// The `"degenerate"` object of an answer whose (unlimited) kind is `kind`.
fn degenerate(answer: &problem::Answer<f64>, kind: Kind, motion: bool) -> Option<Degenerate> {
    match kind {
        Kind::GimbalLock => {
            let (c, value) = answer.lock()?;
            // A rotation's lock always leaves the split free; a screw lock only when the
            // translation does not fix it.
            let angle_free = !motion || answer.angle_free();
            Some(Degenerate::GimbalLock(Lock {
                angle_free,
                cause: if motion {
                    MOTION_LOCK_CAUSE
                } else {
                    ROTATION_LOCK_CAUSE
                },
                combination: combination(c),
                determined: determined(c),
                free: match (motion, angle_free) {
                    (false, _) => ROTATION_LOCK_FREE,
                    (true, true) => MOTION_LOCK_ANGLE_FREE,
                    (true, false) => MOTION_LOCK_FREE,
                },
                free_slides: answer.free_slides(),
                kind: KindName(Kind::GimbalLock),
                residual: answer.residual().unwrap_or(0.0),
                value: Angle(value),
            }))
        }
        Kind::DoubleRoot => Some(Degenerate::DoubleRoot(DoubleRoot {
            cause: if motion {
                MOTION_DOUBLE_CAUSE
            } else {
                ROTATION_DOUBLE_CAUSE
            },
            free: if motion {
                MOTION_DOUBLE_FREE
            } else {
                ROTATION_DOUBLE_FREE
            },
            free_slides: answer.free_slides(),
            kind: KindName(Kind::DoubleRoot),
        })),
        Kind::Single => {
            let (other, other_residual) = answer.other()?;
            Some(Degenerate::Single(Single {
                cause: SINGLE_CAUSE,
                kind: KindName(Kind::Single),
                other: Solution::of(&other, motion),
                other_residual,
            }))
        }
        _ => None,
    }
}

/// The body of any problem's answer, read through [`Outcome`]: the kind, the exact solutions
/// (the first [`Outcome::exact_count`] slots) or the nearest one, the degenerate case's object
/// (a lock, a double root, a single answer's other root), and for a 3C robot
/// ([`problem::Answer::three_c`]) only the solutions within the joint limits (as the library
/// returns them: angles in the joint range, a family's member within the limits), the others
/// dropped with their reason, and the kind `outside_limits` when none is left.
pub fn body(answer: &problem::Answer<f64>, input: InputKind) -> Body {
    let motion = input == InputKind::Motion;
    let slots = answer.slots();
    let ik = answer.three_c();
    // The outcome's own kind (a 3C answer's before its limits).
    let kind = ik.map_or_else(|| answer.kind(), |ik| ik.outcome.kind());
    if !kind.is_exact() {
        return Body::Unreachable {
            nearest: Solution::of(&slots[0], motion),
            residual: answer.residual().unwrap_or(0.0),
        };
    }
    let solutions = match ik {
        Some(ik) => ik.accepted().map(Solution::joints).collect(),
        None => slots[..answer.exact_count()]
            .iter()
            .map(|s| Solution::of(s, motion))
            .collect(),
    };
    let dropped = ik.map_or_else(Vec::new, |ik| {
        ik.checked
            .iter()
            .flatten()
            .filter_map(|c| match c {
                Checked::Dropped { joints, violation } => Some(Dropped {
                    angles: joints.angles.map(Angle),
                    reason: Reason(*violation),
                    slides: joints.slides,
                }),
                Checked::Accepted(_) => None,
            })
            .collect()
    });
    Body::Exact {
        kind: answer.kind(),
        solutions,
        degenerate: degenerate(answer, kind, motion),
        dropped,
    }
}

/// A body with every angle in degrees (a robot's answer in its unit).
pub(super) fn degrees(mut body: Body) -> Body {
    body.degrees();
    body
}
