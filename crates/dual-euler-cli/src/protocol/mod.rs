//! The JSON request/answer protocol shared by `batch` and the one-shot subcommands
//! (`docs/batch-protocol.md`): a [`Request`] read from one line ([`requests`]: the op's input
//! fields by name, the rest as the library's [`problem::Description`]), the registry's solver
//! called once, and a typed [`Answer`] built from any problem's answer through its
//! [`Outcome`](dual_euler::outcome::Outcome) ([`answers::body`]), from which the JSON, the
//! one-shot tables ([`Answer::table`], [`tables`]) and the unit conversion
//! ([`Answer::in_degrees`]) derive. Angles are [`Angle`]s wherever they appear: degrees follow
//! the type of a field, never its name. No angle the library returns is changed (the library
//! puts them in `(-pi, pi]`, or in the joint range a limit sets).
//!
//! [`Answerer`] is the batch path: a cache of the last solver, keyed by the request's
//! [`problem::Description`], in front of the one single-request function, so consecutive
//! requests with the same problem build it once and every answer goes through the same
//! serializer.
//!
//! Adding a problem of the registry to the protocol is one line of [`Op::ALL`] (its name, its
//! description's fields and its input's).

pub mod answers;
pub mod requests;
pub mod tables;

pub use answers::{
    Angle, Answer, Body, Degenerate, DoubleRoot, Dropped, KindName, Lock, Normalized, Reason,
    Single, Solution, body,
};
pub use requests::{Action, Op, Request, ops_help};

use dual_euler::Tolerances;
use dual_euler::jacobian::{Perturbation, first_order_adequate};
use dual_euler::problem::{self, Description, Input, InputKind, Solver, angles_set};
use dual_euler::screw::{Screw, check_rigid};
use nalgebra::{Matrix6, UnitQuaternion};
use requests::{
    Inputs, RotationIn, field, flag, get, matrix, parse, rigid_in, rotation_error, rotation_in,
    vector,
};
use serde_json::Value;

/// What one request answers: the body, whether its angles are in degrees (a robot in degrees),
/// and the input's normalization.
struct Solved {
    body: Body,
    degrees: bool,
    normalized: Option<Normalized>,
}

/// Whether a solver's angles are in degrees: a robot's in its description's unit.
fn in_degrees(solver: &Solver<f64>) -> bool {
    matches!(solver, Solver::Ik3c(robot) if robot.degrees())
}

/// The tolerances every input is checked with (the solvers' own: the registry builds them
/// with the defaults).
fn tolerances() -> Tolerances<f64> {
    Tolerances::default()
}

/// A request's rotation, checked, decomposed. A quaternion goes to the Euler solver as it is
/// (its closed form, as SciPy's); the other problems read its matrix.
fn decompose_rotation(
    solver: &Solver<f64>,
    input: RotationIn,
) -> Result<problem::Answer<f64>, String> {
    let tol = tolerances();
    let r = match input {
        RotationIn::Matrix(m) => dual_euler::rotation::check_rotation(&m, &tol)
            .map_err(|e| rotation_error("rotation", e))?,
        RotationIn::Quaternion(q) => {
            let u = dual_euler::rotation::check_unit_quaternion(&q, &tol)
                .map_err(|e| rotation_error("quaternion", e))?;
            if let Solver::Euler(e) = solver {
                return Ok(problem::Answer::Euler(
                    e.convention.decompose_quaternion_with(&u, &e.tolerances),
                ));
            }
            u.to_rotation_matrix()
        }
    };
    solver
        .decompose(&Input::Rotation(r))
        .map_err(|e| e.to_string())
}

/// What a request asks of the solutions' uncertainty: the perturbation's side and the input's
/// covariance (`k x k`), or only the Jacobians.
struct Asked {
    side: Perturbation,
    covariance: Option<Matrix6<f64>>,
}

/// The request's `covariance`, `perturbation` and `jacobian` fields; `None` when it asks for
/// none of them.
fn asked(inputs: &Inputs, k: usize) -> Result<Option<Asked>, String> {
    let side = match inputs.get("perturbation") {
        None => Perturbation::Right,
        Some(Value::String(s)) if s == "right" => Perturbation::Right,
        Some(Value::String(s)) if s == "left" => Perturbation::Left,
        Some(v) => {
            return Err(format!(
                "field `perturbation` must be \"right\" or \"left\", got {v}"
            ));
        }
    };
    // The request's numbers read as every other matrix field is (`requests::matrix`).
    let covariance = match inputs.get("covariance") {
        None => None,
        Some(v) if k == 3 => Some(matrix::<3>(v, "covariance")?.as_flattened().to_vec()),
        Some(v) => Some(matrix::<6>(v, "covariance")?.as_flattened().to_vec()),
    }
    .map(|flat| Matrix6::from_fn(|r, c| if r < k && c < k { flat[k * r + c] } else { 0.0 }));
    let jacobian = flag(inputs.get("jacobian"), "jacobian")?;
    let any = covariance.is_some() || jacobian || inputs.get("perturbation").is_some();
    Ok(any.then_some(Asked { side, covariance }))
}

/// Each exact solution's [`Uncertainty`] (its Jacobian at the input, in the solution's own
/// variables).
fn with_uncertainty(mut b: Body, solver: &Solver<f64>, input: &Input<f64>, asked: &Asked) -> Body {
    if let Body::Exact { solutions, .. } = &mut b {
        for s in solutions.iter_mut() {
            let slides = s.slides.unwrap_or([0.0; 3]);
            let set = core::array::from_fn(|i| Screw::new(s.angles[i].0, slides[i]));
            let j = solver.jacobian(input, &set, asked.side);
            let n = j.size;
            let rows = |m: &Matrix6<f64>| {
                (0..n)
                    .map(|r| (0..n).map(|c| m[(r, c)]).collect())
                    .collect()
            };
            s.uncertainty = Some(answers::Uncertainty {
                jacobian: rows(&j.matrix),
                covariance: asked.covariance.as_ref().map(|c| rows(&j.propagate(c))),
                conditioning: j.conditioning,
                adequate: asked
                    .covariance
                    .as_ref()
                    .map(|c| first_order_adequate(c, j.conditioning)),
            });
        }
    }
    b
}

/// Decomposes the op's input with its problem.
fn decompose(op: &Op, solver: &Solver<f64>, inputs: &Inputs) -> Result<Solved, String> {
    let k = match solver.input() {
        InputKind::Rotation => 3,
        InputKind::Motion => 6,
    };
    let asked = asked(inputs, k)?;
    let (answer, input, normalized) = match solver.input() {
        InputKind::Rotation => {
            let (input, normalized) = rotation_in(inputs)?;
            // The rotation the Jacobian is taken at, only when one is asked for.
            let at = asked.as_ref().map(|_| match &input {
                RotationIn::Matrix(m) => nalgebra::Rotation3::from_matrix_unchecked(*m),
                RotationIn::Quaternion(q) => UnitQuaternion::new_normalize(*q).to_rotation_matrix(),
            });
            let answer = decompose_rotation(solver, input)?;
            (answer, at.map(Input::Rotation), normalized)
        }
        InputKind::Motion => {
            let name = op.inputs().first().map_or("transform", |(n, _)| *n);
            let (t, normalized) = rigid_in(inputs, name)?;
            let rigid = check_rigid(&t, &tolerances()).map_err(|e| rotation_error(name, e))?;
            let answer = solver
                .decompose(&Input::Motion(rigid))
                .map_err(|e| e.to_string())?;
            (answer, Some(Input::Motion(rigid)), normalized)
        }
    };
    let mut b = body(&answer, solver.input());
    if let (Some(a), Some(input)) = (&asked, &input) {
        b = with_uncertainty(b, solver, input, a);
    }
    Ok(Solved {
        normalized,
        ..in_solver_unit(b, solver)
    })
}

/// fk3c: the robot's pose of the request's joint values (angles in the robot's unit).
fn forward(solver: &Solver<f64>, inputs: &Inputs) -> Result<Solved, String> {
    let j = field(inputs.get("joints"), "joints")?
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
    let slides = vector::<3>(
        get(j, "slides").map_err(|e| format!("joints: {e}"))?,
        "joints.slides",
    )?;
    let degrees = in_degrees(solver);
    let set =
        core::array::from_fn(|i| Screw::new(crate::units::angle_in(angles[i], degrees), slides[i]));
    let h = match solver.compose(&set) {
        Input::Motion(m) => m.to_homogeneous(),
        Input::Rotation(r) => r.to_homogeneous(),
    };
    Ok(in_solver_unit(
        Body::Pose {
            pose: core::array::from_fn(|r| core::array::from_fn(|c| h[(r, c)])),
        },
        solver,
    ))
}

/// compose: the rotation of the request's angles, as a matrix and a quaternion (the Euler
/// solver's own quaternion, the others' of the matrix).
fn compose(solver: &Solver<f64>, inputs: &Inputs) -> Result<Solved, String> {
    let a = vector::<3>(field(inputs.get("angles"), "angles")?, "angles")?;
    let Input::Rotation(r) = solver.compose(&angles_set(a)) else {
        return Err(format!("compose: {} is not a rotation", solver.name()));
    };
    let q = match solver {
        Solver::Euler(e) => e.convention.compose_quaternion(a),
        _ => UnitQuaternion::from_rotation_matrix(&r),
    }
    .into_inner();
    let scalar_first = flag(inputs.get("scalar_first"), "scalar_first")?;
    Ok(in_solver_unit(
        Body::Composed {
            matrix: core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)])),
            quaternion: if scalar_first {
                [q.w, q.i, q.j, q.k]
            } else {
                [q.i, q.j, q.k, q.w]
            },
        },
        solver,
    ))
}

/// The single-request function: one request, its solver built, the library's answer.
fn solve(op: &Op, solver: &Solver<f64>, inputs: &Inputs) -> Result<Solved, String> {
    match op.action() {
        Action::Decompose => decompose(op, solver, inputs),
        Action::Forward => forward(solver, inputs),
        Action::Compose => compose(solver, inputs),
    }
}

/// An answer in its solver's unit (a robot in degrees answers in degrees).
fn in_solver_unit(mut body: Body, solver: &Solver<f64>) -> Solved {
    let degrees = in_degrees(solver);
    if degrees {
        body = answers::degrees(body);
    }
    Solved {
        body,
        degrees,
        normalized: None,
    }
}

/// The cached solver: the description, and the solver it built (or why not).
struct Cached {
    description: Description,
    solver: Result<Solver<f64>, String>,
}

/// Answers requests one at a time, keeping the last request's solver for the next one with the
/// same problem description. Every answer is exactly the one [`answer_line`] gives.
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
        let mut req = match parse(line) {
            Ok(r) => r,
            Err((id, error)) => return Answer::error(id, error),
        };
        let id = req.id;
        match self.solved(&mut req) {
            Ok(s) => Answer {
                id,
                body: s.body,
                degrees: s.degrees,
                normalized: s.normalized,
            },
            Err(error) => Answer::error(id, error),
        }
    }

    fn solved(&mut self, req: &mut Request) -> Result<Solved, String> {
        let op = req.op()?;
        let (inputs, description) = req.split(&op)?;
        let hit = self
            .cached
            .as_ref()
            .is_some_and(|c| c.description == description);
        if !hit {
            let solver = description
                .build::<f64>(&tolerances())
                .map_err(|e| op.build_error(e));
            self.cached = Some(Cached {
                description,
                solver,
            });
        }
        let Some(cached) = &self.cached else {
            return Err("internal: no solver".into());
        };
        match &cached.solver {
            Ok(solver) => solve(&op, solver, &inputs),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every problem of the registry is an op, and every decomposing op a problem.
    #[test]
    fn the_ops_are_the_registry() {
        let decomposing: Vec<&str> = Op::ALL
            .iter()
            .filter(|o| o.action() == Action::Decompose)
            .map(|o| o.name())
            .collect();
        assert_eq!(decomposing, Description::NAMES);
    }

    /// The registry's dual ZXZ problem is an op: its solutions compose back to the transform.
    #[test]
    fn dual_zxz_is_an_op() {
        let t = [
            [0.36, 0.48, -0.8, 1.0],
            [-0.8, 0.6, 0.0, 2.0],
            [0.48, 0.64, 0.6, 3.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let line = serde_json::json!({"id": 1, "op": "dual_zxz", "transform": t}).to_string();
        let a = answer_line(&line);
        assert_eq!(a["status"], "ok", "{a}");
        assert_eq!(a["kind"], "regular", "{a}");
        let solutions = a["solutions"].as_array().unwrap();
        assert_eq!(solutions.len(), 2);
        for s in solutions {
            let set: [Screw<f64>; 3] = core::array::from_fn(|i| {
                Screw::new(
                    s["angles"][i].as_f64().unwrap(),
                    s["slides"][i].as_f64().unwrap(),
                )
            });
            let m = dual_euler::screw::compose_dual_zxz(set).to_homogeneous();
            for (r, row) in t.iter().enumerate() {
                for (c, x) in row.iter().enumerate() {
                    assert!((m[(r, c)] - x).abs() < 1e-12, "{a}");
                }
            }
        }
        // Nothing to describe: any other field is refused by name.
        let bad = serde_json::json!({"op": "dual_zxz", "transform": t, "axes": 1}).to_string();
        let e = answer_line(&bad);
        assert_eq!(
            e["error"],
            "unknown field `axes` for op \"dual_zxz\": it takes `transform`, `normalize`, \
             `covariance`, `perturbation`, `jacobian`"
        );
    }
}
