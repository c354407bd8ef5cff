//! The generic entry point over the library's registry of problems (`dual_euler::problem`): a
//! problem's description as JSON (the Python half makes it from a dict), built by the library
//! in the call's float type with the call's tolerances, then every item decomposed into the
//! library's one record ([`RECORD`]) or followed along trajectories. No problem is named here:
//! a new entry of the library's registry is decomposed and followed as it is.

use crate::motions::{FOLLOW_SCREW, JOINT_ANGLES, JOINT_SLIDES, Tol, start6};
use crate::robot::{FOLLOW_ROBOT, FOLLOW_ROBOT_RECORD, FOUND};
use crate::rotations::{FollowOut, follow_frames};
use crate::run::{Out, compute_ranges, threads};
use crate::{Real, Rotations, Units, by_dtype, matrix4, nan, rows, tolerances, typed, value_error};
use dual_euler::outcome::Outcome;
use dual_euler::problem::{
    Description, Input, InputKind, RECORD, RECORD_WIDTH, Set, Solver, decompose_each,
};
use dual_euler::screw::{Screw, check_rigid};
use dual_euler::{Error, Kind, Tolerances};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A description read from JSON by the library's `Description` (serde): an unknown problem or
/// field is refused with serde's message, which names it.
fn description(json: &str) -> PyResult<Description> {
    serde_json::from_str(json).map_err(|e| PyValueError::new_err(format!("description: {e}")))
}

/// The problem of a description built in `T` with the tolerances given.
fn solver<T: Real>(d: &Description, tol: &Tol) -> PyResult<(Solver<T>, Tolerances<T>)> {
    let tol = tolerances::<T>(tol)?;
    let s = d
        .build::<T>(&tol)
        .map_err(|e| value_error(&format!("description ({})", d.name()), e))?;
    Ok((s, tol))
}

/// The per-item inputs of a call: rotations (matrices or quaternions) or rigid motions.
enum Items<'a, T> {
    Rotations(Rotations<'a, T>),
    Motions(&'a [[T; 16]]),
}

impl<'a, T: Real> Items<'a, T> {
    fn new(
        a: &'a PyReadonlyArray2<'_, T>,
        scalar_first: bool,
        kind: InputKind,
        problem: &str,
    ) -> PyResult<Self> {
        match (kind, a.shape()[1]) {
            (InputKind::Rotation, 9 | 4) => Ok(Items::Rotations(Rotations::new(a, scalar_first)?)),
            (InputKind::Motion, 16) => Ok(Items::Motions(rows::<T, 16>(a, "transforms")?)),
            (k, w) => Err(PyValueError::new_err(format!(
                "inputs: problem {problem:?} decomposes {} (9 or 4 values per rotation, 16 per \
                 rigid motion), got {w} values per item",
                k.name()
            ))),
        }
    }

    fn len(&self) -> usize {
        match self {
            Items::Rotations(r) => r.len(),
            Items::Motions(m) => m.len(),
        }
    }

    /// Item `i` checked as the problem-specific functions check it.
    fn input(&self, i: usize, tol: &Tolerances<T>) -> Result<Input<T>, Error> {
        match self {
            Items::Rotations(r) => r.rotation(i, tol).map(Input::Rotation),
            Items::Motions(m) => check_rigid(&matrix4(&m[i]), tol).map(Input::Motion),
        }
    }
}

/// What a problem decomposes: `(name, "rotation" | "motion")`; raises for a bad description.
#[pyfunction]
fn problem_input(description_json: &str) -> PyResult<(&'static str, &'static str)> {
    let d = description(description_json)?;
    let kind = match d.input() {
        InputKind::Rotation => "rotation",
        InputKind::Motion => "motion",
    };
    Ok((d.name(), kind))
}

/// Decomposes every item (rotations `(N, 9)` or `(N, 4)`, rigid motions `(N, 16)`) by the
/// described problem: the library's records (`PROBLEM_RECORD`, radians) through its bulk path
/// (`problem::decompose_each`), a range per task.
#[pyfunction]
#[pyo3(signature = (description_json, inputs, scalar_first, workers, tol))]
fn decompose<'py>(
    py: Python<'py>,
    description_json: &str,
    inputs: Bound<'py, PyAny>,
    scalar_first: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    let d = description(description_json)?;
    by_dtype!(
        inputs,
        decompose_t(py, &d, &inputs, scalar_first, workers, &tol)
    )
}

fn decompose_t<'py, T: Real>(
    py: Python<'py>,
    d: &Description,
    inputs: &Bound<'py, PyAny>,
    scalar_first: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let (solver, tol) = solver::<T>(d, tol)?;
    let inputs = typed::<T>(inputs, "inputs")?;
    let items = Items::new(&inputs, scalar_first, d.input(), d.name())?;
    let threads = threads(workers)?;
    compute_ranges(
        py,
        threads,
        items.len(),
        RECORD_WIDTH,
        |start, records: &mut [T], codes| {
            let mut kinds = vec![Kind::Invalid; codes.len()];
            let input = |j: usize| items.input(start + j, &tol);
            match decompose_each(&solver, codes.len(), input, records, &mut kinds) {
                Ok(first) => {
                    for (c, k) in codes.iter_mut().zip(&kinds) {
                        *c = *k as u8;
                    }
                    first.map(|(j, e)| (start + j, e.to_string()))
                }
                Err(e) => {
                    records.fill(nan());
                    codes.fill(Kind::Invalid as u8);
                    Some((start, e.to_string()))
                }
            }
        },
    )
}

/// A solution as a frame of [`FOLLOW_ROBOT_RECORD`] (angles, slides, found).
fn frame<T: Real>(s: &Set<T>, found: bool) -> [T; FOLLOW_ROBOT] {
    let mut f = [T::zero(); FOLLOW_ROBOT];
    for k in 0..3 {
        f[JOINT_ANGLES.start + k] = s[k].angle;
        f[JOINT_SLIDES.start + k] = s[k].slide;
    }
    f[FOUND.start] = if found { T::one() } else { T::zero() };
    f
}

fn set_of<T: Real>(f: &[T; FOLLOW_ROBOT]) -> Set<T> {
    core::array::from_fn(|k| Screw::new(f[JOINT_ANGLES.start + k], f[JOINT_SLIDES.start + k]))
}

/// Follows trajectories of `length` frames by the described problem (`Solver::first`,
/// `Solver::follow`): the [`FOLLOW_ROBOT_RECORD`] per frame (radians; NaN and `found` 0 where
/// the problem admits no solution, a robot's limits), an invalid frame NaN and the next one
/// following the last valid one. `start` is `(1, 6)` angles then slides (radians).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (description_json, inputs, scalar_first, length, start, tol, seed))]
fn follow<'py>(
    py: Python<'py>,
    description_json: &str,
    inputs: Bound<'py, PyAny>,
    scalar_first: bool,
    length: usize,
    start: Option<PyReadonlyArray2<'py, f64>>,
    tol: Tol,
    seed: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let d = description(description_json)?;
    by_dtype!(
        inputs,
        follow_t(py, &d, &inputs, scalar_first, length, &start, &tol, &seed)
    )
}

#[allow(clippy::too_many_arguments)]
fn follow_t<'py, T: Real>(
    py: Python<'py>,
    d: &Description,
    inputs: &Bound<'py, PyAny>,
    scalar_first: bool,
    length: usize,
    start: &Option<PyReadonlyArray2<'py, f64>>,
    tol: &Tol,
    seed: &Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let (solver, tol) = solver::<T>(d, tol)?;
    let inputs = typed::<T>(inputs, "inputs")?;
    let items = Items::new(&inputs, scalar_first, d.input(), d.name())?;
    let start = start6::<T>(start, Units { degrees: false })?.map(|s: [T; FOLLOW_SCREW]| {
        let set = core::array::from_fn(|k| {
            Screw::new(s[JOINT_ANGLES.start + k], s[JOINT_SLIDES.start + k])
        });
        frame(&set, true)
    });
    follow_frames(
        py,
        items.len(),
        length,
        start,
        seed,
        |i, prev: Option<[T; FOLLOW_ROBOT]>| {
            let input = items.input(i, &tol)?;
            let answer = solver.decompose(&input)?;
            let next = match prev {
                Some(p) => solver.follow(&input, &set_of(&p), &answer),
                None => solver.first(&answer),
            };
            // A robot's frame whose exact solutions the limits all drop is `outside_limits`.
            let kind = match answer.three_c() {
                Some(ik) => ik.followed_kind(next.is_some()),
                None => answer.kind(),
            } as u8;
            Ok(match next {
                Some(s) => (frame(&s, true), kind, true),
                None => {
                    let none = [Screw::new(nan(), nan()); 3];
                    (frame(&none, false), kind, false)
                }
            })
        },
        |f| f,
    )
}

/// Exports the library's record layout as `PROBLEM_RECORD` (`{name: (start, stop)}`, as the
/// other layouts), its angle fields as `PROBLEM_ANGLE_FIELDS`, the follow frames' layout as
/// `PROBLEM_FOLLOW_RECORD` and the registry's problems as `PROBLEMS`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(problem_input, m)?)?;
    m.add_function(wrap_pyfunction!(decompose, m)?)?;
    m.add_function(wrap_pyfunction!(follow, m)?)?;
    let layout = pyo3::types::PyDict::new(m.py());
    let mut start = 0;
    for f in RECORD {
        layout.set_item(f.name, (start, start + f.width))?;
        start += f.width;
    }
    m.add("PROBLEM_RECORD", layout)?;
    let angles: Vec<&str> = RECORD.iter().filter(|f| f.angle).map(|f| f.name).collect();
    m.add("PROBLEM_ANGLE_FIELDS", angles)?;
    m.add("PROBLEMS", Description::NAMES.to_vec())?;
    crate::add_layout(m, "PROBLEM_FOLLOW_RECORD", FOLLOW_ROBOT_RECORD)
}
