//! Following a motion: from one frame to the next, choose the solution nearest the previous
//! frame's, unwrap its angles (no `2 pi` jumps), and pass through gimbal lock by taking the
//! family member nearest the previous frame.
//!
//! Screws ([`follow_dual`]) are followed the same way for their angles; where the slides are
//! not determined (singular slide systems at a double root, `d1 + s d3` at a gimbal lock) the
//! member of the family with the slides nearest the previous frame's is taken.
//!
//! A trajectory's first frame has no previous frame to follow: [`first_euler`],
//! [`first_davenport`], [`first_dual`] and [`first_three_c`] choose its answer, the same in
//! the CLI's `series` and the Python followers.
//!
//! Distances are the largest per-angle difference. Unwrapping moves each angle by a multiple
//! of `2 pi` onto the value nearest the previous one, so the output is continuous but no longer
//! wrapped to `(-pi, pi]`.
//!
//! ```
//! use dual_euler::continuity::follow_euler;
//! use dual_euler::Convention;
//! let zxz = Convention::parse("ZXZ")?;
//! // The middle angle crosses zero: the primary set would jump (b >= 0 flips a and c by pi).
//! let mut prev = [0.1, -0.2, 1.2]; // the first frame, t = -0.2
//! for k in 0..=40 {
//!     let t = -0.2 + 0.01 * f64::from(k);
//!     let r = zxz.compose([0.3 + t, t, 1.0 - t]);
//!     let next = follow_euler(prev, &zxz.decompose(&r));
//!     assert!(prev.iter().zip(&next).all(|(a, b)| (a - b).abs() < 0.05), "{prev:?} {next:?}");
//!     prev = next;
//! }
//! # Ok::<(), dual_euler::Error>(())
//! ```

pub use crate::angle::{unwrap, unwrap_angle};
use crate::davenport::Davenport;
use crate::euler::{EulerAngles, GimbalLock};
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use crate::outcome::Outcome;
use crate::screw::Screw;
use crate::three_c::{Checked, Inverse, Joints, ThreeC};
use nalgebra::{Isometry3, RealField, Vector3};

fn distance<T: RealField + Copy>(a: &[T; 3], b: &[T; 3]) -> T {
    (0..3).fold(T::zero(), |acc, i| acc.max((a[i] - b[i]).abs()))
}

/// The set of `sets`, unwrapped, nearest `prev`; `None` when `sets` is empty.
pub fn nearest_set<T: RealField + Copy>(prev: [T; 3], sets: &[[T; 3]]) -> Option<[T; 3]> {
    sets.iter().map(|s| unwrap(prev, *s)).min_by(|a, b| {
        distance(a, &prev)
            .partial_cmp(&distance(b, &prev))
            .unwrap_or(core::cmp::Ordering::Equal)
    })
}

/// The member of a gimbal-lock family nearest `prev`: with `first + s third = value`, the
/// least-squares split `third = (prev_3 + s (value - prev_1)) / 2`, unwrapped.
pub fn lock_member<T: RealField + Copy>(prev: [T; 3], lock: &GimbalLock<T>) -> [T; 3] {
    let s: T = lock.combination.sign();
    let half: T = nalgebra::convert(0.5);
    // value - prev_1 taken on the branch nearest s (third - prev_3) = 0, that is near zero.
    let gap = unwrap_angle(T::zero(), lock.value - prev[0] - s * prev[2]);
    let third = prev[2] + s * gap * half;
    let first = prev[0] + gap * half;
    [first, unwrap_angle(prev[1], lock.representative[1]), third]
}

/// The solution of a trajectory's first frame, which has no previous frame to follow: the
/// first slot ([`Outcome::slots`]): the first set (standard Euler angles: the primary one), a
/// double root's or `single` answer's set, a lock's representative (a screw lock's first
/// member), an unreachable frame's nearest solution.
pub fn first<O: Outcome>(first: &O) -> O::Set {
    first.slots()[0]
}

/// [`first`] of standard Euler angles: the primary set, or the lock's representative
/// ([`EulerAngles::primary`]).
pub fn first_euler<T: RealField + Copy>(first: &EulerAngles<T>) -> [T; 3] {
    self::first(first)
}

/// [`first`] of generalized Euler angles.
pub fn first_davenport<T: RealField + Copy>(first: &Davenport<T>) -> [T; 3] {
    self::first(first)
}

/// [`first`] of screws.
pub fn first_dual<T: RealField + Copy>(first: &GeneralizedDual<T>) -> [Screw<T>; 3] {
    self::first(first)
}

/// The joint values of a 3C trajectory's first frame: the first solution accepted within the
/// joint limits; for an unreachable pose its nearest solution, checked against the limits as a
/// solution is ([`ThreeC::check`]). `None` when none is within the limits.
pub fn first_three_c<T: RealField + Copy>(robot: &ThreeC<T>, ik: &Inverse<T>) -> Option<Joints<T>> {
    match &ik.outcome {
        GeneralizedDual::Unreachable { nearest, .. } => match robot.check(&Joints {
            angles: nearest.map(|s| s.angle),
            slides: nearest.map(|s| s.slide),
        }) {
            Checked::Accepted(j) => Some(j),
            Checked::Dropped { .. } => None,
        },
        _ => ik.accepted().next().copied(),
    }
}

/// The standard Euler angles of the next frame nearest `prev` (either set, or the lock member).
pub fn follow_euler<T: RealField + Copy>(prev: [T; 3], next: &EulerAngles<T>) -> [T; 3] {
    match next {
        EulerAngles::Regular { primary, alternate } => {
            nearest_set(prev, &[*primary, *alternate]).unwrap_or(*primary)
        }
        EulerAngles::GimbalLock(lock) => lock_member(prev, lock),
    }
}

/// The generalized Euler angles of the next frame nearest `prev`; for an unreachable frame, its
/// nearest set (unwrapped).
pub fn follow_davenport<T: RealField + Copy>(prev: [T; 3], next: &Davenport<T>) -> [T; 3] {
    match next {
        Davenport::GimbalLock(lock) => lock_member(prev, lock),
        Davenport::Unreachable { nearest, .. } => unwrap(prev, *nearest),
        other => nearest_set(prev, other.sets()).unwrap_or(prev),
    }
}

fn angles_of<T: Copy>(s: &[Screw<T>; 3]) -> [T; 3] {
    s.map(|x| x.angle)
}

fn with_angles<T: RealField + Copy>(s: &[Screw<T>; 3], a: [T; 3]) -> [Screw<T>; 3] {
    core::array::from_fn(|i| Screw::new(a[i], s[i].slide))
}

/// Slides `d + lambda v` (unit `v`) nearest `prev`: `lambda = v . (prev - d)`.
fn slide_along<T: RealField + Copy>(prev: [T; 3], d: [T; 3], v: [T; 3]) -> [T; 3] {
    let (p, d, v) = (Vector3::from(prev), Vector3::from(d), Vector3::from(v));
    let norm = v.norm();
    if norm <= T::zero() || !norm.is_finite() {
        return d.into();
    }
    let v = v / norm;
    (d + v * v.dot(&(p - d))).into()
}

/// The screws of the next frame nearest `prev`. Regular: the set whose angles are nearest,
/// unwrapped. Double root: its set, with the slides moved along `free_slides` to the point
/// nearest the previous slides. Gimbal lock: the lock member nearest in angles (any member of
/// the rotation family when `angle_free`), with `d1 + s d3` split as the previous frame did.
/// Unreachable: the nearest set, unwrapped. Next to a lock (joint axes 1 and 3 within
/// `1e-4` of parallel) a regular or single set's split of `d1 + s d3` is fixed by the pose only
/// to about `eps length / distance^2` (0.26 at `1e-8`): there the slides are moved towards the
/// previous frame's split within that, the other five variables following, and the member is
/// taken when it composes back as well as the solver's own set (within the rounding of
/// composition), as a lock's member is.
///
/// ```
/// use dual_euler::continuity::follow_dual;
/// use dual_euler::generalized_dual::GeneralizedDualSolver;
/// use dual_euler::screw::{Line, Screw};
/// use nalgebra::Vector3;
/// let lines = [
///     Line::new(Vector3::z(), Vector3::zeros())?,
///     Line::new(Vector3::new(1.0, 0.0, 1.0), Vector3::new(0.5, 0.0, 0.0))?,
///     Line::new(Vector3::y(), Vector3::new(0.0, 0.0, 1.0))?,
/// ];
/// let solver = GeneralizedDualSolver::new(lines)?;
/// let joints = |t: f64| [Screw::new(3.0 * t, t), Screw::new(1.0 - t, 0.5), Screw::new(2.9 + t, -t)];
/// let mut prev = joints(0.0);
/// for k in 1..=100 {
///     let now = joints(0.01 * f64::from(k));
///     let t = solver.compose(now);
///     let next = follow_dual(&solver, &t, prev, &solver.decompose(&t));
///     // Angles unwrapped past pi, no jump between the two sets.
///     assert!((0..3).all(|i| (next[i].angle - now[i].angle).abs() < 1e-9), "{k}: {next:?}");
///     prev = next;
/// }
/// # Ok::<(), dual_euler::Error>(())
/// ```
pub fn follow_dual<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    t: &Isometry3<T>,
    prev: [Screw<T>; 3],
    next: &GeneralizedDual<T>,
) -> [Screw<T>; 3] {
    let chosen = select_dual(prev, next);
    let ps = prev.map(|x| x.slide);
    let scale = solver.scale(t);
    let length = scale / solver.rotation_solver().scale();
    let nearer = nearer_member(
        next,
        &chosen,
        &ps,
        scale,
        || solver.member_toward(t, &chosen, &ps, length),
        |s| crate::screw::motion_residual(&solver.compose(*s), t),
        |s| s.map(|x| x.slide),
    );
    match nearer {
        Some(m) => with_angles(&m, unwrap(angles_of(&prev), angles_of(&m))),
        None => chosen,
    }
}

/// Next to a lock, the member `moved` towards the previous frame's slides `prev` (a solver's
/// `member_toward`), when `next` is regular or single, the member composes back as well as
/// `chosen` (within the rounding of composing a set back, `ROUNDING_ULPS eps scale`, or
/// `chosen`'s own residual) and its slides are nearer `prev`. The exactness bound alone would
/// admit moves that shift what the pose determines (`d1 + s d3`, the angles) by up to the bound
/// over the distance to the lock. The one rule of [`follow_dual`] and [`follow_three_c`].
fn nearer_member<T: RealField + Copy, S>(
    next: &GeneralizedDual<T>,
    chosen: &S,
    prev: &[T; 3],
    scale: T,
    moved: impl FnOnce() -> Option<S>,
    residual: impl Fn(&S) -> T,
    slides: impl Fn(&S) -> [T; 3],
) -> Option<S> {
    if !matches!(
        next,
        GeneralizedDual::Regular { .. } | GeneralizedDual::Single { .. }
    ) {
        return None;
    }
    let m = moved()?;
    let ulps: T = nalgebra::convert(crate::generalized_dual::ROUNDING_ULPS);
    let no_worse = residual(&m) <= residual(chosen).max(ulps * T::default_epsilon() * scale);
    (no_worse && distance(&slides(&m), prev) < distance(&slides(chosen), prev)).then_some(m)
}

/// The selection of [`follow_dual`] without the pose: the set, family member and slides nearest
/// `prev` among those `next` reports.
fn select_dual<T: RealField + Copy>(
    prev: [Screw<T>; 3],
    next: &GeneralizedDual<T>,
) -> [Screw<T>; 3] {
    let pa = angles_of(&prev);
    let ps = prev.map(|x| x.slide);
    let nearest = |sets: &[[Screw<T>; 3]]| {
        sets.iter()
            .map(|s| with_angles(s, unwrap(pa, angles_of(s))))
            .min_by(|a, b| {
                distance(&angles_of(a), &pa)
                    .partial_cmp(&distance(&angles_of(b), &pa))
                    .unwrap_or(core::cmp::Ordering::Equal)
            })
    };
    match next {
        GeneralizedDual::Regular { sets } => nearest(sets).unwrap_or(sets[0]),
        GeneralizedDual::Single { set, .. } => with_angles(set, unwrap(pa, angles_of(set))),
        GeneralizedDual::DoubleRoot { set, free_slides } => {
            let s = with_angles(set, unwrap(pa, angles_of(set)));
            let d = slide_along(ps, s.map(|x| x.slide), *free_slides);
            core::array::from_fn(|i| Screw::new(s[i].angle, d[i]))
        }
        GeneralizedDual::GimbalLock(lock) => {
            let base = nearest(&lock.sets).unwrap_or(lock.sets[0]);
            let angles = if lock.angle_free {
                lock_member(pa, &lock.rotation)
            } else {
                angles_of(&base)
            };
            // Every member keeps d2 and d1 + s d3 (and, when angle_free, any split of the
            // angles is exact with the same slides): only the split of d1 + s d3 is chosen.
            let d = slide_along(ps, base.map(|x| x.slide), lock.free_slides);
            core::array::from_fn(|i| Screw::new(angles[i], d[i]))
        }
        GeneralizedDual::Unreachable { nearest: n, .. } => with_angles(n, unwrap(pa, angles_of(n))),
    }
}

/// The dual ZXZ angles of the next frame nearest `prev`, by the rule of [`follow_dual`]'s
/// selection: the regular set whose angles are nearest, unwrapped; at a lock the
/// representative's angles (any split of `b +- d` when the axes coincide, taken as
/// [`lock_member`] takes it) with `sb +- sd` split as the previous frame did.
pub fn follow_dual_zxz<T: RealField + Copy>(
    prev: [Screw<T>; 3],
    next: &crate::screw::DualZxz<T>,
) -> [Screw<T>; 3] {
    use crate::screw::DualZxz;
    let pa = angles_of(&prev);
    match next {
        DualZxz::Regular { sets } => {
            let [a, b] = sets.map(|s| with_angles(&s, unwrap(pa, angles_of(&s))));
            if distance(&angles_of(&b), &pa) < distance(&angles_of(&a), &pa) {
                b
            } else {
                a
            }
        }
        DualZxz::GimbalLock(lock) => {
            let rep = lock.representative;
            let angles = if lock.coaxial {
                lock_member(
                    pa,
                    &GimbalLock {
                        representative: angles_of(&rep),
                        combination: lock.combination,
                        value: lock.angle_value,
                        residual: T::zero(),
                    },
                )
            } else {
                unwrap(pa, angles_of(&rep))
            };
            let free = crate::outcome::Outcome::free_slides(next).unwrap_or([T::zero(); 3]);
            let d = slide_along(prev.map(|x| x.slide), rep.map(|x| x.slide), free);
            core::array::from_fn(|i| Screw::new(angles[i], d[i]))
        }
    }
}

/// The joint values of the next frame of a 3C trajectory nearest `prev`, within the robot's
/// joint limits. The member [`follow_dual`] takes (in joint variables) when it is within every
/// limit as unwrapped and composes back to `ik.pose` ([`ThreeC::is_exact`]); otherwise that
/// member checked as [`ThreeC::inverse`] checks a solution (angles moved into their ranges, a
/// family's member within the limits, judged against `ik.pose`); otherwise the
/// accepted solution of `ik` nearest `prev`. `None` when no solution is within the limits. For
/// an unreachable pose the nearest solution is followed the same way (its kind is
/// `ik.outcome.kind()`).
pub fn follow_three_c<T: RealField + Copy>(
    robot: &ThreeC<T>,
    prev: &Joints<T>,
    ik: &Inverse<T>,
) -> Option<Joints<T>> {
    let p = core::array::from_fn(|i| Screw::new(prev.angles[i], prev.slides[i]));
    let f = select_dual(p, &ik.outcome);
    let mut joints = Joints {
        angles: f.map(|s| s.angle),
        slides: f.map(|s| s.slide),
    };
    // Next to a lock, the member whose split of d1 + s d3 is nearer the previous frame's (the
    // rule of `follow_dual`, judged against the pose).
    if let Some(m) = nearer_member(
        &ik.outcome,
        &joints,
        &prev.slides,
        robot.scale(&ik.pose),
        || robot.member_toward(&ik.pose, &joints, prev),
        |j| crate::screw::motion_residual(&robot.forward(j), &ik.pose),
        |j| j.slides,
    ) {
        joints = Joints {
            angles: unwrap(prev.angles, m.angles),
            slides: m.slides,
        };
    }
    // The member is exact by construction to first order only (a family's member moved to
    // `prev`'s split): it is taken as it is when it composes back to the pose (for an
    // unreachable pose, the nearest solution, as it is).
    let composes = || {
        !ik.outcome.kind().is_exact()
            || robot.is_exact(
                crate::screw::motion_residual(&robot.forward(&joints), &ik.pose),
                &ik.pose,
            )
    };
    if robot.within_limits(&joints) && composes() {
        return Some(joints);
    }
    if let Checked::Accepted(j) = robot.check_solution(&ik.outcome, &f, &ik.pose) {
        return Some(Joints {
            angles: unwrap_in_range(robot, prev.angles, j.angles),
            slides: j.slides,
        });
    }
    ik.accepted()
        .map(|j| Joints {
            angles: unwrap_in_range(robot, prev.angles, j.angles),
            slides: j.slides,
        })
        .min_by(|a, b| {
            distance(&a.angles, &prev.angles)
                .partial_cmp(&distance(&b.angles, &prev.angles))
                .unwrap_or(core::cmp::Ordering::Equal)
        })
}

/// Each angle moved by `2 pi k` nearest `prev` while it stays within its limit.
fn unwrap_in_range<T: RealField + Copy>(robot: &ThreeC<T>, prev: [T; 3], a: [T; 3]) -> [T; 3] {
    let near = unwrap(prev, a);
    core::array::from_fn(|i| match robot.limits()[i].angle {
        Some(r) if !(r[0] <= near[i] && near[i] <= r[1]) => a[i],
        _ => near[i],
    })
}
