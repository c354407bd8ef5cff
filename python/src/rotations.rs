//! Rotations: Euler and Davenport angles both ways, angle rates both ways, and trajectory
//! following. Each function is generic over the scalar type (`f64` or `f32`, chosen by the
//! dtype of its per-item arrays).

use crate::run::{Out, SetsOut, compute, compute_ranges, compute_sets, threads};
use crate::{
    Real, Rotations, Units, by_dtype, combination_code, cv, finite, nan, rows, same_len,
    three_vectors, tolerances, typed, unit_axes, value_error,
};
use dual_euler::batch::{self, Kind};
use dual_euler::continuity::{first_davenport, first_euler, follow_davenport, follow_euler};
use dual_euler::euler::{Combination, EulerAngles, Frame};
use dual_euler::outcome::Outcome;
use dual_euler::rates::{AngleRates, angle_rates as lib_angle_rates, angular_velocity as lib_av};
use dual_euler::{Convention, Davenport, DavenportSolver, Error, RateKind, Tolerances};
use nalgebra::{Unit, Vector3};
use numpy::PyReadonlyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The given tolerance fields (see `crate::tolerances`).
type Tol = Option<Vec<Option<f64>>>;

/// The status names of rate conversions, by code: `RateKind` in its order (0 regular, 1
/// singular, its `name()`), then `invalid` at the code of failed items.
pub fn rate_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = RateKind::ALL.iter().map(|k| k.name()).collect();
    names.resize(usize::from(crate::run::invalid()), "");
    names.push(Kind::Invalid.name());
    names
}

fn convention(name: &str) -> PyResult<Convention> {
    Convention::parse(name).map_err(|e| value_error("convention", e))
}

/// The angle record ([`ANGLE_RECORD`]): both sets (the primary, then the other), the lock's
/// combination code and value (NaN without a lock), the residual; the first `rec.len()` values
/// are written (the primary set alone, both sets, or the whole record).
fn angle_record<T: Real>(
    rec: &mut [T],
    sets: [[T; 3]; 2],
    lock: Option<(Combination, T)>,
    residual: T,
    u: Units,
) {
    const SETS_END: usize = ALTERNATE.end;
    const COMBINATION: usize = LOCK_COMBINATION.start;
    const VALUE: usize = LOCK_VALUE.start;
    // Each value stored on its own: a record built whole and copied was a call to `memcpy` per
    // item (8% of `davenport_angles` on 1e6 rotations, twice that with the width unknown).
    for (k, r) in rec.iter_mut().enumerate() {
        *r = match k {
            0..SETS_END => u.out(sets[k / 3][k % 3]),
            COMBINATION => combination_code(lock.map(|l| l.0)),
            VALUE => lock.map_or(nan(), |l| u.out(l.1)),
            _ => residual,
        };
    }
}

const PRIMARY: core::ops::Range<usize> = 0..3;
const ALTERNATE: core::ops::Range<usize> = 3..6;
const LOCK_COMBINATION: core::ops::Range<usize> = 6..7;
const LOCK_VALUE: core::ops::Range<usize> = 7..8;
const RESIDUAL: core::ops::Range<usize> = 8..9;

/// The Euler angle record: the primary set (SciPy's), the other, the lock's combination code
/// (0 none, 1 sum, 2 difference) and value, the residual. `euler` writes its first 3, 6 or all
/// values.
pub const ANGLE_RECORD: &crate::Layout = &[
    ("primary", PRIMARY),
    ("alternate", ALTERNATE),
    ("lock_combination", LOCK_COMBINATION),
    ("lock_value", LOCK_VALUE),
    ("residual", RESIDUAL),
];

/// The values of a full angle record ([`angle_record`]).
const FULL_RECORD: usize = crate::width(ANGLE_RECORD);

type Parts<T> = ([[T; 3]; 2], Option<(Combination, T)>);

fn decompose_euler<T: Real>(
    conv: Convention,
    rots: &Rotations<'_, T>,
    i: usize,
    tol: &Tolerances<T>,
) -> Result<EulerAngles<T>, Error> {
    match rots {
        Rotations::Matrices(m) => conv.decompose_matrix(&Rotations::matrix(&m[i]), tol),
        Rotations::Quaternions(q, sf) => {
            conv.decompose_quaternion_checked(&Rotations::quaternion(&q[i], *sf), tol)
        }
    }
}

/// Euler angles: the angle record's first `width` values (the primary set, both sets or
/// everything: the ends of [`ANGLE_RECORD`]'s `primary`, `alternate` and `residual`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn euler<'py>(
    py: Python<'py>,
    rotations: Bound<'py, PyAny>,
    scalar_first: bool,
    convention_name: &str,
    width: usize,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        rotations,
        euler_t(
            py,
            &rotations,
            scalar_first,
            convention_name,
            width,
            degrees,
            workers,
            &tol
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn euler_t<'py, T: Real>(
    py: Python<'py>,
    rotations: &Bound<'py, PyAny>,
    scalar_first: bool,
    convention_name: &str,
    width: usize,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let conv = convention(convention_name)?;
    let rotations = typed::<T>(rotations, "rotations")?;
    let rots = Rotations::new(&rotations, scalar_first)?;
    if ![PRIMARY.end, ALTERNATE.end, FULL_RECORD].contains(&width) {
        return Err(PyValueError::new_err("internal: width"));
    }
    let tol = tolerances::<T>(tol)?;
    let u = Units { degrees };
    // A range at a time through the library's vector kernels, written in place for the sets
    // alone (widths 3 and 6); the single-item path only for what they do not return: a lock's
    // combination (full records) and a failure's message.
    compute_ranges(
        py,
        threads(workers)?,
        rots.len(),
        width,
        |start, recs, codes| {
            let n = codes.len();
            let mut kinds = vec![Kind::Invalid; n];
            let single = |j: usize| decompose_euler(conv, &rots, start + j, &tol);
            let (primary, _) = recs.as_chunks_mut::<3>();
            let done = match width {
                w if w == PRIMARY.end => {
                    euler_kernels(conv, &rots, start, &tol, primary, &mut kinds)
                }
                w if w == ALTERNATE.end => {
                    let (both, _) = primary.as_chunks_mut::<2>();
                    euler_kernels(conv, &rots, start, &tol, both, &mut kinds)
                }
                _ => {
                    let mut sets = vec![[[T::zero(); 3]; 2]; n];
                    if let Err(e) = euler_kernels(conv, &rots, start, &tol, &mut sets, &mut kinds) {
                        return Some((start, e.to_string()));
                    }
                    let parts = |j: usize| {
                        single(j).map(|e| {
                            let (slots, _, residual) = e.stored();
                            ((slots, e.lock()), residual)
                        })
                    };
                    return full_records(start, recs, codes, (&sets, &kinds), u, parts);
                }
            };
            if let Err(e) = done {
                return Some((start, e.to_string()));
            }
            if u.degrees {
                for a in recs.iter_mut() {
                    *a = u.out(*a);
                }
            }
            codes_of(start, &kinds, codes, single)
        },
    )
}

/// The library's Euler kernels on the items `start..start + out.len()`, in the output's form
/// (both sets or the primary alone, `batch::EulerOutput`).
fn euler_kernels<T: Real, O: batch::EulerOutput<T>>(
    conv: Convention,
    rots: &Rotations<'_, T>,
    start: usize,
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) -> Result<(), Error> {
    let range = start..start + out.len();
    match rots {
        Rotations::Matrices(m) => batch::euler_each(conv, &m[range], tol, out, kinds),
        Rotations::Quaternions(q, sf) => {
            batch::euler_quaternions_each(conv, &q[range], *sf, tol, out, kinds)
        }
    }
}

/// The status codes of a range the kernels answered, and its first failure with the message
/// of the single-item path (`single(j)`, for item `start + j`).
fn codes_of<X>(
    start: usize,
    kinds: &[Kind],
    codes: &mut [u8],
    single: impl Fn(usize) -> Result<X, Error>,
) -> crate::run::Failure {
    for (code, kind) in codes.iter_mut().zip(kinds) {
        *code = *kind as u8;
    }
    let first = kinds.iter().position(|k| *k == Kind::Invalid)?;
    let message = single(first)
        .err()
        .map_or_else(String::new, |e| e.to_string());
    Some((start + first, message))
}

/// Rotations of Euler angles: row-major matrices (9) or quaternions (4, in the order asked).
#[pyfunction]
fn compose_euler<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    convention_name: &str,
    quaternion: bool,
    scalar_first: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        compose_euler_t(
            py,
            &angles,
            convention_name,
            quaternion,
            scalar_first,
            degrees,
            workers
        )
    )
}

fn compose_euler_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    convention_name: &str,
    quaternion: bool,
    scalar_first: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let conv = convention(convention_name)?;
    let angles = typed::<T>(angles, "angles")?;
    let a = rows::<T, 3>(&angles, "angles")?;
    let u = Units { degrees };
    let k = if quaternion { 4 } else { 9 };
    compute(py, threads(workers)?, a.len(), k, |i, rec: &mut [T]| {
        finite(&a[i], "angles")?;
        let angles = u.inp3(&a[i]);
        if quaternion {
            store_quaternion(&conv.compose_quaternion(angles), scalar_first, rec);
        } else {
            let r = conv.compose(angles);
            for (k, v) in rec.iter_mut().enumerate() {
                *v = r[(k / 3, k % 3)];
            }
        }
        Ok(0)
    })
}

fn store_quaternion<T: Real>(q: &nalgebra::UnitQuaternion<T>, scalar_first: bool, rec: &mut [T]) {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let v = if scalar_first {
        [w, x, y, z]
    } else {
        [x, y, z, w]
    };
    rec.copy_from_slice(&v);
}

fn solver<T: Real>(
    axes: &PyReadonlyArray2<'_, f64>,
    extrinsic: bool,
    tol: &Tolerances<T>,
) -> PyResult<DavenportSolver<T>> {
    let axes = three_vectors::<T>(axes, "axes")?;
    DavenportSolver::with_tolerances(axes, frame_of(extrinsic), tol)
        .map_err(|e| value_error("axes", e))
}

fn decompose_davenport<T: Real>(
    s: &DavenportSolver<T>,
    rots: &Rotations<'_, T>,
    i: usize,
) -> Result<Davenport<T>, Error> {
    match rots {
        Rotations::Matrices(m) => s.decompose_matrix(&Rotations::matrix(&m[i])),
        Rotations::Quaternions(..) => Ok(s.decompose(&rots.rotation(i, s.tolerances())?)),
    }
}

/// Generalized (Davenport) Euler angles: the full angle record (9).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn davenport<'py>(
    py: Python<'py>,
    rotations: Bound<'py, PyAny>,
    scalar_first: bool,
    axes: PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<SetsOut<'py>> {
    by_dtype!(
        rotations,
        davenport_t(
            py,
            &rotations,
            scalar_first,
            &axes,
            extrinsic,
            degrees,
            workers,
            &tol
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn davenport_t<'py, T: Real>(
    py: Python<'py>,
    rotations: &Bound<'py, PyAny>,
    scalar_first: bool,
    axes: &PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<SetsOut<'py>> {
    let s = solver::<T>(axes, extrinsic, &tolerances(tol)?)?;
    let rotations = typed::<T>(rotations, "rotations")?;
    let rots = Rotations::new(&rotations, scalar_first)?;
    let u = Units { degrees };
    // A range at a time through the library's vector kernels, written in place; the
    // single-item path only for a lock's combination and a failure's message.
    compute_sets(
        py,
        threads(workers)?,
        rots.len(),
        |start, sets, residuals, codes| {
            let n = codes.len();
            let mut kinds = vec![Kind::Invalid; n];
            let done = match &rots {
                Rotations::Matrices(m) => {
                    batch::davenport_each(&s, &m[start..start + n], sets, &mut kinds, residuals)
                }
                Rotations::Quaternions(q, sf) => batch::davenport_quaternions_each(
                    &s,
                    &q[start..start + n],
                    *sf,
                    sets,
                    &mut kinds,
                    residuals,
                ),
            };
            if let Err(e) = done {
                return (Some((start, e.to_string())), Vec::new());
            }
            if u.degrees {
                for a in sets.as_flattened_mut().as_flattened_mut() {
                    *a = u.out(*a);
                }
            }
            let first = codes_of(start, &kinds, codes, |j| {
                decompose_davenport(&s, &rots, start + j)
            });
            let mut locks = Vec::new();
            for j in (0..n).filter(|&j| kinds[j] == Kind::GimbalLock) {
                match decompose_davenport(&s, &rots, start + j) {
                    Ok(Davenport::GimbalLock(l)) => locks.push((
                        start + j,
                        combination_code(Some(l.combination)),
                        u.out(l.value),
                    )),
                    // The range's earlier failure, if any, stays the one reported.
                    Ok(_) => return (first.or(Some((start + j, "internal: kind".into()))), locks),
                    Err(e) => return (first.or(Some((start + j, e.to_string()))), locks),
                }
            }
            (first, locks)
        },
    )
}

/// The full records of a range the kernels answered (`sets`, `kinds`): both sets, a lock's
/// combination and value from the single-item path `single(j)` (the kernels give only its
/// representative), the residual; the codes and first failure as [`codes_of`].
fn full_records<T: Real>(
    start: usize,
    recs: &mut [T],
    codes: &mut [u8],
    (sets, kinds): (&[[[T; 3]; 2]], &[Kind]),
    u: Units,
    single: impl Fn(usize) -> Result<(Parts<T>, T), Error>,
) -> crate::run::Failure {
    let first = codes_of(start, kinds, codes, &single);
    for (j, rec) in recs.chunks_exact_mut(FULL_RECORD).enumerate() {
        match kinds[j] {
            Kind::Invalid => rec.fill(nan()),
            Kind::GimbalLock => match single(j) {
                Ok(((sets, lock), residual)) => angle_record(rec, sets, lock, residual, u),
                Err(e) => return Some((start + j, e.to_string())),
            },
            _ => angle_record(rec, sets[j], None, T::zero(), u),
        }
    }
    first
}

/// Rotations of Davenport angles about any three non-zero axes (row-major matrices, or
/// quaternions).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn compose_davenport<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    axes: PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    quaternion: bool,
    scalar_first: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        compose_davenport_t(
            py,
            &angles,
            &axes,
            extrinsic,
            quaternion,
            scalar_first,
            degrees,
            workers
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn compose_davenport_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    axes: &PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    quaternion: bool,
    scalar_first: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let axes = unit_axes(&three_vectors::<T>(axes, "axes")?)?;
    let frame = frame_of(extrinsic);
    let angles = typed::<T>(angles, "angles")?;
    let a = rows::<T, 3>(&angles, "angles")?;
    let u = Units { degrees };
    let k = if quaternion { 4 } else { 9 };
    compute(py, threads(workers)?, a.len(), k, |i, rec: &mut [T]| {
        finite(&a[i], "angles")?;
        let r = dual_euler::davenport::compose(&axes, u.inp3(&a[i]), frame);
        if quaternion {
            store_quaternion(
                &nalgebra::UnitQuaternion::from_rotation_matrix(&r),
                scalar_first,
                rec,
            );
        } else {
            for (k, v) in rec.iter_mut().enumerate() {
                *v = r[(k / 3, k % 3)];
            }
        }
        Ok(0)
    })
}

fn frame_of(extrinsic: bool) -> Frame {
    if extrinsic {
        Frame::Extrinsic
    } else {
        Frame::Intrinsic
    }
}

/// The axes and frame of rates: a convention's, or three given axes.
fn rate_axes<T: Real>(
    convention_name: Option<&str>,
    axes: &Option<PyReadonlyArray2<'_, f64>>,
    extrinsic: bool,
) -> PyResult<([Unit<Vector3<T>>; 3], Frame)> {
    match (convention_name, axes) {
        (Some(c), None) => {
            let c = convention(c)?;
            Ok((c.axes().map(|a| a.unit()), c.frame()))
        }
        (None, Some(a)) => Ok((
            unit_axes(&three_vectors::<T>(a, "axes")?)?,
            frame_of(extrinsic),
        )),
        _ => Err(PyValueError::new_err(
            "expected either a convention or axes",
        )),
    }
}

/// Angular velocity `(N, 3)` (space frame, or body frame) of angles and their rates.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (angles, rates, convention_name, axes, extrinsic, body, degrees, workers))]
fn angular_velocity<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    rates: Bound<'py, PyAny>,
    convention_name: Option<&str>,
    axes: Option<PyReadonlyArray2<'py, f64>>,
    extrinsic: bool,
    body: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        angular_velocity_t(
            py,
            &angles,
            &rates,
            convention_name,
            &axes,
            extrinsic,
            body,
            degrees,
            workers
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn angular_velocity_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    rates: &Bound<'py, PyAny>,
    convention_name: Option<&str>,
    axes: &Option<PyReadonlyArray2<'py, f64>>,
    extrinsic: bool,
    body: bool,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let (axes, frame) = rate_axes::<T>(convention_name, axes, extrinsic)?;
    let angles = typed::<T>(angles, "angles")?;
    let rates = typed::<T>(rates, "rates")?;
    let a = rows::<T, 3>(&angles, "angles")?;
    let r = rows::<T, 3>(&rates, "rates")?;
    same_len(a.len(), r.len(), "angles and rates")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), 3, |i, rec: &mut [T]| {
        finite(&a[i], "angles")?;
        finite(&r[i], "rates")?;
        let w = lib_av(&axes, frame, u.inp3(&a[i]), u.inp3(&r[i]), body);
        for k in 0..3 {
            rec[k] = u.out(w[k]);
        }
        Ok(0)
    })
}

/// The angle-rates record: the rates, the free direction (zero when regular) and the residual.
pub const RATE_RECORD: &crate::Layout = &[
    ("rates", RATES),
    ("free", FREE),
    ("residual", RATE_RESIDUAL),
];
const RATES: core::ops::Range<usize> = 0..3;
const FREE: core::ops::Range<usize> = 3..6;
const RATE_RESIDUAL: core::ops::Range<usize> = 6..7;

/// Angle rates of an angular velocity: the [`RATE_RECORD`]; code 0 regular, 1 singular.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (angles, omega, convention_name, axes, extrinsic, body, degrees, workers, tol))]
fn angle_rates<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    omega: Bound<'py, PyAny>,
    convention_name: Option<&str>,
    axes: Option<PyReadonlyArray2<'py, f64>>,
    extrinsic: bool,
    body: bool,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        angle_rates_t(
            py,
            &angles,
            &omega,
            convention_name,
            &axes,
            extrinsic,
            body,
            degrees,
            workers,
            &tol
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn angle_rates_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    convention_name: Option<&str>,
    axes: &Option<PyReadonlyArray2<'py, f64>>,
    extrinsic: bool,
    body: bool,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let (axes, frame) = rate_axes::<T>(convention_name, axes, extrinsic)?;
    let angles = typed::<T>(angles, "angles")?;
    let omega = typed::<T>(omega, "omega")?;
    let a = rows::<T, 3>(&angles, "angles")?;
    let w = rows::<T, 3>(&omega, "omega")?;
    same_len(a.len(), w.len(), "angles and omega")?;
    let u = Units { degrees };
    let rank = tolerances::<T>(tol)?.rank;
    const WIDTH: usize = crate::width(RATE_RECORD);
    compute(py, threads(workers)?, a.len(), WIDTH, |i, rec: &mut [T]| {
        finite(&a[i], "angles")?;
        finite(&w[i], "omega")?;
        let omega = Vector3::from(u.inp3(&w[i]));
        let (rates, free, residual, code) =
            match lib_angle_rates(&axes, frame, u.inp3(&a[i]), &omega, body, rank) {
                AngleRates::Regular(r) => (r, [T::zero(); 3], T::zero(), 0),
                AngleRates::Singular {
                    rates,
                    free,
                    residual,
                } => (rates, free, residual, 1),
            };
        for k in 0..3 {
            rec[RATES.start + k] = u.out(rates[k]);
            rec[FREE.start + k] = free[k];
        }
        rec[RATE_RESIDUAL.start] = u.out(residual);
        Ok(code)
    })
}

/// Parses an optional start `(3,)` given as a `(1, 3)` float64 array.
pub(crate) fn start3<T: Real>(
    start: &Option<PyReadonlyArray2<'_, f64>>,
    u: Units,
) -> PyResult<Option<[T; 3]>> {
    let Some(s) = start else { return Ok(None) };
    let r = rows::<f64, 3>(s, "start")?;
    if r.len() != 1 || r[0].iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err("start: expected three finite angles"));
    }
    Ok(Some(u.inp3(&r[0].map(cv::<T>))))
}

/// What a following function returns: the frames' records and codes, the first failure,
/// and per trajectory its carry `(n / length, K)`: the answer that would seed a next frame
/// (the last kept one, in the library's units; NaN when none).
pub type FollowOut<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, numpy::PyArray1<u8>>,
    crate::run::Failure,
    Bound<'py, numpy::PyArray2<f64>>,
);

/// Per-trajectory seeds `(n / length, K)` in float64, in the library's units, NaN rows for
/// none: each replaces `start` for its trajectory (the carry of a previous chunk).
pub(crate) fn seeds<T: Real, const K: usize>(
    seed: &Option<PyReadonlyArray2<'_, f64>>,
    trajectories: usize,
) -> PyResult<Option<Vec<Option<[T; K]>>>> {
    let Some(s) = seed else { return Ok(None) };
    let r = rows::<f64, K>(s, "seed")?;
    if r.len() != trajectories {
        return Err(PyValueError::new_err(format!(
            "seed: expected one row per trajectory ({trajectories}), got {}",
            r.len()
        )));
    }
    Ok(Some(
        r.iter()
            .map(|row| (!row.iter().any(|x| x.is_nan())).then(|| row.map(cv::<T>)))
            .collect(),
    ))
}

/// Follows `n / length` trajectories of `length` frames each: `step(i, prev)` answers frame
/// `i` from the previous frame's answer (`None` at the start, or before the first valid frame
/// when no start is given), and says whether its answer seeds the next frame; a failing frame
/// is NaN and `invalid`, and the next frame follows the last valid one. A trajectory starts
/// from its `seed` when given, else from `start`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn follow_frames<'py, T: Real, const K: usize>(
    py: Python<'py>,
    n: usize,
    length: usize,
    start: Option<[T; K]>,
    seed: &Option<PyReadonlyArray2<'_, f64>>,
    step: impl Fn(usize, Option<[T; K]>) -> Result<([T; K], u8, bool), Error> + Sync,
    out_units: impl Fn([T; K]) -> [T; K] + Sync,
) -> PyResult<FollowOut<'py>> {
    if length == 0 || !n.is_multiple_of(length) {
        return Err(PyValueError::new_err("internal: trajectory length"));
    }
    let count = n / length;
    let seeds = seeds::<T, K>(seed, count)?;
    let prev = std::sync::Mutex::new(start);
    let carry = std::sync::Mutex::new(vec![None; count]);
    let (rec, codes, failure) = compute(py, 1, n, K, |i, rec: &mut [T]| {
        let mut p = prev.lock().unwrap_or_else(|e| e.into_inner());
        if i % length == 0 {
            *p = seeds.as_ref().map_or(start, |s| s[i / length].or(start));
        }
        let answer = step(i, *p);
        if let Ok((a, _, true)) = &answer {
            *p = Some(*a);
        }
        if i % length == length - 1 {
            carry.lock().unwrap_or_else(|e| e.into_inner())[i / length] = *p;
        }
        let (a, code, _) = answer?;
        rec.copy_from_slice(&out_units(a));
        Ok(code)
    })?;
    let carry = carry.into_inner().unwrap_or_else(|e| e.into_inner());
    let flat: Vec<Vec<f64>> = carry
        .iter()
        .map(|c| c.map_or(vec![f64::NAN; K], |a| a.iter().map(|x| x.f64()).collect()))
        .collect();
    let carry = numpy::PyArray2::from_vec2(py, &flat)
        .map_err(|e| PyValueError::new_err(format!("internal: {e}")))?;
    Ok((rec, codes, failure, carry))
}

/// Euler angles along trajectories: the set nearest the previous frame's, unwrapped, through
/// locks (`continuity::follow_euler`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (rotations, scalar_first, convention_name, length, start, degrees, tol, seed))]
fn follow_euler_frames<'py>(
    py: Python<'py>,
    rotations: Bound<'py, PyAny>,
    scalar_first: bool,
    convention_name: &str,
    length: usize,
    start: Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: Tol,
    seed: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    by_dtype!(
        rotations,
        follow_euler_t(
            py,
            &rotations,
            scalar_first,
            convention_name,
            length,
            &start,
            degrees,
            &tol,
            &seed
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn follow_euler_t<'py, T: Real>(
    py: Python<'py>,
    rotations: &Bound<'py, PyAny>,
    scalar_first: bool,
    convention_name: &str,
    length: usize,
    start: &Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: &Tol,
    seed: &Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let conv = convention(convention_name)?;
    let rotations = typed::<T>(rotations, "rotations")?;
    let rots = Rotations::new(&rotations, scalar_first)?;
    let u = Units { degrees };
    let start = start3::<T>(start, u)?;
    let tol = tolerances::<T>(tol)?;
    follow_frames(
        py,
        rots.len(),
        length,
        start,
        seed,
        |i, prev| {
            let e = decompose_euler(conv, &rots, i, &tol)?;
            let a = match prev {
                Some(p) => follow_euler(p, &e),
                None => first_euler(&e),
            };
            Ok((a, e.kind() as u8, true))
        },
        |a| a.map(|x| u.out(x)),
    )
}

/// Davenport angles along trajectories (`continuity::follow_davenport`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (rotations, scalar_first, axes, extrinsic, length, start, degrees, tol, seed))]
fn follow_davenport_frames<'py>(
    py: Python<'py>,
    rotations: Bound<'py, PyAny>,
    scalar_first: bool,
    axes: PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    length: usize,
    start: Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: Tol,
    seed: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    by_dtype!(
        rotations,
        follow_davenport_t(
            py,
            &rotations,
            scalar_first,
            &axes,
            extrinsic,
            length,
            &start,
            degrees,
            &tol,
            &seed
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn follow_davenport_t<'py, T: Real>(
    py: Python<'py>,
    rotations: &Bound<'py, PyAny>,
    scalar_first: bool,
    axes: &PyReadonlyArray2<'py, f64>,
    extrinsic: bool,
    length: usize,
    start: &Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: &Tol,
    seed: &Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let s = solver::<T>(axes, extrinsic, &tolerances(tol)?)?;
    let rotations = typed::<T>(rotations, "rotations")?;
    let rots = Rotations::new(&rotations, scalar_first)?;
    let u = Units { degrees };
    let start = start3::<T>(start, u)?;
    follow_frames(
        py,
        rots.len(),
        length,
        start,
        seed,
        |i, prev| {
            let d = decompose_davenport(&s, &rots, i)?;
            let a = match prev {
                Some(p) => follow_davenport(p, &d),
                None => first_davenport(&d),
            };
            Ok((a, d.kind() as u8, true))
        },
        |a| a.map(|x| u.out(x)),
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(euler, m)?)?;
    m.add_function(wrap_pyfunction!(compose_euler, m)?)?;
    m.add_function(wrap_pyfunction!(davenport, m)?)?;
    m.add_function(wrap_pyfunction!(compose_davenport, m)?)?;
    m.add_function(wrap_pyfunction!(angular_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(angle_rates, m)?)?;
    m.add_function(wrap_pyfunction!(follow_euler_frames, m)?)?;
    m.add_function(wrap_pyfunction!(follow_davenport_frames, m)?)?;
    Ok(())
}
