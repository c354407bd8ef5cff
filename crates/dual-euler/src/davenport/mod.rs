//! Generalized (Davenport) Euler angles about three arbitrary axes.
//!
//! # The equation
//! Given unit axes `n1, n2, n3` and a rotation `R`, find `a1, a2, a3` with
//!
//! ```text
//! R = R_n1(a1) R_n2(a2) R_n3(a3)                      (intrinsic, paper eq. (1))
//! R = R_n3(a3) R_n2(a2) R_n1(a1)                      (extrinsic: about fixed axes, n1 first)
//! ```
//!
//! (Davenport 1973; Shuster and Markley 2003, "Generalization of the Euler Angles", J.
//! Astronaut. Sci. 51(2); the paper "On Generalized Dual Euler Angles", Section 2.)
//!
//! # The method (paper, Section 2)
//! With rotations `C_i` taking `z` to `n_i` (here the branch-free orthonormal basis of Duff et
//! al. 2017), `A_1 = C_3^T R^T C_1`, `A_2 = C_1^T C_2`, `A_3 = C_2^T C_3` and their ZXZ angles
//! `A_i = R_z(beta_i) R_x(gamma_i) R_z(delta_i)`, equation (1) becomes the closure of a spherical
//! triangle, `R_x(g1) R_z(t1) R_x(g2) R_z(t2) R_x(g3) R_z(t3) = I`, and
//!
//! ```text
//! cos t1 = (cos g1 cos g2 - cos g3) / (sin g1 sin g2)      (law of cosines, eq. (3))
//! sin t2 = sin g1 / sin g3 sin t1,  sin t3 = sin g2 / sin g3 sin t1   (law of sines)
//! a1 = t1 - delta_1 - beta_2,  a2 = t2 - delta_2 - beta_3,  a3 = t3 - delta_3 - beta_1.
//! ```
//!
//! `A_2`, `A_3` and everything derived from them depend only on the axes and are computed once,
//! in [`DavenportSolver::new`]. Per rotation the solver needs `cos g1 = n1 . R n3` and the two
//! phases `beta_1`, `delta_1`, read off five dot products. The angle sums above are evaluated
//! as arguments of products of complex numbers, which needs no `arccos` and no division: with
//! `W = cos g1 - (n1.n2)(n2.n3)` and `Y = +-sqrt(|n1 x n2|^2 |n2 x n3|^2 - W^2)`,
//! `e^{i t1}`, `e^{i t2}`, `e^{i t3}` are proportional to `X_k + i Y` with
//! `X_1 = cos g1 cos g2 - cos g3`, `X_2 = cos g3 cos g2 - cos g1`, `X_3 = cos g3 cos g1 - cos g2`.
//! Both sets then cost six `atan2` and one square root, or fewer: the second set's `a2` is
//! the first's mirrored about the constant `arg e^{-i (delta_2 + beta_3)}` (`X_2 - i Y` is the
//! conjugate of `X_2 + i Y`), and when `n1.n2 = n2.n3 = 0` exactly (SciPy's axes, proper Euler
//! axes) `X_1 = X_3 = 0`, so the second set's `e^{i a1}`, `e^{i a3}` are the first's negated:
//! `a1 + pi`, `a3 + pi` (`DavenportSolver::second_set`). Five `atan2`, or three.
//!
//! # Cases
//! - **Reachability.** `R` has an exact decomposition iff
//!   `|n1.R n3 - (n1.n2)(n2.n3)| <= |n1 x n2| |n2 x n3|` (`|cos t1| <= 1`). The margin
//!   `|n1 x n2||n2 x n3| - |W|` is compared with [`Tolerances::boundary`].
//! - [`Davenport::Regular`]: two sets. `sets[0]` is SciPy's wherever SciPy has one: with
//!   `phi = atan2(n1.(n2 x n3), n1.n3 - (n1.n2)(n2.n3))` (product order), the root of
//!   `n1 . R_n2(a2) n3 = n1 . R n3` with `sin(a2 - phi) >= 0` when `n1.(n2 x n3) <= sqrt(eps)`,
//!   and with `sin(a2 - phi) <= 0` when `n1.(n2 x n3) > sqrt(eps)` (SciPy's test is `> 0`; within
//!   rounding of coplanar axes, such as proper Euler axes given to rounding, its sign is noise). For consecutive orthogonal axes this is
//!   `Rotation.as_davenport`'s set (SciPy takes the middle angle in `[-lambda, pi - lambda]`,
//!   `lambda = |phi|`, about `n2` or `-n2`): proper Euler axes (`[0, pi]`), Tait-Bryan axes
//!   (`[-pi/2, pi/2]`, as [`crate::euler`] and `as_euler`); for the paper's example it is the
//!   set the paper lists first.
//! - [`Davenport::DoubleRoot`]: the margin is within the tolerance; the two sets coincide.
//! - [`Davenport::GimbalLock`]: `R n3 = +-n1` (`sin g1 = 0`); only `a1 + a3` (for `+n1`) or
//!   `a1 - a3` (for `-n1`) is determined. Possible only when `n1.n2 = +-n2.n3`.
//! - [`Davenport::Unreachable`]: no exact decomposition. The nearest one in the sense of
//!   IK-Geo's least-squares subproblems is returned: `a2` makes `n1 . R_n2(a2) n3` as close as
//!   possible to `n1 . R n3` (subproblem 4), `a1` rotates `R_n2(a2) n3` about `n1` as close as
//!   possible to `R n3` (subproblem 1), and `a3` minimizes `|R - R_n1(a1) R_n2(a2) R_n3(a3)|_F`;
//!   `residual` is the largest entry of the difference.
//! - **Checked degenerate answers.** Next to a lock the margin is quadratic in the rotation, so a
//!   real gap of up to about `sqrt(boundary)` can hide inside the tolerance. A double root or a
//!   lock is therefore returned only when it composes back within the exactness bound
//!   ([`DavenportSolver::is_exact`]: `exact / min |n_a x n_b|`); otherwise the polished set is returned as
//!   [`Davenport::Unreachable`] with its residual (about the gap: e.g. axes `2.9e-11` from proper
//!   Euler axes and `R n3 = -n1` give a residual of `2.8e-11`).
//!
//! # The decision tree
//! Written out once here, in [`DavenportSolver::decompose`] (this file); the regular closed
//! form is in `closed_form`, the degenerate cases in `degenerate`, the refinement in `refine`.
//!
//! 1. `sin^2 g1 <= gimbal_lock^2` ([`Tolerances::gimbal_lock`]): **gimbal lock**, decided before
//!    the margin (at a lock the margin only says whether the axes admit one). Its
//!    representative must be exact; one that misses is polished and rebuilt as a lock, and is
//!    unreachable only if it still misses.
//! 2. Else the fold test `margin / min(1, sin^2 g1)` ([`Tolerances::boundary`]):
//!    - below `-boundary`: **unreachable**, the nearest set (polished);
//!    - within `+-boundary`: **double root**, the better of the merged root and the polished
//!      nearest set, returned only when exact (else polished again, else unreachable);
//!    - above: **regular**, both sets by the closed form. Next to a lock (`sin^2 g1 < 1/4`) `a3`
//!      is refitted from the whole matrix and `D`, `X_k` are formed from `sin^2 g1` measured
//!      directly (`closure_terms`), which composes back within 8 eps down to the lock; the sets
//!      are polished only when `sin^2 g1 < sqrt(eps)` or the axes are ill-conditioned (their
//!      rounding amplified by `1 / min |n_a x n_b|`). `decompose_precise`, which the
//!      generalized dual Euler angles use for a motion's orientation, polishes them below
//!      `sin^2 g1 = 0.01` too (the same residual, angles about twice as close).
//!
//! Every degenerate answer is judged by [`DavenportSolver::is_exact`]: a degenerate kind is
//! never reported for a set that does not compose back.
//!
//! **What feeds what.** A loosened [`Tolerances::gimbal_lock`] feeds the judge: a rotation up to
//! that far from a lock is decided a lock in step 1, and its representative composes back only
//! to about that distance. Such a lock is accepted within [`Tolerances::is_lock_exact`] and
//! reports its true residual ([`GimbalLock::residual`]); it is never unreachable
//! (`tests/singular_families.rs`, at and `1e-12..10 gimbal_lock` from the lock). The fold feeds
//! the motions' slides ([`crate::generalized_dual`]): next to it the orientation cannot tell its
//! two roots apart within `fold_uncertainty` (about `sqrt(2 eps / (|n1 x n2||n2 x n3|))`).
//!
//! # Accuracy
//! Next to gimbal lock (`sin g1 < 1/2`) the phases `beta_1`, `delta_1` are ill-conditioned
//! individually, so `a3` is then refitted from the whole matrix given `a1` and `a2`; results
//! compose back to a few ulps for every reachable rotation (see the tests and README for the
//! measured bound).
//!
//! # Example: the paper's Section 2 example
//! ```
//! use dual_euler::{Davenport, DavenportSolver};
//! use nalgebra::{Rotation3, Unit, Vector3};
//! let d = |x: f64| x.to_radians();
//! let n1 = Vector3::new(d(80.).cos() * d(45.).cos(), d(80.).cos() * d(45.).sin(), d(80.).sin());
//! let n2 = Vector3::new(d(60.).sin(), d(60.).cos(), 0.0);
//! let n3 = Vector3::x();
//! let n = Vector3::new(d(50.).cos() * d(25.).cos(), d(50.).cos() * d(25.).sin(), d(50.).sin());
//! let r = Rotation3::from_axis_angle(&Unit::new_normalize(n), d(60.));
//! let solver = DavenportSolver::new([n1, n2, n3])?;
//! let Davenport::Regular { sets } = solver.decompose(&r) else { panic!("regular") };
//! for set in sets {
//!     assert!((solver.compose(set).matrix() - r.matrix()).abs().max() < 1e-14);
//! }
//! let deg = sets.map(|s| s.map(f64::to_degrees));
//! assert!((deg[0][0] - 48.64).abs() < 0.01 && (deg[0][1] + 4.50).abs() < 0.01);
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::angle::wrap;
use crate::angle::{Arctan, Scalar};
use crate::error::{Error, Result};
use crate::least_squares;
use crate::outcome::{Combination, Frame, GimbalLock, Kind};
use crate::rotation::{check_rotation_named, complete_basis, residual, unit_axis};
use crate::to_f64;
use crate::tolerance::Tolerances;
use nalgebra::{Matrix3, RealField, Rotation3, Unit, UnitQuaternion, Vector3};

mod closed_form;
mod degenerate;
mod refine;

/// The outcome of a generalized Euler decomposition.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Davenport<T> {
    /// Two distinct exact sets, ordered as the module docs say (SciPy's set first wherever SciPy has one).
    Regular {
        /// `[a1, a2, a3]` each, in `[-pi, pi]`.
        sets: [[T; 3]; 2],
    },
    /// `R` is on the reachability boundary: the two sets coincide.
    DoubleRoot {
        /// The one set.
        set: [T; 3],
    },
    /// `R n3 = +-n1`: a one-parameter family (`a1 + a3` or `a1 - a3` fixed); the representative
    /// has its third angle (in the order of the output) zero.
    GimbalLock(GimbalLock<T>),
    /// No exact decomposition exists (or, within rounding of a degenerate configuration, none
    /// that composes back within the promised bound was found); the nearest one (see the module
    /// docs) and its residual.
    Unreachable {
        /// The nearest set.
        nearest: [T; 3],
        /// `max_ij |R - compose(nearest)|_ij`.
        residual: T,
    },
}

impl<T: RealField + Copy> Davenport<T> {
    /// The exact sets: two, one (double root; gimbal-lock representative) or none (unreachable).
    pub fn sets(&self) -> &[[T; 3]] {
        match self {
            Davenport::Regular { sets } => sets,
            Davenport::DoubleRoot { set } => core::slice::from_ref(set),
            Davenport::GimbalLock(lock) => core::slice::from_ref(&lock.representative),
            Davenport::Unreachable { .. } => &[],
        }
    }

    /// Whether an exact decomposition exists.
    pub fn is_reachable(&self) -> bool {
        !matches!(self, Davenport::Unreachable { .. })
    }

    /// The residual of an unreachable answer's nearest set (`None` for exact answers).
    pub fn unreachable_residual(&self) -> Option<T> {
        match self {
            Davenport::Unreachable { residual, .. } => Some(*residual),
            _ => None,
        }
    }

    /// The residual an answer reports: an unreachable answer's nearest set's, a lock's
    /// ([`GimbalLock::residual`]); `None` for the others (exact to rounding).
    pub fn residual(&self) -> Option<T> {
        match self {
            Davenport::Unreachable { residual, .. } => Some(*residual),
            Davenport::GimbalLock(lock) => Some(lock.residual),
            _ => None,
        }
    }

    /// The kind of the answer (its name is the one the CLI and the Python package use).
    pub fn kind(&self) -> Kind {
        match self {
            Davenport::Regular { .. } => Kind::Regular,
            Davenport::DoubleRoot { .. } => Kind::DoubleRoot,
            Davenport::GimbalLock(_) => Kind::GimbalLock,
            Davenport::Unreachable { .. } => Kind::Unreachable,
        }
    }
}

impl<T: RealField + Copy> crate::outcome::Outcome for Davenport<T> {
    type Scalar = T;
    type Set = [T; 3];
    fn kind(&self) -> Kind {
        Davenport::kind(self)
    }
    fn slots(&self) -> [[T; 3]; 2] {
        match self {
            Davenport::Regular { sets } => *sets,
            Davenport::DoubleRoot { set } => [*set; 2],
            Davenport::GimbalLock(l) => [l.representative; 2],
            Davenport::Unreachable { nearest, .. } => [*nearest; 2],
        }
    }
    fn exact_count(&self) -> usize {
        self.sets().len()
    }
    fn residual(&self) -> Option<T> {
        Davenport::residual(self)
    }
    fn lock(&self) -> Option<(Combination, T)> {
        match self {
            Davenport::GimbalLock(l) => Some((l.combination, l.value)),
            _ => None,
        }
    }
}

/// A solver for one axis triple: all that depends only on the axes is computed once here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DavenportSolver<T: RealField + Copy> {
    /// The axes as given (normalized), in the user's order.
    axes: [Unit<Vector3<T>>; 3],
    frame: Frame,
    tol: Tolerances<T>,
    /// The axes in product order (`R = R_p1 R_p2 R_p3`) and the bases completing them.
    n1: Vector3<T>,
    n2: Vector3<T>,
    n3: Vector3<T>,
    x1: Vector3<T>,
    y1: Vector3<T>,
    x3: Vector3<T>,
    y3: Vector3<T>,
    /// cos g2 = n1.n2, cos g3 = n2.n3 and |n1 x n2| |n2 x n3|.
    c2: T,
    c3: T,
    c2c3: T,
    s2s3: T,
    /// c2 - c3 = n2.(n1 - n3) and c2 + c3 = n2.(n1 + n3), exact for n1 = +-n3.
    dm: T,
    dp: T,
    /// e^{-i beta_2}, e^{-i (delta_2 + beta_3)}, e^{-i delta_3} as (re, im).
    rot_b2: (T, T),
    rot_d2b3: (T, T),
    rot_d3: (T, T),
    /// Consecutive axes closer than `ILL_CONDITIONED` (in `|n_a x n_b|`): the closed-form sets
    /// are then polished, as rounding in them is amplified by about `1 / |n_a x n_b|`.
    ill_conditioned: bool,
    /// `min(|n1 x n2|, |n2 x n3|)`.
    min_sine: T,
    /// `n1.n2 = n2.n3 = 0` exactly: the second set is the first's half turns
    /// ([`DavenportSolver::second_set`]).
    half_turns: bool,
    /// The sign of `Y` in the first set: `-1`, or `+1` when `n1.(n2 x n3) > 0` (product
    /// order), so that the first set is SciPy's range generalized (module docs).
    first_y: T,
    /// `2 arg e^{-i (delta_2 + beta_3)}`, wrapped: the second set's `a2` is this minus the first's.
    mirror_a2: T,
}

/// What [`DavenportSolver::regular_lane`] says of its sets.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lane {
    /// They are the answer (with `a3` refitted when `near_lock`).
    pub regular: bool,
    /// `sin^2 g1 < NEAR_LOCK_SIN_SQ`: `a3` is refitted from the whole matrix.
    pub near_lock: bool,
}

/// See [`DavenportSolver`]'s `ill_conditioned`: below `|n_a x n_b| = 0.05` the closed form's
/// rounding, amplified by `1 / |n_a x n_b|`, exceeds 20 eps, and the sets are polished.
const ILL_CONDITIONED: f64 = 0.05;

/// Below `sin^2 g1 = 1/4` (`g1` within 30 degrees of a lock) the phases `beta_1`, `delta_1` lose
/// up to a factor 2 to cancellation, and `a3` is refitted from the whole matrix.
const NEAR_LOCK_SIN_SQ: f64 = 0.25;

/// Below `sin^2 g1 = 0.01` [`DavenportSolver::decompose_precise`] polishes the regular sets as
/// well (`eps / sin g1`, the angles' conditioning there, is over 10 eps).
const PRECISE_SIN_SQ: f64 = 0.01;

/// `sqrt(eps)`: below it a difference of numbers near 1 has lost half its digits. Below
/// `sin^2 g1 = sqrt(eps)` the refitted set is also polished (it composes back within 8 eps
/// without, but its angles are then twice as far from the exact ones as polished: the
/// polish is cheap where it is this rare); and the band just outside the boundary where the
/// nearest set is polished and may turn out to be a double root.
fn half_digits<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

/// Gauss-Newton budget of an ordinary polish: the closed form is accurate to a few hundred eps,
/// which quadratic convergence removes in two steps.
const POLISH_STEPS: usize = 4;

/// Gauss-Newton budget of the least-squares set and of a refined lock: from the closed form's
/// `sqrt(eps)`-accurate start at the fold (linear convergence, halving) 48 steps suffice.
const POLISH_STEPS_NEAREST: usize = 48;

/// Gauss-Newton budget of the last refinement of a double root (linear convergence at the fold).
const POLISH_STEPS_FOLD: usize = 64;

#[inline(always)]
fn cmul<T: RealField + Copy>(a: (T, T), b: (T, T)) -> (T, T) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

#[inline(always)]
fn arg<T: RealField + Copy>(z: (T, T)) -> T {
    Scalar::atan2(z.1, z.0)
}

/// The unit complex number `e^{-i phi}` from an unnormalized `e^{i phi}`.
fn unit_conj<T: RealField + Copy>(z: (T, T)) -> (T, T) {
    let h = z.0.hypot(z.1);
    (z.0 / h, -z.1 / h)
}

/// `R_n(angle) v` by Rodrigues' formula, with `(cos, sin)` of the angle given.
#[inline(always)]
fn rotate<T: RealField + Copy>(n: &Vector3<T>, cs: (T, T), v: &Vector3<T>) -> Vector3<T> {
    v * cs.0 + n.cross(v) * cs.1 + n * (n.dot(v) * (T::one() - cs.0))
}

/// The rotation about `n = x x y` closest to a matrix `M` in the Frobenius norm, as the
/// unnormalized `e^{i a}`, from `M x` and `M y`: `(x.Mx + y.My) + i (y.Mx - x.My)`.
#[inline(always)]
fn trace_fit<T: RealField + Copy>(
    x: &Vector3<T>,
    y: &Vector3<T>,
    mx: &Vector3<T>,
    my: &Vector3<T>,
) -> (T, T) {
    (x.dot(mx) + y.dot(my), y.dot(mx) - x.dot(my))
}

/// [`rotate`] with every product written out (no nalgebra call left to inline).
#[inline(always)]
fn rotate_lane<T: RealField + Copy>(n: &Vector3<T>, cs: (T, T), v: &Vector3<T>) -> Vector3<T> {
    let cross = Vector3::new(
        n.y * v.z - n.z * v.y,
        n.z * v.x - n.x * v.z,
        n.x * v.y - n.y * v.x,
    );
    let along = (n.x * v.x + n.y * v.y + n.z * v.z) * (T::one() - cs.0);
    Vector3::new(
        v.x * cs.0 + cross.x * cs.1 + n.x * along,
        v.y * cs.0 + cross.y * cs.1 + n.y * along,
        v.z * cs.0 + cross.z * cs.1 + n.z * along,
    )
}

/// [`unit`] for the lanes: `sqrt` of the sum of squares instead of `hypot` (a libm call), safe
/// because these moduli are about `sin g1 >= 0.1` in size; zero stays zero, as in [`unit`].
#[inline(always)]
fn unit_lane<T: RealField + Copy>(z: (T, T)) -> (T, T) {
    let h = (z.0 * z.0 + z.1 * z.1).sqrt();
    let positive = h > T::zero();
    let h = if positive { h } else { T::one() };
    (
        if positive { z.0 / h } else { T::one() },
        if positive { z.1 / h } else { T::zero() },
    )
}

/// `(cos, sin)` of the argument of `z`.
#[inline(always)]
fn unit<T: RealField + Copy>(z: (T, T)) -> (T, T) {
    let h = z.0.hypot(z.1);
    if h > T::zero() {
        (z.0 / h, z.1 / h)
    } else {
        (T::one(), T::zero())
    }
}

impl<T: RealField + Copy> DavenportSolver<T> {
    /// An intrinsic solver (`R = R_n1(a1) R_n2(a2) R_n3(a3)`) with the default tolerances.
    ///
    /// The axes need not be normalized. Fails on non-finite or zero axes and when `n1 || n2` or
    /// `n2 || n3` (see [`Error::ParallelAxes`]); `n1 = n3` is allowed (proper Euler angles).
    pub fn new(axes: [Vector3<T>; 3]) -> Result<Self> {
        Self::with_tolerances(axes, Frame::Intrinsic, &Tolerances::default())
    }

    /// An extrinsic solver (`R = R_n3(a3) R_n2(a2) R_n1(a1)`) with the default tolerances.
    pub fn extrinsic(axes: [Vector3<T>; 3]) -> Result<Self> {
        Self::with_tolerances(axes, Frame::Extrinsic, &Tolerances::default())
    }

    /// A solver for either frame with explicit tolerances.
    pub fn with_tolerances(
        axes: [Vector3<T>; 3],
        frame: Frame,
        tol: &Tolerances<T>,
    ) -> Result<Self> {
        let tol = tol.validate()?;
        let a = [
            unit_axis(&axes[0], 0)?,
            unit_axis(&axes[1], 1)?,
            unit_axis(&axes[2], 2)?,
        ];
        for first in 0..2 {
            let sine = a[first].cross(&a[first + 1]).norm();
            if sine <= tol.parallel {
                return Err(Error::ParallelAxes {
                    first,
                    sine: to_f64(sine),
                    tolerance: to_f64(tol.parallel),
                });
            }
        }
        // Extrinsic about (n1, n2, n3) is intrinsic about (n3, n2, n1).
        let [p1, p2, p3] = match frame {
            Frame::Intrinsic => [a[0], a[1], a[2]],
            Frame::Extrinsic => [a[2], a[1], a[0]],
        }
        .map(|u| u.into_inner());
        let (x1, y1) = complete_basis(&p1);
        let (x2, y2) = complete_basis(&p2);
        let (x3, y3) = complete_basis(&p3);
        // ZXZ phases of A_2 = C_1^T C_2 and A_3 = C_2^T C_3 (times sin g2, sin g3):
        // e^{i beta} sin g = -A[1][2] + i A[0][2], e^{i delta} sin g = A[2][1] + i A[2][0].
        let beta2 = (-y1.dot(&p2), x1.dot(&p2));
        let delta2 = (p1.dot(&y2), p1.dot(&x2));
        let beta3 = (-y2.dot(&p3), x2.dot(&p3));
        let delta3 = (p2.dot(&y3), p2.dot(&x3));
        let rot_d2b3 = cmul(unit_conj(delta2), unit_conj(beta3));
        let c2 = p1.dot(&p2);
        let c3 = p2.dot(&p3);
        let s2s3 = p1.cross(&p2).norm() * p2.cross(&p3).norm();
        Ok(Self {
            axes: a,
            frame,
            tol,
            n1: p1,
            n2: p2,
            n3: p3,
            x1,
            y1,
            x3,
            y3,
            c2,
            c3,
            c2c3: c2 * c3,
            s2s3,
            dm: p2.dot(&(p1 - p3)),
            dp: p2.dot(&(p1 + p3)),
            rot_b2: unit_conj(beta2),
            rot_d2b3,
            rot_d3: unit_conj(delta3),
            ill_conditioned: p1.cross(&p2).norm().min(p2.cross(&p3).norm())
                < nalgebra::convert(ILL_CONDITIONED),
            min_sine: p1.cross(&p2).norm().min(p2.cross(&p3).norm()),
            half_turns: c2 == T::zero() && c3 == T::zero(),
            // SciPy's `as_davenport` flips n2 when its offset `lambda = atan2(-n1.(n2 x n3),
            // n1.n3)` (product order) is negative, and takes the middle angle in
            // `[-lambda, pi - lambda]`: the other root.
            // Within rounding of coplanar axes (proper Euler axes given to rounding, where the
            // sign of the determinant is noise) the order of exactly coplanar ones.
            first_y: if p1.dot(&p2.cross(&p3)) > half_digits() {
                T::one()
            } else {
                -T::one()
            },
            mirror_a2: wrap(arg(rot_d2b3) * nalgebra::convert(2.0)),
        })
    }

    /// The unit axes, in the order given.
    pub fn axes(&self) -> [Unit<Vector3<T>>; 3] {
        self.axes
    }

    /// How far (in the angles) from a double root the orientation alone cannot tell the two
    /// roots apart: the fold's margin grows like `|n1 x n2||n2 x n3| h^2 / 2` at a distance `h`,
    /// and a margin below rounding (`eps`) is no answer, so `h` up to about
    /// `sqrt(2 eps / (|n1 x n2||n2 x n3|))`: `2e-8` for well-separated axes, `0.02` for axes
    /// `1e-6` from parallel (the 3C robot with two tiny twists). A motion's translation tells
    /// them apart there ([`crate::generalized_dual`]'s fold starts reach this far).
    pub(crate) fn fold_uncertainty(&self) -> T {
        let two: T = nalgebra::convert(2.0);
        (two * T::default_epsilon() / self.s2s3).sqrt()
    }

    /// Whether consecutive axes are closer than `|n_a x n_b| = 0.05`, where rounding in the closed
    /// form is amplified and the solver polishes its sets.
    pub fn is_ill_conditioned(&self) -> bool {
        self.ill_conditioned
    }

    /// Intrinsic or extrinsic.
    pub fn frame(&self) -> Frame {
        self.frame
    }

    /// The tolerances in use.
    pub fn tolerances(&self) -> &Tolerances<T> {
        &self.tol
    }

    /// `R_n1(a1) R_n2(a2) R_n3(a3)` (intrinsic) or `R_n3(a3) R_n2(a2) R_n1(a1)` (extrinsic).
    pub fn compose(&self, angles: [T; 3]) -> Rotation3<T> {
        compose(&self.axes, angles, self.frame)
    }

    /// Decomposes a rotation matrix after checking it (see
    /// [`crate::rotation::check_rotation`]).
    pub fn decompose_matrix(&self, m: &Matrix3<T>) -> Result<Davenport<T>> {
        let r = check_rotation_named(m, "rotation matrix", &self.tol)?;
        Ok(self.decompose(&r))
    }

    /// Decomposes the rotation of a unit quaternion.
    pub fn decompose_quaternion(&self, q: &UnitQuaternion<T>) -> Davenport<T> {
        self.decompose(&q.to_rotation_matrix())
    }

    /// Decomposes a rotation; see the module docs for the cases.
    pub fn decompose(&self, r: &Rotation3<T>) -> Davenport<T> {
        let m = r.matrix();
        let at = |row, col| m[(row, col)];
        // The rotation's primitives once: the closed form and the decision tree read them.
        let p = self.primitives(&at);
        let (sets, lane) = self.regular_lane::<Scalar, false>(&p, at);
        if lane.regular {
            let sets = if lane.near_lock {
                self.regular_lane::<Scalar, true>(&p, at).0
            } else {
                sets
            };
            return Davenport::Regular { sets };
        }
        let closed_form::Primitives {
            a02,
            a12,
            a20,
            a21,
            c1,
            s1_sq,
            w,
        } = p;
        let near_lock = s1_sq < nalgebra::convert(NEAR_LOCK_SIN_SQ);
        let tol = &self.tol;
        // Very close to a lock (sin^2 g1 < sqrt(eps), where 1 - c1 has lost half its digits) D,
        // the X_k and the margin are rewritten with sin^2 g1 measured directly
        // (`closure_terms`); the regular sets further out are `regular_lane`'s.
        let (d, margin, x1, x3) = if s1_sq < half_digits() {
            let (d, x1, x3) = self.closure_terms(c1, s1_sq, w, T::zero(), true);
            (d, d / (self.s2s3 + w.abs()), x1, x3)
        } else {
            let margin = self.s2s3 - w.abs();
            let (d, x1, x3) = self.closure_terms(c1, s1_sq, w, margin, false);
            (d, margin, x1, x3)
        };
        // Not snapped to zero inside the boundary tolerance: next to a lock a tiny Y still
        // moves t1 and t3 a lot, and the exact value composes back best.
        let y = d.max(T::zero()).sqrt();
        let x2 = -w;
        // e^{-i delta_1} e^{-i beta_2} and e^{-i delta_3} e^{-i beta_1}, times sin g1.
        let q1 = cmul((a21, -a20), self.rot_b2);
        let q3 = cmul(self.rot_d3, (-a12, -a02));
        let solve = |y: T| {
            let z1 = cmul((x1, y), q1);
            let z2 = cmul((x2, y), self.rot_d2b3);
            let z3 = cmul((x3, y), q3);
            (z1, z2, z3)
        };
        if s1_sq <= tol.gimbal_lock * tol.gimbal_lock {
            // A lock is on the boundary: Y = 0 exactly, as sqrt of rounding noise would not be.
            // Decided before the margin, which at a lock only says whether the axes admit one:
            // the lock's own check (its representative composes back) decides.
            return self.gimbal_lock(m, c1, solve(T::zero()).1);
        }
        // The fold test is on sin^2 t1 (see `Tolerances::boundary`): next to a lock the margin
        // is quadratic in the distance to it and must not be mistaken for a double root.
        let fold = margin / s1_sq.min(T::one());
        if fold < -tol.boundary {
            return self.unreachable(m, w, margin);
        }
        let polish_below: T = half_digits();
        let finish = |(z1, z2, z3): ((T, T), (T, T), (T, T))| {
            if near_lock {
                let a3 = unit(self.fit_third(m, unit(z1), unit(z2)));
                let set = [arg(z1), arg(z2), arg(a3)];
                if s1_sq < polish_below || self.ill_conditioned {
                    self.order(self.polish(m, set))
                } else {
                    self.order(set)
                }
            } else if self.ill_conditioned {
                self.order(self.polish(m, [arg(z1), arg(z2), arg(z3)]))
            } else {
                self.order([arg(z1), arg(z2), arg(z3)])
            }
        };
        if fold <= tol.boundary {
            self.double_root(m, finish(solve(y)), w)
        } else {
            let first = self.first_y * y;
            Davenport::Regular {
                sets: [finish(solve(first)), finish(solve(-first))],
            }
        }
    }

    /// The problem's scale for the exactness predicate: [`crate::tolerance::rotation_scale`] of
    /// the axes' smallest sine.
    pub fn scale(&self) -> T {
        crate::tolerance::rotation_scale(self.min_sine)
    }

    /// Whether a rotation residual is exact for these axes ([`Tolerances::is_exact`] at
    /// [`DavenportSolver::scale`]): the bound every answer this solver calls exact meets.
    pub fn is_exact(&self, residual: T) -> bool {
        self.tol.is_exact(residual, self.scale())
    }

    /// Output order to product order (the inverse of [`DavenportSolver::order`]).
    fn unorder(&self, a: [T; 3]) -> [T; 3] {
        self.order(a)
    }

    /// Product order to output order.
    #[inline(always)]
    pub(crate) fn order(&self, [a1, a2, a3]: [T; 3]) -> [T; 3] {
        match self.frame {
            Frame::Intrinsic => [a1, a2, a3],
            Frame::Extrinsic => [a3, a2, a1],
        }
    }
}

impl<T> From<GimbalLock<T>> for Davenport<T> {
    fn from(lock: GimbalLock<T>) -> Self {
        Davenport::GimbalLock(lock)
    }
}

/// `R_n1(a1) R_n2(a2) R_n3(a3)` (intrinsic) or `R_n3(a3) R_n2(a2) R_n1(a1)` (extrinsic).
pub fn compose<T: RealField + Copy>(
    axes: &[Unit<Vector3<T>>; 3],
    angles: [T; 3],
    frame: Frame,
) -> Rotation3<T> {
    let r = |k: usize| Rotation3::from_axis_angle(&axes[k], angles[k]);
    match frame {
        Frame::Intrinsic => r(0) * r(1) * r(2),
        Frame::Extrinsic => r(2) * r(1) * r(0),
    }
}
