//! The lane kernels of the per-item batch entry points.
//!
//! Inputs are taken [`BLOCK`] at a time and transposed so that each matrix entry has its own
//! array. The branch-free closed form (`euler::matrix::matrix_lane`,
//! `euler::quaternion::quaternion_lane`, [`DavenportSolver::regular_lane`]) and a branch-free
//! acceptance test then run over the whole block as one loop without calls, which the compiler
//! turns into vector code for the instruction set [`super::dispatch`] compiled it for. The lanes
//! the closed form does not answer (gimbal locks, double roots, inputs that need checking,
//! projecting or rejecting) are handed to the scalar path, one by one. While a block computes,
//! the next block's inputs and outputs are fetched into the cache in parts ([`Ahead`]); a block
//! of fewer than [`VECTOR_FROM`] items goes to the scalar path whole.
//!
//! The fast lanes run the same code the scalar path runs, and every threshold they test is
//! either the scalar path's own (the lock and fold tests, on the same bits) or stricter than it
//! by [`accept::ACCEPT_MARGIN_ULPS`] (the rotation check, whose sums are formed in another order here):
//! kinds and angles are those of the scalar path, bit for bit.

// The lane index runs over several arrays at once (one per matrix entry): an index loop is the
// clearest form, and the one the vectorizer reads best.
#![allow(clippy::needless_range_loop)]

mod accept;
mod prefetch;

use super::EulerOutput;
use crate::angle::{Arctan, Lanes};
use crate::davenport::{Davenport, DavenportSolver};
use crate::euler::{
    Convention, EulerAngles, matrix_args, matrix_finish, quaternion_args, quaternion_finish,
    quaternion_lock, regular_sets,
};
use crate::outcome::{Frame, Kind};
use crate::rotation::{check_rotation_named, check_unit_quaternion_named};
use crate::tolerance::Tolerances;
use accept::{Accept, rotation_lane};
use nalgebra::{Matrix3, Quaternion, RealField};
use prefetch::Ahead;

/// Inputs per block: enough lanes for every vector width, small enough for the transposed block
/// (9 arrays in, 6 out) to stay in the L1 cache.
pub(super) const BLOCK: usize = 64;

/// Blocks shorter than this go through the scalar path item by item (the same kinds and bits):
/// a block's loops compute all [`BLOCK`] lanes, about 1.2 us with AVX-512, and the scalar path
/// costs about 0.1 us per item. A single `(3, 3)` matrix from Python took 3.5 us in the native
/// call, most of it that block.
const VECTOR_FROM: usize = 12;

/// Transposes up to [`BLOCK`] inputs into one array per entry, reused across blocks: the lanes
/// past `items` keep what they held (an earlier block's inputs, or zeros), computed and ignored.
#[inline(always)]
fn transpose_into<T: RealField + Copy, const N: usize>(
    soa: &mut [[T; BLOCK]; N],
    items: &[[T; N]],
) {
    for (k, item) in items.iter().enumerate() {
        for (e, x) in item.iter().enumerate() {
            soa[e][k] = *x;
        }
    }
}

/// Lanes per chunk of [`atan2_into`]'s loops: one 64-byte vector of AVX-512 (8 `f64`, 16
/// `f32`; two or four vectors of narrower instruction sets). With 8 `f32` lanes the `f32`
/// kernel ran on half vectors (1e6 ZXZ matrices: 23.8 ms, slower than `f64`'s 21.9).
#[inline(always)]
const fn chunk<T>() -> usize {
    if core::mem::size_of::<T>() == 4 {
        16
    } else {
        8
    }
}

/// `atan2` of the first `chunks` chunks of [`chunk`] lanes of `N` arrays of arguments into
/// `ts`, as one tight loop each; each chunk fetches its share of the next block's memory
/// (`ahead`, parts `first_part` to `first_part + N * BLOCK / chunk`).
#[inline(always)]
fn atan2_into<T: RealField + Copy, const N: usize>(
    ts: &mut [[T; BLOCK]; N],
    ys: &[[T; BLOCK]; N],
    xs: &[[T; BLOCK]; N],
    chunks: usize,
    ahead: &Ahead,
    first_part: usize,
) {
    for i in 0..N {
        let chunk = chunk::<T>();
        for c in 0..chunks.min(BLOCK / chunk) {
            ahead.part(first_part + i * (BLOCK / chunk) + c);
            for k in c * chunk..(c + 1) * chunk {
                ts[i][k] = Lanes::atan2(ys[i][k], xs[i][k]);
            }
        }
    }
}

/// Both sets of every lane of a block from its three `atan2` and `finish` (the closed form's
/// second half): the convention's order and alternate set as constants of the loop, so that
/// it vectorizes (with them read from `conv` in the loop it ran scalar, with branches).
#[inline(always)]
fn block_sets<T: RealField + Copy>(
    conv: Convention,
    sets: &mut Sets<T>,
    ts: &[[T; BLOCK]; 3],
    fast: &[bool; BLOCK],
    finish: impl Fn([T; 3], usize) -> [T; 3],
) {
    match conv.set_parameters() {
        (false, false) => sets_of::<T, false, false>(sets, ts, fast, finish),
        (false, true) => sets_of::<T, false, true>(sets, ts, fast, finish),
        (true, false) => sets_of::<T, true, false>(sets, ts, fast, finish),
        (true, true) => sets_of::<T, true, true>(sets, ts, fast, finish),
    }
}

#[inline(always)]
fn sets_of<T: RealField + Copy, const EXTRINSIC: bool, const PROPER: bool>(
    sets: &mut Sets<T>,
    ts: &[[T; BLOCK]; 3],
    fast: &[bool; BLOCK],
    finish: impl Fn([T; 3], usize) -> [T; 3],
) {
    for k in 0..BLOCK {
        let angles = finish([ts[0][k], ts[1][k], ts[2][k]], k);
        sets.store(k, regular_sets::<T, EXTRINSIC, PROPER>(angles), fast[k]);
    }
}

/// The working arrays of an Euler kernel's blocks (`N` entries per input), one per call as
/// [`DavenportArgs`]: zeroed per block they were a third of the kernel's instructions
/// (`memset`; `scripts/callgrind.sh batch_euler_zxz_avx2`: 386 instructions per matrix, 262
/// since).
struct EulerBlock<T, const N: usize> {
    soa: [[T; BLOCK]; N],
    ys: [[T; BLOCK]; 3],
    xs: [[T; BLOCK]; 3],
    ts: [[T; BLOCK]; 3],
    sets: Sets<T>,
}

impl<T: RealField + Copy, const N: usize> EulerBlock<T, N> {
    fn new() -> Self {
        let zeros = || [[T::zero(); BLOCK]; 3];
        EulerBlock {
            soa: [[T::zero(); BLOCK]; N],
            ys: zeros(),
            xs: zeros(),
            ts: zeros(),
            sets: Sets::new(),
        }
    }

    /// The block's three `atan2`, fetching the next block (`ahead`) as they go.
    #[inline(always)]
    fn atan2(&mut self, ahead: &Ahead) {
        atan2_into(
            &mut self.ts,
            &self.ys,
            &self.xs,
            BLOCK / chunk::<T>(),
            ahead,
            0,
        );
    }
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

/// An Euler outcome in the output's form.
#[inline(always)]
fn stored<T: Copy, O: EulerOutput<T>>((sets, kind): ([[T; 3]; 2], Kind)) -> (O, Kind) {
    (O::from_sets(sets), kind)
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
pub(super) fn wxyz<T: Copy>(q: &[T; 4], scalar_first: bool) -> [T; 4] {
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
    ($conv:expr, $f:ident::<$($t:ty),+>($($arg:expr),*)) => {
        match $conv.lane_parameters() {
            (0, 1, false) => $f::<$($t),+, 0, 1, false>($($arg),*),
            (0, 2, false) => $f::<$($t),+, 0, 2, false>($($arg),*),
            (1, 0, false) => $f::<$($t),+, 1, 0, false>($($arg),*),
            (1, 2, false) => $f::<$($t),+, 1, 2, false>($($arg),*),
            (2, 0, false) => $f::<$($t),+, 2, 0, false>($($arg),*),
            (2, 1, false) => $f::<$($t),+, 2, 1, false>($($arg),*),
            (0, 1, true) => $f::<$($t),+, 0, 1, true>($($arg),*),
            (0, 2, true) => $f::<$($t),+, 0, 2, true>($($arg),*),
            (1, 0, true) => $f::<$($t),+, 1, 0, true>($($arg),*),
            (1, 2, true) => $f::<$($t),+, 1, 2, true>($($arg),*),
            (2, 0, true) => $f::<$($t),+, 2, 0, true>($($arg),*),
            // The product axes of a convention are distinct: (2, 1) is all that is left.
            _ => $f::<$($t),+, 2, 1, true>($($arg),*),
        }
    };
}

/// Euler angles of row-major matrices, per item (see [`super::euler_each`]); `tol` validated.
#[inline(always)]
pub(super) fn euler<T: RealField + Copy, O: EulerOutput<T>>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) {
    specialized!(conv, euler_ij::<T, O>(conv, rotations, tol, out, kinds))
}

#[inline(always)]
fn euler_ij<
    T: RealField + Copy,
    O: EulerOutput<T>,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) {
    let accept = Accept::rotation(tol);
    let lock_tol = tol.gimbal_lock;
    let mut blk = EulerBlock::<T, 9>::new();
    let mut case = [[false; BLOCK]; 2];
    let mut fast = [false; BLOCK];
    for (b, ms) in rotations.chunks(BLOCK).enumerate() {
        let here = b * BLOCK..b * BLOCK + ms.len();
        let ahead = Ahead::new(rotations, out, b, 3 * BLOCK / chunk::<T>());
        let (out, kinds) = (&mut out[here.clone()], &mut kinds[here]);
        if ms.len() < VECTOR_FROM {
            for (k, m) in ms.iter().enumerate() {
                (out[k], kinds[k]) = stored(euler_scalar(conv, m, tol));
            }
            continue;
        }
        transpose_into(&mut blk.soa, ms);
        // Three loops (the arguments, the atan2, the angles) rather than one: the single loop
        // spilled registers (1e6 ZXZ matrices with AVX-512: 66 ns per matrix, 55 as three).
        for k in 0..BLOCK {
            let m: [T; 9] = core::array::from_fn(|e| blk.soa[e][k]);
            let g = matrix_args::<T, I, J, TB>(|r, c| m[3 * r + c], lock_tol);
            for i in 0..3 {
                (blk.ys[i][k], blk.xs[i][k]) = g.yx[i];
            }
            case[0][k] = g.direct;
            case[1][k] = g.positive;
            fast[k] = rotation_lane(&m, accept) & !g.lock;
        }
        blk.atan2(&ahead);
        let finish = |t, k: usize| matrix_finish::<T, I, J, TB>(t, case[0][k], case[1][k]);
        block_sets(conv, &mut blk.sets, &blk.ts, &fast, finish);
        let sets = &blk.sets;
        for (k, m) in ms.iter().enumerate() {
            (out[k], kinds[k]) = stored(if sets.fast[k] {
                (sets.get(k), Kind::Regular)
            } else {
                euler_scalar(conv, m, tol)
            });
        }
    }
}

/// Euler angles of quaternions (`[x, y, z, w]`, or `[w, x, y, z]` when `scalar_first`), per
/// item (see [`super::euler_quaternions_each`]); `tol` validated.
#[inline(always)]
pub(super) fn euler_quaternions<T: RealField + Copy, O: EulerOutput<T>>(
    conv: Convention,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) {
    specialized!(
        conv,
        euler_quaternions_ij::<T, O>(conv, quaternions, scalar_first, tol, out, kinds)
    )
}

#[inline(always)]
fn euler_quaternions_ij<
    T: RealField + Copy,
    O: EulerOutput<T>,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    conv: Convention,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) {
    let accept = Accept::quaternion(tol);
    let lock_tol = tol.gimbal_lock;
    let mut blk = EulerBlock::<T, 4>::new();
    let mut fast = [false; BLOCK];
    for (b, qs) in quaternions.chunks(BLOCK).enumerate() {
        let ahead = Ahead::new(quaternions, out, b, 3 * BLOCK / chunk::<T>());
        let here = b * BLOCK..b * BLOCK + qs.len();
        let (out, kinds) = (&mut out[here.clone()], &mut kinds[here]);
        if qs.len() < VECTOR_FROM {
            for (k, q) in qs.iter().enumerate() {
                (out[k], kinds[k]) = stored(euler_quaternion_scalar(conv, q, scalar_first, tol));
            }
            continue;
        }
        transpose_into(&mut blk.soa, qs);
        // Three loops, as for matrices. The two block loops are written out twice on purpose:
        // one generic loop over a trait for both closed forms cost the matrix kernel 37%
        // (AVX-512, 1e6 ZXZ matrices: 72.6 against 53.0 ms in the same minutes).
        for k in 0..BLOCK {
            let q = wxyz(&core::array::from_fn(|e| blk.soa[e][k]), scalar_first);
            let norm = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
            let unit = (norm - T::one()).abs() <= accept.deviation;
            let (yx, sin_mid) = quaternion_args::<T, I, J, TB>(q);
            for i in 0..3 {
                (blk.ys[i][k], blk.xs[i][k]) = yx[i];
            }
            fast[k] = unit & !quaternion_lock(sin_mid, lock_tol);
        }
        blk.atan2(&ahead);
        let finish = |t, _| quaternion_finish::<T, I, J, TB>(t);
        block_sets(conv, &mut blk.sets, &blk.ts, &fast, finish);
        let sets = &blk.sets;
        for (k, q) in qs.iter().enumerate() {
            (out[k], kinds[k]) = stored(if sets.fast[k] {
                (sets.get(k), Kind::Regular)
            } else {
                euler_quaternion_scalar(conv, q, scalar_first, tol)
            });
        }
    }
}

/// The arguments of a block's Davenport `atan2`: the first set's three and the second set's
/// `a1`, `a3` ([`DavenportSolver::second_set`] gives the rest).
///
/// One per call, reused by every block (zeroing them per block was a fifth of the kernel's
/// instructions): lanes past a short block's end keep an earlier block's values, computed and
/// ignored.
struct DavenportArgs<T> {
    first: ([[T; BLOCK]; 3], [[T; BLOCK]; 3]),
    second: ([[T; BLOCK]; 2], [[T; BLOCK]; 2]),
    /// Their `atan2`.
    ts: ([[T; BLOCK]; 3], [[T; BLOCK]; 2]),
}

impl<T: RealField + Copy> DavenportArgs<T> {
    fn new() -> Self {
        let zeros = || [[T::zero(); BLOCK]; 3];
        let pair = || [[T::zero(); BLOCK]; 2];
        Self {
            first: (zeros(), zeros()),
            second: (pair(), pair()),
            ts: (zeros(), pair()),
        }
    }

    /// Lane `j`'s arguments, as [`DavenportSolver::regular_args`] gives them.
    #[inline(always)]
    fn set(&mut self, j: usize, z: &[[(T, T); 3]; 2]) {
        for i in 0..3 {
            (self.first.1[i][j], self.first.0[i][j]) = z[0][i];
        }
        (self.second.1[0][j], self.second.0[0][j]) = z[1][0];
        (self.second.1[1][j], self.second.0[1][j]) = z[1][2];
    }

    /// The `atan2` of the first `chunks` chunks: the first set's three, and the second set's two
    /// only where the axes have no half turns (`ahead` in [`davenport_parts`] parts).
    #[inline(always)]
    fn atan2(&mut self, solver: &DavenportSolver<T>, chunks: usize, ahead: &Ahead) {
        let (first, second) = &mut self.ts;
        atan2_into(first, &self.first.0, &self.first.1, chunks, ahead, 0);
        if !solver.has_half_turns() {
            let parts = 3 * (BLOCK / chunk::<T>());
            atan2_into(second, &self.second.0, &self.second.1, chunks, ahead, parts);
        }
    }
}

/// The refitted arguments of the first `lanes` lanes of `picked` (the kernel's second pass).
#[inline(always)]
fn refit_args<T: RealField + Copy, const HALF_TURNS: bool>(
    solver: &DavenportSolver<T>,
    picked: &[[T; BLOCK]; 9],
    lanes: usize,
    args: &mut DavenportArgs<T>,
) {
    for j in 0..lanes {
        let m: [T; 9] = core::array::from_fn(|e| picked[e][j]);
        let (z, _) = solver.regular_args::<true, HALF_TURNS>(|r, c| m[3 * r + c]);
        args.set(j, &z);
    }
}

/// How many parts [`DavenportArgs::atan2`] fetches the next block in: one per chunk of `atan2`.
fn davenport_parts<T: RealField + Copy>(solver: &DavenportSolver<T>) -> usize {
    let sets = if solver.has_half_turns() { 3 } else { 5 };
    sets * (BLOCK / chunk::<T>())
}

/// Both Davenport sets of lane `k` from its `atan2` ([`DavenportArgs::atan2`]), in the solver's
/// order ([`DavenportSolver::order`], written as a select).
#[inline(always)]
fn davenport_sets<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    (first, second): &([[T; BLOCK]; 3], [[T; BLOCK]; 2]),
    k: usize,
    extrinsic: bool,
) -> [[T; 3]; 2] {
    let a = [first[0][k], first[1][k], first[2][k]];
    let b = solver.second_set(a, (second[0][k], second[1][k]));
    let order = |[a1, a2, a3]: [T; 3]| {
        if extrinsic {
            [a3, a2, a1]
        } else {
            [a1, a2, a3]
        }
    };
    [order(a), order(b)]
}

/// The stored outcome of a Davenport decomposition: both slots, kind, residual
/// ([`crate::outcome::Outcome::stored`]).
pub(super) fn davenport_outcome<T: RealField + Copy>(d: Davenport<T>) -> ([[T; 3]; 2], Kind, T) {
    crate::outcome::Outcome::stored(&d)
}

/// The scalar path for one matrix: checked, decomposed, or invalid.
fn davenport_scalar<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    m: &[T; 9],
) -> ([[T; 3]; 2], Kind, T) {
    match solver.decompose_matrix(&Matrix3::from_row_slice(m)) {
        Ok(d) => davenport_outcome(d),
        Err(_) => (nan_sets(), Kind::Invalid, nalgebra::convert(f64::NAN)),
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
    let mut sets = Sets::new();
    let mut args = DavenportArgs::new();
    let mut picked = [[T::zero(); BLOCK]; 9];
    let mut soa = [[T::zero(); BLOCK]; 9];
    for (b, ms) in rotations.chunks(BLOCK).enumerate() {
        // The kinds are one line per block and the residuals are written only for the rare
        // lanes of the scalar path: the hardware prefetcher keeps up with both.
        let ahead = Ahead::new(rotations, out, b, davenport_parts(solver));
        let here = b * BLOCK..b * BLOCK + ms.len();
        let (out, kinds, residuals) = (
            &mut out[here.clone()],
            &mut kinds[here.clone()],
            &mut residuals[here],
        );
        if ms.len() < VECTOR_FROM {
            for (k, m) in ms.iter().enumerate() {
                (out[k], kinds[k], residuals[k]) = davenport_scalar(solver, m);
            }
            continue;
        }
        transpose_into(&mut soa, ms);
        let mut needs_refit = [false; BLOCK];
        // As for Euler angles: the arguments, their atan2 and the sets as separate loops.
        let mut fast = [false; BLOCK];
        for k in 0..BLOCK {
            let m: [T; 9] = core::array::from_fn(|e| soa[e][k]);
            let (z, lane) = solver.regular_args::<false, false>(|r, c| m[3 * r + c]);
            args.set(k, &z);
            let ok = rotation_lane(&m, accept) & lane.regular;
            fast[k] = ok & !lane.near_lock;
            needs_refit[k] = ok & lane.near_lock;
        }
        args.atan2(solver, BLOCK / chunk::<T>(), &ahead);
        let extrinsic = solver.frame() == Frame::Extrinsic;
        for k in 0..BLOCK {
            sets.store(k, davenport_sets(solver, &args.ts, k, extrinsic), fast[k]);
        }
        // The lanes that need `a3` refitted, compacted (a separate loop: the running count
        // would stop the one above from vectorizing) and run again with the refit, in the
        // block's own loops over whole chunks (the lanes past `count` hold other lanes of the
        // block, computed and ignored).
        let mut near = [0usize; BLOCK];
        let mut count = 0;
        for k in 0..ms.len() {
            near[count] = k;
            count += usize::from(needs_refit[k]);
        }
        let chunks = count.div_ceil(chunk::<T>());
        let lanes = (chunks * chunk::<T>()).min(BLOCK);
        for e in 0..9 {
            for j in 0..lanes {
                picked[e][j] = soa[e][near[j]];
            }
        }
        if solver.has_half_turns() {
            refit_args::<T, true>(solver, &picked, lanes, &mut args);
        } else {
            refit_args::<T, false>(solver, &picked, lanes, &mut args);
        }
        args.atan2(solver, chunks, &Ahead::NONE);
        for j in 0..count {
            sets.store(
                near[j],
                davenport_sets(solver, &args.ts, j, extrinsic),
                true,
            );
        }
        // Every lane's sets stored as one loop without calls, then the lanes the closed form
        // does not answer overwritten by the scalar path: with the scalar path inside the one
        // loop, 1e6 random rotations took 44 ns each, 32 as two loops (the Euler kernels' loop
        // of that form measured the same either way).
        for k in 0..ms.len() {
            (out[k], kinds[k], residuals[k]) = (sets.get(k), Kind::Regular, T::zero());
        }
        for (k, m) in ms.iter().enumerate() {
            if !sets.fast[k] {
                (out[k], kinds[k], residuals[k]) = davenport_scalar(solver, m);
            }
        }
    }
}
