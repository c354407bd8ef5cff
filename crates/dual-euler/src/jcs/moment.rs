//! A net joint moment (or force) in the joint's axes.
//!
//! # The equations
//! With the joint axes `e1`, `e2`, `e3` (unit, not orthogonal), a moment `M` given in the lab
//! frame has
//! - non-orthogonal components `m` with `M = m1 e1 + m2 e2 + m3 e3` (Desroches, Cheze and
//!   Dumas 2010, J. Biomech. Eng. 132:114503): `m = E^-1 M`, `E = [e1 e2 e3]`;
//! - orthogonal projections `p_i = M . e_i` (O'Reilly et al. 2013, J. Biomech. Eng.
//!   135:114504), the ones conjugate to the angle rates: with the relative angular velocity
//!   `omega = rate_1 e1 + rate_2 e2 + rate_3 e3`, the power is
//!   `M . omega = sum_i p_i rate_i`.

use nalgebra::{Matrix3, Vector3};

/// The two readings of a moment in a joint's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentComponents {
    /// `m` with `M = sum m_i e_i`; NaN when the axes are coplanar (a lock: `e1 = +-e3`).
    pub nonorthogonal: [f64; 3],
    /// `M . e_i`.
    pub orthogonal: [f64; 3],
}

/// `moment` (lab frame) in the joint axes `axes` ([`super::JointAngles::axes`]).
pub fn moment_components(axes: &[Vector3<f64>; 3], moment: &Vector3<f64>) -> MomentComponents {
    let e = Matrix3::from_columns(axes);
    // |det E| is the volume of the axes' parallelepiped: zero at a lock.
    let nonorthogonal = match e.try_inverse() {
        Some(inv) if e.determinant().abs() > 1e-12 => (inv * moment).into(),
        _ => [f64::NAN; 3],
    };
    MomentComponents {
        nonorthogonal,
        orthogonal: core::array::from_fn(|i| axes[i].dot(moment)),
    }
}
