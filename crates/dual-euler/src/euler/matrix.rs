//! Standard Euler angles from a rotation matrix: `atan2` of a hypotenuse and a diagonal entry for
//! the middle angle, of off-diagonal pairs for the outer ones, the third from the opposite 2x2
//! block next to a lock (module docs, "Accuracy"); branch-free lanes for the batch kernels.

use super::*;

/// Decomposes `m = R_i(a) R_j(b) R_k(c)` (`k = i` proper, else Tait-Bryan).
pub(super) fn from_matrix<T: RealField + Copy>(
    m: &Matrix3<T>,
    i: usize,
    j: usize,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    // Monomorphize the index arithmetic: the six (i, j) pairs.
    match (i, j) {
        (0, 1) => from_matrix_ij::<T, 0, 1>(m, tait_bryan, lock_tol),
        (0, 2) => from_matrix_ij::<T, 0, 2>(m, tait_bryan, lock_tol),
        (1, 0) => from_matrix_ij::<T, 1, 0>(m, tait_bryan, lock_tol),
        (1, 2) => from_matrix_ij::<T, 1, 2>(m, tait_bryan, lock_tol),
        (2, 0) => from_matrix_ij::<T, 2, 0>(m, tait_bryan, lock_tol),
        _ => from_matrix_ij::<T, 2, 1>(m, tait_bryan, lock_tol),
    }
}

#[inline(always)]
fn from_matrix_ij<T: RealField + Copy, const I: usize, const J: usize>(
    r: &Matrix3<T>,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    let at = |row: usize, col: usize| r[(row, col)];
    let (angles, lock) = if tait_bryan {
        matrix_lane::<Scalar, T, I, J, true>(at, lock_tol)
    } else {
        matrix_lane::<Scalar, T, I, J, false>(at, lock_tol)
    };
    if !lock {
        return Raw { angles, lock: None };
    }
    let l = 3 - I - J;
    let e: T = parity(I, J);
    let m = |row, col| reduced::<T, I, J>(at, tait_bryan, row, col);
    let cb = m(I, I);
    let (comb, v) = if cb > T::zero() {
        let sum = Scalar::atan2(e * (m(l, J) - m(J, l)), m(J, J) + m(l, l));
        (Combination::Sum, sum)
    } else {
        let diff = Scalar::atan2(e * (m(l, J) + m(J, l)), m(J, J) - m(l, l));
        (Combination::Difference, diff)
    };
    // Undo the Tait-Bryan reduction (see `matrix_lane`): a lock's combination flips when e = +1.
    let comb = if tait_bryan && e > T::zero() {
        comb.flipped()
    } else {
        comb
    };
    Raw {
        angles: [v, angles[1], T::zero()],
        lock: Some((comb, v)),
    }
}

/// Entry `(row, col)` of the matrix whose proper `IJI` decomposition gives the Tait-Bryan `IJK`
/// one: with `R_J(pi/2) e_K = e e_I`, `R R_J(pi/2) = R_I(a) R_J(b + pi/2) R_I(-e c)`. Only
/// columns move (`l = K`: column `l` becomes `e` column `I`, column `I` becomes `-e` column
/// `l`), so this is exact.
#[inline(always)]
fn reduced<T: RealField + Copy, const I: usize, const J: usize>(
    at: impl Fn(usize, usize) -> T,
    tait_bryan: bool,
    row: usize,
    col: usize,
) -> T {
    let l = 3 - I - J;
    let e: T = parity(I, J);
    if !tait_bryan {
        at(row, col)
    } else if col == l {
        at(row, I) * e
    } else if col == I {
        at(row, l) * -e
    } else {
        at(row, col)
    }
}

/// The regular closed form of `M = R_I(a) R_J(b) R_K(c)` (`K = I` proper, else Tait-Bryan,
/// `TB`), entries read through `at(row, col)`: the angles in product order, and whether
/// `sin b <= lock_tol` (a gimbal lock, where the angles are not the answer).
///
/// Written without branches (every case is a select) so that the batch kernels run it on many
/// rotations at once; the scalar path runs the same code, so both give the same bits. The
/// kernels run its halves ([`matrix_args`], the three `atan2`, [`matrix_finish`]) as separate
/// loops, which keeps each loop's registers few.
#[inline(always)]
pub(crate) fn matrix_lane<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    at: impl Fn(usize, usize) -> T,
    lock_tol: T,
) -> ([T; 3], bool) {
    let g = matrix_args::<T, I, J, TB>(at, lock_tol);
    let [(y0, x0), (y1, x1), (y2, x2)] = g.yx;
    let t = [A::atan2(y0, x0), A::atan2(y1, x1), A::atan2(y2, x2)];
    (
        matrix_finish::<T, I, J, TB>(t, g.direct, g.positive),
        g.lock,
    )
}

/// The first half of [`matrix_lane`]: the arguments `(y, x)` of its three `atan2` (of `b`, `a`
/// and `t`, from which `c` follows), the case of `c`, and the lock test.
pub(crate) struct MatrixArgs<T> {
    pub yx: [(T, T); 3],
    pub direct: bool,
    pub positive: bool,
    pub lock: bool,
}

#[inline(always)]
pub(crate) fn matrix_args<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    at: impl Fn(usize, usize) -> T,
    lock_tol: T,
) -> MatrixArgs<T> {
    let l = 3 - I - J;
    let e: T = parity(I, J);
    let m = |row, col| reduced::<T, I, J>(&at, TB, row, col);
    // Entries of a rotation are at most 1 in size: no overflow, and a sum of squares that
    // underflows is far inside the lock tolerance, so `sqrt` does what `hypot` would, cheaper.
    let (p, q) = (m(I, J), m(I, l));
    let sb = (p * p + q * q).sqrt();
    let cb = m(I, I);
    // Far from b = 0 and pi, c comes from row I; near them only a + c (cb > 0) or a - c is well
    // conditioned: then it is taken from the opposite 2x2 block.
    let half: T = nalgebra::convert(0.5);
    let direct = sb >= half;
    let positive = cb > T::zero();
    let (y, x) = if direct {
        (m(I, J), e * m(I, l))
    } else if positive {
        (e * (m(l, J) - m(J, l)), m(J, J) + m(l, l))
    } else {
        (e * (m(l, J) + m(J, l)), m(J, J) - m(l, l))
    };
    MatrixArgs {
        yx: [(sb, cb), (m(J, I), -e * m(l, I)), (y, x)],
        direct,
        positive,
        lock: sb <= lock_tol,
    }
}

/// [`Convention::regular_sets`] for a convention whose angles are stored in reverse product order
/// (`EXTRINSIC`) and whose axes are proper (`PROPER`).
#[inline(always)]
pub(crate) fn regular_sets<T: RealField + Copy, const EXTRINSIC: bool, const PROPER: bool>(
    angles: [T; 3],
) -> [[T; 3]; 2] {
    let [a, b, c] = if EXTRINSIC {
        [angles[2], angles[1], angles[0]]
    } else {
        angles
    };
    let pi = T::pi();
    let middle = if PROPER { -b } else { wrap_near(pi - b) };
    [[a, b, c], [wrap_near(a + pi), middle, wrap_near(c + pi)]]
}

/// The second half of [`matrix_lane`]: the angles from the three `atan2` `[b, a, t]`.
#[inline(always)]
pub(crate) fn matrix_finish<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    [b, a, t]: [T; 3],
    direct: bool,
    positive: bool,
) -> [T; 3] {
    let e: T = parity(I, J);
    let c = if direct {
        t
    } else if positive {
        wrap_near(t - a)
    } else {
        wrap_near(a - t)
    };
    if TB {
        // Undo the reduction: b = b' - pi/2, c = -e c'.
        [a, b - T::frac_pi_2(), -e * c]
    } else {
        [a, b, c]
    }
}
