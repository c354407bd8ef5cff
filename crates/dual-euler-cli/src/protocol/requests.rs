//! Reading a request line: the id, the op, the op's input fields by name and its problem's
//! description ([`Description`], which refuses an unknown field or a bad value), and
//! the ops' list ([`Op::ALL`]), the one list `batch --help` and the manual page read.

use super::answers::Normalized;
use dual_euler::problem::Description;
use nalgebra::{Matrix3, Matrix4, Quaternion, UnitQuaternion};
use serde::{Deserialize, Deserializer};
use serde_json::value::RawValue;
use serde_json::{Map, Value};

/// A field that is present, also when it is `null` (which is then refused as ill-typed).
fn present<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Value>, D::Error> {
    Value::deserialize(d).map(Some)
}

/// One request line: its id, its op, and every other field by name, read as JSON: the op
/// takes its input fields out ([`Op::inputs`]) and its problem's description from the rest
/// (the fields [`Op::fields`] lists before the inputs).
#[derive(Deserialize)]
pub struct Request<'a> {
    /// Echoed byte for byte.
    #[serde(borrow, default)]
    pub id: Option<&'a RawValue>,
    #[serde(default, deserialize_with = "present")]
    op: Option<Value>,
    #[serde(flatten)]
    fields: Map<String, Value>,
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
pub(super) fn parse(line: &str) -> Result<Request<'_>, (Option<&RawValue>, String)> {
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
const ALPHA: (&str, &str) = (
    "alpha",
    "radians, in (0, pi): the kappa axis's inclination to the omega axis (50 degrees on most \
     instruments)",
);
const CONVENTION: (&str, &str) = (
    "convention",
    "one of the 24, SciPy style (\"ZXZ\" intrinsic, \"zxz\" extrinsic)",
);
const ROBOT: (&str, &str) = (
    "robot",
    "{\"links\": [{\"alpha\", \"a\"} x3], \"base\"?, \"tool\"?, \"offsets\"?, \"limits\"?, \
     \"degrees\"?}: its angles in and out (joints, solutions) are in its unit",
);

const LINES: (&str, &str) = (
    "lines",
    "three objects {\"direction\": [3], \"point\": [3]}",
);
const COVARIANCE: (&str, &str) = (
    "covariance",
    "k x k, radians: the input's covariance in the tangent space (3x3 for a rotation, 6x6 \
     [omega, v] for a rigid motion); each solution then has `jacobian`, `covariance` (J S J^T), \
     `conditioning` and `adequate` (dual_euler::jacobian)",
);
const PERTURBATION: (&str, &str) = (
    "perturbation",
    "\"right\" (default: R Exp(d), body frame) or \"left\" (Exp(d) R, space frame)",
);
const JACOBIAN: (&str, &str) = (
    "jacobian",
    "bool, default false: each solution's `jacobian` and `conditioning`, without a covariance",
);
const ROTATION_INPUT: &[(&str, &str)] = &[
    ROTATION,
    QUATERNION,
    SCALAR_FIRST,
    NORMALIZE,
    COVARIANCE,
    PERTURBATION,
    JACOBIAN,
];
const TRANSFORM_INPUT: &[(&str, &str)] = &[
    ("transform", "4x4 rigid motion, row-major"),
    NORMALIZE_BLOCK,
    COVARIANCE,
    PERTURBATION,
    JACOBIAN,
];
const POSE_INPUT: &[(&str, &str)] = &[
    ("pose", "4x4 rigid motion, row-major"),
    NORMALIZE_BLOCK,
    COVARIANCE,
    PERTURBATION,
    JACOBIAN,
];

/// What an op does with its problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Decomposes its input with the problem of the op's name: a rotation (`rotation` or
    /// `quaternion`) or a rigid motion (the op's first input field), as the problem says.
    Decompose,
    /// Composes joint values (`joints`) with the problem `ik3c`: forward kinematics.
    Forward,
    /// Composes angles (`angles`) to a rotation with `euler` (given `convention`) or
    /// `davenport` (given `axes`).
    Compose,
}

/// One op of the protocol: its name, what it does, the fields describing its problem (read as
/// the library's [`Description`]) and its input fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Op {
    name: &'static str,
    action: Action,
    problem: &'static str,
    description: &'static [(&'static str, &'static str)],
    inputs: &'static [(&'static str, &'static str)],
}

impl Op {
    /// An op decomposing with the registry's problem `name` (its description's fields, then its
    /// input's).
    const fn decompose(
        name: &'static str,
        description: &'static [(&'static str, &'static str)],
        inputs: &'static [(&'static str, &'static str)],
    ) -> Self {
        Op {
            name,
            action: Action::Decompose,
            problem: name,
            description,
            inputs,
        }
    }

    /// Every op, in the order the help lists them: one line per problem of the registry
    /// ([`Description::NAMES`]), then the composing ops.
    pub const ALL: &'static [Op] = &[
        Op::decompose("euler", &[CONVENTION], ROTATION_INPUT),
        Op::decompose("davenport", &[AXES, EXTRINSIC], ROTATION_INPUT),
        Op::decompose("dual_zxz", &[], TRANSFORM_INPUT),
        Op::decompose("screw", &[LINES], TRANSFORM_INPUT),
        Op::decompose("ik3c", &[ROBOT], POSE_INPUT),
        Op::decompose("kappa", &[ALPHA], ROTATION_INPUT),
        Op {
            name: "fk3c",
            action: Action::Forward,
            problem: "ik3c",
            description: &[ROBOT],
            inputs: &[(
                "joints",
                "{\"angles\": [3], \"slides\": [3]}, the angles in the robot's unit",
            )],
        },
        Op {
            name: "compose",
            action: Action::Compose,
            problem: "euler",
            description: &[CONVENTION, AXES, EXTRINSIC],
            inputs: &[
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
        },
    ];

    /// The op's name in requests.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// What it does.
    pub fn action(&self) -> Action {
        self.action
    }

    /// Its input fields, by name (the first of a rigid motion's is the 4x4 matrix).
    pub fn inputs(&self) -> &'static [(&'static str, &'static str)] {
        self.inputs
    }

    /// The fields the op takes besides `id` and `op`, each with what it is: its problem's
    /// description, then its input. The one definition `dual-euler batch --help` and the manual
    /// page read, and the list an unknown field's message names.
    pub fn fields(&self) -> Vec<(&'static str, &'static str)> {
        self.description
            .iter()
            .chain(self.inputs)
            .copied()
            .collect()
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
                .iter()
                .find(|o| o.name() == op)
                .copied()
                .ok_or_else(|| format!("unknown op {op:?}: expected one of {}", names())),
            Some(_) => Err("field `op` must be a string".into()),
        }
    }

    /// The problem whose description the request's other fields are: the op's, or compose's
    /// choice by `convention` or `axes`.
    fn problem(&self, rest: &Map<String, Value>) -> Result<&'static str, String> {
        if self.action != Action::Compose {
            return Ok(self.problem);
        }
        let has = |k: &str| rest.contains_key(k);
        match (has("convention"), has("axes")) {
            (true, false) if has("extrinsic") => Err(
                "field `extrinsic` goes with `axes`; a convention says its frame by its case \
                 (\"ZXZ\" intrinsic, \"zxz\" extrinsic)"
                    .into(),
            ),
            (true, false) => Ok("euler"),
            (false, true) => Ok("davenport"),
            (true, true) => Err("give `convention` or `axes`, not both".into()),
            (false, false) => Err("missing field `convention` (or `axes`)".into()),
        }
    }

    /// A field the op does not take.
    fn unknown(&self, name: &str) -> String {
        format!(
            "unknown field `{name}` for op \"{}\": it takes {}",
            self.name,
            self.fields()
                .iter()
                .map(|(t, _)| format!("`{t}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }

    /// Serde's refusal of a request's description: an unknown field (one of the request's
    /// own) named with the fields the op takes; a bad value with what the description's field
    /// is (named when the op has one: serde's message is about its contents).
    fn description_error(&self, e: &serde_json::Error, given: &Value) -> String {
        let s = e.to_string();
        let unknown = s
            .strip_prefix("unknown field `")
            .and_then(|t| t.split('`').next())
            .filter(|name| given.get(*name).is_some());
        match (unknown, self.description) {
            (Some(name), _) => self.unknown(name),
            (None, []) => s,
            (None, _) if s.starts_with("missing field") => s,
            (None, [(name, what)]) => format!("field `{name}`: {s} (expected {what})"),
            (None, fields) => format!(
                "{s} (op \"{}\" takes {})",
                self.name,
                fields
                    .iter()
                    .map(|(t, what)| format!("`{t}`: {what}"))
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        }
    }

    /// What the problem's build refused, named by its first description field (the one that
    /// holds the rest: `convention`, `axes`, `lines`, `robot`).
    pub(super) fn build_error(&self, e: dual_euler::Error) -> String {
        match self.description.first() {
            Some((name, _)) => core_error(name, e),
            None => e.to_string(),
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

/// An op's input fields, taken out of its request by name.
pub(super) struct Inputs(Map<String, Value>);

impl Inputs {
    /// A field, when given (also `null`).
    pub(super) fn get(&self, name: &str) -> Option<&Value> {
        self.0.get(name)
    }
}

impl Request<'_> {
    /// The op.
    pub(super) fn op(&self) -> Result<Op, String> {
        Op::parse(self.op.as_ref())
    }

    /// Splits the request for `op`: its input fields by name, and every other field (with
    /// `"problem"`: the op's problem) as the library's [`Description`], which refuses an
    /// unknown field or a bad value.
    pub(super) fn split(&mut self, op: &Op) -> Result<(Inputs, Description), String> {
        let mut rest = std::mem::take(&mut self.fields);
        let mut inputs = Map::new();
        for (name, _) in op.inputs {
            if let Some((k, v)) = rest.remove_entry(*name) {
                inputs.insert(k, v);
            }
        }
        if rest.contains_key("problem") {
            return Err(op.unknown("problem"));
        }
        let problem = op.problem(&rest)?;
        rest.insert("problem".into(), Value::String(problem.into()));
        let described = Value::Object(rest);
        let d = Description::deserialize(&described)
            .map_err(|e| op.description_error(&e, &described))?;
        Ok((Inputs(inputs), d))
    }
}

pub(super) fn field<'v>(v: Option<&'v Value>, name: &str) -> Result<&'v Value, String> {
    v.ok_or_else(|| format!("missing field `{name}`"))
}

pub(super) fn get<'v>(
    o: &'v serde_json::Map<String, Value>,
    name: &str,
) -> Result<&'v Value, String> {
    o.get(name).ok_or_else(|| format!("missing field `{name}`"))
}

pub(super) fn number(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what} must be a finite number, got {v}"))
}

pub(super) fn vector<const N: usize>(v: &Value, what: &str) -> Result<[f64; N], String> {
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

pub(super) fn matrix<const N: usize>(v: &Value, what: &str) -> Result<[[f64; N]; N], String> {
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

pub(super) fn matrix3(v: &Value, what: &str) -> Result<Matrix3<f64>, String> {
    let m = matrix::<3>(v, what)?;
    Ok(Matrix3::from_fn(|r, c| m[r][c]))
}

pub(super) fn matrix4(v: &Value, what: &str) -> Result<Matrix4<f64>, String> {
    let m = matrix::<4>(v, what)?;
    Ok(Matrix4::from_fn(|r, c| m[r][c]))
}

pub(super) fn core_error(what: &str, e: dual_euler::Error) -> String {
    format!("{what}: {e}")
}

pub(super) fn flag(v: Option<&Value>, name: &str) -> Result<bool, String> {
    match v {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(_) => Err(format!("field `{name}` must be a boolean")),
    }
}
/// A request's rotation as it was given.
pub(super) enum RotationIn {
    Matrix(Matrix3<f64>),
    Quaternion(Quaternion<f64>),
}

const NORMALIZE_HINT: &str =
    " (\"normalize\": true, or --normalize on the command line, normalizes it)";

/// A check of a typed rotation failed: the message says how to have it normalized.
pub(super) fn rotation_error(what: &str, e: dual_euler::Error) -> String {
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
pub(super) fn rotation_in(inputs: &Inputs) -> Result<(RotationIn, Option<Normalized>), String> {
    let normalize = flag(inputs.get("normalize"), "normalize")?;
    let scalar_first = flag(inputs.get("scalar_first"), "scalar_first")?;
    match (inputs.get("rotation"), inputs.get("quaternion")) {
        (Some(_), None) if inputs.get("scalar_first").is_some() => {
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
pub(super) fn rigid_in(
    inputs: &Inputs,
    name: &str,
) -> Result<(Matrix4<f64>, Option<Normalized>), String> {
    let mut t = matrix4(field(inputs.get(name), name)?, name)?;
    if !flag(inputs.get("normalize"), "normalize")? {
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
