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
use dual_euler::three_c::{Checked, Joints, RobotDescription, ThreeC as Robot, Variable};
use dual_euler::{Error, Tolerances};
use nalgebra::Vector3;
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
pub(crate) const FOUND: core::ops::Range<usize> = JOINT_SLIDES.end..JOINT_SLIDES.end + 1;

/// The 3C follow record's layout.
pub const FOLLOW_ROBOT_RECORD: &crate::Layout = &[
    ("angles", JOINT_ANGLES),
    ("slides", JOINT_SLIDES),
    ("found", FOUND),
];

/// Values per frame of a 3C follow record.
pub(crate) const FOLLOW_ROBOT: usize = crate::width(FOLLOW_ROBOT_RECORD);

/// One dropped solution: flat index, solution slot and the library's reason.
type Reason = (usize, usize, String);

#[pyclass(name = "NativeThreeC", module = "dual_euler._native", frozen)]
pub struct NativeThreeC {
    robot: Robot<f64>,
    /// The same robot in `f32`, or why it cannot be built there (its tolerances are looser).
    robot32: Result<Robot<f32>, String>,
    /// The description it was built from, as the library writes it (JSON).
    description: String,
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

/// Copies one part of a description (the second) into another (the first).
type AddPart = fn(&mut RobotDescription, &RobotDescription);

/// The robot of a description in `T` with tolerances `tol`: the library's
/// `RobotDescription::build_with`, the one builder of robot files. Its error is prefixed with
/// the part that failed (`links`, `base`, `tool`, `offsets`, `limits`): the first part whose
/// addition to the description before it makes the library refuse it.
fn build<T: Real>(d: &RobotDescription, tol: &Tolerances<T>) -> PyResult<Robot<T>> {
    d.build_with(tol).map_err(|e| {
        let mut partial = RobotDescription {
            base: None,
            tool: None,
            offsets: None,
            limits: None,
            ..d.clone()
        };
        let mut part = "links";
        let steps: [(&str, AddPart); 4] = [
            ("base", |p, d| p.base = d.base),
            ("tool", |p, d| p.tool = d.tool),
            ("offsets", |p, d| p.offsets = d.offsets),
            ("limits", |p, d| p.limits = d.limits),
        ];
        for (name, add) in steps {
            if partial.build_with(tol).is_err() {
                break;
            }
            add(&mut partial, d);
            part = name;
        }
        value_error(part, e)
    })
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
    /// A robot from its description, the robot file's contents as JSON (`degrees`, `links`,
    /// `base`, `tool`, `offsets`, `limits`), read by the library's `RobotDescription` (unknown
    /// fields refused) and built by it in `f64` and `f32` with the tolerance fields given
    /// (`tol`).
    #[new]
    #[pyo3(signature = (description_json, tol=None))]
    fn new(description_json: &str, tol: Tol) -> PyResult<Self> {
        let d: RobotDescription = serde_json::from_str(description_json)
            .map_err(|e| PyValueError::new_err(format!("robot description: {e}")))?;
        let robot = build::<f64>(&d, &tolerances(&tol)?)?;
        let robot32 = tolerances::<f32>(&tol)
            .and_then(|t| build::<f32>(&d, &t))
            .map_err(|e| e.to_string());
        let description = serde_json::to_string(&d)
            .map_err(|e| PyValueError::new_err(format!("internal: robot description: {e}")))?;
        Ok(Self {
            robot,
            robot32,
            description,
        })
    }

    /// The description as the library reads it, JSON (absent parts `null`).
    fn description_json(&self) -> &str {
        &self.description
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
