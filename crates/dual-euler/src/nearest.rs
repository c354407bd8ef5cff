//! The nearest solution of a rigid motion in a pose metric, for screws about three lines
//! ([`GeneralizedDualSolver::nearest_in_pose`]) and the 3C robot
//! ([`ThreeC::nearest_in_pose`]).
//!
//! # Which "nearest" each entry point returns
//! Every entry point returns the same exact solutions when they exist. They differ only in what
//! they return for a motion that has none:
//!
//! | entry point | the answer when no exact solution exists |
//! |---|---|
//! | [`DavenportSolver::decompose`] | a rotation only: the nearest angles in the sense of IK-Geo's least-squares subproblems ([`crate::davenport`], `Unreachable`) |
//! | [`GeneralizedDualSolver::decompose`], [`ThreeC::inverse`] | [`GeneralizedDual::Unreachable`], **orientation first**: the angles of the rotation's nearest decomposition (or of its double root or lock), then the slides by least squares on the translation. It minimizes no metric of motions: the rotation is fitted first and the translation gets what is left (the `residual` is [`motion_residual`]) |
//! | [`GeneralizedDualSolver::nearest_in_pose`], [`ThreeC::nearest_in_pose`] | [`PoseFit`]: the nearest solution in the pose metric [`PoseMetric`], with slides at most [`PoseMetric::max_slide`] long; never farther in that metric than the orientation-first answer |
//!
//! The orientation-first answer is the cheap one (closed form), and the right one when the
//! orientation matters more than the position; the pose metric is the one to ask for when both
//! do. They can differ by orders of magnitude: for the 3C robot with links
//! `(alpha, a) = (0.1, 1), (0.2, 1), (0.3, 1)` and the identity pose, the orientation-first
//! answer is off by 1.0 in the translation (distance 0.25 at the default length 4), while the
//! pose fit is at distance 6.3e-7 ([`motion_residual`] 4.4e-7).
//!
//! # The metric
//! For motions `A = (R_A, t_A)` and `B = (R_B, t_B)` and a length `L` ([`PoseMetric`]):
//!
//! ```text
//! d(A, B)^2 = |R_A - R_B|_F^2 + |t_A - t_B|^2 / L^2
//! ```
//!
//! the Frobenius norm of the difference of the `3x4` matrices `[R | t / L]`. The rotation term is
//! the chordal distance of `SO(3)`, `|R_A - R_B|_F = 2 sqrt(2) sin(theta / 2)` with `theta` the
//! angle of `R_A^T R_B` (`sqrt(2) theta` to second order, the geodesic distance's chordal
//! counterpart); it is a smooth sum of squares, which a least-squares fit needs. The translation
//! term makes `L` the length that weighs as much as a rotation of `0.72` rad (`|R_A - R_B|_F = 1`).
//! Such a weighted Frobenius norm of the difference of homogeneous matrices is invariant under
//! left shifts (a change of the fixed frame) and under right shifts by rotations, but not by
//! translations: no metric on `SE(3)` is invariant on both sides (Park 1995, "Distance metrics
//! on the rigid-body motions with applications to mechanism design", ASME J. Mech. Design
//! 117(1); Chirikjian 2015, "Partial bi-invariance of SE(3) metrics", ASME J. Comput. Inf. Sci.
//! Eng. 15(1)). So the distance depends on the moving frame's origin: for screws, where the
//! motion takes the origin; for the 3C robot, the tool frame's origin.
//!
//! The default length ([`PoseMetric::of_solver`], [`PoseMetric::of_robot`]) is the problem's
//! own: `1 +` the lengths that [`GeneralizedDualSolver::scale`] and [`ThreeC::scale`] count
//! (the target's translation and the lines' points; for the robot the pose's translation, the
//! link lengths, base and tool translations and the largest slide offset, max-abs sizes).
//!
//! # Why the slides are bounded
//! The motion is affine in the slides: `t = t_0(a) + W(a) d`, where the columns of `W` are the
//! joint axes at the configuration, the same vectors as the columns of the rotation's Jacobian.
//! A rotation that cannot be reached has its nearest reachable rotations on the boundary of the
//! reachable set, where the rotation's Jacobian is singular: the joint axes are coplanar and
//! `W` is singular too (a double root). Just inside, at depth `delta`, `W` is regular with a
//! smallest singular value of about `sqrt(delta)`, and slides of about `|e| / sqrt(delta)`
//! meet any translation `e` exactly, at a rotation cost of order `delta`. Over unbounded slides
//! the distance can therefore be brought as near as wished to the rotation's own distance from
//! the reachable rotations, but in general never reaches it: **the nearest solution does not
//! exist**, and a least-squares fit without a bound creeps along ever longer slides (for the
//! example above, Levenberg-Marquardt on all six variables from the orientation-first answer:
//! distance 1.4e-4 with slides near 270 after 100 iterations, 3.3e-6 near 1800 after 1000,
//! 5.8e-7 near 4300 after 3000). A fit is therefore sought with `|d_i| <= max_slide`,
//! where a minimum exists; [`PoseFit::at_slide_bound`] says when a slide of the fit sits on the
//! bound, that is when longer slides would come nearer. At the example's default bound
//! (`4096 = 1024 L`) the fit is at distance 6.3e-7, at `max_slide = 1000` at 1.1e-5, at `100`
//! at 1.0e-3: the distance falls like `1 / max_slide^2`.
//!
//! # The method
//! 1. The orientation-first answer ([`GeneralizedDualSolver::decompose`],
//!    [`ThreeC::inverse`]). An exact answer is returned as it is (for the robot an exact
//!    solution within the joint limits first), with its distance (zero to rounding).
//! 2. Otherwise a fit from several starts (angles; the slides follow from them): the
//!    orientation-first answer's, the decompositions of the rotation about the joint axes (both
//!    sets of [`DavenportSolver::decompose`], or its double root, lock representative or
//!    nearest set), and the eight points of the grid `{-pi/2, pi/2}^3`. The grid is there for
//!    the bounded problem, whose minimum can lie elsewhere: on 1000 unreachable 3C poses and
//!    1000 unreachable screw motions (perturbed composed ones, `max_slide = 10` for half of
//!    them and the default for the others), the fit without the grid ended more than 0.1%
//!    farther than the best fit found in 86 and 175 cases, with it in none (a 27-point grid,
//!    at three times the cost, found nothing more).
//! 3. From each start, Levenberg-Marquardt on the three angles with the slides projected out
//!    (variable projection: Golub and Pereyra 1973, SIAM J. Numer. Anal. 10(2); Kaufman 1975,
//!    BIT 15). For given angles the best slides solve the bounded linear least-squares problem
//!    `min |W d - (t_target - t_0)|` over `|d_i| <= max_slide` exactly (three variables: every
//!    set of slides held at a bound is tried). The residual is the 12-vector
//!    `[R - R_target, (t - t_target) / L]`; the Jacobian's column for angle `i`, with joint axis
//!    `w_i` through `q_i` at the configuration (the spatial Jacobian of Murray, Li and Sastry
//!    1994, ch. 3), is `[[w_i]x R, w_i x (t - q_i) / L]`, its translation part projected off
//!    the directions of the free slides (Kaufman's approximation). The damping follows Nielsen
//!    (1999, "Damping parameter in Marquardt's method", IMM-REP-1999-05); the steps come from
//!    one SVD of the Jacobian per iteration. A step is taken only when it lowers the distance.
//! 4. The nearest of all, measured by the metric on the motion composed back through the public
//!    [`GeneralizedDualSolver::compose`] / [`ThreeC::forward`], with the orientation-first
//!    answer itself among the candidates: the fit is never farther than it.
//!
//! A fit costs 11 short runs (typically 8 to 32 iterations each), about a millisecond in `f64`
//! on a current x86 core; exact answers cost one `decompose` or `inverse` and a distance.
//!
//! # Non-finite input
//! Every entry point is total. A target with a non-finite entry is answered with the
//! orientation-first answer, `distance` infinite, `exact` false and a NaN `residual` (a
//! non-finite motion is never within a bound); [`PoseMetric::distance`] is infinite whenever it
//! is not finite. Lengths are checked where they are given ([`PoseMetric::new`],
//! [`PoseMetric::with_max_slide`]: [`Error::NonFinite`] or [`Error::BadTolerance`]), and a
//! matrix by [`GeneralizedDualSolver::nearest_in_pose_matrix`] ([`check_rigid`]).
//!
//! # Example: the 3C robot whose identity pose is unreachable
//! ```
//! use dual_euler::nearest::PoseMetric;
//! use dual_euler::screw::motion_residual;
//! use dual_euler::three_c::{Link, ThreeC};
//! use dual_euler::Kind;
//! use nalgebra::Isometry3;
//! let robot = ThreeC::new([Link::new(0.1, 1.0), Link::new(0.2, 1.0), Link::new(0.3, 1.0)])?;
//! let pose = Isometry3::identity();
//! let metric = PoseMetric::of_robot(&robot, &pose);
//! let fit = robot.nearest_in_pose(&pose, &metric);
//! assert_eq!(fit.orientation_first, Kind::Unreachable);
//! assert!(fit.orientation_first_distance > 0.2);
//! assert!(fit.distance < 1e-6 && fit.at_slide_bound);
//! assert!(motion_residual(&robot.forward(&fit.solution), &pose) < 1e-6);
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::angle::wrap;
use crate::davenport::{Davenport, DavenportSolver};
use crate::error::{Error, Result};
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use crate::outcome::Kind;
use crate::rotation::SVD_MAX_ITER;
use crate::screw::{Screw, check_rigid, motion_residual};
use crate::three_c::{Joints, ThreeC};
use nalgebra::{Isometry3, Matrix3, Matrix4, RealField, SMatrix, SVector, UnitQuaternion, Vector3};

/// The default [`PoseMetric::max_slide`] in lengths `L`: long enough that a bound slide costs
/// little (the distance at the bound falls like `1 / max_slide^2`: 6.3e-7 for the module
/// docs' example), short enough that composing such slides back rounds by about
/// `1024 eps L`, within the exactness bound `4096 eps (1 + lengths)`.
pub const SLIDE_RANGE: f64 = 1024.0;

/// The grid of starts: every angle at `-pi/2` or `+pi/2`, eight starts a quarter turn from
/// every axis of the other starts. Measured (module docs): without the grid 86 of 1000
/// unreachable 3C poses and 175 of 1000 screw motions end more than 0.1% farther than the best
/// fit found; with these eight starts none, as with 27 starts `{-2 pi/3, 0, 2 pi/3}^3` at three
/// times the cost.
const GRID: f64 = core::f64::consts::FRAC_PI_2;

/// Levenberg-Marquardt iterations per start: from the orientation-first answers of 300
/// unreachable 3C poses, 238 runs took fewer than 16 iterations and one more than 64.
const STEPS: usize = 100;

/// Damping increases tried per iteration before a start is given up: the damping grows by
/// `2, 4, 8, ...` (Nielsen), so 16 tries multiply it by `2^136`, far past any useful step.
const DAMPING_TRIES: usize = 16;

/// Nielsen's `tau`: the first damping is `tau` times the largest squared singular value of the
/// Jacobian, his "moderate" choice for a start not known to be near the minimum.
const INITIAL_DAMPING: f64 = 1e-3;

/// A start has converged when its angle step is at most this many ulps (of angles about 1).
const STEP_ULPS: f64 = 4.0;

/// The pose metric of the module docs, `d^2 = |R_A - R_B|_F^2 + |t_A - t_B|^2 / L^2`, and the
/// slide bound of the search ([`PoseMetric::max_slide`]). Both are finite and positive (the
/// constructors check them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseMetric<T> {
    length: T,
    max_slide: T,
}

/// `x` when finite and positive.
fn positive<T: RealField + Copy>(x: T, what: &'static str) -> Result<T> {
    if !x.is_finite() {
        return Err(Error::NonFinite { what, index: 0 });
    }
    if x <= T::zero() {
        return Err(Error::BadTolerance {
            what,
            value: crate::to_f64(x),
        });
    }
    Ok(x)
}

impl<T: RealField + Copy> PoseMetric<T> {
    /// The metric with length `L = length`, and slides up to [`SLIDE_RANGE`]` * length`. Fails
    /// with [`Error::NonFinite`] or, for `length <= 0`, [`Error::BadTolerance`].
    pub fn new(length: T) -> Result<Self> {
        let length = positive(length, "pose metric length")?;
        Ok(Self {
            length,
            max_slide: length * nalgebra::convert(SLIDE_RANGE),
        })
    }

    /// The same metric with slides up to `max_slide` (each `|d_i|`, for the robot in the user's
    /// joint values). Fails with [`Error::NonFinite`] (no bound is infinite: see the module
    /// docs) or, for `max_slide <= 0`, [`Error::BadTolerance`].
    pub fn with_max_slide(self, max_slide: T) -> Result<Self> {
        Ok(Self {
            max_slide: positive(max_slide, "pose metric max_slide")?,
            ..self
        })
    }

    /// [`PoseMetric::new`], or the unit length when `length` is not a valid one (lengths that
    /// overflow; a NaN coordinate is skipped by `amax`, as in the solvers' scales).
    fn or_unit(length: T) -> Self {
        Self::new(length).unwrap_or(Self {
            length: T::one(),
            max_slide: nalgebra::convert(SLIDE_RANGE),
        })
    }

    /// The default metric of screws about `solver`'s lines with target `t`: `L = 1 +` the
    /// lengths that [`GeneralizedDualSolver::scale`] counts (the largest coordinate of `t`'s
    /// translation plus that of each line's point).
    pub fn of_solver(solver: &GeneralizedDualSolver<T>, t: &Isometry3<T>) -> Self {
        let lengths = solver
            .lines()
            .iter()
            .fold(t.translation.vector.amax(), |acc, l| acc + l.point().amax());
        Self::or_unit(T::one() + lengths)
    }

    /// The default metric of `robot` with target `pose`: `L = 1 +` the lengths that
    /// [`ThreeC::scale`] counts (the largest coordinates of the pose's, the base's and the
    /// tool's translations, the largest slide offset and the link lengths `|a_i|`).
    pub fn of_robot(robot: &ThreeC<T>, pose: &Isometry3<T>) -> Self {
        let offsets = robot.offsets().slides;
        let lengths = robot.links().iter().fold(
            pose.translation.vector.amax()
                + robot.base().translation.vector.amax()
                + robot.tool().translation.vector.amax()
                + offsets.iter().fold(T::zero(), |m, d| m.max(d.abs())),
            |acc, l| acc + l.a.abs(),
        );
        Self::or_unit(T::one() + lengths)
    }

    /// The length `L`.
    pub fn length(&self) -> T {
        self.length
    }

    /// The largest slide `|d_i|` the fit considers.
    pub fn max_slide(&self) -> T {
        self.max_slide
    }

    /// `d(a, b)`; infinite when it is not finite (NaN entries, overflow).
    pub fn distance(&self, a: &Isometry3<T>, b: &Isometry3<T>) -> T {
        let ra = a.rotation.to_rotation_matrix().into_inner();
        let rb = b.rotation.to_rotation_matrix().into_inner();
        let d = ((ra - rb).norm_squared()
            + ((a.translation.vector - b.translation.vector) / self.length).norm_squared())
        .sqrt();
        if d.is_finite() { d } else { infinity() }
    }
}

/// `|x| <= b`, false when `x` is NaN.
fn within<T: RealField + Copy>(x: T, b: T) -> bool {
    x.abs() <= b
}

/// `x > y`, false when either is NaN.
fn greater<T: RealField + Copy>(x: T, y: T) -> bool {
    x.partial_cmp(&y) == Some(core::cmp::Ordering::Greater)
}

fn infinity<T: RealField + Copy>() -> T {
    T::one() / T::zero()
}

/// The nearest solution in a [`PoseMetric`] ([`GeneralizedDualSolver::nearest_in_pose`]: `S`
/// is the three screws; [`ThreeC::nearest_in_pose`]: the [`Joints`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoseFit<T, S = [Screw<T>; 3]> {
    /// The solution: an exact one when the orientation-first answer has one, else the nearest
    /// found (angles in `[-pi, pi]`, slides within the metric's bound unless it is the
    /// orientation-first answer itself; joint limits are not applied, see
    /// [`ThreeC::check`]).
    pub solution: S,
    /// The metric distance of the motion `solution` composes to from the target: never larger
    /// than `orientation_first_distance`.
    pub distance: T,
    /// [`motion_residual`] of that motion against the target.
    pub residual: T,
    /// Whether `residual` is exact ([`GeneralizedDualSolver::is_exact`],
    /// [`ThreeC::is_exact`]): true for the exact answers of the orientation-first solver, and
    /// for a fit that found an exact solution where that solver found none.
    pub exact: bool,
    /// Whether a slide of `solution` sits at the bound `max_slide` (to `sqrt(eps)` relative):
    /// then the distance would fall further with longer slides, and no nearest solution may
    /// exist (module docs).
    pub at_slide_bound: bool,
    /// The kind of the orientation-first answer ([`GeneralizedDualSolver::decompose`],
    /// [`ThreeC::inverse`]); the fit runs only when it is [`Kind::Unreachable`].
    pub orientation_first: Kind,
    /// The metric distance of the orientation-first answer (its nearest solution when
    /// unreachable, else the exact solution returned).
    pub orientation_first_distance: T,
}

/// A chain of three screws whose pose and joint axes can be evaluated: the two problems of the
/// module in one fitting routine.
trait Chain<T: RealField + Copy> {
    /// The pose at angles `a` and slides `d`, and the joint axes there, in the target's frame.
    fn at(&self, a: &[T; 3], d: &[T; 3]) -> At<T>;
}

/// The pose `(r, t)` of a chain at one configuration, and its joint axes: directions `w` through
/// points `q`.
struct At<T: RealField + Copy> {
    r: Matrix3<T>,
    t: Vector3<T>,
    w: [Vector3<T>; 3],
    q: [Vector3<T>; 3],
}

impl<T: RealField + Copy> Chain<T> for GeneralizedDualSolver<T> {
    /// `S_L1 S_L2 S_L3` ([`GeneralizedDualSolver::compose`]); joint axis `i` is line `i`
    /// carried by the screws before it.
    fn at(&self, a: &[T; 3], d: &[T; 3]) -> At<T> {
        let screws = core::array::from_fn(|i| Screw::new(a[i], d[i]));
        let lines = crate::least_squares::joint_lines(&self.lines(), &screws);
        At {
            r: lines.end.rotation.to_rotation_matrix().into_inner(),
            t: lines.end.translation.vector,
            w: lines.w,
            q: lines.q,
        }
    }
}

impl<T: RealField + Copy> Chain<T> for ThreeC<T> {
    /// [`ThreeC::frames`] at the joint values (offsets applied there): the tool frame, and
    /// joint axis `i` as the `z` axis of frame `J_i`.
    fn at(&self, a: &[T; 3], d: &[T; 3]) -> At<T> {
        let f = self.frames(&Joints {
            angles: *a,
            slides: *d,
        });
        At {
            r: f.tool.rotation.to_rotation_matrix().into_inner(),
            t: f.tool.translation.vector,
            w: f.joints.map(|j| j.rotation * Vector3::z()),
            q: f.joints.map(|j| j.translation.vector),
        }
    }
}

/// The target and the metric, as the fit uses them.
struct Target<T: RealField + Copy> {
    r: Matrix3<T>,
    t: Vector3<T>,
    inv_length: T,
    max_slide: T,
}

/// One point of a fit: the angles, the slides that are best for them, the pose there, which
/// slides are free (not held at the bound), the residual vector and its squared norm (the
/// squared distance).
struct State<T: RealField + Copy> {
    a: [T; 3],
    d: [T; 3],
    at: At<T>,
    free: [bool; 3],
    res: SVector<T, 12>,
    f: T,
}

/// `min |W d - e|` over `|d_i| <= b`, `W = [w_0, w_1, w_2]` (unit columns), and which slides
/// are free. The unconstrained solution when it is within the bound (LU); otherwise every
/// choice of slides held at `-b` or `+b` with the others solved freely is tried, and the best
/// feasible one kept: the minimum of this convex problem is one of them.
fn bounded_slides<T: RealField + Copy>(
    w: &[Vector3<T>; 3],
    e: &Vector3<T>,
    b: T,
) -> ([T; 3], [bool; 3]) {
    if let Some(d) = Matrix3::from_columns(w).lu().solve(e)
        && d.iter().all(|x| within(*x, b))
    {
        return ([d.x, d.y, d.z], [true; 3]);
    }
    let mut best: Option<(T, [T; 3], [bool; 3])> = None;
    // Pattern `code` in base 3: digit i is 0 (free), 1 (held at -b) or 2 (held at +b). Code 0,
    // all free, is the unconstrained solve above.
    for code in 1..27usize {
        let digits = [code % 3, (code / 3) % 3, code / 9];
        let mut d = [T::zero(); 3];
        let mut free = [false; 3];
        let mut rest = *e;
        for i in 0..3 {
            match digits[i] {
                0 => free[i] = true,
                1 => d[i] = -b,
                _ => d[i] = b,
            }
            if !free[i] {
                rest -= w[i] * d[i];
            }
        }
        let mut idx = (0..3).filter(|i| free[*i]);
        match (idx.next(), idx.next()) {
            (None, _) => {}
            (Some(j), None) => d[j] = w[j].dot(&rest) / w[j].norm_squared(),
            (Some(j), Some(k)) => {
                // The 2x2 normal equations. Consecutive joint axes are never parallel; axes 1
                // and 3 are at a lock, where a pattern holding one of them at the bound reaches
                // the same minimum.
                let det = w[j].cross(&w[k]).norm_squared();
                if !greater(det, T::default_epsilon()) {
                    continue;
                }
                let (gjj, gjk, gkk) = (w[j].norm_squared(), w[j].dot(&w[k]), w[k].norm_squared());
                let (rj, rk) = (w[j].dot(&rest), w[k].dot(&rest));
                d[j] = (gkk * rj - gjk * rk) / det;
                d[k] = (gjj * rk - gjk * rj) / det;
            }
        }
        if (0..3).any(|i| free[i] && !within(d[i], b)) {
            continue;
        }
        let r = (w[0] * d[0] + w[1] * d[1] + w[2] * d[2] - e).norm_squared();
        if best.is_none_or(|(o, _, _)| r < o) {
            best = Some((r, d, free));
        }
    }
    best.map_or(([T::zero(); 3], [false; 3]), |(_, d, free)| (d, free))
}

/// The state at angles `a`: the chain at zero slides, then the best slides, which move the
/// pose and the later joint axes along the earlier ones (`t = t_0 + W d`).
fn state<T: RealField + Copy>(chain: &impl Chain<T>, tg: &Target<T>, a: [T; 3]) -> State<T> {
    let a = a.map(wrap);
    let mut at = chain.at(&a, &[T::zero(); 3]);
    let (d, free) = bounded_slides(&at.w, &(tg.t - at.t), tg.max_slide);
    at.t += at.w[0] * d[0] + at.w[1] * d[1] + at.w[2] * d[2];
    at.q[1] += at.w[0] * d[0];
    at.q[2] += at.w[0] * d[0] + at.w[1] * d[1];
    let dr = at.r - tg.r;
    let dt = (at.t - tg.t) * tg.inv_length;
    let res = SVector::<T, 12>::from_fn(|i, _| if i < 9 { dr[i] } else { dt[i - 9] });
    State {
        a,
        d,
        at,
        free,
        f: res.norm_squared(),
        res,
    }
}

/// The Jacobian of the residual with respect to the angles, the slides following (Kaufman's
/// approximation): the translation parts projected off the span of the free slides' axes.
fn jacobian<T: RealField + Copy>(s: &State<T>, inv_length: T) -> SMatrix<T, 12, 3> {
    // An orthonormal basis of the free slides' axes (Gram-Schmidt; an axis within sqrt(eps)
    // of the span of the others adds nothing a slide of bounded length could follow).
    let mut basis = [Vector3::zeros(); 3];
    let mut n = 0;
    for j in 0..3 {
        if !s.free[j] {
            continue;
        }
        let mut u = s.at.w[j];
        for b in &basis[..n] {
            u -= b * b.dot(&u);
        }
        let norm = u.norm();
        if norm > T::default_epsilon().sqrt() {
            basis[n] = u / norm;
            n += 1;
        }
    }
    let mut jac = SMatrix::<T, 12, 3>::zeros();
    for i in 0..3 {
        let w = s.at.w[i];
        let dr = w.cross_matrix() * s.at.r;
        let mut v = w.cross(&(s.at.t - s.at.q[i])) * inv_length;
        for b in &basis[..n] {
            v -= b * b.dot(&v);
        }
        for k in 0..9 {
            jac[(k, i)] = dr[k];
        }
        for k in 0..3 {
            jac[(9 + k, i)] = v[k];
        }
    }
    jac
}

/// Levenberg-Marquardt on the angles from `a0` (module docs, step 3); at most [`STEPS`]
/// iterations, each step taken only when it lowers the distance.
fn fit<T: RealField + Copy>(chain: &impl Chain<T>, tg: &Target<T>, a0: [T; 3]) -> State<T> {
    let mut s = state(chain, tg, a0);
    let two: T = nalgebra::convert(2.0);
    let mut damping = -T::one();
    let mut nu = two;
    let tiny = T::default_epsilon() * nalgebra::convert(STEP_ULPS);
    'steps: for _ in 0..STEPS {
        if s.f == T::zero() {
            break;
        }
        let jac = jacobian(&s, tg.inv_length);
        let Some(svd) = crate::rotation::svd_input(&jac)
            .and_then(|j| j.try_svd(true, true, crate::rotation::svd_eps(), SVD_MAX_ITER))
        else {
            break;
        };
        let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
            break;
        };
        let sv = svd.singular_values;
        if damping < T::zero() {
            damping = sv[0] * sv[0] * nalgebra::convert(INITIAL_DAMPING);
        }
        let ur = u.tr_mul(&s.res);
        for _ in 0..DAMPING_TRIES {
            // (J^T J + damping I) step = -J^T res, by the SVD.
            let mut step = SVector::<T, 3>::zeros();
            for i in 0..3 {
                step -= v_t.row(i).transpose() * (sv[i] / (sv[i] * sv[i] + damping) * ur[i]);
            }
            if !greater(step.amax(), tiny) {
                break 'steps;
            }
            let next = state(chain, tg, core::array::from_fn(|i| s.a[i] + step[i]));
            if next.f < s.f {
                // Nielsen's update from the gain ratio of actual to predicted decrease.
                let predicted = s.f - (s.res + jac * step).norm_squared();
                let k = two * (s.f - next.f) / predicted - T::one();
                let factor = T::one() - k * k * k;
                if predicted > T::zero() && factor.is_finite() {
                    damping *= factor.max(nalgebra::convert(1.0 / 3.0));
                }
                nu = two;
                s = next;
                continue 'steps;
            }
            damping *= nu;
            nu *= two;
        }
        break;
    }
    s
}

/// Whether every entry of the motion is finite.
fn finite<T: RealField + Copy>(t: &Isometry3<T>) -> bool {
    let q = t.rotation.coords;
    t.translation
        .vector
        .iter()
        .chain(q.iter())
        .all(|x| x.is_finite())
}

/// The starts of the rotation's own decomposition: both sets, or the double root, lock
/// representative or nearest set.
fn rotation_starts<T: RealField + Copy>(d: &Davenport<T>) -> [Option<[T; 3]>; 2] {
    match d {
        Davenport::Regular { sets } => [Some(sets[0]), Some(sets[1])],
        Davenport::DoubleRoot { set } => [Some(*set), None],
        Davenport::GimbalLock(lock) => [Some(lock.representative), None],
        Davenport::Unreachable { nearest, .. } => [Some(*nearest), None],
    }
}

/// Steps 2-4 of the module docs: the best of `first` (a solution and its distance) and the fits
/// from `starts` and the grid, each made a solution by `make` and measured by `measure`.
fn search<T: RealField + Copy, S: Copy>(
    chain: &impl Chain<T>,
    target: &Isometry3<T>,
    metric: &PoseMetric<T>,
    first: (S, T),
    starts: &[Option<[T; 3]>],
    make: impl Fn(&State<T>) -> S,
    measure: impl Fn(&S) -> T,
) -> (S, T) {
    let tg = Target {
        r: target.rotation.to_rotation_matrix().into_inner(),
        t: target.translation.vector,
        inv_length: T::one() / metric.length,
        max_slide: metric.max_slide,
    };
    let g: T = nalgebra::convert(GRID);
    let sign = |bit: bool| if bit { -g } else { g };
    let grid = (0..8).map(|k| [sign(k & 1 != 0), sign(k & 2 != 0), sign(k & 4 != 0)]);
    let mut best = first;
    for a0 in starts.iter().flatten().copied().chain(grid) {
        let solution = make(&fit(chain, &tg, a0));
        let distance = measure(&solution);
        if distance < best.1 {
            best = (solution, distance);
        }
    }
    best
}

/// Whether a slide sits at the bound, to `sqrt(eps)` relative: a fit converging onto the bound
/// from inside (all slides free) ends within about `1e-10` of it in `f64`.
fn at_bound<T: RealField + Copy>(slides: &[T; 3], metric: &PoseMetric<T>) -> bool {
    let near = metric.max_slide * (T::one() - T::default_epsilon().sqrt());
    slides.iter().any(|d| d.abs() >= near)
}

impl<T: RealField + Copy> GeneralizedDualSolver<T> {
    /// The screws whose motion is nearest `t` in the pose metric `metric` (see
    /// [`crate::nearest`]): the exact solution of [`GeneralizedDualSolver::decompose`] when
    /// there is one (the nearer of two), else the nearest fit found with slides within
    /// `metric.max_slide()`, never farther than the orientation-first answer.
    pub fn nearest_in_pose(&self, t: &Isometry3<T>, metric: &PoseMetric<T>) -> PoseFit<T> {
        let first = self.decompose(t);
        let measure = |s: &[Screw<T>; 3]| metric.distance(&self.compose(*s), t);
        let candidates = match &first {
            GeneralizedDual::Unreachable { nearest, .. } => core::slice::from_ref(nearest),
            exact => exact.sets(),
        };
        let start = candidates.iter().fold(
            ([Screw::new(T::zero(), T::zero()); 3], infinity()),
            |best, s| {
                let d = measure(s);
                if d < best.1 || best.1 == infinity() {
                    (*s, d)
                } else {
                    best
                }
            },
        );
        let (solution, distance) = if first.kind().is_exact() || !finite(t) {
            start
        } else {
            let r = t.rotation.to_rotation_matrix();
            let [s1, s2] = rotation_starts(&self.rotation_solver().decompose(&r));
            search(
                self,
                t,
                metric,
                start,
                &[Some(start.0.map(|s| s.angle)), s1, s2],
                |s| core::array::from_fn(|i| Screw::new(s.a[i], s.d[i])),
                measure,
            )
        };
        let residual = motion_residual(&self.compose(solution), t);
        PoseFit {
            solution,
            distance,
            residual,
            exact: self.is_exact(residual, t),
            at_slide_bound: at_bound(&solution.map(|s| s.slide), metric),
            orientation_first: first.kind(),
            orientation_first_distance: start.1,
        }
    }

    /// [`GeneralizedDualSolver::nearest_in_pose`] of a 4x4 homogeneous matrix, after checking
    /// it ([`check_rigid`] with the solver's tolerances).
    pub fn nearest_in_pose_matrix(
        &self,
        m: &Matrix4<T>,
        metric: &PoseMetric<T>,
    ) -> Result<PoseFit<T>> {
        Ok(self.nearest_in_pose(&check_rigid(m, self.tolerances())?, metric))
    }
}

impl<T: RealField + Copy> ThreeC<T> {
    /// The joint values whose pose ([`ThreeC::forward`]) is nearest `pose` in the pose metric
    /// `metric` (see [`crate::nearest`]): an exact solution of [`ThreeC::inverse`] when there
    /// is one (one within the joint limits first), else the nearest fit found with slides
    /// within `metric.max_slide()`, never farther than the orientation-first answer. The fit
    /// does not apply the joint limits ([`ThreeC::check`] does).
    pub fn nearest_in_pose(
        &self,
        pose: &Isometry3<T>,
        metric: &PoseMetric<T>,
    ) -> PoseFit<T, Joints<T>> {
        let ik = self.inverse(pose);
        let measure = |j: &Joints<T>| metric.distance(&self.forward(j), pose);
        let joints = |s: &[Screw<T>; 3]| Joints {
            angles: s.map(|x| x.angle),
            slides: s.map(|x| x.slide),
        };
        let chosen = match &ik.outcome {
            GeneralizedDual::Unreachable { nearest, .. } => joints(nearest),
            exact => ik
                .accepted()
                .next()
                .copied()
                .or_else(|| exact.sets().first().map(joints))
                .unwrap_or_else(Joints::zero),
        };
        let start = (chosen, measure(&chosen));
        let (solution, distance) = if ik.outcome.kind().is_exact() || !finite(pose) {
            start
        } else {
            let [s1, s2] = self.rotation_decomposition(pose).map_or([None; 2], |d| {
                let o = self.offsets().angles;
                rotation_starts(&d).map(|s| s.map(|a| core::array::from_fn(|i| a[i] - o[i])))
            });
            search(
                self,
                pose,
                metric,
                start,
                &[Some(chosen.angles), s1, s2],
                |s| Joints {
                    angles: s.a,
                    slides: s.d,
                },
                measure,
            )
        };
        let residual = motion_residual(&self.forward(&solution), pose);
        PoseFit {
            solution,
            distance,
            residual,
            exact: self.is_exact(residual, pose),
            at_slide_bound: at_bound(&solution.slides, metric),
            orientation_first: ik.outcome.kind(),
            orientation_first_distance: start.1,
        }
    }

    /// The decomposition of the pose's rotation about the joint axes at the zero
    /// configuration, in DH angles: `base^-1 pose tool^-1 X_3^-1 (X_1 X_2)^-1` has the rotation
    /// `R_b^T R R_tool^T R_x(-(alpha_1 + alpha_2 + alpha_3))` (the links' rotations are all
    /// about x). `None` only if the axes were refused, which [`ThreeC::new`] already excludes.
    fn rotation_decomposition(&self, pose: &Isometry3<T>) -> Option<Davenport<T>> {
        let axes = self.joint_lines().map(|l| l.direction().into_inner());
        let solver = DavenportSolver::new(axes).ok()?;
        let alpha = self.links().iter().fold(T::zero(), |acc, l| acc + l.alpha);
        let r = self.base().rotation.inverse()
            * pose.rotation
            * self.tool().rotation.inverse()
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -alpha);
        Some(solver.decompose(&r.to_rotation_matrix()))
    }
}
