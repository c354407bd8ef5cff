//! Rigid motions: dual ZXZ angles and screws about three lines, both ways, their rates,
//! trajectory following and the nearest screws in the pose metric. Generic over the scalar
//! type as the rotations are.

use crate::rotations::{FollowOut, follow_frames};
use crate::run::{Out, compute, threads};
use crate::{
    Real, Units, by_dtype, combination_code, cv, finite, flag, lines, matrix4, nan, rows, same_len,
    store_matrix4, tolerances, typed, value_error,
};
use dual_euler::continuity::{first_dual, follow_dual};
use dual_euler::euler::Combination;
use dual_euler::generalized_dual::GeneralizedDual;
use dual_euler::nearest::{PoseFit, PoseMetric};
use dual_euler::rates::JointRates;
use dual_euler::screw::{DualZxz, Screw, check_rigid, compose_dual_zxz as lib_compose_dual_zxz};
use dual_euler::{Error, GeneralizedDualSolver, Tolerances};
use nalgebra::{Isometry3, Vector3};
use numpy::PyReadonlyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The given tolerance fields (see `crate::tolerances`).
pub type Tol = Option<Vec<Option<f64>>>;

/// Values per item of [`dual_record`].
pub const DUAL: usize = 19;

/// Values per item of [`fit_record`].
pub const FIT: usize = 12;

fn screws<T: Real>(a: [T; 3], s: [T; 3]) -> [Screw<T>; 3] {
    core::array::from_fn(|i| Screw::new(a[i], s[i]))
}

/// The screw record: angles of both solutions `[0..6]`, their slides `[6..12]`, the lock's
/// combination code `[12]` and angle value `[13]` (NaN without a lock), the residual `[14]`
/// (an unreachable answer's, a lock's; zero for the others),
/// the free slide direction `[15..18]` (zero when the slides are determined) and whether the
/// lock's angles are free too `[18]`.
pub fn dual_record<T: Real>(rec: &mut [T], g: &GeneralizedDual<T>, u: Units) {
    let z = [T::zero(); 3];
    let zero = T::zero();
    let (sets, lock, residual, free, angle_free) = match g {
        GeneralizedDual::Regular { sets } => (*sets, None, zero, z, false),
        GeneralizedDual::Single { set, .. } => ([*set; 2], None, zero, z, false),
        GeneralizedDual::DoubleRoot { set, free_slides } => {
            ([*set; 2], None, zero, *free_slides, false)
        }
        GeneralizedDual::GimbalLock(l) => (
            l.sets,
            Some((l.rotation.combination, l.rotation.value)),
            l.residual,
            l.free_slides,
            l.angle_free,
        ),
        GeneralizedDual::Unreachable { nearest, residual } => {
            ([*nearest; 2], None, *residual, z, false)
        }
    };
    for s in 0..2 {
        for j in 0..3 {
            rec[3 * s + j] = u.out(sets[s][j].angle);
            rec[6 + 3 * s + j] = sets[s][j].slide;
        }
    }
    rec[12] = combination_code(lock.map(|l: (Combination, T)| l.0));
    rec[13] = lock.map_or(nan(), |l| u.out(l.1));
    rec[14] = residual;
    rec[15..18].copy_from_slice(&free);
    rec[18] = flag(angle_free);
}

/// The pose-fit record: angles `[0..3]`, slides `[3..6]`, the distance `[6]`, the residual
/// `[7]`, exact `[8]`, at the slide bound `[9]`, the orientation-first distance `[10]` and the
/// metric's length `[11]`; the code is the orientation-first answer's kind.
pub fn fit_record<T: Real>(
    rec: &mut [T],
    angles: [T; 3],
    slides: [T; 3],
    fit: &PoseFit<T, impl Sized>,
    length: T,
    u: Units,
) -> u8 {
    for k in 0..3 {
        rec[k] = u.out(angles[k]);
        rec[3 + k] = slides[k];
    }
    rec[6] = fit.distance;
    rec[7] = fit.residual;
    rec[8] = flag(fit.exact);
    rec[9] = flag(fit.at_slide_bound);
    rec[10] = fit.orientation_first_distance;
    rec[11] = length;
    fit.orientation_first as u8
}

/// The pose metric of a call: `length` `None` is the problem's default (`of_default`, per
/// item); `max_slide` `None` the default bound of the length. Checked once, before any item,
/// by the library's constructors.
#[derive(Clone, Copy)]
pub struct Metric<T> {
    length: Option<T>,
    max_slide: Option<T>,
}

impl<T: Real> Metric<T> {
    pub fn new(length: Option<f64>, max_slide: Option<f64>) -> PyResult<Self> {
        let m = Self {
            length: length.map(cv),
            max_slide: max_slide.map(cv),
        };
        // Validation by the library: the length, and the bound with a valid length.
        PoseMetric::new(m.length.unwrap_or(T::one()))
            .and_then(|p| match m.max_slide {
                Some(s) => p.with_max_slide(s),
                None => Ok(p),
            })
            .map_err(|e| value_error("pose metric", e))?;
        Ok(m)
    }

    /// The metric for one item, from the problem's default when no length was given.
    pub fn at(&self, default: impl FnOnce() -> PoseMetric<T>) -> Result<PoseMetric<T>, Error> {
        let base = match self.length {
            Some(l) => PoseMetric::new(l)?,
            None => default(),
        };
        match self.max_slide {
            Some(s) => base.with_max_slide(s),
            None => Ok(base),
        }
    }
}

/// Dual ZXZ angles: angles `[0..6]`, slides `[6..12]`, the lock's combination code `[12]`,
/// angle value `[13]`, slide value `[14]` and coaxial flag `[15]`.
#[pyfunction]
fn dual_zxz<'py>(
    py: Python<'py>,
    transforms: Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        transforms,
        dual_zxz_t(py, &transforms, degrees, workers, &tol)
    )
}

fn dual_zxz_t<'py, T: Real>(
    py: Python<'py>,
    transforms: &Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let transforms = typed::<T>(transforms, "transforms")?;
    let t = rows::<T, 16>(&transforms, "transforms")?;
    let tol = tolerances::<T>(tol)?;
    let u = Units { degrees };
    compute(py, threads(workers)?, t.len(), 16, |i, rec: &mut [T]| {
        let iso = check_rigid(&matrix4(&t[i]), &tol)?;
        let d = dual_euler::screw::dual_zxz_with(&iso, &tol);
        let (sets, lock) = match &d {
            DualZxz::Regular { sets } => (*sets, None),
            DualZxz::GimbalLock(l) => ([l.representative; 2], Some(l)),
        };
        for s in 0..2 {
            for j in 0..3 {
                rec[3 * s + j] = u.out(sets[s][j].angle);
                rec[6 + 3 * s + j] = sets[s][j].slide;
            }
        }
        rec[12] = combination_code(lock.map(|l| l.combination));
        rec[13] = lock.map_or(nan(), |l| u.out(l.angle_value));
        rec[14] = lock.map_or(nan(), |l| l.slide_value);
        rec[15] = lock.map_or(T::zero(), |l| flag(l.coaxial));
        Ok(d.kind() as u8)
    })
}

type JointSlices<'a, T> = (&'a [[T; 3]], &'a [[T; 3]]);

fn joint_values<'a, T: Real>(
    angles: &'a PyReadonlyArray2<'_, T>,
    slides: &'a PyReadonlyArray2<'_, T>,
) -> PyResult<JointSlices<'a, T>> {
    let a = rows::<T, 3>(angles, "angles")?;
    let s = rows::<T, 3>(slides, "slides")?;
    same_len(a.len(), s.len(), "angles and slides")?;
    Ok((a, s))
}

fn check_joints<T: Real>(a: &[T; 3], s: &[T; 3]) -> Result<(), Error> {
    finite(a, "angles")?;
    finite(s, "slides")
}

/// Rigid motions (row-major 4x4) of dual ZXZ angles and slides.
#[pyfunction]
fn compose_dual_zxz<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    slides: Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        compose_dual_zxz_t(py, &angles, &slides, degrees, workers)
    )
}

fn compose_dual_zxz_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    slides: &Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let angles = typed::<T>(angles, "angles")?;
    let slides = typed::<T>(slides, "slides")?;
    let (a, s) = joint_values(&angles, &slides)?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), 16, |i, rec: &mut [T]| {
        check_joints(&a[i], &s[i])?;
        let h = lib_compose_dual_zxz(screws(u.inp3(&a[i]), s[i])).to_homogeneous();
        store_matrix4(&h, rec);
        Ok(0)
    })
}

fn dual_solver<T: Real>(
    directions: &PyReadonlyArray2<'_, f64>,
    points: &PyReadonlyArray2<'_, f64>,
    tol: &Tolerances<T>,
) -> PyResult<GeneralizedDualSolver<T>> {
    GeneralizedDualSolver::with_tolerances(lines::<T>(directions, points)?, tol)
        .map_err(|e| value_error("lines", e))
}

/// Screws about three lines (generalized dual Euler angles): the screw record.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn screw_angles<'py>(
    py: Python<'py>,
    transforms: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        transforms,
        screw_angles_t(
            py,
            &transforms,
            &directions,
            &points,
            degrees,
            workers,
            &tol
        )
    )
}

fn screw_angles_t<'py, T: Real>(
    py: Python<'py>,
    transforms: &Bound<'py, PyAny>,
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let solver = dual_solver::<T>(directions, points, &tolerances(tol)?)?;
    let transforms = typed::<T>(transforms, "transforms")?;
    let t = rows::<T, 16>(&transforms, "transforms")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, t.len(), DUAL, |i, rec| {
        let g = solver.decompose_matrix(&matrix4(&t[i]))?;
        dual_record(rec, &g, u);
        Ok(g.kind() as u8)
    })
}

/// The nearest screws in the pose metric (`GeneralizedDualSolver::nearest_in_pose`): the
/// pose-fit record.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (transforms, directions, points, length, max_slide, degrees, workers, tol))]
fn screw_nearest_in_pose<'py>(
    py: Python<'py>,
    transforms: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    length: Option<f64>,
    max_slide: Option<f64>,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        transforms,
        screw_nearest_t(
            py,
            &transforms,
            &directions,
            &points,
            length,
            max_slide,
            degrees,
            workers,
            &tol
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn screw_nearest_t<'py, T: Real>(
    py: Python<'py>,
    transforms: &Bound<'py, PyAny>,
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    length: Option<f64>,
    max_slide: Option<f64>,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let solver = dual_solver::<T>(directions, points, &tolerances(tol)?)?;
    let metric = Metric::<T>::new(length, max_slide)?;
    let transforms = typed::<T>(transforms, "transforms")?;
    let t = rows::<T, 16>(&transforms, "transforms")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, t.len(), FIT, |i, rec| {
        let target: Isometry3<T> = check_rigid(&matrix4(&t[i]), solver.tolerances())?;
        let m = metric.at(|| PoseMetric::of_solver(&solver, &target))?;
        let fit = solver.nearest_in_pose(&target, &m);
        let s = fit.solution;
        Ok(fit_record(
            rec,
            s.map(|x| x.angle),
            s.map(|x| x.slide),
            &fit,
            m.length(),
            u,
        ))
    })
}

/// Rigid motions of screws about three lines (any lines, parallel or not).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn compose_screws<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    slides: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        compose_screws_t(py, &angles, &slides, &directions, &points, degrees, workers)
    )
}

fn compose_screws_t<'py, T: Real>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    slides: &Bound<'py, PyAny>,
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let l = lines::<T>(directions, points)?;
    let angles = typed::<T>(angles, "angles")?;
    let slides = typed::<T>(slides, "slides")?;
    let (a, s) = joint_values(&angles, &slides)?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), 16, |i, rec: &mut [T]| {
        check_joints(&a[i], &s[i])?;
        let sc = screws(u.inp3(&a[i]), s[i]);
        let m = l[0].motion(sc[0]) * l[1].motion(sc[1]) * l[2].motion(sc[2]);
        store_matrix4(&m.to_homogeneous(), rec);
        Ok(0)
    })
}

/// The twist record `[omega (3), v (3)]`.
pub fn twist_record<T: Real>(rec: &mut [T], (w, v): (Vector3<T>, Vector3<T>), u: Units) {
    for k in 0..3 {
        rec[k] = u.out(w[k]);
        rec[3 + k] = v[k];
    }
}

/// The joint-rates record: angle rates `[0..3]`, slide rates `[3..6]`, the free direction
/// `[6..12]` (zero when regular) and the residual `[12]`; code 0 regular, 1 singular.
pub fn joint_rates_record<T: Real>(rec: &mut [T], r: &JointRates<T>, u: Units) -> u8 {
    let zero = [Screw::new(T::zero(), T::zero()); 3];
    let (rates, free, residual, code) = match r {
        JointRates::Regular(r) => (*r, zero, T::zero(), 0),
        JointRates::Singular {
            rates,
            free,
            residual,
        } => (*rates, *free, *residual, 1),
    };
    for k in 0..3 {
        rec[k] = u.out(rates[k].angle);
        rec[3 + k] = rates[k].slide;
        rec[6 + k] = free[k].angle;
        rec[9 + k] = free[k].slide;
    }
    rec[12] = residual;
    code
}

/// Twists of screws about three lines and their rates.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn screw_twist<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    slides: Bound<'py, PyAny>,
    angle_rates: Bound<'py, PyAny>,
    slide_rates: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        screw_twist_t(
            py,
            [&angles, &slides, &angle_rates, &slide_rates],
            &directions,
            &points,
            degrees,
            workers
        )
    )
}

fn screw_twist_t<'py, T: Real>(
    py: Python<'py>,
    arrays: [&Bound<'py, PyAny>; 4],
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let solver = dual_solver::<T>(directions, points, &Tolerances::default())?;
    let [angles, slides, angle_rates, slide_rates] = [
        typed::<T>(arrays[0], "angles")?,
        typed::<T>(arrays[1], "slides")?,
        typed::<T>(arrays[2], "angle_rates")?,
        typed::<T>(arrays[3], "slide_rates")?,
    ];
    let (a, s) = joint_values(&angles, &slides)?;
    let (ar, sr) = joint_values(&angle_rates, &slide_rates)?;
    same_len(a.len(), ar.len(), "joint values and rates")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), 6, |i, rec: &mut [T]| {
        check_joints(&a[i], &s[i])?;
        check_joints(&ar[i], &sr[i])?;
        let j = screws(u.inp3(&a[i]), s[i]);
        let r = screws(u.inp3(&ar[i]), sr[i]);
        twist_record(rec, dual_euler::rates::twist(&solver, &j, &r), u);
        Ok(0)
    })
}

/// Joint rates (angle and slide rates) of screws about three lines for twists.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn screw_joint_rates<'py>(
    py: Python<'py>,
    angles: Bound<'py, PyAny>,
    slides: Bound<'py, PyAny>,
    omega: Bound<'py, PyAny>,
    velocity: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
    tol: Tol,
) -> PyResult<Out<'py>> {
    by_dtype!(
        angles,
        screw_joint_rates_t(
            py,
            [&angles, &slides, &omega, &velocity],
            &directions,
            &points,
            degrees,
            workers,
            &tol
        )
    )
}

fn screw_joint_rates_t<'py, T: Real>(
    py: Python<'py>,
    arrays: [&Bound<'py, PyAny>; 4],
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    degrees: bool,
    workers: i64,
    tol: &Tol,
) -> PyResult<Out<'py>> {
    let solver = dual_solver::<T>(directions, points, &tolerances(tol)?)?;
    let [angles, slides, omega, velocity] = [
        typed::<T>(arrays[0], "angles")?,
        typed::<T>(arrays[1], "slides")?,
        typed::<T>(arrays[2], "omega")?,
        typed::<T>(arrays[3], "velocity")?,
    ];
    let (a, s) = joint_values(&angles, &slides)?;
    let (w, v) = joint_values(&omega, &velocity)?;
    same_len(a.len(), w.len(), "joint values and twists")?;
    let u = Units { degrees };
    let rank = solver.tolerances().rank;
    compute(py, threads(workers)?, a.len(), 13, |i, rec: &mut [T]| {
        check_joints(&a[i], &s[i])?;
        finite(&w[i], "omega")?;
        finite(&v[i], "velocity")?;
        let j = screws(u.inp3(&a[i]), s[i]);
        let r = dual_euler::rates::joint_rates(
            &solver,
            &j,
            &Vector3::from(u.inp3(&w[i])),
            &Vector3::from(v[i]),
            rank,
        );
        Ok(joint_rates_record(rec, &r, u))
    })
}

/// A start `(1, 6)` in float64: three angles then three slides.
pub fn start6<T: Real>(
    start: &Option<PyReadonlyArray2<'_, f64>>,
    u: Units,
) -> PyResult<Option<[T; 6]>> {
    let Some(s) = start else { return Ok(None) };
    let r = rows::<f64, 6>(s, "start")?;
    if r.len() != 1 || r[0].iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(
            "start: expected three finite angles and three finite slides",
        ));
    }
    let mut out = r[0].map(cv::<T>);
    for x in out.iter_mut().take(3) {
        *x = u.inp(*x);
    }
    Ok(Some(out))
}

/// `[angles, slides]` of screws, angles converted to the output unit.
pub fn joints6_out<T: Real>(s: [T; 6], u: Units) -> [T; 6] {
    let mut o = s;
    for x in o.iter_mut().take(3) {
        *x = u.out(*x);
    }
    o
}

pub fn pack<T: Real>(s: &[Screw<T>; 3]) -> [T; 6] {
    [
        s[0].angle, s[1].angle, s[2].angle, s[0].slide, s[1].slide, s[2].slide,
    ]
}

pub fn unpack<T: Real>(p: &[T; 6]) -> [Screw<T>; 3] {
    screws([p[0], p[1], p[2]], [p[3], p[4], p[5]])
}

/// Screws along trajectories (`continuity::follow_dual`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (transforms, directions, points, length, start, degrees, tol, seed))]
fn follow_screw_frames<'py>(
    py: Python<'py>,
    transforms: Bound<'py, PyAny>,
    directions: PyReadonlyArray2<'py, f64>,
    points: PyReadonlyArray2<'py, f64>,
    length: usize,
    start: Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: Tol,
    seed: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    by_dtype!(
        transforms,
        follow_screw_t(
            py,
            &transforms,
            &directions,
            &points,
            length,
            &start,
            degrees,
            &tol,
            &seed
        )
    )
}

#[allow(clippy::too_many_arguments)]
fn follow_screw_t<'py, T: Real>(
    py: Python<'py>,
    transforms: &Bound<'py, PyAny>,
    directions: &PyReadonlyArray2<'py, f64>,
    points: &PyReadonlyArray2<'py, f64>,
    length: usize,
    start: &Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    tol: &Tol,
    seed: &Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let solver = dual_solver::<T>(directions, points, &tolerances(tol)?)?;
    let transforms = typed::<T>(transforms, "transforms")?;
    let t = rows::<T, 16>(&transforms, "transforms")?;
    let u = Units { degrees };
    let start = start6::<T>(start, u)?;
    follow_frames(
        py,
        t.len(),
        length,
        start,
        seed,
        |i, prev| {
            let rigid = check_rigid(&matrix4(&t[i]), solver.tolerances())?;
            let g = solver.decompose(&rigid);
            let s = match prev {
                Some(p) => follow_dual(&solver, &rigid, unpack(&p), &g),
                None => first_dual(&g),
            };
            Ok((pack(&s), g.kind() as u8, true))
        },
        |a| joints6_out(a, u),
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dual_zxz, m)?)?;
    m.add_function(wrap_pyfunction!(compose_dual_zxz, m)?)?;
    m.add_function(wrap_pyfunction!(screw_angles, m)?)?;
    m.add_function(wrap_pyfunction!(screw_nearest_in_pose, m)?)?;
    m.add_function(wrap_pyfunction!(compose_screws, m)?)?;
    m.add_function(wrap_pyfunction!(screw_twist, m)?)?;
    m.add_function(wrap_pyfunction!(screw_joint_rates, m)?)?;
    m.add_function(wrap_pyfunction!(follow_screw_frames, m)?)?;
    m.add("DUAL_RECORD", DUAL)?;
    Ok(())
}
