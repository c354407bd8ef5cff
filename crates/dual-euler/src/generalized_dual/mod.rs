//! Generalized dual Euler angles: a rigid motion as three screws about three arbitrary lines
//! (paper, Sections 2 and 3).
//!
//! # The equation
//! Given lines `L1, L2, L3` (unit directions `n_i` through points `p_i`) and a rigid motion
//! `T = (R, t)`, find screws `(a_i, d_i)` with
//!
//! ```text
//! T = S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3),   S_L(a, d): x -> R_n(a) (x - p) + p + d n.
//! ```
//!
//! The rotation part is the generalized Euler problem `R = R_n1(a1) R_n2(a2) R_n3(a3)`, solved
//! by [`DavenportSolver`]. A motion about lines fixed in space in the other order is this
//! problem with the lines reversed.
//!
//! # The method (paper, Section 3: the principle of transference without dual numbers)
//! Rigid motions `C_i` take the z axis to `L_i` (rotation part: the orthonormal basis completing
//! `n_i`, translation `p_i`). With `A_1 = C_3^-1 T^-1 C_1`, `A_2 = C_1^-1 C_2`,
//! `A_3 = C_2^-1 C_3` and their dual ZXZ angles
//! `A_i = Z(beta_i, s_beta_i) X(gamma_i, s_gamma_i) Z(delta_i, s_delta_i)`
//! ([`crate::screw::dual_zxz`]), the equation becomes the dual spherical triangle
//! `X(g1) Z(t1) X(g2) Z(t2) X(g3) Z(t3) = I` with
//! `t1 = delta_1 + a1 + beta_2`, `t2 = delta_2 + a2 + beta_3`, `t3 = delta_3 + a3 + beta_1`,
//! all dual. The real parts are Section 2 ([`DavenportSolver`]). The dual parts obey the linear
//! system (6), `A d_gamma + B d_theta = 0`, whose entries are the partial derivatives of the laws
//! of cosines (3)-(5) (corrected as in the project's PAPER-NOTES):
//!
//! ```text
//!       [ -s1 c2 - c1 s2 cos t1   -c1 s2 - s1 c2 cos t1    s3                    ]
//!   A = [  s1                     -c3 s2 - s3 c2 cos t2   -s3 c2 - c3 s2 cos t2  ]
//!       [ -c3 s1 - s3 c1 cos t3    s2                     -s3 c1 - c3 s1 cos t3  ]
//!   B = diag(s1 s2 sin t1, s3 s2 sin t2, s3 s1 sin t3)     (s_i = sin g_i, c_i = cos g_i)
//! ```
//!
//! so `d_theta_i = -(A d_gamma)_i / B_ii` and `d1 = d_theta_1 - s_delta_1 - s_beta_2`,
//! `d2 = d_theta_2 - s_delta_2 - s_beta_3`, `d3 = d_theta_3 - s_delta_3 - s_beta_1`.
//!
//! # When `B` is (nearly) singular
//! By the law of sines the three diagonal entries of `B` are equal, `b = s1 s2 sin t1`, and `b`
//! vanishes exactly at a gimbal lock (`s1 = 0`) or a double root (`sin t1 = 0`); `s2` and `s3`
//! are non-zero because consecutive lines are not parallel. The solver never divides by a small
//! `b`: when `|b| < 1/8` the slides come instead from the equivalent 3x3 system of the product of
//! exponentials in the space frame,
//!
//! ```text
//! [n1, R1 n2, R1 R2 n3] d = t - c(a),    c(a) = translation of S_L1(a1, 0) S_L2(a2, 0) S_L3(a3, 0),
//! ```
//!
//! whose columns are the joint axes in the current configuration. It is singular exactly when
//! those axes are coplanar. Then:
//! - [`GeneralizedDual::DoubleRoot`]: on the orientation's reachability boundary the axes are
//!   coplanar; the slides are determined up to `free_slides` (a unit vector `v` of slide space,
//!   `d + lambda v` compose to the same motion), provided `t - c` lies in the plane. If it does
//!   not, no exact solution exists and the result is [`GeneralizedDual::Unreachable`].
//! - [`GeneralizedDual::GimbalLock`]: `R n3 = s n1` (`s = +-1`), so joint axes 1 and 3 are
//!   parallel and only `d1 + s d3` is determined. The angles are no longer a free family as in
//!   the rotation case: the translation fixes where along it the motion sits, through the scalar
//!   equation `(R_n1(a1) m) . k = m . w` with `m = n1 x n2`, `k = t - p1 + R p3` and
//!   `w = R_n2(a2) (p3 - p2) + p2 - p1`, that is `P cos a1 + Q sin a1 = C`: zero, one or two
//!   solutions, or every `a1` when `P = Q = C = 0` (joint lines 1 and 3 coincide).
//!
//! # The decision tree
//! Written out once here; each branch is implemented in one file (`regular`, `degenerate`,
//! `refine`), and every set is judged by one judge (the solver's own: [`motion_residual`]
//! against the target within [`GeneralizedDualSolver::is_exact`]; for the 3C robot, the forward
//! kinematics against the pose).
//!
//! 1. The orientation, by [`DavenportSolver::decompose`] (with its regular sets next to a lock
//!    polished, `decompose_precise`):
//!    - **regular** (two angle sets): for each set, the slides by (6) when `|b| >= 1/8`
//!      (`B_SWITCH`), else by the slide system:
//!      - clearly regular: LU (polished when `|sin g1| < 1/8`, next to a lock, where the angles
//!        are known only to `eps / sin g1`);
//!      - singular, with the two sets closer than `SET_GAP`: the **double root** branch below;
//!      - singular otherwise (lines nearly parallel, or next to a lock): two minimum-norm starts
//!        (cut at `eps` and at [`Tolerances::rank`]), each polished, the better kept.
//!
//!      A closed-form set that is not exact, or any set of an ill-conditioned axis triple, is
//!      polished. Two polished sets that ran to one root (closer than `SET_GAP` while their
//!      orientation sets are not) are kept apart: the one that moved gets its own orientation
//!      back with the slide system's full solve. Then each set is judged on its own: two exact sets are
//!      [`GeneralizedDual::Regular`], one is [`GeneralizedDual::Single`] (with the other root and
//!      its residual), none is [`GeneralizedDual::Unreachable`] with the better set.
//!    - **double root**: minimum-norm slides, a polish of all six variables
//!      (`POLISH_STEPS_FOLD` steps), minimum-norm slides again: exact is
//!      [`GeneralizedDual::DoubleRoot`] with the free slide direction. Otherwise the pose may
//!      sit just off the fold, with two roots on either side of the double root: starts
//!      `FOLD_STARTS` along the joint axes' null direction, polished, give
//!      [`GeneralizedDual::Regular`] or [`GeneralizedDual::Single`]; none exact is unreachable.
//!    - **gimbal lock**: the roots of `P cos a1 + Q sin a1 = C`. Two roots, or one tangent root
//!      (within `sqrt(eps)` of tangency), are [`GeneralizedDual::GimbalLock`], each member
//!      judged on its own (an inexact member is replaced by the exact one, none exact is
//!      unreachable). `P = Q = C = 0` within rounding (joint lines 1 and 3 coincide) is a lock
//!      with `angle_free`. No root is unreachable with the nearest member.
//!    - **unreachable**: the nearest angles ([`Davenport::Unreachable`]) with least-squares
//!      slides.
//! 2. Nothing else downgrades an answer: an exact set is never reported unreachable.
//!
//! **What feeds what** (`tests/singular_families.rs` holds each at and `1e-12..1e-1` from it):
//! - The orientation's double root feeds the slides. With nearly parallel joint axes (a 3C robot
//!   with two tiny twists) the orientation reads a double root while the roots the translation
//!   fixes lie up to `DavenportSolver::fold_uncertainty` away (`0.02` for twists of `1e-6`):
//!   the fold's starts reach `FOLD_REACH` times that for ill-conditioned axes.
//! - A loosened `gimbal_lock` feeds the judge: the lock's members compose back only to about the
//!   distance to the lock, and are accepted within [`Tolerances::is_lock_exact`], reporting
//!   [`DualGimbalLock::residual`].
//! - The lock feeds the follower: next to it (`|z1 x z3| < NEAR_LOCK_SINE`) the split of
//!   `d1 + s d3` is fixed only to about `eps length / sigma^2`, and
//!   [`crate::continuity::follow_dual`] takes the member nearest the previous frame within it.
//!
//! # Example: screws about three lines, composed and decomposed
//! ```
//! use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
//! use dual_euler::screw::{Line, Screw, motion_residual};
//! use nalgebra::Vector3;
//! let lines = [
//!     Line::new(Vector3::new(0.0, 0.3, 1.0), Vector3::new(1.0, 0.0, 0.0))?,
//!     Line::new(Vector3::new(1.0, 0.0, 0.2), Vector3::new(0.0, 2.0, 0.0))?,
//!     Line::new(Vector3::new(0.1, 1.0, 0.0), Vector3::new(0.0, 0.0, -1.0))?,
//! ];
//! let solver = GeneralizedDualSolver::new(lines)?;
//! let known = [Screw::new(0.4f64, 1.5), Screw::new(-1.1, 0.3), Screw::new(2.0, -0.7)];
//! let t = solver.compose(known);
//! let GeneralizedDual::Regular { sets } = solver.decompose(&t) else { panic!("regular") };
//! for set in sets {
//!     assert!(motion_residual(&solver.compose(set), &t) < 1e-12);
//! }
//! assert!(sets.iter().any(|s| (0..3).all(|i| (s[i].angle - known[i].angle).abs() < 1e-10
//!     && (s[i].slide - known[i].slide).abs() < 1e-10)));
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::davenport::{Davenport, DavenportSolver};
use crate::error::Result;
use crate::euler::{Frame, GimbalLock, wrap};
use crate::least_squares::{self, Cut, MinNorm};
use crate::outcome::Kind;
use crate::rotation::complete_basis;
use crate::screw::{
    DualZxz, Line, Screw, check_rigid, dual_zxz_parts, motion_residual, zxz_slides,
};
use crate::tolerance::Tolerances;
use nalgebra::{Isometry3, Matrix3, Matrix4, RealField, Rotation3, Vector3, Vector6};

mod degenerate;
mod refine;
mod regular;

/// The outcome of a generalized dual Euler decomposition.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum GeneralizedDual<T> {
    /// Two exact solutions `[(a1, d1), (a2, d2), (a3, d3)]`, in the order of
    /// [`Davenport::Regular`] for the angles. Also the answer just off the reachability
    /// boundary where the orientation alone reads as a double root but the translation
    /// separates the two roots (within about `1e-6` of the fold, where float64 cannot tell the
    /// kinds apart: ACCURACY.md); the order of the two sets is then unspecified.
    Regular {
        /// The two solutions.
        sets: [[Screw<T>; 3]; 2],
    },
    /// One exact solution. The other root of the orientation was not found exact: its best
    /// slides do not compose back within the exactness bound
    /// ([`GeneralizedDualSolver::is_exact`]), or do so only with their own rounding unaccounted
    /// for (not certified): next to a gimbal lock (joint axes 1 and 3 nearly parallel) its
    /// slides grow like `1 / distance` and cannot be composed back to the problem's rounding.
    /// Just off the reachability boundary (see [`GeneralizedDual::Regular`]) `set` is the one
    /// root found exact and `other` where the search for the second stopped, which need not be
    /// a root. `other` is reported with its residual.
    Single {
        /// The exact solution.
        set: [Screw<T>; 3],
        /// The other root's nearest solution.
        other: [Screw<T>; 3],
        /// [`motion_residual`] of `other`.
        other_residual: T,
    },
    /// The orientation is a double root: one set of angles, and the joint axes are coplanar, so
    /// the slides are determined only up to `free_slides`.
    DoubleRoot {
        /// The solution with the smallest slides (`|d|` minimal).
        set: [Screw<T>; 3],
        /// Unit vector `v` in `(d1, d2, d3)`, the right singular vector of the smallest singular
        /// value of `[n1, R1 n2, R1 R2 n3]`: `set` with slides `d + lambda v` is exact too (to
        /// `lambda` times that singular value, zero at the exact double root).
        free_slides: [T; 3],
    },
    /// `R n3 = +-n1`; see [`DualGimbalLock`].
    GimbalLock(DualGimbalLock<T>),
    /// No exact solution; the nearest one: the angles of [`Davenport::Unreachable`] (or of the
    /// double root or lock) with least-squares slides. This is the orientation-first nearest;
    /// for the nearest in a pose metric see [`GeneralizedDualSolver::nearest_in_pose`]
    /// ([`crate::nearest`] says which metric each entry point uses).
    Unreachable {
        /// The nearest solution.
        nearest: [Screw<T>; 3],
        /// [`motion_residual`] of `nearest` against the input.
        residual: T,
    },
}

/// Gimbal lock of a generalized dual decomposition: joint axes 1 and 3 are parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DualGimbalLock<T> {
    /// The rotation family: `a1 + a3` (`Sum`) or `a1 - a3` (`Difference`) is fixed.
    pub rotation: GimbalLock<T>,
    /// The members of the family that also match the translation: two roots of
    /// `P cos a1 + Q sin a1 = C`, each with `d3 = 0`. Equal when the equation has a double
    /// root, or when only one of them composes back within the exactness bound.
    pub sets: [[Screw<T>; 3]; 2],
    /// Unit vector in `(d1, d2, d3)`, `(1, 0, -s) / sqrt 2`: only `d1 + s d3` is determined.
    pub free_slides: [T; 3],
    /// `true` when joint lines 1 and 3 coincide: then every member of the rotation family (with
    /// `d2` and `d1 + s d3` as in `sets`) is a solution, and `sets` holds the one with `a3 = 0`.
    pub angle_free: bool,
    /// The larger [`motion_residual`] of `sets` against the input: rounding at a lock within
    /// the default tolerance; with a loosened `gimbal_lock`, about the distance to the lock
    /// (within [`Tolerances::is_lock_exact`]'s bound).
    pub residual: T,
}

impl<T: RealField + Copy> GeneralizedDual<T> {
    /// The exact solutions: two, one (single, double root) or the two lock members; none when
    /// unreachable.
    pub fn sets(&self) -> &[[Screw<T>; 3]] {
        match self {
            GeneralizedDual::Regular { sets } => sets,
            GeneralizedDual::Single { set, .. } => core::slice::from_ref(set),
            GeneralizedDual::DoubleRoot { set, .. } => core::slice::from_ref(set),
            GeneralizedDual::GimbalLock(lock) => &lock.sets,
            GeneralizedDual::Unreachable { .. } => &[],
        }
    }

    /// Whether an exact solution exists.
    pub fn is_reachable(&self) -> bool {
        !matches!(self, GeneralizedDual::Unreachable { .. })
    }

    /// The residual of an unreachable answer's nearest solution (`None` for exact answers).
    pub fn unreachable_residual(&self) -> Option<T> {
        match self {
            GeneralizedDual::Unreachable { residual, .. } => Some(*residual),
            _ => None,
        }
    }

    /// The residual an answer reports: an unreachable answer's nearest solution's, a lock's
    /// ([`DualGimbalLock::residual`]); `None` for the others (exact to rounding; a single
    /// answer's other root has its own `other_residual`).
    pub fn residual(&self) -> Option<T> {
        match self {
            GeneralizedDual::Unreachable { residual, .. } => Some(*residual),
            GeneralizedDual::GimbalLock(lock) => Some(lock.residual),
            _ => None,
        }
    }

    /// The kind of the answer (its name is the one the CLI and the Python package use).
    pub fn kind(&self) -> Kind {
        match self {
            GeneralizedDual::Regular { .. } => Kind::Regular,
            GeneralizedDual::Single { .. } => Kind::Single,
            GeneralizedDual::DoubleRoot { .. } => Kind::DoubleRoot,
            GeneralizedDual::GimbalLock(_) => Kind::GimbalLock,
            GeneralizedDual::Unreachable { .. } => Kind::Unreachable,
        }
    }

    /// The two roots of a regular orientation with their residuals `r`, judged each on its own:
    /// two exact sets are [`GeneralizedDual::Regular`], one is [`GeneralizedDual::Single`],
    /// none [`GeneralizedDual::Unreachable`] with the better set.
    fn pair(sets: [[Screw<T>; 3]; 2], r: [T; 2], judge: &impl Judge<T>) -> Self {
        let ok = judge.exact_pair(&sets, r);
        match (ok[0], ok[1]) {
            (true, true) => GeneralizedDual::Regular { sets },
            (true, false) => GeneralizedDual::Single {
                set: sets[0],
                other: sets[1],
                other_residual: r[1],
            },
            (false, true) => GeneralizedDual::Single {
                set: sets[1],
                other: sets[0],
                other_residual: r[0],
            },
            (false, false) => Self::nearest([(sets[0], r[0]), (sets[1], r[1])]),
        }
    }

    /// Unreachable, with the candidate of smaller residual (NaN-safe: a finite residual beats a
    /// NaN one).
    fn nearest(c: [([Screw<T>; 3], T); 2]) -> Self {
        let best = if c[1].1 < c[0].1 || !c[0].1.is_finite() {
            c[1]
        } else {
            c[0]
        };
        GeneralizedDual::Unreachable {
            nearest: best.0,
            residual: best.1,
        }
    }
}

impl<T: RealField + Copy> crate::outcome::Outcome for GeneralizedDual<T> {
    type Scalar = T;
    type Set = [Screw<T>; 3];
    fn kind(&self) -> Kind {
        GeneralizedDual::kind(self)
    }
    fn slots(&self) -> [[Screw<T>; 3]; 2] {
        match self {
            GeneralizedDual::Regular { sets } => *sets,
            GeneralizedDual::Single { set, .. } | GeneralizedDual::DoubleRoot { set, .. } => {
                [*set; 2]
            }
            GeneralizedDual::GimbalLock(lock) => lock.sets,
            GeneralizedDual::Unreachable { nearest, .. } => [*nearest; 2],
        }
    }
    fn exact_count(&self) -> usize {
        self.sets().len()
    }
    fn residual(&self) -> Option<T> {
        GeneralizedDual::residual(self)
    }
    fn lock(&self) -> Option<(crate::outcome::Combination, T)> {
        match self {
            GeneralizedDual::GimbalLock(l) => Some((l.rotation.combination, l.rotation.value)),
            _ => None,
        }
    }
    fn free_slides(&self) -> Option<[T; 3]> {
        match self {
            GeneralizedDual::DoubleRoot { free_slides, .. } => Some(*free_slides),
            GeneralizedDual::GimbalLock(l) => Some(l.free_slides),
            _ => None,
        }
    }
    fn other(&self) -> Option<([Screw<T>; 3], T)> {
        match self {
            GeneralizedDual::Single {
                other,
                other_residual,
                ..
            } => Some((*other, *other_residual)),
            _ => None,
        }
    }
    fn angle_free(&self) -> bool {
        matches!(self, GeneralizedDual::GimbalLock(l) if l.angle_free)
    }
}

/// How the solutions of one decomposition are judged: the residual of a set and whether a
/// residual is exact. [`GeneralizedDualSolver::decompose`] judges against its target in its
/// own frame at [`GeneralizedDualSolver::scale`]; [`crate::three_c::ThreeC::inverse`] judges
/// the forward kinematics against the pose at the robot's scale, so that every solution is
/// judged once, in the frame the caller sees.
pub(crate) trait Judge<T: RealField + Copy> {
    /// The residual of `set` (a [`motion_residual`]).
    fn residual(&self, set: &[Screw<T>; 3]) -> T;
    /// [`Judge::residual`] of `set` given `trig[i] = set[i].angle.sin_cos()`, which the regular
    /// solve computes for its slides anyway: a judge that composes with them saves its own.
    fn residual_trig(&self, set: &[Screw<T>; 3], trig: &Trig<T>) -> T {
        let _ = trig;
        self.residual(set)
    }
    /// Whether `residual` is exact ([`Tolerances::is_exact`] at the problem's scale).
    fn is_exact(&self, residual: T) -> bool;
    /// The problem's scale ([`crate::tolerance::motion_scale`]).
    fn scale(&self) -> T;
    /// The tolerances of the problem.
    fn tolerances(&self) -> &Tolerances<T>;
    /// Whether a gimbal-lock member's `residual` is within the lock's bound
    /// ([`Tolerances::is_lock_exact`] at the problem's scale): with a loosened `gimbal_lock`
    /// the pose is up to about that far from the lock, and the lock is the answer.
    fn is_lock_exact(&self, residual: T) -> bool {
        self.tolerances().is_lock_exact(residual, self.scale())
    }
    /// Whether `residual` is within the rounding of composing a set back, `ROUNDING_ULPS`
    /// times `eps` times the problem's scale (a numerical switch, not a kind: an answer above
    /// it is still exact up to [`Judge::is_exact`]).
    fn is_rounding(&self, residual: T) -> bool {
        let ulps: T = nalgebra::convert(ROUNDING_ULPS);
        residual <= T::default_epsilon() * ulps * self.scale()
    }

    /// Whether `set` with its computed `residual` is certainly exact: the residual plus the
    /// rounding of computing it (composing a slide `d` rounds by about `eps |d|`, see
    /// [`EVAL_ULPS`]) within the bound. Next to a lock the far root's slides grow like
    /// `1 / distance`, and its residual computed in this precision can pass the bound while the
    /// true one does not (measured in ACCURACY.md's lock families against 50 digits).
    fn certifies(&self, set: &[Screw<T>; 3], residual: T) -> bool {
        let d = set.iter().fold(T::zero(), |m, s| m.max(s.slide.abs()));
        let ulps: T = nalgebra::convert(EVAL_ULPS);
        self.is_exact(residual + T::default_epsilon() * ulps * d)
    }

    /// Which of two candidates are exact: the certified ones ([`Judge::certifies`]) when any
    /// is; otherwise those whose computed residual is within the bound, so that rounding alone
    /// never turns an answer unreachable (an exact answer is never reported unreachable).
    fn exact_pair(&self, sets: &[[Screw<T>; 3]; 2], r: [T; 2]) -> [bool; 2] {
        let cert = [0, 1].map(|k| self.certifies(&sets[k], r[k]));
        if cert[0] || cert[1] {
            cert
        } else {
            r.map(|r| self.is_exact(r))
        }
    }
}

/// `(sin, cos)` of a set's three angles.
pub(crate) type Trig<T> = [(T, T); 3];

/// `(sin, cos)` of `a + b` from those of `a` and `b`.
fn add_angles<T: RealField + Copy>((sa, ca): (T, T), (sb, cb): (T, T)) -> (T, T) {
    (sa * cb + ca * sb, ca * cb - sa * sb)
}

/// The rounding of composing a set, in units of `eps` times its largest slide: the
/// translation sums a few rotated slide vectors, each rounded to about `eps |d|`.
const EVAL_ULPS: f64 = 4.0;

/// The residual of a closed-form set, in units of `eps` times the problem's scale, above
/// which the regular solve solves its slides again ([`Judge::is_rounding`]): composing a set
/// back rounds by a few `eps` per term at the problem's scale, and most closed-form sets
/// compose back within that; the tail above it is where equation (6)'s rounding shows.
pub(crate) const ROUNDING_ULPS: f64 = 16.0;

/// The solver's own judge: [`motion_residual`] of the composed screws against `t`, at
/// [`GeneralizedDualSolver::scale`].
struct Own<'a, T: RealField + Copy> {
    solver: &'a GeneralizedDualSolver<T>,
    t: &'a Isometry3<T>,
    scale: T,
}

impl<T: RealField + Copy> Judge<T> for Own<'_, T> {
    fn residual(&self, set: &[Screw<T>; 3]) -> T {
        motion_residual(&self.solver.compose(*set), self.t)
    }
    fn is_exact(&self, residual: T) -> bool {
        self.solver.tol.is_exact(residual, self.scale)
    }
    fn scale(&self) -> T {
        self.scale
    }
    fn tolerances(&self) -> &Tolerances<T> {
        &self.solver.tol
    }
}

/// A solver for one line triple: what depends only on the lines is computed once here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneralizedDualSolver<T: RealField + Copy> {
    lines: [Line<T>; 3],
    rot: DavenportSolver<T>,
    tol: Tolerances<T>,
    /// Rotation parts of `C_1` and `C_3` (columns `x, y, n`).
    q1: Matrix3<T>,
    q3: Matrix3<T>,
    /// Dual ZXZ angles of `A_2 = C_1^-1 C_2` and `A_3 = C_2^-1 C_3`, and sin/cos of their gammas.
    z2: [Screw<T>; 3],
    z3: [Screw<T>; 3],
    g2: (T, T),
    g3: (T, T),
    /// `(sin, cos)` of `beta_2`, `delta_2 + beta_3` and `delta_3`: the constant parts of the
    /// transference's `t1`, `t2` and `t3`, which are then sums of known sines and cosines.
    beta2: (T, T),
    delta2_beta3: (T, T),
    delta3: (T, T),
}

/// Below this `|b| = |sin g1 sin g2 sin t1|` the slides come from the space-frame system:
/// equation (6) divides by `b`, and the rounding it amplifies stays under 8 eps there.
const B_SWITCH: f64 = 0.125;

/// Two angle sets closer than this (largest angle difference) with coplanar joint axes are one
/// double root: the roots separate like `sqrt(distance)` from the fold, so `1e-6` is a distance
/// of about `1e-12` from it, where rounding of the orientation (`sqrt(eps)` in the angles at
/// the fold) can no longer tell them apart.
const SET_GAP: f64 = 1e-6;

/// The Jacobian's columns are equilibrated when their max-abs norms span more than this: with
/// long slides the moment columns dwarf the others and a relative SVD cut would drop the
/// rotation's directions; at an ordinary double root the unscaled steps converge better
/// (measured in ACCURACY.md's boundary family).
const EQUILIBRATE_SPREAD: f64 = 1e4;

/// Gauss-Newton budget of an ordinary refinement (quadratic convergence: a few steps reach
/// rounding from the closed form's error).
const POLISH_STEPS: usize = 10;

/// Gauss-Newton budget at a double root, where the Jacobian is singular and the steps only
/// about halve the error: 64 halvings take any start below rounding.
const POLISH_STEPS_FOLD: usize = 64;

/// The distances along the joint axes' null direction at which [`GeneralizedDualSolver`] starts
/// the two roots just off a fold when the double root's own polish does not get exact: the
/// band float64 cannot decide reaches to about `1e-6` (ACCURACY.md). On the 3C boundary cases
/// that were unreachable the roots were `4.7e-8..9.4e-8` from the double root and every one
/// was found from `1e-7`; `1e-6` is the band's edge.
const FOLD_STARTS: [f64; 2] = [1e-7, 1e-6];

/// A regular or single set is next to a lock when `|z1 x z3|` of its joint axes is below this:
/// the lock families' widest distance (ACCURACY.md). There the angles `a1`, `a3` are known
/// only to about `eps / sine` and move with the slides, and the split of `d1 + s d3` only to
/// about `eps / sine^2`: the 3C limits' held polish and the followers
/// ([`crate::continuity::follow_dual`]) move it, with the other five variables polished.
pub(crate) const NEAR_LOCK_SINE: f64 = 1e-4;

/// The slide direction the joint axes `w` fix least: the right singular vector of the
/// smallest singular value of `[z1, z2, z3]` (the columns of the slide system), `None` if
/// the SVD fails.
pub(crate) fn weak_slides<T: RealField + Copy>(w: &[Vector3<T>; 3]) -> Option<[T; 3]> {
    let m = Matrix3::from_columns(w);
    least_squares::min_norm3(&m, &Vector3::zeros(), Cut::Absolute(T::zero())).map(|s| s.null.into())
}

/// Past `FOLD_STARTS` the starts go on, in half decades, to this many times the orientation's
/// uncertainty at the fold ([`DavenportSolver::fold_uncertainty`]); for well-separated axes
/// that is below `FOLD_STARTS` and adds none. On the 3C robots with two tiny twists of
/// `tests/singular_families.rs` (10,000 cases) a reach of 0.1 uncertainties left 82 unreachable,
/// 0.3 left 2, 1, 2, 4 and 8 none; 8 leaves room (the starts run only when the double root's own
/// polish is not exact).
const FOLD_REACH: f64 = 8.0;

/// ... but not past this distance in the angles, where the double root's neighbourhood ends.
const FOLD_REACH_MAX: f64 = 0.5;

/// `sqrt(eps)`: how far past tangency `|C| / sqrt(P^2 + Q^2)` of a lock's angle equation may be
/// and still be one tangent root (a tangent root is known only to the square root of the
/// rounding in the ratio; the member is then judged by its residual like every other).
fn tangent_window<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

fn basis<T: RealField + Copy>(n: &Vector3<T>) -> Matrix3<T> {
    let (x, y) = complete_basis(n);
    Matrix3::from_columns(&[x, y, *n])
}

fn first_set<T: RealField + Copy>(z: DualZxz<T>) -> [Screw<T>; 3] {
    match z {
        DualZxz::Regular { sets } => sets[0],
        DualZxz::GimbalLock(family) => family.representative,
    }
}

/// The space-frame slide system of one angle set: `M = [n1, R1 n2, R1 R2 n3]`, `r = t - c(a)`.
struct SlideSystem<T: RealField + Copy> {
    m: Matrix3<T>,
    r: Vector3<T>,
}

impl<T: RealField + Copy> GeneralizedDualSolver<T> {
    /// A solver with the default tolerances. Fails when consecutive lines are parallel
    /// ([`crate::Error::ParallelAxes`], judged on the directions as in [`DavenportSolver`]).
    pub fn new(lines: [Line<T>; 3]) -> Result<Self> {
        Self::with_tolerances(lines, &Tolerances::default())
    }

    /// A solver with explicit tolerances.
    pub fn with_tolerances(lines: [Line<T>; 3], tol: &Tolerances<T>) -> Result<Self> {
        let dirs = lines.map(|l| l.direction().into_inner());
        let rot = DavenportSolver::with_tolerances(dirs, Frame::Intrinsic, tol)?;
        let tol = *rot.tolerances();
        let q = dirs.map(|n| basis(&n));
        let p = lines.map(|l| l.point());
        // C_a^-1 C_b: rotation Q_a^T Q_b, translation Q_a^T (p_b - p_a).
        let rel = |a: usize, b: usize| {
            let r = Rotation3::from_matrix_unchecked(q[a].tr_mul(&q[b]));
            first_set(dual_zxz_parts(&r, &q[a].tr_mul(&(p[b] - p[a])), &tol))
        };
        let z2 = rel(0, 1);
        let z3 = rel(1, 2);
        Ok(Self {
            lines,
            rot,
            tol,
            q1: q[0],
            q3: q[2],
            z2,
            z3,
            g2: z2[1].angle.sin_cos(),
            g3: z3[1].angle.sin_cos(),
            beta2: z2[0].angle.sin_cos(),
            delta2_beta3: (z2[2].angle + z3[0].angle).sin_cos(),
            delta3: z3[2].angle.sin_cos(),
        })
    }

    /// The lines.
    pub fn lines(&self) -> [Line<T>; 3] {
        self.lines
    }

    /// The tolerances in use.
    pub fn tolerances(&self) -> &Tolerances<T> {
        &self.tol
    }

    /// `S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3)`.
    pub fn compose(&self, screws: [Screw<T>; 3]) -> Isometry3<T> {
        let [l1, l2, l3] = &self.lines;
        l1.motion(screws[0]) * l2.motion(screws[1]) * l3.motion(screws[2])
    }

    /// Decomposes a 4x4 homogeneous matrix after checking it ([`check_rigid`]).
    pub fn decompose_matrix(&self, m: &Matrix4<T>) -> Result<GeneralizedDual<T>> {
        Ok(self.decompose(&check_rigid(m, &self.tol)?))
    }

    /// Decomposes a rigid motion; see the module docs for the method and the cases. Without an
    /// exact solution: the orientation-first nearest; see [`crate::nearest`] for the
    /// pose-metric nearest.
    pub fn decompose(&self, t: &Isometry3<T>) -> GeneralizedDual<T> {
        let judge = Own {
            solver: self,
            t,
            scale: self.scale(t),
        };
        self.decompose_judged(t, &judge)
    }

    /// [`GeneralizedDualSolver::decompose`], every solution judged by `judge` (once).
    pub(crate) fn decompose_judged(
        &self,
        t: &Isometry3<T>,
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        let r = t.rotation.to_rotation_matrix();
        match self.rot.decompose_precise(&r) {
            Davenport::Regular { sets } => self.regular(t, &r, sets, judge),
            Davenport::DoubleRoot { set } => self.singular(t, set, judge),
            Davenport::GimbalLock(lock) => self.gimbal_lock(t, &r, lock, judge),
            Davenport::Unreachable { nearest, .. } => self.unreachable(t, nearest, judge),
        }
    }

    /// The problem's scale for the exactness predicate: [`crate::tolerance::motion_scale`] of
    /// the lengths involved (the target's translation and the lines' points) and the axes'
    /// smallest sine.
    pub fn scale(&self, t: &Isometry3<T>) -> T {
        crate::tolerance::motion_scale(self.length(t), T::one()) * self.rot.scale()
    }

    /// The solver of the rotation part.
    pub fn rotation_solver(&self) -> &DavenportSolver<T> {
        &self.rot
    }

    /// Whether a [`motion_residual`] against `t` is exact ([`Tolerances::is_exact`] at
    /// [`GeneralizedDualSolver::scale`]): the bound every solution this solver returns meets.
    pub fn is_exact(&self, residual: T, t: &Isometry3<T>) -> bool {
        self.tol.is_exact(residual, self.scale(t))
    }

    /// The lengths of the problem: the target's translation and the lines' points (max-abs
    /// sizes, which cannot overflow as a Euclidean norm of huge entries would).
    fn length(&self, t: &Isometry3<T>) -> T {
        self.lines
            .iter()
            .fold(t.translation.vector.amax(), |acc, l| acc + l.point().amax())
    }
}
