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
use dual_euler::jacobian::{Perturbation, first_order_adequate, quaternion_tangent};
use dual_euler::outcome::Outcome;
use dual_euler::problem::{
    Description, Input, InputKind, RECORD, RECORD_WIDTH, Set, Solver, decompose_each,
};
use dual_euler::screw::{Screw, check_rigid};
use dual_euler::{Error, Kind, Tolerances};
use nalgebra::{Matrix3x4, Matrix6};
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

/// The per-item record of [`jacobians`]: per slot the Jacobian (6x6 row-major, its leading
/// `k x m` block used), the propagated covariance (6x6, leading `k x k`), the conditioning and
/// whether first order is adequate; NaN for a slot the kind does not have.
const JACOBIAN_RECORD: &crate::Layout = &[
    ("jacobian", 0..72),
    ("covariance", 72..144),
    ("conditioning", 144..146),
    ("adequate", 146..148),
];
const JACOBIAN_WIDTH: usize = 148;

/// The Jacobians of every item's exact solutions ([`Solver::jacobian`], `perturbation`
/// `"right"` or `"left"`) and, when `covariance` is given (`(1 or N, w * w)`, `w` 3 for a
/// rotation matrix, 4 for a quaternion `[x, y, z, w]` or in the caller's order with
/// `scalar_first`, 6 for a rigid motion; radians), the propagated covariance `J S J^T`. For
/// quaternion inputs with `entries` the Jacobian is with respect to the quaternion's entries
/// (`J P`, `jacobian::quaternion_tangent`), `k x 4`; otherwise to the tangent.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (description_json, inputs, scalar_first, entries, perturbation, covariance, workers, tol))]
fn jacobians<'py>(
    py: Python<'py>,
    description_json: &str,
    inputs: Bound<'py, PyAny>,
    scalar_first: bool,
    entries: bool,
    perturbation: &str,
    covariance: Option<Bound<'py, PyAny>>,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    let d = description(description_json)?;
    let side = match perturbation {
        "right" => Perturbation::Right,
        "left" => Perturbation::Left,
        other => {
            return Err(PyValueError::new_err(format!(
                "perturbation: expected \"right\" or \"left\", got {other:?}"
            )));
        }
    };
    by_dtype!(
        inputs,
        jacobians_t(
            py,
            &d,
            &inputs,
            scalar_first,
            entries,
            side,
            covariance.as_ref(),
            workers,
            &tol
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn jacobians_t<'py, T: Real>(
    py: Python<'py>,
    d: &Description,
    inputs: &Bound<'py, PyAny>,
    scalar_first: bool,
    entries: bool,
    side: Perturbation,
    covariance: Option<&Bound<'py, PyAny>>,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let (solver, tol) = solver::<T>(d, tol)?;
    let inputs = typed::<T>(inputs, "inputs")?;
    let items = Items::new(&inputs, scalar_first, d.input(), d.name())?;
    // With respect to the quaternion's entries only when the caller gave quaternions (a SciPy
    // Rotation arrives as quaternions, and its covariance is the tangent's).
    let quaternions = entries && matches!(&items, Items::Rotations(r) if r.is_quaternions());
    let width = match (d.input(), quaternions) {
        (InputKind::Motion, _) => 6,
        (InputKind::Rotation, true) => 4,
        (InputKind::Rotation, false) => 3,
    };
    let cov = match covariance {
        Some(c) => Some(typed::<T>(c, "covariance")?),
        None => None,
    };
    let cov_rows: Option<&[T]> = match &cov {
        Some(c) => {
            let (m, w) = (c.shape()[0], c.shape()[1]);
            if w != width * width || (m != 1 && m != items.len()) {
                return Err(PyValueError::new_err(format!(
                    "covariance: expected ({width}, {width}) per item for {} inputs, got {m} of \
                     {w} values",
                    if quaternions {
                        "quaternion"
                    } else {
                        d.input().name()
                    }
                )));
            }
            Some(
                c.as_slice()
                    .map_err(|_| PyValueError::new_err("internal: covariance"))?,
            )
        }
        None => None,
    };
    let threads = threads(workers)?;
    compute_ranges(
        py,
        threads,
        items.len(),
        JACOBIAN_WIDTH,
        |start, records: &mut [T], codes| {
            let mut first = None;
            for (j, (rec, code)) in records
                .chunks_exact_mut(JACOBIAN_WIDTH)
                .zip(codes.iter_mut())
                .enumerate()
            {
                rec.fill(nan());
                let i = start + j;
                let answer = items
                    .input(i, &tol)
                    .and_then(|x| Ok((x, solver.decompose(&x)?)));
                let (input, answer) = match answer {
                    Ok(a) => a,
                    Err(e) => {
                        *code = Kind::Invalid as u8;
                        first = first.or(Some((i, e.to_string())));
                        continue;
                    }
                };
                *code = answer.kind() as u8;
                // The quaternion's tangent map, in the caller's order of its entries.
                let q_map = match &items {
                    Items::Rotations(r) if quaternions => r.unit_quaternion(i).map(|q| {
                        let p = quaternion_tangent(&q, side);
                        if scalar_first {
                            Matrix3x4::from_columns(&[
                                p.column(3),
                                p.column(0),
                                p.column(1),
                                p.column(2),
                            ])
                        } else {
                            p
                        }
                    }),
                    _ => None,
                };
                let s = cov_rows.map(|c| {
                    let m = if c.len() == width * width { 0 } else { i };
                    let row = &c[m * width * width..(m + 1) * width * width];
                    // The covariance as given, 6x6 padded; a quaternion's projected onto the
                    // tangent. Fixed sizes: no allocation per item.
                    let given = Matrix6::<T>::from_fn(|r, c| {
                        if r < width && c < width {
                            row[width * r + c]
                        } else {
                            T::zero()
                        }
                    });
                    match &q_map {
                        Some(p) => {
                            let t = p * given.fixed_view::<4, 4>(0, 0) * p.transpose();
                            let mut s6 = Matrix6::<T>::zeros();
                            s6.fixed_view_mut::<3, 3>(0, 0).copy_from(&t);
                            s6
                        }
                        None => given,
                    }
                });
                let slots = answer.slots();
                for k in 0..answer.exact_count().min(2) {
                    let jac = solver.jacobian(&input, &slots[k], side);
                    let n = jac.size;
                    let mut out = Matrix6::<T>::repeat(nan());
                    match &q_map {
                        Some(p) => {
                            let jq = jac.matrix.fixed_view::<3, 3>(0, 0) * p;
                            out.fixed_view_mut::<3, 4>(0, 0).copy_from(&jq);
                        }
                        None => out
                            .view_mut((0, 0), (n, n))
                            .copy_from(&jac.matrix.view((0, 0), (n, n))),
                    }
                    // Row-major.
                    for r in 0..6 {
                        for c in 0..6 {
                            rec[36 * k + 6 * r + c] = out[(r, c)];
                        }
                    }
                    if let Some(s6) = &s {
                        let p = jac.propagate(s6);
                        for r in 0..6 {
                            for c in 0..6 {
                                rec[72 + 36 * k + 6 * r + c] =
                                    if r < n && c < n { p[(r, c)] } else { nan() };
                            }
                        }
                        rec[146 + k] = if first_order_adequate(s6, jac.conditioning) {
                            T::one()
                        } else {
                            T::zero()
                        };
                    }
                    rec[144 + k] = jac.conditioning;
                }
            }
            first
        },
    )
}

/// Exports the library's record layout as `PROBLEM_RECORD` (`{name: (start, stop)}`, as the
/// other layouts), its angle fields as `PROBLEM_ANGLE_FIELDS`, the follow frames' layout as
/// `PROBLEM_FOLLOW_RECORD` and the registry's problems as `PROBLEMS`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(problem_input, m)?)?;
    m.add_function(wrap_pyfunction!(decompose, m)?)?;
    m.add_function(wrap_pyfunction!(follow, m)?)?;
    m.add_function(wrap_pyfunction!(jacobians, m)?)?;
    crate::add_layout(m, "JACOBIAN_RECORD", JACOBIAN_RECORD)?;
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
