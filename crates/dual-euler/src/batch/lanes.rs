//! The lane kernels of the per-item batch entry points.
//!
//! Inputs are taken [`BLOCK`] at a time and transposed so that each matrix entry has its own
//! array. The branch-free closed form ([`crate::euler::matrix_lane`],
//! [`crate::euler::quaternion_lane`], [`DavenportSolver::regular_lane`]) and a branch-free
//! acceptance test then run over the whole block as one loop without calls, which the compiler
//! turns into vector code for the instruction set [`super::dispatch`] compiled it for. The lanes
//! the closed form does not answer (gimbal locks, double roots, inputs that need checking,
//! projecting or rejecting) are handed to the scalar path, one by one.
//!
//! The fast lanes run the same code the scalar path runs, and every threshold they test is
//! either the scalar path's own (the lock and fold tests, on the same bits) or stricter than it
//! by [`ACCEPT_MARGIN_ULPS`] (the rotation check, whose sums are formed in another order here):
//! kinds and angles are those of the scalar path, bit for bit.

// The lane index runs over several arrays at once (one per matrix entry): an index loop is the
// clearest form, and the one the vectorizer reads best.
#![allow(clippy::needless_range_loop)]

use crate::angle::{Arctan, Lanes};
use crate::davenport::{Davenport, DavenportSolver};
use crate::euler::{
    Convention, EulerAngles, matrix_args, matrix_finish, quaternion_args, quaternion_finish,
    quaternion_lock,
};
use crate::outcome::Kind;
use crate::rotation::{check_rotation_named, check_unit_quaternion_named, orthonormal_to_rounding};
use crate::tolerance::Tolerances;
use nalgebra::{Matrix3, Quaternion, RealField};

/// Inputs per block: enough lanes for every vector width, small enough for the transposed block
/// (9 arrays in, 6 out) to stay in the L1 cache.
pub(super) const BLOCK: usize = 64;

/// How much stricter than the scalar check the fast lanes' acceptance is, in `eps`: the
/// orthonormality deviation and the determinant are summed in another order here, which moves
/// them by a few `eps` at most; inputs within this margin of a threshold go to the scalar path.
const ACCEPT_MARGIN_ULPS: f64 = 16.0;

/// The thresholds of the fast lanes' rotation check.
#[derive(Clone, Copy)]
struct Accept<T> {
    deviation: T,
    determinant: T,
}

impl<T: RealField + Copy> Accept<T> {
    /// Stricter than [`check_rotation_named`] by the margin, and only for matrices it returns
    /// unchanged (orthonormal to rounding).
    fn rotation(tol: &Tolerances<T>) -> Self {
        let margin = T::default_epsilon() * nalgebra::convert(ACCEPT_MARGIN_ULPS);
        Accept {
            deviation: orthonormal_to_rounding::<T>().min(tol.orthonormality) - margin,
            determinant: tol.determinant - margin,
        }
    }

    /// Stricter than [`check_unit_quaternion_named`] by the margin.
    fn quaternion(tol: &Tolerances<T>) -> Self {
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
fn rotation_lane<T: RealField + Copy>(m: &[T; 9], accept: Accept<T>) -> bool {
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

/// Transposes up to [`BLOCK`] inputs into one array per entry (the rest stays zero: those
/// lanes are computed and ignored).
#[inline(always)]
fn transpose<T: RealField + Copy, const N: usize>(items: &[[T; N]]) -> [[T; BLOCK]; N] {
    let mut soa = [[T::zero(); BLOCK]; N];
    for (k, item) in items.iter().enumerate() {
        for (e, x) in item.iter().enumerate() {
            soa[e][k] = *x;
        }
    }
    soa
}

/// `atan2` of every lane of `N` arrays of arguments, as one tight loop each.
#[inline(always)]
fn atan2_block<T: RealField + Copy, const N: usize>(
    ys: &[[T; BLOCK]; N],
    xs: &[[T; BLOCK]; N],
) -> [[T; BLOCK]; N] {
    let mut ts = [[T::zero(); BLOCK]; N];
    for i in 0..N {
        for k in 0..BLOCK {
            ts[i][k] = Lanes::atan2(ys[i][k], xs[i][k]);
        }
    }
    ts
}

/// Both sets of every lane of a block, and which lanes they answer.
struct Sets<T> {
    sets: [[T; BLOCK]; 6],
    fast: [bool; BLOCK],
}

impl<T: RealField + Copy> Sets<T> {
    fn new() -> Self {
        Sets {
            sets: [[T::zero(); BLOCK]; 6],
            fast: [false; BLOCK],
        }
    }

    #[inline(always)]
    fn store(&mut self, k: usize, [p, a]: [[T; 3]; 2], fast: bool) {
        for e in 0..3 {
            self.sets[e][k] = p[e];
            self.sets[3 + e][k] = a[e];
        }
        self.fast[k] = fast;
    }

    #[inline(always)]
    fn get(&self, k: usize) -> [[T; 3]; 2] {
        let s = &self.sets;
        [[s[0][k], s[1][k], s[2][k]], [s[3][k], s[4][k], s[5][k]]]
    }
}

fn nan_sets<T: RealField + Copy>() -> [[T; 3]; 2] {
    [[nalgebra::convert(f64::NAN); 3]; 2]
}

fn euler_outcome<T: RealField + Copy>(e: EulerAngles<T>) -> ([[T; 3]; 2], Kind) {
    match e {
        EulerAngles::Regular { primary, alternate } => ([primary, alternate], Kind::Regular),
        EulerAngles::GimbalLock(l) => ([l.representative; 2], Kind::GimbalLock),
    }
}

/// The scalar path for one matrix: checked, decomposed, or invalid.
fn euler_scalar<T: RealField + Copy>(
    conv: Convention,
    m: &[T; 9],
    tol: &Tolerances<T>,
) -> ([[T; 3]; 2], Kind) {
    match check_rotation_named(&Matrix3::from_row_slice(m), "rotation matrix", tol) {
        Ok(r) => euler_outcome(conv.decompose_with(&r, tol)),
        Err(_) => (nan_sets(), Kind::Invalid),
    }
}

/// `[w, x, y, z]` of a stored quaternion.
#[inline(always)]
fn wxyz<T: Copy>(q: &[T; 4], scalar_first: bool) -> [T; 4] {
    if scalar_first {
        *q
    } else {
        [q[3], q[0], q[1], q[2]]
    }
}

fn euler_quaternion_scalar<T: RealField + Copy>(
    conv: Convention,
    q: &[T; 4],
    scalar_first: bool,
    tol: &Tolerances<T>,
) -> ([[T; 3]; 2], Kind) {
    let [w, x, y, z] = wxyz(q, scalar_first);
    match check_unit_quaternion_named(&Quaternion::new(w, x, y, z), "quaternion", tol) {
        Ok(u) => euler_outcome(conv.decompose_quaternion_with(&u, tol)),
        Err(_) => (nan_sets(), Kind::Invalid),
    }
}

/// `f::<T, I, J, TB>(args)` for the product axes `I, J` of `conv` and whether it is Tait-Bryan:
/// the twelve specializations of the closed forms.
macro_rules! specialized {
    ($conv:expr, $f:ident::<$t:ty>($($arg:expr),*)) => {
        match $conv.lane_parameters() {
            (0, 1, false) => $f::<$t, 0, 1, false>($($arg),*),
            (0, 2, false) => $f::<$t, 0, 2, false>($($arg),*),
            (1, 0, false) => $f::<$t, 1, 0, false>($($arg),*),
            (1, 2, false) => $f::<$t, 1, 2, false>($($arg),*),
            (2, 0, false) => $f::<$t, 2, 0, false>($($arg),*),
            (2, 1, false) => $f::<$t, 2, 1, false>($($arg),*),
            (0, 1, true) => $f::<$t, 0, 1, true>($($arg),*),
            (0, 2, true) => $f::<$t, 0, 2, true>($($arg),*),
            (1, 0, true) => $f::<$t, 1, 0, true>($($arg),*),
            (1, 2, true) => $f::<$t, 1, 2, true>($($arg),*),
            (2, 0, true) => $f::<$t, 2, 0, true>($($arg),*),
            // The product axes of a convention are distinct: (2, 1) is all that is left.
            _ => $f::<$t, 2, 1, true>($($arg),*),
        }
    };
}

/// Euler angles of row-major matrices, per item (see [`super::euler_each`]); `tol` validated.
#[inline(always)]
pub(super) fn euler<T: RealField + Copy>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
) {
    specialized!(conv, euler_ij::<T>(conv, rotations, tol, out, kinds))
}

#[inline(always)]
fn euler_ij<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
) {
    let accept = Accept::rotation(tol);
    let lock_tol = tol.gimbal_lock;
    let blocks = rotations
        .chunks(BLOCK)
        .zip(out.chunks_mut(BLOCK))
        .zip(kinds.chunks_mut(BLOCK));
    for ((ms, out), kinds) in blocks {
        let soa = transpose(ms);
        // Three loops (the arguments, the atan2, the angles) rather than one: the single loop
        // spilled registers (1e6 ZXZ matrices with AVX-512: 66 ns per matrix, 55 as three).
        let mut ys = [[T::zero(); BLOCK]; 3];
        let mut xs = [[T::zero(); BLOCK]; 3];
        let mut case = [[false; BLOCK]; 2];
        let mut fast = [false; BLOCK];
        for k in 0..BLOCK {
            let m: [T; 9] = core::array::from_fn(|e| soa[e][k]);
            let g = matrix_args::<T, I, J, TB>(|r, c| m[3 * r + c], lock_tol);
            for i in 0..3 {
                (ys[i][k], xs[i][k]) = g.yx[i];
            }
            case[0][k] = g.direct;
            case[1][k] = g.positive;
            fast[k] = rotation_lane(&m, accept) & !g.lock;
        }
        let ts = atan2_block(&ys, &xs);
        let mut sets = Sets::new();
        for k in 0..BLOCK {
            let t = [ts[0][k], ts[1][k], ts[2][k]];
            let angles = matrix_finish::<T, I, J, TB>(t, case[0][k], case[1][k]);
            sets.store(k, conv.regular_sets(angles), fast[k]);
        }
        for (k, m) in ms.iter().enumerate() {
            (out[k], kinds[k]) = if sets.fast[k] {
                (sets.get(k), Kind::Regular)
            } else {
                euler_scalar(conv, m, tol)
            };
        }
    }
}

/// Euler angles of quaternions (`[x, y, z, w]`, or `[w, x, y, z]` when `scalar_first`), per
/// item (see [`super::euler_quaternions_each`]); `tol` validated.
#[inline(always)]
pub(super) fn euler_quaternions<T: RealField + Copy>(
    conv: Convention,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    tol: &Tolerances<T>,
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
) {
    specialized!(
        conv,
        euler_quaternions_ij::<T>(conv, quaternions, scalar_first, tol, out, kinds)
    )
}

#[inline(always)]
fn euler_quaternions_ij<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    conv: Convention,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    tol: &Tolerances<T>,
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
) {
    let accept = Accept::quaternion(tol);
    let lock_tol = tol.gimbal_lock;
    let blocks = quaternions
        .chunks(BLOCK)
        .zip(out.chunks_mut(BLOCK))
        .zip(kinds.chunks_mut(BLOCK));
    for ((qs, out), kinds) in blocks {
        let soa = transpose(qs);
        // Three loops, as for matrices. The two block loops are written out twice on purpose:
        // one generic loop over a trait for both closed forms cost the matrix kernel 37%
        // (AVX-512, 1e6 ZXZ matrices: 72.6 against 53.0 ms in the same minutes).
        let mut ys = [[T::zero(); BLOCK]; 3];
        let mut xs = [[T::zero(); BLOCK]; 3];
        let mut fast = [false; BLOCK];
        for k in 0..BLOCK {
            let q = wxyz(&core::array::from_fn(|e| soa[e][k]), scalar_first);
            let norm = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
            let unit = (norm - T::one()).abs() <= accept.deviation;
            let (yx, sin_mid) = quaternion_args::<T, I, J, TB>(q);
            for i in 0..3 {
                (ys[i][k], xs[i][k]) = yx[i];
            }
            fast[k] = unit & !quaternion_lock(sin_mid, lock_tol);
        }
        let ts = atan2_block(&ys, &xs);
        let mut sets = Sets::new();
        for k in 0..BLOCK {
            let angles = quaternion_finish::<T, I, J, TB>([ts[0][k], ts[1][k], ts[2][k]]);
            sets.store(k, conv.regular_sets(angles), fast[k]);
        }
        for (k, q) in qs.iter().enumerate() {
            (out[k], kinds[k]) = if sets.fast[k] {
                (sets.get(k), Kind::Regular)
            } else {
                euler_quaternion_scalar(conv, q, scalar_first, tol)
            };
        }
    }
}

/// The stored outcome of a Davenport decomposition: both slots, kind, residual.
pub(super) fn davenport_outcome<T: RealField + Copy>(d: Davenport<T>) -> ([[T; 3]; 2], Kind, T) {
    match d {
        Davenport::Regular { sets } => (sets, Kind::Regular, T::zero()),
        Davenport::DoubleRoot { set } => ([set; 2], Kind::DoubleRoot, T::zero()),
        Davenport::GimbalLock(l) => ([l.representative; 2], Kind::GimbalLock, T::zero()),
        Davenport::Unreachable { nearest, residual } => ([nearest; 2], Kind::Unreachable, residual),
    }
}

/// Davenport angles of row-major matrices, per item (see [`super::davenport_each`]).
#[inline(always)]
pub(super) fn davenport<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    rotations: &[[T; 9]],
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) {
    let accept = Accept::rotation(solver.tolerances());
    let blocks = rotations
        .chunks(BLOCK)
        .zip(out.chunks_mut(BLOCK))
        .zip(kinds.chunks_mut(BLOCK))
        .zip(residuals.chunks_mut(BLOCK));
    for (((ms, out), kinds), residuals) in blocks {
        let soa = transpose(ms);
        let mut sets = Sets::new();
        let mut needs_refit = [false; BLOCK];
        // As for Euler angles: the arguments, their atan2 and the sets as separate loops.
        let mut ys = [[T::zero(); BLOCK]; 6];
        let mut xs = [[T::zero(); BLOCK]; 6];
        let mut fast = [false; BLOCK];
        for k in 0..BLOCK {
            let m: [T; 9] = core::array::from_fn(|e| soa[e][k]);
            let (z, lane) = solver.regular_args::<false>(|r, c| m[3 * r + c]);
            for i in 0..6 {
                (xs[i][k], ys[i][k]) = z[i / 3][i % 3];
            }
            let ok = rotation_lane(&m, accept) & lane.regular;
            fast[k] = ok & !lane.near_lock;
            needs_refit[k] = ok & lane.near_lock;
        }
        let ts = atan2_block(&ys, &xs);
        for k in 0..BLOCK {
            let first = solver.order([ts[0][k], ts[1][k], ts[2][k]]);
            let second = solver.order([ts[3][k], ts[4][k], ts[5][k]]);
            sets.store(k, [first, second], fast[k]);
        }
        // The lanes that need `a3` refitted, compacted (a separate loop: the running count
        // would stop the one above from vectorizing) and run again with the refit.
        let mut near = [0usize; BLOCK];
        let mut count = 0;
        for k in 0..ms.len() {
            near[count] = k;
            count += usize::from(needs_refit[k]);
        }
        let mut refit = Sets::new();
        let picked: [[T; BLOCK]; 9] = core::array::from_fn(|e| {
            core::array::from_fn(|j| {
                if j < count {
                    soa[e][near[j]]
                } else {
                    T::zero()
                }
            })
        });
        for j in 0..count {
            let m: [T; 9] = core::array::from_fn(|e| picked[e][j]);
            let (both, _) = solver.regular_lane::<Lanes, true>(|r, c| m[3 * r + c]);
            refit.store(j, both, true);
        }
        for j in 0..count {
            let k = near[j];
            sets.store(k, refit.get(j), true);
        }
        for (k, m) in ms.iter().enumerate() {
            (out[k], kinds[k], residuals[k]) = if sets.fast[k] {
                (sets.get(k), Kind::Regular, T::zero())
            } else {
                match solver.decompose_matrix(&Matrix3::from_row_slice(m)) {
                    Ok(d) => davenport_outcome(d),
                    Err(_) => (nan_sets(), Kind::Invalid, nalgebra::convert(f64::NAN)),
                }
            };
        }
    }
}
