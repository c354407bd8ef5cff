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
use dual_euler::nearest::{PoseFit, PoseMetric};
use dual_euler::outcome::Outcome;
use dual_euler::rates::JointRates;
use dual_euler::screw::{DualZxz, Screw, check_rigid, compose_dual_zxz as lib_compose_dual_zxz};
use dual_euler::{Error, GeneralizedDualSolver, Tolerances};
use nalgebra::{Isometry3, Vector3};
use numpy::PyReadonlyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The given tolerance fields (see `crate::tolerances`).
pub type Tol = Option<Vec<Option<f64>>>;

/// The columns of the screw record ([`dual_record`]), in [`SCREW_RECORD`] order.
pub mod screw {
    type R = core::ops::Range<usize>;
    /// Angles of both solutions (the second: the other root where there is one).
    pub const ANGLES: R = 0..6;
    /// Their slides.
    pub const SLIDES: R = 6..12;
    /// The residual: an unreachable answer's, a lock's; zero for the others.
    pub const RESIDUAL: R = 12..13;
    /// A single answer's other root's residual (NaN for the other kinds).
    pub const OTHER_RESIDUAL: R = 13..14;
    /// The lock's combination code (0 none, 1 sum, 2 difference).
    pub const LOCK_COMBINATION: R = 14..15;
    /// The lock's angle value (NaN without a lock).
    pub const LOCK_VALUE: R = 15..16;
    /// The free slide direction (zero when the slides are determined).
    pub const FREE_SLIDES: R = 16..19;
    /// Whether the lock's angles are free too (1) or not (0).
    pub const ANGLE_FREE: R = 19..20;
}

/// The screw record's layout.
pub const SCREW_RECORD: &crate::Layout = &[
    ("angles", screw::ANGLES),
    ("slides", screw::SLIDES),
    ("residual", screw::RESIDUAL),
    ("other_residual", screw::OTHER_RESIDUAL),
    ("lock_combination", screw::LOCK_COMBINATION),
    ("lock_value", screw::LOCK_VALUE),
    ("free_slides", screw::FREE_SLIDES),
    ("angle_free", screw::ANGLE_FREE),
];

/// Values per item of [`dual_record`].
pub const DUAL: usize = crate::width(SCREW_RECORD);

/// The columns of the pose-fit record ([`fit_record`]).
mod fit {
    type R = core::ops::Range<usize>;
    pub const ANGLES: R = 0..3;
    pub const SLIDES: R = 3..6;
    pub const RESIDUAL: R = 6..7;
    pub const DISTANCE: R = 7..8;
    pub const EXACT: R = 8..9;
    pub const AT_SLIDE_BOUND: R = 9..10;
    pub const ORIENTATION_FIRST_DISTANCE: R = 10..11;
    pub const LENGTH: R = 11..12;
}

/// The pose-fit record's layout: angles, slides, the residual (largest entry of the 4x4
/// difference), the metric distance, exact and at-the-slide-bound flags, the
/// orientation-first distance and the metric's length.
pub const FIT_RECORD: &crate::Layout = &[
    ("angles", fit::ANGLES),
    ("slides", fit::SLIDES),
    ("residual", fit::RESIDUAL),
    ("distance", fit::DISTANCE),
    ("exact", fit::EXACT),
    ("at_slide_bound", fit::AT_SLIDE_BOUND),
    (
        "orientation_first_distance",
        fit::ORIENTATION_FIRST_DISTANCE,
    ),
    ("length", fit::LENGTH),
];

/// Values per item of [`fit_record`].
pub const FIT: usize = crate::width(FIT_RECORD);

/// The columns of the dual ZXZ record.
mod zxz {
    type R = core::ops::Range<usize>;
    pub const ANGLES: R = 0..6;
    pub const SLIDES: R = 6..12;
    pub const LOCK_COMBINATION: R = 12..13;
    pub const LOCK_ANGLE: R = 13..14;
    pub const LOCK_SLIDE: R = 14..15;
    pub const COAXIAL: R = 15..16;
}

/// The dual ZXZ record's layout: angles and slides of both sets, the lock's combination code,
/// angle and slide values (NaN without a lock) and coaxial flag.
pub const DUAL_ZXZ_RECORD: &crate::Layout = &[
    ("angles", zxz::ANGLES),
    ("slides", zxz::SLIDES),
    ("lock_combination", zxz::LOCK_COMBINATION),
    ("lock_angle", zxz::LOCK_ANGLE),
    ("lock_slide", zxz::LOCK_SLIDE),
    ("coaxial", zxz::COAXIAL),
];

const OMEGA: core::ops::Range<usize> = 0..3;
const VELOCITY: core::ops::Range<usize> = 3..6;

/// The twist record's layout: `omega`, then `v` (the velocity of the body point at the origin).
pub const TWIST_RECORD: &crate::Layout = &[("omega", OMEGA), ("velocity", VELOCITY)];

/// The columns of the joint-rates record ([`joint_rates_record`]).
mod rates {
    type R = core::ops::Range<usize>;
    pub const ANGLE_RATES: R = 0..3;
    pub const SLIDE_RATES: R = 3..6;
    pub const RESIDUAL: R = 6..7;
    pub const FREE_ANGLE_RATES: R = 7..10;
    pub const FREE_SLIDE_RATES: R = 10..13;
}

/// The joint-rates record's layout: angle and slide rates, the residual of the twist, the free
/// direction's angle and slide parts (zero when regular).
pub const JOINT_RATE_RECORD: &crate::Layout = &[
    ("angle_rates", rates::ANGLE_RATES),
    ("slide_rates", rates::SLIDE_RATES),
    ("residual", rates::RESIDUAL),
    ("free_angle_rates", rates::FREE_ANGLE_RATES),
    ("free_slide_rates", rates::FREE_SLIDE_RATES),
];

/// Values per item of [`joint_rates_record`].
pub const JOINT_RATES: usize = crate::width(JOINT_RATE_RECORD);

/// The joint values' columns in a frame of [`follow_screw_frames`], its carry and start (and
/// in the 3C robot's follow records).
pub const JOINT_ANGLES: core::ops::Range<usize> = 0..3;
pub const JOINT_SLIDES: core::ops::Range<usize> = 3..6;

/// The layout of a frame of [`follow_screw_frames`] (and of its carry): angles, then slides.
pub const FOLLOW_SCREW_RECORD: &crate::Layout =
    &[("angles", JOINT_ANGLES), ("slides", JOINT_SLIDES)];

/// Values per frame of [`follow_screw_frames`].
pub const FOLLOW_SCREW: usize = crate::width(FOLLOW_SCREW_RECORD);

fn screws<T: Real>(a: [T; 3], s: [T; 3]) -> [Screw<T>; 3] {
    core::array::from_fn(|i| Screw::new(a[i], s[i]))
}

/// The screw record ([`SCREW_RECORD`]) of an answer. A single answer's second slot is the
/// other root's nearest solution, with its residual (as the CLI reports it).
pub fn dual_record<T: Real, O: Outcome<Scalar = T, Set = [Screw<T>; 3]>>(
    rec: &mut [T],
    g: &O,
    u: Units,
) {
    // Read through the library's `Outcome`: a single answer's other root in the second slot.
    let sets = match g.other() {
        Some((other, _)) => [g.slots()[0], other],
        None => g.slots(),
    };
    let (_, _, residual) = g.stored();
    let other_residual = g.other().map_or(nan(), |o| o.1);
    let lock = g.lock();
    let free = g.free_slides().unwrap_or([T::zero(); 3]);
    let angle_free = g.angle_free();
    for s in 0..2 {
        for j in 0..3 {
            rec[screw::ANGLES.start + 3 * s + j] = u.out(sets[s][j].angle);
            rec[screw::SLIDES.start + 3 * s + j] = sets[s][j].slide;
        }
    }
    rec[screw::RESIDUAL.start] = residual;
    rec[screw::OTHER_RESIDUAL.start] = other_residual;
    rec[screw::LOCK_COMBINATION.start] = combination_code(lock.map(|l: (Combination, T)| l.0));
    rec[screw::LOCK_VALUE.start] = lock.map_or(nan(), |l| u.out(l.1));
    rec[screw::FREE_SLIDES].copy_from_slice(&free);
    rec[screw::ANGLE_FREE.start] = flag(angle_free);
}

/// The pose-fit record ([`FIT_RECORD`]); the code is the orientation-first answer's kind.
pub fn fit_record<T: Real>(
    rec: &mut [T],
    angles: [T; 3],
    slides: [T; 3],
    fit: &PoseFit<T, impl Sized>,
    length: T,
    u: Units,
) -> u8 {
    for k in 0..3 {
        rec[fit::ANGLES.start + k] = u.out(angles[k]);
        rec[fit::SLIDES.start + k] = slides[k];
    }
    rec[fit::RESIDUAL.start] = fit.residual;
    rec[fit::DISTANCE.start] = fit.distance;
    rec[fit::EXACT.start] = flag(fit.exact);
    rec[fit::AT_SLIDE_BOUND.start] = flag(fit.at_slide_bound);
    rec[fit::ORIENTATION_FIRST_DISTANCE.start] = fit.orientation_first_distance;
    rec[fit::LENGTH.start] = length;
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

/// Dual ZXZ angles: the [`DUAL_ZXZ_RECORD`].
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
    const WIDTH: usize = crate::width(DUAL_ZXZ_RECORD);
    compute(py, threads(workers)?, t.len(), WIDTH, |i, rec: &mut [T]| {
        let iso = check_rigid(&matrix4(&t[i]), &tol)?;
        let d = dual_euler::screw::dual_zxz_with(&iso, &tol);
        let (sets, lock) = match &d {
            DualZxz::Regular { sets } => (*sets, None),
            DualZxz::GimbalLock(l) => ([l.representative; 2], Some(l)),
        };
        for s in 0..2 {
            for j in 0..3 {
                rec[zxz::ANGLES.start + 3 * s + j] = u.out(sets[s][j].angle);
                rec[zxz::SLIDES.start + 3 * s + j] = sets[s][j].slide;
            }
        }
        rec[zxz::LOCK_COMBINATION.start] = combination_code(lock.map(|l| l.combination));
        rec[zxz::LOCK_ANGLE.start] = lock.map_or(nan(), |l| u.out(l.angle_value));
        rec[zxz::LOCK_SLIDE.start] = lock.map_or(nan(), |l| l.slide_value);
        rec[zxz::COAXIAL.start] = lock.map_or(T::zero(), |l| flag(l.coaxial));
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

/// Values per item of [`twist_record`].
pub const TWIST: usize = crate::width(TWIST_RECORD);

/// The twist record ([`TWIST_RECORD`]).
pub fn twist_record<T: Real>(rec: &mut [T], (w, v): (Vector3<T>, Vector3<T>), u: Units) {
    for k in 0..3 {
        rec[OMEGA.start + k] = u.out(w[k]);
        rec[VELOCITY.start + k] = v[k];
    }
}

/// The joint-rates record ([`JOINT_RATE_RECORD`]); code 0 regular, 1 singular.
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
        rec[rates::ANGLE_RATES.start + k] = u.out(rates[k].angle);
        rec[rates::SLIDE_RATES.start + k] = rates[k].slide;
        rec[rates::FREE_ANGLE_RATES.start + k] = free[k].angle;
        rec[rates::FREE_SLIDE_RATES.start + k] = free[k].slide;
    }
    rec[rates::RESIDUAL.start] = residual;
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
    compute(py, threads(workers)?, a.len(), TWIST, |i, rec: &mut [T]| {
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
    compute(
        py,
        threads(workers)?,
        a.len(),
        JOINT_RATES,
        |i, rec: &mut [T]| {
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
        },
    )
}

/// A start `(1, 6)` in float64: three angles then three slides ([`FOLLOW_SCREW_RECORD`]).
pub fn start6<T: Real>(
    start: &Option<PyReadonlyArray2<'_, f64>>,
    u: Units,
) -> PyResult<Option<[T; FOLLOW_SCREW]>> {
    let Some(s) = start else { return Ok(None) };
    let r = rows::<f64, FOLLOW_SCREW>(s, "start")?;
    if r.len() != 1 || r[0].iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(
            "start: expected three finite angles and three finite slides",
        ));
    }
    let mut out = r[0].map(cv::<T>);
    for x in &mut out[JOINT_ANGLES] {
        *x = u.inp(*x);
    }
    Ok(Some(out))
}

/// `[angles, slides]` of screws, angles converted to the output unit.
pub fn joints6_out<T: Real>(s: [T; FOLLOW_SCREW], u: Units) -> [T; FOLLOW_SCREW] {
    let mut o = s;
    for x in &mut o[JOINT_ANGLES] {
        *x = u.out(*x);
    }
    o
}

pub fn pack<T: Real>(s: &[Screw<T>; 3]) -> [T; FOLLOW_SCREW] {
    let mut p = [T::zero(); FOLLOW_SCREW];
    for k in 0..3 {
        p[JOINT_ANGLES.start + k] = s[k].angle;
        p[JOINT_SLIDES.start + k] = s[k].slide;
    }
    p
}

pub fn unpack<T: Real>(p: &[T; FOLLOW_SCREW]) -> [Screw<T>; 3] {
    core::array::from_fn(|k| Screw::new(p[JOINT_ANGLES.start + k], p[JOINT_SLIDES.start + k]))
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
    Ok(())
}
