//! Standard Euler angles from a unit quaternion (Bernardes and Viollet 2022, as in SciPy);
//! branch-free lanes for the batch kernels.

use super::*;

/// Decomposes the rotation of `q` as `R_i(a) R_j(b) R_k(c)` by Bernardes and Viollet (2022).
pub(super) fn from_quaternion<T: RealField + Copy>(
    q: &Quaternion<T>,
    i: usize,
    j: usize,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    // Monomorphize the index arithmetic, as for matrices.
    let wxyz = [q.w, q.i, q.j, q.k];
    match (i, j, tait_bryan) {
        (0, 1, false) => from_quaternion_ij::<T, 0, 1, false>(wxyz, lock_tol),
        (0, 2, false) => from_quaternion_ij::<T, 0, 2, false>(wxyz, lock_tol),
        (1, 0, false) => from_quaternion_ij::<T, 1, 0, false>(wxyz, lock_tol),
        (1, 2, false) => from_quaternion_ij::<T, 1, 2, false>(wxyz, lock_tol),
        (2, 0, false) => from_quaternion_ij::<T, 2, 0, false>(wxyz, lock_tol),
        (2, 1, false) => from_quaternion_ij::<T, 2, 1, false>(wxyz, lock_tol),
        (0, 1, true) => from_quaternion_ij::<T, 0, 1, true>(wxyz, lock_tol),
        (0, 2, true) => from_quaternion_ij::<T, 0, 2, true>(wxyz, lock_tol),
        (1, 0, true) => from_quaternion_ij::<T, 1, 0, true>(wxyz, lock_tol),
        (1, 2, true) => from_quaternion_ij::<T, 1, 2, true>(wxyz, lock_tol),
        (2, 0, true) => from_quaternion_ij::<T, 2, 0, true>(wxyz, lock_tol),
        _ => from_quaternion_ij::<T, 2, 1, true>(wxyz, lock_tol),
    }
}

#[inline(always)]
fn from_quaternion_ij<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    wxyz: [T; 4],
    lock_tol: T,
) -> Raw<T> {
    let (angles, lock) = quaternion_lane::<Scalar, T, I, J, TB>(wxyz, lock_tol);
    if !lock {
        return Raw { angles, lock: None };
    }
    let QuaternionParts {
        plus,
        minus,
        mid,
        sign,
    } = quaternion_parts::<Scalar, T, I, J, TB>(wxyz);
    let two: T = nalgebra::convert(2.0);
    let lock = if mid < T::frac_pi_2() {
        (Combination::Sum, wrap(two * plus))
    } else {
        (Combination::Difference, wrap(two * minus))
    };
    // a was scaled by `sign` (Tait-Bryan): a +- c = v becomes a -+ c = -v when sign = -1.
    let lock = if TB && sign < T::zero() {
        (lock.0.flipped(), -lock.1)
    } else {
        lock
    };
    Raw {
        angles,
        lock: Some(lock),
    }
}

/// The half-angle sums of Bernardes and Viollet, before the Tait-Bryan shift.
struct QuaternionParts<T> {
    plus: T,
    minus: T,
    /// The middle angle of the proper sequence.
    mid: T,
    /// The parity of the extrinsic axes (`+-1`).
    sign: T,
}

#[inline(always)]
fn quaternion_terms<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    [w, x, y, z]: [T; 4],
) -> ((T, T, T, T), T) {
    let (i, j, tait_bryan) = (I, J, TB);
    // Bernardes-Viollet is stated for the extrinsic sequence (first rotation rightmost):
    // R = R_i(a) R_j(b) R_k(c) is extrinsic k, j, i with angles (c, b, a).
    let (ei, ej) = if tait_bryan { (3 - i - j, j) } else { (i, j) };
    let ek = if tait_bryan { i } else { 3 - ei - ej };
    let v = [x, y, z];
    let sign: T = parity(ei, ej);
    let terms = if tait_bryan {
        (
            w - v[ej],
            v[ei] + v[ek] * sign,
            v[ej] + w,
            v[ek] * sign - v[ei],
        )
    } else {
        (w, v[ei], v[ej], v[ek] * sign)
    };
    (terms, sign)
}

#[inline(always)]
fn quaternion_parts<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
) -> QuaternionParts<T> {
    let ([(y0, x0), (y1, x1), (y2, x2)], _) = quaternion_args::<T, I, J, TB>(wxyz);
    let (_, sign) = quaternion_terms::<T, I, J, TB>(wxyz);
    let two: T = nalgebra::convert(2.0);
    QuaternionParts {
        plus: A::atan2(y0, x0),
        minus: A::atan2(y1, x1),
        mid: two * A::atan2(y2, x2),
        sign,
    }
}

/// The first half of [`quaternion_lane`]: the arguments `(y, x)` of its three `atan2` (the
/// half-angle sums `plus`, `minus` and half the middle angle) and the middle angle's sine.
#[inline(always)]
pub(crate) fn quaternion_args<
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
) -> ([(T, T); 3], T) {
    let ((a, b, c, d), _) = quaternion_terms::<T, I, J, TB>(wxyz);
    // |a|, |b|, |c|, |d| <= 2: as for matrices, `sqrt` of the sum of squares is safe here.
    let h_cd = (c * c + d * d).sqrt();
    let h_ab = (a * a + b * b).sqrt();
    let two: T = nalgebra::convert(2.0);
    // sin(mid) = 2 sin(mid/2) cos(mid/2).
    let sin_mid = two * h_cd * h_ab / (h_cd * h_cd + h_ab * h_ab);
    ([(b, a), (d, c), (h_cd, h_ab)], sin_mid)
}

/// Whether a middle angle's sine is a lock: written `!(>)` so that NaN counts as one (the
/// scalar path's test before the lanes).
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub(crate) fn quaternion_lock<T: RealField + Copy>(sin_mid: T, lock_tol: T) -> bool {
    !(sin_mid > lock_tol)
}

/// The second half of [`quaternion_lane`]: the angles in product order from the three `atan2`.
#[inline(always)]
pub(crate) fn quaternion_finish<
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    [plus, minus, half_mid]: [T; 3],
) -> [T; 3] {
    let two: T = nalgebra::convert(2.0);
    let mut mid = two * half_mid;
    // Product order: a = theta_3 = plus + minus, c = theta_1 = plus - minus.
    let (mut a, c) = (plus + minus, plus - minus);
    if TB {
        // The parity of the extrinsic axes of the reduction (see `quaternion_terms`).
        let (ei, ej) = (3 - I - J, J);
        let sign: T = parity(ei, ej);
        a *= sign;
        mid -= T::frac_pi_2();
    }
    [wrap_near(a), mid, wrap_near(c)]
}

/// The regular case of [`from_quaternion`] for one quaternion `[w, x, y, z]`, without branches
/// (see [`super::matrix::matrix_lane`]): the angles in product order and whether the middle angle's sine is at
/// most `lock_tol` (a lock, where the angles are not the answer). The kernels run its halves
/// ([`quaternion_args`], the `atan2`, [`quaternion_finish`]) as separate loops.
#[inline(always)]
pub(crate) fn quaternion_lane<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
    lock_tol: T,
) -> ([T; 3], bool) {
    let ([(y0, x0), (y1, x1), (y2, x2)], sin_mid) = quaternion_args::<T, I, J, TB>(wxyz);
    let t = [A::atan2(y0, x0), A::atan2(y1, x1), A::atan2(y2, x2)];
    (
        quaternion_finish::<T, I, J, TB>(t),
        quaternion_lock(sin_mid, lock_tol),
    )
}
