//! The JSON request/answer protocol shared by `batch` and the one-shot subcommands
//! (`docs/batch-protocol.md`): a typed [`Request`] read from one line, the library called once,
//! and a typed [`Answer`] built from the library's result and its [`Kind`], from which the JSON,
//! the one-shot tables ([`Answer::table`]) and the unit conversion ([`Answer::in_degrees`])
//! derive. Angles are [`Angle`]s wherever they appear: degrees follow the type of a field, never
//! its name. No angle the library returns is changed (the library puts them in `(-pi, pi]`, or
//! in the joint range a limit sets).
//!
//! [`Answerer`] is the batch path: a cache of the last solver, keyed by the request's solver
//! fields (`convention`; `axes` and `extrinsic`; compose's three; `lines`; `robot`), in front
//! of the one single-request function, so consecutive requests with the same solver build it
//! once and every answer goes through the same serializer.

use dual_euler::davenport::Davenport;
use dual_euler::euler::EulerAngles;
use dual_euler::generalized_dual::GeneralizedDual;
use dual_euler::screw::{Line, Screw};
use dual_euler::three_c::{Checked, Joints, LimitViolation, RobotDescription, Variable};
use dual_euler::{Combination, Convention, DavenportSolver, GeneralizedDualSolver, Kind, ThreeC};
use nalgebra::{Matrix3, Matrix4, Quaternion, UnitQuaternion, Vector3};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;
use serde_json::value::RawValue;

// ---------------------------------------------------------------------------------------------
// Answers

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
}

impl Solution {
    fn angles(a: &[f64; 3]) -> Self {
        Self {
            angles: a.map(Angle),
            slides: None,
        }
    }

    fn screws(s: &[Screw<f64>; 3]) -> Self {
        Self {
            angles: s.map(|x| Angle(x.angle)),
            slides: Some(s.map(|x| x.slide)),
        }
    }

    fn joints(j: &Joints<f64>) -> Self {
        Self {
            angles: j.angles.map(Angle),
            slides: Some(j.slides),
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

fn json_text(v: &impl Serialize) -> String {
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

const ROTATION_LOCK_CAUSE: &str = "the first and third axes are aligned (R n3 = +-n1)";
const ROTATION_LOCK_FREE: &str =
    "the split of the first and third angles (the representative has the third angle zero)";

fn rotation_lock(lock: &dual_euler::GimbalLock<f64>) -> (Vec<Solution>, Option<Degenerate>) {
    (
        vec![Solution::angles(&lock.representative)],
        Some(Degenerate::GimbalLock(Lock {
            angle_free: true,
            cause: ROTATION_LOCK_CAUSE,
            combination: combination(lock.combination),
            determined: determined(lock.combination),
            free: ROTATION_LOCK_FREE,
            free_slides: None,
            kind: KindName(Kind::GimbalLock),
            residual: lock.residual,
            value: Angle(lock.value),
        })),
    )
}

fn exact(solutions: Vec<Solution>, degenerate: Option<Degenerate>) -> Body {
    Body::Exact {
        kind: degenerate.as_ref().map_or(Kind::Regular, Degenerate::kind),
        solutions,
        degenerate,
        dropped: vec![],
    }
}

/// The answer of `euler`.
pub fn euler_body(result: &EulerAngles<f64>) -> Body {
    match result {
        EulerAngles::Regular { primary, alternate } => exact(
            vec![Solution::angles(primary), Solution::angles(alternate)],
            None,
        ),
        EulerAngles::GimbalLock(lock) => {
            let (s, d) = rotation_lock(lock);
            exact(s, d)
        }
    }
}

/// The answer of `davenport`.
pub fn davenport_body(result: &Davenport<f64>) -> Body {
    match result {
        Davenport::Regular { sets } => exact(
            vec![Solution::angles(&sets[0]), Solution::angles(&sets[1])],
            None,
        ),
        Davenport::DoubleRoot { set } => exact(
            vec![Solution::angles(set)],
            Some(Degenerate::DoubleRoot(DoubleRoot {
                cause: "the two solutions coincide (the reachability boundary)",
                free: "nothing: the two solutions coincide",
                free_slides: None,
                kind: KindName(Kind::DoubleRoot),
            })),
        ),
        Davenport::GimbalLock(lock) => {
            let (s, d) = rotation_lock(lock);
            exact(s, d)
        }
        Davenport::Unreachable { nearest, residual } => Body::Unreachable {
            nearest: Solution::angles(nearest),
            residual: *residual,
        },
    }
}

/// The answer of `screw` (and of `ik3c` before its joint limits).
pub fn dual_body(g: &GeneralizedDual<f64>) -> Body {
    match g {
        GeneralizedDual::Regular { sets } => exact(
            vec![Solution::screws(&sets[0]), Solution::screws(&sets[1])],
            None,
        ),
        GeneralizedDual::Single {
            set,
            other,
            other_residual,
        } => exact(
            vec![Solution::screws(set)],
            Some(Degenerate::Single(Single {
                cause: "the other root's slides do not compose back within the exactness bound \
                        (next to a gimbal lock they grow like 1 / distance)",
                kind: KindName(Kind::Single),
                other: Solution::screws(other),
                other_residual: *other_residual,
            })),
        ),
        GeneralizedDual::DoubleRoot { set, free_slides } => exact(
            vec![Solution::screws(set)],
            Some(Degenerate::DoubleRoot(DoubleRoot {
                cause: "double root: the joint axes are coplanar",
                free: "slides + lambda * free_slides, for every lambda",
                free_slides: Some(*free_slides),
                kind: KindName(Kind::DoubleRoot),
            })),
        ),
        GeneralizedDual::GimbalLock(lock) => exact(
            lock.sets.iter().map(Solution::screws).collect(),
            Some(Degenerate::GimbalLock(Lock {
                angle_free: lock.angle_free,
                cause: "joint axes 1 and 3 are parallel",
                combination: combination(lock.rotation.combination),
                determined: determined(lock.rotation.combination),
                free: if lock.angle_free {
                    "slides along free_slides, and the split of the first and third angles"
                } else {
                    "slides along free_slides"
                },
                free_slides: Some(lock.free_slides),
                kind: KindName(Kind::GimbalLock),
                residual: lock.residual,
                value: Angle(lock.rotation.value),
            })),
        ),
        GeneralizedDual::Unreachable { nearest, residual } => Body::Unreachable {
            nearest: Solution::screws(nearest),
            residual: *residual,
        },
    }
}

/// The answer of `ik3c`: the outcome as it leaves the library ([`Inverse::outcome_in_range`]),
/// with only the solutions within the joint limits (as the library returns them: angles in the
/// joint range, a family's member within the limits) and the others dropped with their reason.
///
/// [`Inverse::outcome_in_range`]: dual_euler::three_c::Inverse::outcome_in_range
pub fn ik3c_body(ik: &dual_euler::three_c::Inverse<f64>) -> Body {
    let mut body = dual_body(&ik.outcome_in_range());
    if let Body::Exact {
        kind,
        solutions,
        dropped,
        ..
    } = &mut body
    {
        *kind = ik.kind();
        *solutions = ik.accepted().map(Solution::joints).collect();
        *dropped = ik
            .checked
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
            .collect();
    }
    body
}

// ---------------------------------------------------------------------------------------------
// Requests

/// A field that is present, also when it is `null` (which is then refused as ill-typed).
fn present<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Value>, D::Error> {
    Value::deserialize(d).map(Some)
}

/// One request line. Every field is read as JSON and checked by the op that takes it; a field
/// the protocol does not have is refused by name.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Request<'a> {
    /// Echoed byte for byte.
    #[serde(borrow, default)]
    pub id: Option<&'a RawValue>,
    #[serde(default, deserialize_with = "present")]
    op: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    convention: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    rotation: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    quaternion: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    scalar_first: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    normalize: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    axes: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    extrinsic: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    angles: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    lines: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    transform: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    robot: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    pose: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    joints: Option<Value>,
}

/// The id of a line that is not a valid request, when it has one.
#[derive(Deserialize)]
struct IdOnly<'a> {
    #[serde(borrow, default)]
    id: Option<&'a RawValue>,
}

/// Serde's message without its position (a request is one line).
fn without_position(e: &serde_json::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at line ") {
        Some(k) => s[..k].to_string(),
        None => s,
    }
}

/// Reads one line: the request, or the error answer (with the id when one could be read).
fn parse(line: &str) -> Result<Request<'_>, (Option<&RawValue>, String)> {
    // Serde would also read a struct from an array: only an object is a request.
    let object = line.trim_start().starts_with('{');
    match serde_json::from_str::<Request>(line) {
        Ok(r) if object => Ok(r),
        r => Err(match serde_json::from_str::<Value>(line) {
            Err(e) => (None, format!("not JSON: {e}")),
            Ok(Value::Object(_)) => {
                let id = serde_json::from_str::<IdOnly>(line).ok().and_then(|r| r.id);
                let e = r.err().map_or_else(String::new, |e| without_position(&e));
                (id, e)
            }
            Ok(_) => (None, "a request must be a JSON object".into()),
        }),
    }
}

/// The ops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// Euler angles in one of the 24 conventions.
    Euler,
    /// Davenport angles about three axes.
    Davenport,
    /// Screws about three lines.
    Screw,
    /// 3C inverse kinematics.
    Ik3c,
    /// 3C forward kinematics.
    Fk3c,
    /// Angles to a rotation.
    Compose,
}

const ROTATION: (&str, &str) = (
    "rotation",
    "3x3 rotation matrix, row-major (orthonormal to 1e-6, determinant +1); or `quaternion`",
);
const QUATERNION: (&str, &str) = (
    "quaternion",
    "[x, y, z, w] (SciPy's order), unit to 1e-6; [w, x, y, z] with `scalar_first`",
);
const SCALAR_FIRST: (&str, &str) = (
    "scalar_first",
    "bool, default false: quaternions are [w, x, y, z] (SciPy's from_quat(q, scalar_first=True))",
);
const NORMALIZE: (&str, &str) = (
    "normalize",
    "bool, default false: normalize the quaternion, or project the matrix onto its nearest \
     rotation, and report how far it was (`normalized`)",
);
const NORMALIZE_BLOCK: (&str, &str) = (
    "normalize",
    "bool, default false: project the rotation block onto its nearest rotation, and report how \
     far it was (`normalized`)",
);
const EXTRINSIC: (&str, &str) = (
    "extrinsic",
    "bool, default false: R = R_n3(a3) R_n2(a2) R_n1(a1) instead of R_n1(a1) R_n2(a2) R_n3(a3)",
);
const AXES: (&str, &str) = ("axes", "three 3-vectors (normalized by the tool)");
const CONVENTION: (&str, &str) = (
    "convention",
    "one of the 24, SciPy style (\"ZXZ\" intrinsic, \"zxz\" extrinsic)",
);
const ROBOT: (&str, &str) = (
    "robot",
    "{\"links\": [{\"alpha\", \"a\"} x3], \"base\"?, \"tool\"?, \"offsets\"?, \"limits\"?, \
     \"degrees\"?}: its angles in and out (joints, solutions) are in its unit",
);

impl Op {
    /// Every op, in the order the help lists them.
    pub const ALL: [Op; 6] = [
        Op::Euler,
        Op::Davenport,
        Op::Screw,
        Op::Ik3c,
        Op::Fk3c,
        Op::Compose,
    ];

    /// The op's name in requests.
    pub fn name(self) -> &'static str {
        match self {
            Op::Euler => "euler",
            Op::Davenport => "davenport",
            Op::Screw => "screw",
            Op::Ik3c => "ik3c",
            Op::Fk3c => "fk3c",
            Op::Compose => "compose",
        }
    }

    /// The fields the op takes besides `id` and `op`, each with what it is: the one definition
    /// the field check and `dual-euler batch --help` read.
    pub fn fields(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Op::Euler => &[CONVENTION, ROTATION, QUATERNION, SCALAR_FIRST, NORMALIZE],
            Op::Davenport => &[
                AXES,
                EXTRINSIC,
                ROTATION,
                QUATERNION,
                SCALAR_FIRST,
                NORMALIZE,
            ],
            Op::Screw => &[
                (
                    "lines",
                    "three objects {\"direction\": [3], \"point\": [3]}",
                ),
                ("transform", "4x4 rigid motion, row-major"),
                NORMALIZE_BLOCK,
            ],
            Op::Ik3c => &[
                ROBOT,
                ("pose", "4x4 rigid motion, row-major"),
                NORMALIZE_BLOCK,
            ],
            Op::Fk3c => &[
                ROBOT,
                (
                    "joints",
                    "{\"angles\": [3], \"slides\": [3]}, the angles in the robot's unit",
                ),
            ],
            Op::Compose => &[
                CONVENTION,
                AXES,
                EXTRINSIC,
                (
                    "angles",
                    "[3], radians: the Euler angles (with `convention`) or \
                  Davenport angles (with `axes`)",
                ),
                (
                    "scalar_first",
                    "bool, default false: the answer's quaternion is [w, x, y, z] (SciPy's \
                     as_quat(scalar_first=True)); [x, y, z, w] otherwise",
                ),
            ],
        }
    }

    fn parse(v: Option<&Value>) -> Result<Op, String> {
        let names = || {
            Op::ALL
                .iter()
                .map(|o| o.name())
                .collect::<Vec<_>>()
                .join(", ")
        };
        match v {
            None => Err("missing field `op`".into()),
            Some(Value::String(op)) => Op::ALL
                .into_iter()
                .find(|o| o.name() == op)
                .ok_or_else(|| format!("unknown op {op:?}: expected one of {}", names())),
            Some(_) => Err("field `op` must be a string".into()),
        }
    }
}

/// The list of ops and their fields, for `dual-euler batch --help` and the manual page.
pub fn ops_help() -> String {
    let mut out = String::from("Ops and their fields (besides \"id\" and \"op\"):\n");
    for op in Op::ALL {
        out.push_str(&format!("\n  \"{}\"\n", op.name()));
        for (name, what) in op.fields() {
            out.push_str(&format!("      {name}: {what}\n"));
        }
    }
    out.push_str(
        "\nAngles are radians, except a robot's in degrees (\"degrees\": true). Every answer has \
         \"id\", \"kind\" and \"status\"; docs/batch-protocol.md specifies them.\n",
    );
    out
}

impl Request<'_> {
    /// The fields given besides `id` and `op`, by name.
    fn given(&self) -> [(&'static str, bool); 13] {
        [
            ("convention", self.convention.is_some()),
            ("rotation", self.rotation.is_some()),
            ("quaternion", self.quaternion.is_some()),
            ("scalar_first", self.scalar_first.is_some()),
            ("normalize", self.normalize.is_some()),
            ("axes", self.axes.is_some()),
            ("extrinsic", self.extrinsic.is_some()),
            ("angles", self.angles.is_some()),
            ("lines", self.lines.is_some()),
            ("transform", self.transform.is_some()),
            ("robot", self.robot.is_some()),
            ("pose", self.pose.is_some()),
            ("joints", self.joints.is_some()),
        ]
    }

    /// Refuses a field the op does not take.
    fn check_fields(&self, op: Op) -> Result<(), String> {
        let takes = op.fields();
        match self
            .given()
            .iter()
            .find(|(name, given)| *given && !takes.iter().any(|(t, _)| t == name))
        {
            Some((name, _)) => Err(format!(
                "unknown field `{name}` for op \"{}\": it takes {}",
                op.name(),
                takes
                    .iter()
                    .map(|(t, _)| format!("`{t}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            None => Ok(()),
        }
    }

    /// The fields that build the op's solver: the cache key.
    fn solver_key(&self, op: Op) -> [Option<&Value>; 3] {
        match op {
            Op::Euler => [self.convention.as_ref(), None, None],
            Op::Davenport => [self.axes.as_ref(), self.extrinsic.as_ref(), None],
            // Every field that decides which solver (or which error) compose builds.
            Op::Compose => [
                self.convention.as_ref(),
                self.axes.as_ref(),
                self.extrinsic.as_ref(),
            ],
            Op::Screw => [self.lines.as_ref(), None, None],
            Op::Ik3c | Op::Fk3c => [self.robot.as_ref(), None, None],
        }
    }
}

fn field<'v>(v: &'v Option<Value>, name: &str) -> Result<&'v Value, String> {
    v.as_ref().ok_or_else(|| format!("missing field `{name}`"))
}

fn get<'v>(o: &'v serde_json::Map<String, Value>, name: &str) -> Result<&'v Value, String> {
    o.get(name).ok_or_else(|| format!("missing field `{name}`"))
}

fn number(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what} must be a finite number, got {v}"))
}

fn vector<const N: usize>(v: &Value, what: &str) -> Result<[f64; N], String> {
    let arr = v
        .as_array()
        .ok_or_else(|| format!("{what} must be an array of {N} numbers"))?;
    if arr.len() != N {
        return Err(format!("{what} must have {N} entries, got {}", arr.len()));
    }
    let mut out = [0.0; N];
    for (i, x) in arr.iter().enumerate() {
        out[i] = number(x, &format!("{what}[{i}]"))?;
    }
    Ok(out)
}

fn matrix<const N: usize>(v: &Value, what: &str) -> Result<[[f64; N]; N], String> {
    let rows = v
        .as_array()
        .ok_or_else(|| format!("{what} must be a {N}x{N} array (row-major)"))?;
    if rows.len() != N {
        return Err(format!("{what} must have {N} rows, got {}", rows.len()));
    }
    let mut out = [[0.0; N]; N];
    for (r, row) in rows.iter().enumerate() {
        out[r] = vector::<N>(row, &format!("{what}[{r}]"))?;
    }
    Ok(out)
}

fn matrix3(v: &Value, what: &str) -> Result<Matrix3<f64>, String> {
    let m = matrix::<3>(v, what)?;
    Ok(Matrix3::from_fn(|r, c| m[r][c]))
}

fn matrix4(v: &Value, what: &str) -> Result<Matrix4<f64>, String> {
    let m = matrix::<4>(v, what)?;
    Ok(Matrix4::from_fn(|r, c| m[r][c]))
}

fn core_error(what: &str, e: dual_euler::Error) -> String {
    format!("{what}: {e}")
}

fn axes(v: &Value) -> Result<[Vector3<f64>; 3], String> {
    let arr = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or("field `axes` must be an array of three 3-vectors")?;
    let mut out = [Vector3::zeros(); 3];
    for (i, a) in arr.iter().enumerate() {
        out[i] = Vector3::from(vector::<3>(a, &format!("axes[{i}]"))?);
    }
    Ok(out)
}

fn lines(v: &Value) -> Result<[Line<f64>; 3], String> {
    let arr = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or("field `lines` must be an array of three objects {\"direction\", \"point\"}")?;
    let mut out = [Line::z_axis(); 3];
    for (i, l) in arr.iter().enumerate() {
        let o = l
            .as_object()
            .ok_or_else(|| format!("lines[{i}] must be an object"))?;
        if let Some(k) = o.keys().find(|k| *k != "direction" && *k != "point") {
            return Err(format!(
                "lines[{i}]: unknown field `{k}`, expected `direction` or `point`"
            ));
        }
        let what = |f: &str| format!("lines[{i}].{f}");
        let d = vector::<3>(
            get(o, "direction").map_err(|e| format!("lines[{i}]: {e}"))?,
            &what("direction"),
        )?;
        let p = vector::<3>(
            get(o, "point").map_err(|e| format!("lines[{i}]: {e}"))?,
            &what("point"),
        )?;
        out[i] = Line::new(Vector3::from(d), Vector3::from(p))
            .map_err(|e| core_error(&format!("lines[{i}]"), e))?;
    }
    Ok(out)
}

/// Reads a robot from a protocol field (the JSON form of [`RobotDescription`]).
pub fn robot(v: &Value) -> Result<ThreeC<f64>, String> {
    let desc = RobotDescription::deserialize(v).map_err(|e| format!("field `robot`: {e}"))?;
    desc.build().map_err(|e| core_error("robot", e))
}

/// A request's solver, built from its solver fields.
enum Solver {
    Euler(Convention),
    Davenport(Box<DavenportSolver<f64>>),
    Screw(Box<GeneralizedDualSolver<f64>>),
    Robot(Box<ThreeC<f64>>),
}

fn flag(v: &Option<Value>, name: &str) -> Result<bool, String> {
    match v {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(_) => Err(format!("field `{name}` must be a boolean")),
    }
}

fn davenport_solver(req: &Request) -> Result<Solver, String> {
    let ax = axes(field(&req.axes, "axes")?)?;
    let solver = if flag(&req.extrinsic, "extrinsic")? {
        DavenportSolver::extrinsic(ax)
    } else {
        DavenportSolver::new(ax)
    };
    Ok(Solver::Davenport(Box::new(
        solver.map_err(|e| core_error("axes", e))?,
    )))
}

fn euler_solver(req: &Request) -> Result<Solver, String> {
    let name = field(&req.convention, "convention")?
        .as_str()
        .ok_or("field `convention` must be a string")?;
    Ok(Solver::Euler(
        Convention::parse(name).map_err(|e| core_error("convention", e))?,
    ))
}

fn build_solver(op: Op, req: &Request) -> Result<Solver, String> {
    Ok(match op {
        Op::Euler => euler_solver(req)?,
        Op::Davenport => davenport_solver(req)?,
        Op::Compose => match (&req.convention, &req.axes) {
            (Some(_), None) if req.extrinsic.is_some() => {
                return Err(
                    "field `extrinsic` goes with `axes`; a convention says its frame by \
                            its case (\"ZXZ\" intrinsic, \"zxz\" extrinsic)"
                        .into(),
                );
            }
            (Some(_), None) => euler_solver(req)?,
            (None, Some(_)) => davenport_solver(req)?,
            (Some(_), Some(_)) => return Err("give `convention` or `axes`, not both".into()),
            (None, None) => return Err("missing field `convention` (or `axes`)".into()),
        },
        Op::Screw => Solver::Screw(Box::new(
            GeneralizedDualSolver::new(lines(field(&req.lines, "lines")?)?)
                .map_err(|e| core_error("lines", e))?,
        )),
        Op::Ik3c | Op::Fk3c => Solver::Robot(Box::new(robot(field(&req.robot, "robot")?)?)),
    })
}

/// A request's rotation as it was given.
enum RotationIn {
    Matrix(Matrix3<f64>),
    Quaternion(Quaternion<f64>),
}

const NORMALIZE_HINT: &str =
    " (\"normalize\": true, or --normalize on the command line, normalizes it)";

/// A check of a typed rotation failed: the message says how to have it normalized.
fn rotation_error(what: &str, e: dual_euler::Error) -> String {
    use dual_euler::Error as E;
    let hint = match e {
        E::NotOrthonormal { .. } | E::NotProperRotation { .. } | E::NotUnitQuaternion { .. } => {
            NORMALIZE_HINT
        }
        _ => "",
    };
    format!("{}{hint}", core_error(what, e))
}

/// The rotation of an euler or davenport request: `rotation` or `quaternion` (in the order
/// `scalar_first` says), normalized when `normalize` asks, with how far it was.
fn rotation_in(req: &Request) -> Result<(RotationIn, Option<Normalized>), String> {
    let normalize = flag(&req.normalize, "normalize")?;
    let scalar_first = flag(&req.scalar_first, "scalar_first")?;
    match (&req.rotation, &req.quaternion) {
        (Some(_), None) if req.scalar_first.is_some() => {
            Err("field `scalar_first` goes with `quaternion`, not `rotation`".into())
        }
        (Some(r), None) => {
            let m = matrix3(r, "rotation")?;
            if !normalize {
                return Ok((RotationIn::Matrix(m), None));
            }
            let n = dual_euler::rotation::nearest_rotation(&m)
                .map_err(|e| core_error("rotation", e))?;
            let distance = dual_euler::rotation::residual(&m, n.matrix());
            Ok((
                RotationIn::Matrix(*n.matrix()),
                Some(Normalized {
                    distance,
                    input: "rotation",
                }),
            ))
        }
        (None, Some(q)) => {
            let v = vector::<4>(q, "quaternion")?;
            let q = if scalar_first {
                Quaternion::new(v[0], v[1], v[2], v[3])
            } else {
                Quaternion::new(v[3], v[0], v[1], v[2])
            };
            if !normalize {
                return Ok((RotationIn::Quaternion(q), None));
            }
            let u = UnitQuaternion::try_new(q, f64::MIN_POSITIVE)
                .ok_or("quaternion: a zero quaternion cannot be normalized")?;
            Ok((
                RotationIn::Quaternion(u.into_inner()),
                Some(Normalized {
                    distance: (q.norm() - 1.0).abs(),
                    input: "quaternion",
                }),
            ))
        }
        (Some(_), Some(_)) => Err("give `rotation` or `quaternion`, not both".into()),
        (None, None) => Err("missing field `rotation` (or `quaternion`)".into()),
    }
}

/// A request's 4x4 rigid motion, its rotation block replaced by the nearest rotation when
/// `normalize` asks, with how far it was.
fn rigid_in(
    req: &Request,
    v: &Option<Value>,
    name: &str,
) -> Result<(Matrix4<f64>, Option<Normalized>), String> {
    let mut t = matrix4(field(v, name)?, name)?;
    if !flag(&req.normalize, "normalize")? {
        return Ok((t, None));
    }
    let block = t.fixed_view::<3, 3>(0, 0).into_owned();
    let n = dual_euler::rotation::nearest_rotation(&block).map_err(|e| core_error(name, e))?;
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(n.matrix());
    Ok((
        t,
        Some(Normalized {
            distance: dual_euler::rotation::residual(&block, n.matrix()),
            input: "rotation",
        }),
    ))
}

/// What one request answers: the body, whether its angles are in degrees (a robot in degrees),
/// and the input's normalization.
struct Solved {
    body: Body,
    degrees: bool,
    normalized: Option<Normalized>,
}

impl From<Body> for Solved {
    fn from(body: Body) -> Self {
        Solved {
            body,
            degrees: false,
            normalized: None,
        }
    }
}

/// The single-request function: one request, its solver built, the library's answer.
fn solve(op: Op, solver: &Solver, req: &Request) -> Result<Solved, String> {
    match (op, solver) {
        (Op::Euler, Solver::Euler(conv)) => {
            let (input, normalized) = rotation_in(req)?;
            let result = match input {
                RotationIn::Matrix(m) => conv
                    .decompose_matrix(&m, &Default::default())
                    .map_err(|e| rotation_error("rotation", e))?,
                RotationIn::Quaternion(q) => conv
                    .decompose_quaternion_checked(&q, &Default::default())
                    .map_err(|e| rotation_error("quaternion", e))?,
            };
            Ok(Solved {
                normalized,
                ..euler_body(&result).into()
            })
        }
        (Op::Davenport, Solver::Davenport(solver)) => {
            let (input, normalized) = rotation_in(req)?;
            let result = match input {
                RotationIn::Matrix(m) => solver
                    .decompose_matrix(&m)
                    .map_err(|e| rotation_error("rotation", e))?,
                RotationIn::Quaternion(q) => solver.decompose_quaternion(
                    &dual_euler::rotation::check_unit_quaternion(&q, solver.tolerances())
                        .map_err(|e| rotation_error("quaternion", e))?,
                ),
            };
            Ok(Solved {
                normalized,
                ..davenport_body(&result).into()
            })
        }
        (Op::Compose, solver) => {
            let a = vector::<3>(field(&req.angles, "angles")?, "angles")?;
            let (r, q) = match solver {
                Solver::Euler(conv) => (conv.compose(a), conv.compose_quaternion(a)),
                Solver::Davenport(solver) => {
                    let r = solver.compose(a);
                    (r, UnitQuaternion::from_rotation_matrix(&r))
                }
                _ => return Err("internal: the solver does not match the op".into()),
            };
            let q = q.into_inner();
            Ok(Body::Composed {
                matrix: core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)])),
                quaternion: if flag(&req.scalar_first, "scalar_first")? {
                    [q.w, q.i, q.j, q.k]
                } else {
                    [q.i, q.j, q.k, q.w]
                },
            }
            .into())
        }
        (Op::Screw, Solver::Screw(solver)) => {
            let (t, normalized) = rigid_in(req, &req.transform, "transform")?;
            let g = solver
                .decompose_matrix(&t)
                .map_err(|e| rotation_error("transform", e))?;
            Ok(Solved {
                normalized,
                ..dual_body(&g).into()
            })
        }
        (Op::Ik3c, Solver::Robot(robot)) => {
            let (pose, normalized) = rigid_in(req, &req.pose, "pose")?;
            let ik = robot
                .inverse_matrix(&pose)
                .map_err(|e| rotation_error("pose", e))?;
            Ok(Solved {
                normalized,
                ..in_robot_unit(ik3c_body(&ik), robot)
            })
        }
        (Op::Fk3c, Solver::Robot(robot)) => {
            let j = field(&req.joints, "joints")?
                .as_object()
                .ok_or("field `joints` must be an object {\"angles\", \"slides\"}")?;
            if let Some(k) = j.keys().find(|k| *k != "angles" && *k != "slides") {
                return Err(format!(
                    "joints: unknown field `{k}`, expected `angles` or `slides`"
                ));
            }
            let angles = vector::<3>(
                get(j, "angles").map_err(|e| format!("joints: {e}"))?,
                "joints.angles",
            )?;
            let j = Joints {
                angles: angles.map(|x| crate::units::angle_in(x, robot.degrees())),
                slides: vector::<3>(
                    get(j, "slides").map_err(|e| format!("joints: {e}"))?,
                    "joints.slides",
                )?,
            };
            let h = robot.forward(&j).to_homogeneous();
            Ok(in_robot_unit(
                Body::Pose {
                    pose: core::array::from_fn(|r| core::array::from_fn(|c| h[(r, c)])),
                },
                robot,
            ))
        }
        _ => Err("internal: the solver does not match the op".into()),
    }
}

/// A robot's answer in the robot's unit.
fn in_robot_unit(mut body: Body, robot: &ThreeC<f64>) -> Solved {
    if robot.degrees() {
        body.degrees();
    }
    Solved {
        body,
        degrees: robot.degrees(),
        normalized: None,
    }
}

/// The cached solver: the op, its solver fields, and the solver they built (or why not).
struct Cached {
    op: Op,
    key: [Option<Value>; 3],
    solver: Result<Solver, String>,
}

/// Answers requests one at a time, keeping the last request's solver for the next one with the
/// same op and solver fields. Every answer is exactly the one [`answer_line`] gives.
#[derive(Default)]
pub struct Answerer {
    cached: Option<Cached>,
}

impl Answerer {
    /// A new answerer, with no solver cached.
    pub fn new() -> Self {
        Self::default()
    }

    /// Answers one line.
    pub fn answer<'l>(&mut self, line: &'l str) -> Answer<'l> {
        let req = match parse(line) {
            Ok(r) => r,
            Err((id, error)) => return Answer::error(id, error),
        };
        let id = req.id;
        match self.solved(&req) {
            Ok(s) => Answer {
                id,
                body: s.body,
                degrees: s.degrees,
                normalized: s.normalized,
            },
            Err(error) => Answer::error(id, error),
        }
    }

    fn solved(&mut self, req: &Request) -> Result<Solved, String> {
        let op = Op::parse(req.op.as_ref())?;
        req.check_fields(op)?;
        let key = req.solver_key(op);
        let hit = self
            .cached
            .as_ref()
            .is_some_and(|c| c.op == op && c.key.iter().map(Option::as_ref).eq(key));
        if !hit {
            self.cached = Some(Cached {
                op,
                key: key.map(|k| k.cloned()),
                solver: build_solver(op, req),
            });
        }
        let Some(cached) = &self.cached else {
            return Err("internal: no solver".into());
        };
        match &cached.solver {
            Ok(solver) => solve(op, solver, req),
            Err(e) => Err(e.clone()),
        }
    }
}

/// Answers one line of the batch protocol on its own. Never panics; every failure is an
/// `"error"` answer.
pub fn answer(line: &str) -> Answer<'_> {
    Answerer::new().answer(line)
}

/// [`answer`] as a JSON value (the id as JSON numbers parse; the bytes of an id are echoed only
/// by the serialized [`Answer`]).
pub fn answer_line(line: &str) -> Value {
    answer(line).to_value()
}

/// Answers lines in order through one [`Answerer`] (shared solvers), exactly as
/// [`answer_line`] answers each of them.
pub fn answer_lines(lines: &[&str]) -> Vec<Value> {
    let mut a = Answerer::new();
    lines.iter().map(|l| a.answer(l).to_value()).collect()
}
