//! The 3C robot (the Python class `ThreeC` wraps it): built from the parts of its description
//! (the one the CLI reads from robot files), forward and inverse kinematics with the limits'
//! dropped solutions and their reasons, rates both ways, trajectory following and the nearest
//! joint values in the pose metric. The robot is built in `f64` and in `f32` (float32 calls).

use crate::motions::{
    DUAL, FIT, JOINT_ANGLES, JOINT_RATES, JOINT_SLIDES, Metric, SCREW_RECORD, TWIST, Tol,
    dual_record, fit_record, joint_rates_record, start6, twist_record,
};
use crate::rotations::{FollowOut, follow_frames};
use crate::run::{Out, compute, threads};
use crate::{
    Real, Units, by_dtype, cv, flag, matrix4, nan, rows, same_len, store_matrix4, tolerances,
    typed, value_error,
};
use dual_euler::continuity::{first_three_c, follow_three_c};
use dual_euler::nearest::PoseMetric;
use dual_euler::screw::check_rigid;
use dual_euler::three_c::{Checked, JointLimit, Joints, Link, ThreeC as Robot, Variable};
use dual_euler::{Error, Tolerances};
use nalgebra::{Isometry3, Matrix4, Vector3};
use numpy::PyReadonlyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Mutex;

/// The columns an inverse-kinematics record adds to the screw record, per solution slot `k`:
/// 1 accepted, 0 dropped, NaN no solution; for a dropped one the violated joint, the variable
/// (0 angle, 1 slide), its value and range (`min, max` per slot), in the robot's units.
mod ik {
    use super::DUAL;
    type R = core::ops::Range<usize>;
    pub const ACCEPTED: R = DUAL..DUAL + 2;
    pub const JOINT: R = DUAL + 2..DUAL + 4;
    pub const VARIABLE: R = DUAL + 4..DUAL + 6;
    pub const VALUE: R = DUAL + 6..DUAL + 8;
    pub const RANGE: R = DUAL + 8..DUAL + 12;
}

/// The inverse-kinematics record's layout: the screw record's fields, then [`ik`]'s.
pub const INVERSE_RECORD: &crate::Layout = &{
    const EMPTY: (&str, core::ops::Range<usize>) = ("", 0..0);
    let mut out = [EMPTY; SCREW_RECORD.len() + 5];
    let mut i = 0;
    while i < SCREW_RECORD.len() {
        out[i] = (
            SCREW_RECORD[i].0,
            SCREW_RECORD[i].1.start..SCREW_RECORD[i].1.end,
        );
        i += 1;
    }
    out[i] = ("accepted", ik::ACCEPTED);
    out[i + 1] = ("violated_joint", ik::JOINT);
    out[i + 2] = ("violated_variable", ik::VARIABLE);
    out[i + 3] = ("violated_value", ik::VALUE);
    out[i + 4] = ("violated_range", ik::RANGE);
    out
};

/// Values per item of an inverse-kinematics record.
const INVERSE: usize = crate::width(INVERSE_RECORD);

/// The columns of a 3C follow frame (and its carry): the joint values, then 1 where a
/// solution within the limits was found (0 otherwise).
const FOUND: core::ops::Range<usize> = JOINT_SLIDES.end..JOINT_SLIDES.end + 1;

/// The 3C follow record's layout.
pub const FOLLOW_ROBOT_RECORD: &crate::Layout = &[
    ("angles", JOINT_ANGLES),
    ("slides", JOINT_SLIDES),
    ("found", FOUND),
];

/// Values per frame of a 3C follow record.
const FOLLOW_ROBOT: usize = crate::width(FOLLOW_ROBOT_RECORD);

/// One dropped solution: flat index, solution slot and the library's reason.
type Reason = (usize, usize, String);

const ANGLE_LIMIT: core::ops::Range<usize> = 0..2;
const SLIDE_LIMIT: core::ops::Range<usize> = 2..4;

/// The layout of a joint's row of the `limits` argument: the angle's `(min, max)`, then the
/// slide's (a NaN pair is no limit).
pub const LIMIT_RECORD: &crate::Layout = &[("angle", ANGLE_LIMIT), ("slide", SLIDE_LIMIT)];

/// Values per joint of the `limits` argument.
const LIMIT: usize = crate::width(LIMIT_RECORD);

/// The parts of a robot's description, in float64 (`limits` NaN pairs are no limit).
struct Parts {
    links: [[f64; 2]; 3],
    base: Option<[[f64; 4]; 4]>,
    tool: Option<[[f64; 4]; 4]>,
    offsets: Option<[[f64; 3]; 2]>,
    limits: Option<[[f64; LIMIT]; 3]>,
    degrees: bool,
}

#[pyclass(name = "NativeThreeC", module = "dual_euler._native", frozen)]
pub struct NativeThreeC {
    robot: Robot<f64>,
    /// The same robot in `f32`, or why it cannot be built there (its tolerances are looser).
    robot32: Result<Robot<f32>, String>,
}

/// The robot of a scalar type.
pub trait Scalar: Real {
    fn robot(n: &NativeThreeC) -> PyResult<&Robot<Self>>;
}

impl Scalar for f64 {
    fn robot(n: &NativeThreeC) -> PyResult<&Robot<f64>> {
        Ok(&n.robot)
    }
}

impl Scalar for f32 {
    fn robot(n: &NativeThreeC) -> PyResult<&Robot<f32>> {
        n.robot32
            .as_ref()
            .map_err(|e| PyValueError::new_err(format!("float32: {e}")))
    }
}

fn matrix_rows(
    m: Option<PyReadonlyArray2<'_, f64>>,
    what: &str,
) -> PyResult<Option<[[f64; 4]; 4]>> {
    let Some(m) = m else { return Ok(None) };
    let r = rows::<f64, 4>(&m, what)?;
    if r.len() != 4 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected a 4x4 matrix"
        )));
    }
    Ok(Some([r[0], r[1], r[2], r[3]]))
}

fn isometry<T: Real>(m: &[[f64; 4]; 4], tol: &Tolerances<T>, what: &str) -> PyResult<Isometry3<T>> {
    let h = Matrix4::from_fn(|i, j| cv::<T>(m[i][j]));
    check_rigid(&h, tol).map_err(|e| value_error(what, e))
}

/// The robot of `parts` in `T`, as `RobotDescription::build` builds it (angles in degrees
/// converted to radians) but with the given tolerances; each part checked in turn.
fn build<T: Real>(p: &Parts, tol: &Tolerances<T>) -> PyResult<Robot<T>> {
    let k = if p.degrees {
        core::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let links = p.links.map(|l| Link::new(cv::<T>(l[0] * k), cv::<T>(l[1])));
    let mut robot = Robot::with_tolerances(links, tol)
        .map_err(|e| value_error("links", e))?
        .with_degrees(p.degrees);
    if let Some(b) = &p.base {
        robot = robot
            .with_base(isometry(b, tol, "base")?)
            .map_err(|e| value_error("base", e))?;
    }
    if let Some(t) = &p.tool {
        robot = robot
            .with_tool(isometry(t, tol, "tool")?)
            .map_err(|e| value_error("tool", e))?;
    }
    if let Some(o) = &p.offsets {
        robot = robot
            .with_offsets(Joints {
                angles: o[0].map(|a| cv::<T>(a * k)),
                slides: o[1].map(cv::<T>),
            })
            .map_err(|e| value_error("offsets", e))?;
    }
    if let Some(lim) = &p.limits {
        let pair = |a: f64, b: f64, k: f64| {
            (!(a.is_nan() && b.is_nan())).then_some([cv::<T>(a * k), cv::<T>(b * k)])
        };
        robot = robot
            .with_limits(lim.map(|l| JointLimit {
                angle: pair(l[ANGLE_LIMIT.start], l[ANGLE_LIMIT.start + 1], k),
                slide: pair(l[SLIDE_LIMIT.start], l[SLIDE_LIMIT.start + 1], 1.0),
            }))
            .map_err(|e| value_error("limits", e))?;
    }
    Ok(robot)
}

fn joints<T: Real>(a: [T; 3], s: [T; 3]) -> Joints<T> {
    Joints {
        angles: a,
        slides: s,
    }
}

fn check_joint_values<T: Real>(a: &[T; 3], s: &[T; 3]) -> Result<(), Error> {
    crate::finite(a, "joint angles")?;
    crate::finite(s, "joint slides")
}

/// Four per-item `(N, 3)` arrays of equal length (joint values and rates or twists).
fn four<'a, T: Real>(
    arrays: &'a [PyReadonlyArray2<'_, T>; 4],
    names: [&str; 4],
) -> PyResult<[&'a [[T; 3]]; 4]> {
    let r = [
        rows::<T, 3>(&arrays[0], names[0])?,
        rows::<T, 3>(&arrays[1], names[1])?,
        rows::<T, 3>(&arrays[2], names[2])?,
        rows::<T, 3>(&arrays[3], names[3])?,
    ];
    for k in 1..4 {
        same_len(
            r[0].len(),
            r[k].len(),
            &format!("{} and {}", names[0], names[k]),
        )?;
    }
    Ok(r)
}

fn typed4<'py, T: Real>(
    a: [&Bound<'py, PyAny>; 4],
    names: [&str; 4],
) -> PyResult<[PyReadonlyArray2<'py, T>; 4]> {
    Ok([
        typed::<T>(a[0], names[0])?,
        typed::<T>(a[1], names[1])?,
        typed::<T>(a[2], names[2])?,
        typed::<T>(a[3], names[3])?,
    ])
}

fn forward_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    slides: &Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let robot = T::robot(me)?;
    let angles = typed::<T>(angles, "angles")?;
    let slides = typed::<T>(slides, "slides")?;
    let a = rows::<T, 3>(&angles, "angles")?;
    let s = rows::<T, 3>(&slides, "slides")?;
    same_len(a.len(), s.len(), "angles and slides")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), 16, |i, rec: &mut [T]| {
        check_joint_values(&a[i], &s[i])?;
        let h = robot.forward(&joints(u.inp3(&a[i]), s[i])).to_homogeneous();
        store_matrix4(&h, rec);
        Ok(0)
    })
}

fn inverse_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    poses: &Bound<'py, PyAny>,
    degrees: bool,
    workers: i64,
) -> PyResult<(Out<'py>, Vec<Reason>)> {
    let robot = T::robot(me)?;
    let poses = typed::<T>(poses, "poses")?;
    let p = rows::<T, 16>(&poses, "poses")?;
    let u = Units { degrees };
    let reasons = Mutex::new(Vec::new());
    let out = compute(
        py,
        threads(workers)?,
        p.len(),
        INVERSE,
        |i, rec: &mut [T]| {
            let ik = robot.inverse_matrix(&matrix4(&p[i]))?;
            dual_record(&mut rec[..DUAL], &ik.outcome_in_range(), u);
            rec[DUAL..].fill(nan());
            for k in 0..2 {
                match &ik.checked[k] {
                    None => {}
                    Some(Checked::Accepted(_)) => rec[ik::ACCEPTED.start + k] = T::one(),
                    Some(Checked::Dropped { violation, .. }) => {
                        rec[ik::ACCEPTED.start + k] = T::zero();
                        rec[ik::JOINT.start + k] = cv(violation.joint as f64);
                        rec[ik::VARIABLE.start + k] =
                            flag(matches!(violation.variable, Variable::Slide));
                        rec[ik::VALUE.start + k] = cv(violation.value);
                        rec[ik::RANGE.start + 2 * k] = cv(violation.range[0]);
                        rec[ik::RANGE.start + 2 * k + 1] = cv(violation.range[1]);
                        reasons.lock().unwrap_or_else(|e| e.into_inner()).push((
                            i,
                            k,
                            violation.to_string(),
                        ));
                    }
                }
            }
            // The library's kind of the answer: `outside_limits` when the limits drop every
            // solution (as the CLI reports it).
            Ok(ik.kind() as u8)
        },
    )?;
    let mut reasons = reasons.into_inner().unwrap_or_else(|e| e.into_inner());
    reasons.sort();
    Ok((out, reasons))
}

fn twist_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    arrays: [&Bound<'py, PyAny>; 4],
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let robot = T::robot(me)?;
    let names = ["angles", "slides", "angle_rates", "slide_rates"];
    let arrays = typed4::<T>(arrays, names)?;
    let [a, s, ar, sr] = four(&arrays, names)?;
    let u = Units { degrees };
    compute(py, threads(workers)?, a.len(), TWIST, |i, rec: &mut [T]| {
        check_joint_values(&a[i], &s[i])?;
        check_joint_values(&ar[i], &sr[i])?;
        let j = joints(u.inp3(&a[i]), s[i]);
        let r = joints(u.inp3(&ar[i]), sr[i]);
        twist_record(rec, robot.twist(&j, &r), u);
        Ok(0)
    })
}

fn joint_rates_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    arrays: [&Bound<'py, PyAny>; 4],
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let robot = T::robot(me)?;
    let names = ["angles", "slides", "omega", "velocity"];
    let arrays = typed4::<T>(arrays, names)?;
    let [a, s, w, v] = four(&arrays, names)?;
    let u = Units { degrees };
    compute(
        py,
        threads(workers)?,
        a.len(),
        JOINT_RATES,
        |i, rec: &mut [T]| {
            check_joint_values(&a[i], &s[i])?;
            crate::finite(&w[i], "omega")?;
            crate::finite(&v[i], "velocity")?;
            let j = joints(u.inp3(&a[i]), s[i]);
            let r = robot.joint_rates(&j, &Vector3::from(u.inp3(&w[i])), &Vector3::from(v[i]));
            Ok(joint_rates_record(rec, &r, u))
        },
    )
}

fn follow_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    poses: &Bound<'py, PyAny>,
    length: usize,
    start: &Option<PyReadonlyArray2<'py, f64>>,
    degrees: bool,
    seed: &Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<FollowOut<'py>> {
    let robot = T::robot(me)?;
    let poses = typed::<T>(poses, "poses")?;
    let p = rows::<T, 16>(&poses, "poses")?;
    let u = Units { degrees };
    let one = T::one();
    let frame = |a: [T; 3], s: [T; 3], found: T| {
        let mut f = [T::zero(); FOLLOW_ROBOT];
        f[JOINT_ANGLES].copy_from_slice(&a);
        f[JOINT_SLIDES].copy_from_slice(&s);
        f[FOUND.start] = found;
        f
    };
    let start = start6::<T>(start, u)?.map(|s| {
        let (a, sl) = (&s[JOINT_ANGLES], &s[JOINT_SLIDES]);
        frame([a[0], a[1], a[2]], [sl[0], sl[1], sl[2]], one)
    });
    let joints_of = |q: &[T; FOLLOW_ROBOT]| {
        let (a, s) = (&q[JOINT_ANGLES], &q[JOINT_SLIDES]);
        joints([a[0], a[1], a[2]], [s[0], s[1], s[2]])
    };
    follow_frames(
        py,
        p.len(),
        length,
        start,
        seed,
        |i, prev: Option<[T; FOLLOW_ROBOT]>| {
            let ik = robot.inverse_matrix(&matrix4(&p[i]))?;
            let next = match prev {
                Some(q) => follow_three_c(robot, &joints_of(&q), &ik),
                None => first_three_c(robot, &ik),
            };
            let kind = ik.followed_kind(next.is_some()) as u8;
            Ok(match next {
                Some(j) => (frame(j.angles, j.slides, one), kind, true),
                None => (frame([nan(); 3], [nan(); 3], T::zero()), kind, false),
            })
        },
        |q| {
            let mut o = q;
            for x in &mut o[JOINT_ANGLES] {
                *x = u.out(*x);
            }
            o
        },
    )
}

#[allow(clippy::too_many_arguments)]
fn nearest_t<'py, T: Scalar>(
    me: &NativeThreeC,
    py: Python<'py>,
    poses: &Bound<'py, PyAny>,
    length: Option<f64>,
    max_slide: Option<f64>,
    degrees: bool,
    workers: i64,
) -> PyResult<Out<'py>> {
    let robot = T::robot(me)?;
    let metric = Metric::<T>::new(length, max_slide)?;
    let poses = typed::<T>(poses, "poses")?;
    let p = rows::<T, 16>(&poses, "poses")?;
    let u = Units { degrees };
    compute(py, threads(workers)?, p.len(), FIT, |i, rec| {
        let pose = check_rigid(&matrix4(&p[i]), robot.tolerances())?;
        let m = metric.at(|| PoseMetric::of_robot(robot, &pose))?;
        let fit = robot.nearest_in_pose(&pose, &m);
        let j = fit.solution;
        Ok(fit_record(rec, j.angles, j.slides, &fit, m.length(), u))
    })
}

#[pymethods]
impl NativeThreeC {
    /// A robot from the parts of its description: `links` `(3, 2)` of `(alpha, a)`, optional
    /// `base` and `tool` `(4, 4)`, `offsets` `(2, 3)` (angles, slides), `limits` `(3, 4)` (angle
    /// min, max, slide min, max per joint; a NaN pair is no limit), `degrees` (alpha, angle
    /// offsets and limits in degrees, as in a robot file) and the tolerance fields given
    /// (`tol`). Each part is checked in turn.
    #[new]
    #[pyo3(signature = (links, base=None, tool=None, offsets=None, limits=None, degrees=false, tol=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        links: PyReadonlyArray2<'_, f64>,
        base: Option<PyReadonlyArray2<'_, f64>>,
        tool: Option<PyReadonlyArray2<'_, f64>>,
        offsets: Option<PyReadonlyArray2<'_, f64>>,
        limits: Option<PyReadonlyArray2<'_, f64>>,
        degrees: bool,
        tol: Tol,
    ) -> PyResult<Self> {
        let l = rows::<f64, 2>(&links, "links")?;
        if l.len() != 3 {
            return Err(PyValueError::new_err(format!(
                "links: expected 3 links (alpha, a), got {}",
                l.len()
            )));
        }
        let offsets = match offsets {
            None => None,
            Some(o) => {
                let o = rows::<f64, 3>(&o, "offsets")?;
                if o.len() != 2 {
                    return Err(PyValueError::new_err(
                        "offsets: expected (angles, slides), shape (2, 3)",
                    ));
                }
                Some([o[0], o[1]])
            }
        };
        let limits = match limits {
            None => None,
            Some(lim) => {
                let lim = rows::<f64, LIMIT>(&lim, "limits")?;
                if lim.len() != 3 {
                    return Err(PyValueError::new_err(
                        "limits: expected one (angle min, max, slide min, max) per joint, shape (3, 4)",
                    ));
                }
                Some([lim[0], lim[1], lim[2]])
            }
        };
        let parts = Parts {
            links: [l[0], l[1], l[2]],
            base: matrix_rows(base, "base")?,
            tool: matrix_rows(tool, "tool")?,
            offsets,
            limits,
            degrees,
        };
        let robot = build::<f64>(&parts, &tolerances(&tol)?)?;
        let robot32 = tolerances::<f32>(&tol)
            .and_then(|t| build::<f32>(&parts, &t))
            .map_err(|e| e.to_string());
        Ok(Self { robot, robot32 })
    }

    /// Forward kinematics: row-major poses (16).
    fn forward<'py>(
        &self,
        py: Python<'py>,
        angles: Bound<'py, PyAny>,
        slides: Bound<'py, PyAny>,
        degrees: bool,
        workers: i64,
    ) -> PyResult<Out<'py>> {
        by_dtype!(
            angles,
            forward_t(self, py, &angles, &slides, degrees, workers)
        )
    }

    /// Inverse kinematics: the inverse record (see `INVERSE`) and the dropped solutions'
    /// reasons.
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        poses: Bound<'py, PyAny>,
        degrees: bool,
        workers: i64,
    ) -> PyResult<(Out<'py>, Vec<Reason>)> {
        by_dtype!(poses, inverse_t(self, py, &poses, degrees, workers))
    }

    /// End-effector twists `[omega, v]` for joint values and joint rates.
    #[allow(clippy::too_many_arguments)]
    fn twist<'py>(
        &self,
        py: Python<'py>,
        angles: Bound<'py, PyAny>,
        slides: Bound<'py, PyAny>,
        angle_rates: Bound<'py, PyAny>,
        slide_rates: Bound<'py, PyAny>,
        degrees: bool,
        workers: i64,
    ) -> PyResult<Out<'py>> {
        by_dtype!(
            angles,
            twist_t(
                self,
                py,
                [&angles, &slides, &angle_rates, &slide_rates],
                degrees,
                workers
            )
        )
    }

    /// Joint rates for end-effector twists: the joint-rates record.
    #[allow(clippy::too_many_arguments)]
    fn joint_rates<'py>(
        &self,
        py: Python<'py>,
        angles: Bound<'py, PyAny>,
        slides: Bound<'py, PyAny>,
        omega: Bound<'py, PyAny>,
        velocity: Bound<'py, PyAny>,
        degrees: bool,
        workers: i64,
    ) -> PyResult<Out<'py>> {
        by_dtype!(
            angles,
            joint_rates_t(
                self,
                py,
                [&angles, &slides, &omega, &velocity],
                degrees,
                workers
            )
        )
    }

    /// Joint values along trajectories of `length` poses (`continuity::follow_three_c`):
    /// the [`FOLLOW_ROBOT_RECORD`] (NaN joint values where no solution within the limits was
    /// found). Without a start, a trajectory starts from the first
    /// pose's first accepted solution (from the zero joint values when it has none).
    #[pyo3(signature = (poses, length, start, degrees, seed))]
    fn follow<'py>(
        &self,
        py: Python<'py>,
        poses: Bound<'py, PyAny>,
        length: usize,
        start: Option<PyReadonlyArray2<'py, f64>>,
        degrees: bool,
        seed: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<FollowOut<'py>> {
        by_dtype!(
            poses,
            follow_t(self, py, &poses, length, &start, degrees, &seed)
        )
    }

    /// The joint values nearest each pose in the pose metric (`ThreeC::nearest_in_pose`):
    /// the pose-fit record (angles, slides, distance, residual, exact, at the slide bound,
    /// orientation-first distance, length), coded by the orientation-first kind.
    #[pyo3(signature = (poses, length, max_slide, degrees, workers))]
    fn nearest_in_pose<'py>(
        &self,
        py: Python<'py>,
        poses: Bound<'py, PyAny>,
        length: Option<f64>,
        max_slide: Option<f64>,
        degrees: bool,
        workers: i64,
    ) -> PyResult<Out<'py>> {
        by_dtype!(
            poses,
            nearest_t(self, py, &poses, length, max_slide, degrees, workers)
        )
    }
}
