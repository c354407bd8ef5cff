//! The fast lanes' acceptance: which inputs the branch-free closed form may answer, by a test
//! stricter than the scalar path's own by [`ACCEPT_MARGIN_ULPS`].

use crate::rotation::orthonormal_to_rounding;
use crate::tolerance::Tolerances;
use nalgebra::RealField;

/// How much stricter than the scalar check the fast lanes' acceptance is, in `eps`: the
/// orthonormality deviation and the determinant are summed in another order here, which moves
/// them by a few `eps` at most; inputs within this margin of a threshold go to the scalar path.
pub(super) const ACCEPT_MARGIN_ULPS: f64 = 16.0;

/// The thresholds of the fast lanes' rotation check.
#[derive(Clone, Copy)]
pub(super) struct Accept<T> {
    pub(super) deviation: T,
    pub(super) determinant: T,
}

impl<T: RealField + Copy> Accept<T> {
    /// Stricter than [`check_rotation_named`](crate::rotation::check_rotation_named) by the margin, and only for matrices it returns
    /// unchanged (orthonormal to rounding).
    pub(super) fn rotation(tol: &Tolerances<T>) -> Self {
        let margin = T::default_epsilon() * nalgebra::convert(ACCEPT_MARGIN_ULPS);
        Accept {
            deviation: orthonormal_to_rounding::<T>().min(tol.orthonormality) - margin,
            determinant: tol.determinant - margin,
        }
    }

    /// Stricter than [`check_unit_quaternion_named`](crate::rotation::check_unit_quaternion_named) by the margin.
    pub(super) fn quaternion(tol: &Tolerances<T>) -> Self {
        let margin = T::default_epsilon() * nalgebra::convert(ACCEPT_MARGIN_ULPS);
        Accept {
            deviation: tol.unit_norm - margin,
            determinant: T::zero(),
        }
    }
}

/// Whether the row-major `m` passes the rotation check unchanged, with the margin. Every
/// comparison is false for NaN, and an infinite entry makes a deviation infinite or NaN.
#[inline(always)]
pub(super) fn rotation_lane<T: RealField + Copy>(m: &[T; 9], accept: Accept<T>) -> bool {
    let one = T::one();
    let dot = |a: usize, b: usize| m[a] * m[b] + m[3 + a] * m[3 + b] + m[6 + a] * m[6 + b];
    let small = |x: T| x.abs() <= accept.deviation;
    let det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
        + m[2] * (m[3] * m[7] - m[4] * m[6]);
    small(dot(0, 0) - one)
        & small(dot(1, 1) - one)
        & small(dot(2, 2) - one)
        & small(dot(0, 1))
        & small(dot(0, 2))
        & small(dot(1, 2))
        & ((det - one).abs() <= accept.determinant)
}
