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
use crate::rotation::SVD_MAX_ITER;
use crate::screw::Screw;
use nalgebra::{Matrix3, Matrix6, RealField, Rotation3, Unit, Vector3, Vector6};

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
/// unit vectors), for example [`crate::Tolerances::parallel`].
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
    let Some(svd) = m.try_svd(true, true, T::default_epsilon(), SVD_MAX_ITER) else {
        return singular_nan_free(&omega_s);
    };
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return singular_nan_free(&omega_s);
    };
    let s = svd.singular_values;
    let cut = tol * s[0];
    let mut x = Vector3::zeros();
    for i in 0..3 {
        if s[i] > cut {
            x += v_t.row(i).transpose() * (u.column(i).dot(&omega_s) / s[i]);
        }
    }
    let rates = [x.x, x.y, x.z];
    if s[2] > cut {
        AngleRates::Regular(rates)
    } else {
        let v = v_t.row(2);
        AngleRates::Singular {
            rates,
            free: [v[0], v[1], v[2]],
            residual: (m * x - omega_s).norm(),
        }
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

/// The joint lines `(w_i, q_i)` of a screw decomposition at a configuration, in the space frame.
fn lines_at<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    screws: &[Screw<T>; 3],
) -> [(Vector3<T>, Vector3<T>); 3] {
    let [l1, l2, l3] = solver.lines();
    let s1 = l1.motion(screws[0]);
    let s12 = s1 * l2.motion(screws[1]);
    [
        (l1.direction().into_inner(), l1.point()),
        (
            s1.rotation * l2.direction().into_inner(),
            s1.transform_point(&l2.point().into()).coords,
        ),
        (
            s12.rotation * l3.direction().into_inner(),
            s12.transform_point(&l3.point().into()).coords,
        ),
    ]
}

/// The twist `(omega, v)` of `S_L1 S_L2 S_L3` for screws and their rates (`angle` = `theta'`,
/// `slide` = `d'`), in the space frame: `v` is the velocity of the body point at the origin.
pub fn twist<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    screws: &[Screw<T>; 3],
    rates: &[Screw<T>; 3],
) -> (Vector3<T>, Vector3<T>) {
    let mut omega = Vector3::zeros();
    let mut v = Vector3::zeros();
    for (i, (w, q)) in lines_at(solver, screws).iter().enumerate() {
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
    let lines = lines_at(solver, screws);
    let mut jac = Matrix6::zeros();
    for (i, (w, q)) in lines.iter().enumerate() {
        let m = q.cross(w);
        for k in 0..3 {
            jac[(k, i)] = w[k];
            jac[(k + 3, i)] = m[k];
            jac[(k + 3, i + 3)] = w[k];
        }
    }
    // The Jacobian [[W, 0], [V, W]] is singular exactly when W is (det = det(W)^2), so W decides,
    // and when it is regular the block structure gives the transference: theta' = W^-1 omega, then
    // d' = W^-1 (v - V theta').
    let w = Matrix3::from_columns(&[lines[0].0, lines[1].0, lines[2].0]);
    let (wmax, wmin) = match w.try_svd(false, false, T::default_epsilon(), SVD_MAX_ITER) {
        Some(svd) => (svd.singular_values.max(), svd.singular_values.min()),
        None => (T::one(), T::zero()),
    };
    if wmin > tol * wmax
        && let Some(lu_theta) = w.lu().solve(omega)
    {
        let vt = lines
            .iter()
            .enumerate()
            .fold(Vector3::zeros(), |acc, (i, (wi, q))| {
                acc + q.cross(wi) * lu_theta[i]
            });
        if let Some(d) = w.lu().solve(&(v - vt)) {
            return JointRates::Regular(core::array::from_fn(|i| Screw::new(lu_theta[i], d[i])));
        }
    }
    let rhs = Vector6::new(omega.x, omega.y, omega.z, v.x, v.y, v.z);
    let svd = jac.try_svd(true, true, T::default_epsilon(), SVD_MAX_ITER);
    let Some((Some(u), Some(v_t), s)) = svd.map(|svd| (svd.u, svd.v_t, svd.singular_values)) else {
        // A failed solve explains nothing: the residual is the whole twist.
        return JointRates::Singular {
            rates: [Screw::new(T::zero(), T::zero()); 3],
            free: [Screw::new(T::zero(), T::zero()); 3],
            residual: rhs.norm(),
        };
    };
    // The squared conditioning of W: cut at tol^2 relative.
    let cut = tol * tol * s[0];
    let mut x = Vector6::zeros();
    for i in 0..6 {
        if s[i] > cut {
            x += v_t.row(i).transpose() * (u.column(i).dot(&rhs) / s[i]);
        }
    }
    let rates = core::array::from_fn(|i| Screw::new(x[i], x[i + 3]));
    let n = v_t.row(5);
    JointRates::Singular {
        rates,
        free: core::array::from_fn(|i| Screw::new(n[i], n[i + 3])),
        residual: (jac * x - rhs).norm(),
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
