//! Angle rates and angular velocity, and their dual: joint rates and twists.
//!
//! # Rotations
//! For `R = R_n1(a1) R_n2(a2) R_n3(a3)` (intrinsic), the angular velocity in the space frame is
//!
//! ```text
//! omega_s = n1 a1' + R_n1(a1) n2 a2' + R_n1(a1) R_n2(a2) n3 a3' = W a',   omega_b = R^T omega_s
//! ```
//!
//! (for extrinsic `R = R_n3(a3) R_n2(a2) R_n1(a1)`: `omega_s = n3 a3' + R_n3(a3) n2 a2' +
//! R_n3(a3) R_n2(a2) n1 a1'`). The inverse solves `W a' = omega_s`. `W` is singular at a gimbal
//! lock (its first and third columns parallel) and at the reachability boundary (all three
//! coplanar); there the answer is [`AngleRates::Singular`] with the minimum-norm least-squares
//! rates, the direction of rates that produce no rotation, and the part of `omega` no rates can
//! produce. It never divides by a near-zero determinant.
//!
//! # Rigid motions (the principle of transference)
//! For screws about lines `L_i` (the joint lines at the current configuration pass through `q_i`
//! along `w_i`), the twist `(omega, v)` (with `v` the velocity of the point of the moving body at
//! the space origin) is `sum_i (w_i theta_i', q_i x w_i theta_i' + w_i d_i')`: the real part is
//! the rotation formula above and the dual part its transference. [`twist`] and
//! [`joint_rates`] work on a [`GeneralizedDualSolver`]'s lines.

use crate::euler::Frame;
use crate::generalized_dual::GeneralizedDualSolver;
use crate::least_squares::{self, Cut};
use crate::outcome::RateKind;
use crate::rotation::SVD_MAX_ITER;
use crate::screw::Screw;
use nalgebra::{Matrix3, RealField, Rotation3, Unit, Vector3, Vector6};

/// The angle rates for an angular velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AngleRates<T> {
    /// `W` is regular: the unique rates.
    Regular([T; 3]),
    /// `W` is singular (smallest singular value at most `tol` times the largest).
    Singular {
        /// The minimum-norm least-squares rates.
        rates: [T; 3],
        /// Unit rates that produce no angular velocity (`W v = 0`): `rates + lambda v` give the
        /// same angular velocity.
        free: [T; 3],
        /// `|W rates - omega|`: the part of `omega` that no rates produce.
        residual: T,
    },
}

/// The columns of `W` (the joint axes at the configuration, space frame), in the order of the
/// angles.
pub fn axes_at<T: RealField + Copy>(
    axes: &[Unit<Vector3<T>>; 3],
    frame: Frame,
    angles: [T; 3],
) -> [Vector3<T>; 3] {
    let r = |i: usize| Rotation3::from_axis_angle(&axes[i], angles[i]);
    match frame {
        Frame::Intrinsic => {
            let r1 = r(0);
            let r12 = r1 * r(1);
            [
                axes[0].into_inner(),
                r1 * axes[1].into_inner(),
                r12 * axes[2].into_inner(),
            ]
        }
        Frame::Extrinsic => {
            let r3 = r(2);
            let r32 = r3 * r(1);
            [
                r32 * axes[0].into_inner(),
                r3 * axes[1].into_inner(),
                axes[2].into_inner(),
            ]
        }
    }
}

/// The angular velocity (space frame, or body frame with `body = true`) for angles and their
/// rates about the given axes and frame.
pub fn angular_velocity<T: RealField + Copy>(
    axes: &[Unit<Vector3<T>>; 3],
    frame: Frame,
    angles: [T; 3],
    rates: [T; 3],
    body: bool,
) -> Vector3<T> {
    let w = axes_at(axes, frame, angles);
    let omega = w[0] * rates[0] + w[1] * rates[1] + w[2] * rates[2];
    if body {
        crate::davenport::compose(axes, angles, frame).inverse() * omega
    } else {
        omega
    }
}

/// The angle rates for an angular velocity (space frame, or body frame with `body = true`);
/// `tol` decides singularity (relative to the largest singular value of `W`, whose columns are
/// unit vectors), for example [`crate::Tolerances::rank`].
pub fn angle_rates<T: RealField + Copy>(
    axes: &[Unit<Vector3<T>>; 3],
    frame: Frame,
    angles: [T; 3],
    omega: &Vector3<T>,
    body: bool,
    tol: T,
) -> AngleRates<T> {
    let omega_s = if body {
        crate::davenport::compose(axes, angles, frame) * omega
    } else {
        *omega
    };
    let w = axes_at(axes, frame, angles);
    let m = Matrix3::from_columns(&w);
    let Some(sol) = least_squares::min_norm3(&m, &omega_s, Cut::Relative(tol)) else {
        return singular_nan_free(&omega_s);
    };
    let x = sol.x;
    let rates = [x.x, x.y, x.z];
    if sol.singular {
        AngleRates::Singular {
            rates,
            free: [sol.null.x, sol.null.y, sol.null.z],
            residual: (m * x - omega_s).norm(),
        }
    } else {
        AngleRates::Regular(rates)
    }
}

#[cold]
fn singular_nan_free<T: RealField + Copy>(omega: &Vector3<T>) -> AngleRates<T> {
    // The SVD of a 3x3 matrix of unit columns always converges; this keeps the function total.
    // Zero rates leave the whole angular velocity unexplained: that is the residual, never a
    // claim of an exact answer.
    AngleRates::Singular {
        rates: [T::zero(); 3],
        free: [T::zero(), T::zero(), T::one()],
        residual: omega.norm(),
    }
}

/// The twist `(omega, v)` of `S_L1 S_L2 S_L3` for screws and their rates (`angle` = `theta'`,
/// `slide` = `d'`), in the space frame: `v` is the velocity of the body point at the origin.
pub fn twist<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    screws: &[Screw<T>; 3],
    rates: &[Screw<T>; 3],
) -> (Vector3<T>, Vector3<T>) {
    let lines = least_squares::joint_lines(&solver.lines(), screws);
    let mut omega = Vector3::zeros();
    let mut v = Vector3::zeros();
    for (i, (w, q)) in lines.w.iter().zip(&lines.q).enumerate() {
        omega += w * rates[i].angle;
        v += q.cross(w) * rates[i].angle + w * rates[i].slide;
    }
    (omega, v)
}

/// The joint rates for a twist: regular, or singular with the minimum-norm least-squares rates
/// (angle rates then slide rates in `rates`), the free direction and the residual.
pub fn joint_rates<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    screws: &[Screw<T>; 3],
    omega: &Vector3<T>,
    v: &Vector3<T>,
    tol: T,
) -> JointRates<T> {
    let lines = least_squares::joint_lines(&solver.lines(), screws);
    let jac = least_squares::twist_jacobian(&lines.w, &lines.q, &Vector3::zeros());
    // The Jacobian [[W, 0], [V, W]] is singular exactly when W is (det = det(W)^2), so W decides,
    // and when it is regular the block structure gives the transference: theta' = W^-1 omega, then
    // d' = W^-1 (v - V theta').
    let w = Matrix3::from_columns(&lines.w);
    let svd = crate::rotation::svd_input(&w)
        .and_then(|w| w.try_svd(false, false, crate::rotation::svd_eps(), SVD_MAX_ITER));
    let (wmax, wmin) = match svd {
        Some(svd) => (svd.singular_values.max(), svd.singular_values.min()),
        None => (T::one(), T::zero()),
    };
    if wmin > tol * wmax
        && let Some(lu_theta) = w.lu().solve(omega)
    {
        let vt = (0..3).fold(Vector3::zeros(), |acc, i| {
            acc + lines.q[i].cross(&lines.w[i]) * lu_theta[i]
        });
        if let Some(d) = w.lu().solve(&(v - vt)) {
            return JointRates::Regular(core::array::from_fn(|i| Screw::new(lu_theta[i], d[i])));
        }
    }
    let rhs = Vector6::new(omega.x, omega.y, omega.z, v.x, v.y, v.z);
    // The squared conditioning of W: cut at tol^2 relative.
    let Some(sol) = least_squares::min_norm6(&jac, &rhs, Cut::Relative(tol * tol)) else {
        // A failed solve explains nothing: the residual is the whole twist.
        return JointRates::Singular {
            rates: [Screw::new(T::zero(), T::zero()); 3],
            free: [Screw::new(T::zero(), T::zero()); 3],
            residual: rhs.norm(),
        };
    };
    let x = sol.x;
    let rates = core::array::from_fn(|i| Screw::new(x[i], x[i + 3]));
    let n = sol.null;
    JointRates::Singular {
        rates,
        free: core::array::from_fn(|i| Screw::new(n[i], n[i + 3])),
        residual: (jac * x - rhs).norm(),
    }
}

impl<T> AngleRates<T> {
    /// The kind of the answer.
    pub fn kind(&self) -> RateKind {
        match self {
            AngleRates::Regular(_) => RateKind::Regular,
            AngleRates::Singular { .. } => RateKind::Singular,
        }
    }
}

impl<T> JointRates<T> {
    /// The kind of the answer.
    pub fn kind(&self) -> RateKind {
        match self {
            JointRates::Regular(_) => RateKind::Regular,
            JointRates::Singular { .. } => RateKind::Singular,
        }
    }
}

/// The joint rates for a twist.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointRates<T> {
    /// The unique rates (`angle` = `theta'`, `slide` = `d'`).
    Regular([Screw<T>; 3]),
    /// The Jacobian is singular (coplanar or parallel joint axes).
    Singular {
        /// The minimum-norm least-squares rates.
        rates: [Screw<T>; 3],
        /// Unit rates producing no twist.
        free: [Screw<T>; 3],
        /// The part of the twist that no rates produce.
        residual: T,
    },
}
