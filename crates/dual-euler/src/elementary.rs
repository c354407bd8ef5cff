//! The library's own `atan2`, in `f64` and `f32`: branch-free, so that a loop over lanes
//! vectorizes, and bit-identical on every instruction set.
//!
//! Both functions are `#[inline(always)]` and have no early return, no branch with side effects
//! and no call into libm (scalar x86 code may still lower a select to a compare and jump; the
//! vector code has none): the quadrant, the range reduction and the special values are all
//! selects of values (`if c { a } else { b }`, which LLVM turns into `select`), `abs`, `copysign`
//! and sign-bit tests. A loop such as `for k in 0..8 { out[k] = atan2(y[k], x[k]) }` inside a
//! function compiled with `#[target_feature(enable = "avx2,fma")]` (or `avx512f`) becomes vector
//! code on 4 (or 8) `f64` lanes, and `f32` on twice as many (BENCHMARKS.md, "The library's own
//! `atan2`").
//!
//! **No fused multiply-add.** The code never calls `mul_add`, and Rust never contracts `a * b + c`
//! into an FMA on its own, so every operation is one IEEE-754 operation rounded to nearest and
//! the result is the same bit pattern on baseline x86-64 (SSE2), with AVX2+FMA or AVX-512, on
//! aarch64, scalar or in vector lanes.
//!
//! **Accuracy** (ACCURACY.md, "Elementary functions"; measured by the workspace member
//! `crates/elementary-accuracy` against `atan2l`, the x87 80-bit `fpatan`, for `f64`, and against
//! `f64` libm for `f32`, on 10^8 inputs per input family plus the special values): see each
//! function. The test command checks 10^6 inputs per function and every special value against
//! the same reference, with a bound of 2 ulps.

// The method, shared by both precisions.
//
// 1. `num = min(|y|, |x|)`, `den = max(|y|, |x|)`, so that `t = num / den` is in `[0, 1]`; the
//    special pairs are mapped onto ordinary ones (both infinite: `1 / 1`; both zero: `0 / 1`).
//    Huge operands are scaled down by a power of two (exact, and the ratio is unchanged; what
//    underflows then had a ratio far below the smallest subnormal).
// 2. `atan(t) = A + atan(u)` with fdlibm's breakpoints: `t < 7/16`: `A = 0`, `u = num / den`;
//    `7/16 <= t < 11/16`: `A = atan(1/2)`, `u = (2 num - den) / (2 den + num)`; `t >= 11/16`:
//    `A = pi/4`, `u = (num - den) / (num + den)`. The numerators are exact (Sterbenz), so each
//    region costs one division and `|u| <= 7/16`. Where the result is `atan(u)` itself (the
//    first region, `|y| <= |x|`, `x >= 0`), the rounding of that division is corrected through
//    the exact remainder: there the result's ulp is `u`'s, and without it the error reaches 1.45
//    ulps where `t` is just above a power of two and `atan(t)` just below it. Everywhere else
//    the constant added (`atan(1/2)`, `pi/4`, `pi/2`, `pi`) makes the result's ulp at least
//    four times `u`'s (region 1: `u <= 0.14` where the result is above 1/2, `u < 0.038` below;
//    region 2: `|u| <= 0.19`, result above 0.6; swapped or `x < 0`: result above 1.1), so the
//    division's rounding and that of `d` (together under 1.5 ulps of `u`) stay under 3/8 of an
//    ulp without it.
// 3. `atan(u) = u + u z P(z)`, `z = u^2`, with `P` a polynomial fitted to
//    `(atan(sqrt z) - sqrt z) / z^(3/2)` on `[0, (7/16)^2]` (Chebyshev fit by mpmath, see
//    `crates/elementary-accuracy/fit.py`).
// 4. The quadrant: the result is `K + s atan(u)` with `K = base + s A` (`base` 0, `pi/2` or `pi`,
//    `s = +-1`), and `K` is carried as a double-word `K_hi + K_lo` (one fast two-sum), so the
//    constants add no rounding of their own; the sign of `y` is copied last.

/// `f64` coefficients of `P`, lowest degree first: `atan(u) ~ u + u z P(z)` on `|u| <= 7/16`,
/// relative error 2^-55.4 after rounding the coefficients (`fit.py`).
const P64: [f64; 11] = [
    -0.333_333_333_333_333_26,
    0.199_999_999_999_877_7,
    -0.142_857_142_831_486_4,
    0.111_111_109_005_604_75,
    -0.090_909_001_955_601_48,
    0.076_920_873_487_671_68,
    -0.066_632_392_991_071_36,
    0.058_477_247_206_451_06,
    -0.050_339_427_764_858_48,
    0.037_825_218_661_067_12,
    -0.017_547_235_157_290_005,
];

/// `f32` coefficients of `P`, lowest degree first, relative error 2^-27.4 after rounding to `f32`.
const P32: [f32; 5] = [
    -0.333_333_3,
    0.199_993_15,
    -0.142_565_76,
    0.106_683_86,
    -0.062_158_115,
];

/// `2^-200` and `2^200`, `2^-64` and `2^64`: the scalings of step 1 (huge operands scaled down
/// lose only what lies far below the result's last place).
const SCALE_DOWN: f64 = f64::from_bits(0x3370_0000_0000_0000);
const SCALE_UP: f64 = f64::from_bits(0x4C70_0000_0000_0000);
const SCALE_DOWN_F: f32 = f32::from_bits(0x1F80_0000);
const SCALE_UP_F: f32 = f32::from_bits(0x5F80_0000);

// Double-word constants `hi + lo` (hi = the value rounded to nearest, as in `core::consts`;
// lo = the rest, rounded).
const ATAN_HALF_HI: f64 = 0.463_647_609_000_806_1;
const ATAN_HALF_LO: f64 = 2.269_877_745_296_168_7e-17;
const PI_4_HI: f64 = core::f64::consts::FRAC_PI_4;
const PI_4_LO: f64 = 3.061_616_997_868_383e-17;
const PI_2_HI: f64 = core::f64::consts::FRAC_PI_2;
const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_HI: f64 = core::f64::consts::PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

const ATAN_HALF_HI_F: f32 = 0.463_647_6;
const ATAN_HALF_LO_F: f32 = 5.012_158_7e-9;
const PI_4_HI_F: f32 = core::f32::consts::FRAC_PI_4;
const PI_4_LO_F: f32 = -2.185_569_4e-8;
const PI_2_HI_F: f32 = core::f32::consts::FRAC_PI_2;
const PI_2_LO_F: f32 = -4.371_139e-8;
const PI_HI_F: f32 = core::f32::consts::PI;
const PI_LO_F: f32 = -8.742_278e-8;

// The pieces shared by the branch-free functions and their scalar twins (`atan2_scalar`,
// `atan2f_scalar`): the same operations in the same order, so both give the same bits. All are
// `#[inline(always)]` and straight-line (selects only), so the branch-free functions stay
// branch-free.

/// Step 1's special pairs (both infinite: `1 / 1`; `den` infinite: `0 / 1`; both zero: `0 / 1`)
/// and the scaling by a power of two of huge and tiny `den` (exact; the ratio is unchanged) so
/// that `2 den + num` cannot overflow and nothing below is rounded in the subnormal range. The
/// identity for `den` in `[1e-270, 1e270]`.
#[inline(always)]
fn prepare64(num: f64, den: f64) -> (f64, f64) {
    let both_inf = num == f64::INFINITY;
    let den_inf = den == f64::INFINITY;
    let num = if both_inf {
        1.0
    } else if den_inf {
        0.0
    } else {
        num
    };
    let den = if den_inf || den == 0.0 { 1.0 } else { den };
    let scale = if den > 1e270 {
        SCALE_DOWN
    } else if den < 1e-270 {
        SCALE_UP
    } else {
        1.0
    };
    (num * scale, den * scale)
}

/// The same for `f32` (the identity for `den` in `[1e-18, 1e30]`).
#[inline(always)]
fn prepare32(num: f32, den: f32) -> (f32, f32) {
    let both_inf = num == f32::INFINITY;
    let den_inf = den == f32::INFINITY;
    let num = if both_inf {
        1.0
    } else if den_inf {
        0.0
    } else {
        num
    };
    let den = if den_inf || den == 0.0 { 1.0 } else { den };
    let scale = if den > 1e30 {
        SCALE_DOWN_F
    } else if den < 1e-18 {
        SCALE_UP_F
    } else {
        1.0
    };
    (num * scale, den * scale)
}

/// `rem = n - u d` exactly, without FMA: `u` and `d` split at half their bits (masks).
#[inline(always)]
fn remainder64(n: f64, u: f64, d: f64) -> f64 {
    let split = |v: f64| {
        let hi = f64::from_bits(v.to_bits() & 0xFFFF_FFFF_F800_0000);
        (hi, v - hi)
    };
    let ((uh, ul), (dh, dl)) = (split(u), split(d));
    (((n - uh * dh) - uh * dl) - ul * dh) - ul * dl
}

/// `1 / d` from an integer estimate and one Newton step (enough for a correction term).
#[inline(always)]
fn recip64(d: f64) -> f64 {
    let inv = f64::from_bits(0x7FDE_6238_22FC_16E6_u64.wrapping_sub(d.to_bits()));
    inv * (2.0 - d * inv)
}

#[inline(always)]
fn remainder32(n: f32, u: f32, d: f32) -> f32 {
    let split = |v: f32| {
        let hi = f32::from_bits(v.to_bits() & 0xFFFF_F000);
        (hi, v - hi)
    };
    let ((uh, ul), (dh, dl)) = (split(u), split(d));
    (((n - uh * dh) - uh * dl) - ul * dh) - ul * dl
}

#[inline(always)]
fn recip32(d: f32) -> f32 {
    let inv = f32::from_bits(0x7EF3_11C7_u32.wrapping_sub(d.to_bits()));
    inv * (2.0 - d * inv)
}

/// `P(z)` in `f64` by Estrin's scheme: pairs `c_k + c_(k+1) z` combined with `z^2`, `z^4`,
/// `z^8`, four levels of dependent operations where Horner has twenty. A decomposition's
/// `atan2` calls are a dependency chain (the matrix, `sqrt`, `atan2`, the angles), so its
/// latency, not the count of operations (the same), is what scalar code waits for: the scalar
/// ZXZ decomposition took 12% less time with it and the narrower correction of step 2 of the
/// method (BENCHMARKS.md, "The library's own `atan2`").
/// Its rounding differs from Horner's only far below the result's (`P` enters as `u^3 P`,
/// `|u^3 P| <= 0.03 |u|`).
#[inline(always)]
fn poly64(z: f64) -> f64 {
    let c = &P64;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let p01 = c[0] + c[1] * z;
    let p23 = c[2] + c[3] * z;
    let p45 = c[4] + c[5] * z;
    let p67 = c[6] + c[7] * z;
    let p89 = c[8] + c[9] * z;
    let p03 = p01 + p23 * z2;
    let p47 = p45 + p67 * z2;
    let p8a = p89 + c[10] * z2;
    (p03 + p47 * z4) + p8a * z8
}

/// `P(z)` in `f32` by Estrin's scheme (as [`poly64`]): three levels where Horner has eight.
#[inline(always)]
fn poly32(z: f32) -> f32 {
    let c = &P32;
    let z2 = z * z;
    let p01 = c[0] + c[1] * z;
    let p23 = c[2] + c[3] * z;
    (p01 + p23 * z2) + c[4] * (z2 * z2)
}

/// `K = base + s A` as a double word `(k_hi, k_lo)`: a fast two-sum (`|base| >= |A|` or
/// `base = 0`) gives `k_hi + k_err = base_hi + s a_hi` exactly. `const`, so that the scalar
/// twin's table of the 12 cases is these very operations, evaluated at compile time (Rust's
/// `const` floating point is IEEE-754 rounded to nearest, no FMA).
#[inline(always)]
const fn offset64(s: f64, a_hi: f64, a_lo: f64, base_hi: f64, base_lo: f64) -> (f64, f64) {
    let sa = s * a_hi;
    let k_hi = base_hi + sa;
    let k_err = sa - (k_hi - base_hi);
    (k_hi, k_err + (base_lo + s * a_lo))
}

#[inline(always)]
const fn offset32(s: f32, a_hi: f32, a_lo: f32, base_hi: f32, base_lo: f32) -> (f32, f32) {
    let sa = s * a_hi;
    let k_hi = base_hi + sa;
    let k_err = sa - (k_hi - base_hi);
    (k_hi, k_err + (base_lo + s * a_lo))
}

/// `K + s atan(u)` with `atan(u) = u + (tail + du)`, the sign of `y` copied last.
#[inline(always)]
fn finish64(k_hi: f64, k_lo: f64, s: f64, u: f64, tail: f64, du: f64, y: f64) -> f64 {
    (k_hi + (s * u + (s * (tail + du) + k_lo))).copysign(y)
}

#[inline(always)]
fn finish32(k_hi: f32, k_lo: f32, s: f32, u: f32, tail: f32, du: f32, y: f32) -> f32 {
    (k_hi + (s * u + (s * (tail + du) + k_lo))).copysign(y)
}

/// The scalar twins' table of `(k_hi, k_lo, s)`, indexed by `4 region + 2 swap + x_neg`
/// (`region` 0: `A = 0`, 1: `atan(1/2)`, 2: `pi/4`), built by [`offset64`] from the constants the
/// branch-free function selects.
const OFFSETS64: [[f64; 3]; 12] = {
    let mut t = [[0.0; 3]; 12];
    let mut i = 0;
    while i < 12 {
        let (region, swap, x_neg) = (i / 4, i & 2 != 0, i & 1 != 0);
        let s = if swap != x_neg { -1.0 } else { 1.0 };
        let (a_hi, a_lo) = match region {
            2 => (PI_4_HI, PI_4_LO),
            1 => (ATAN_HALF_HI, ATAN_HALF_LO),
            _ => (0.0, 0.0),
        };
        let (base_hi, base_lo) = if swap {
            (PI_2_HI, PI_2_LO)
        } else if x_neg {
            (PI_HI, PI_LO)
        } else {
            (0.0, 0.0)
        };
        let (k_hi, k_lo) = offset64(s, a_hi, a_lo, base_hi, base_lo);
        t[i] = [k_hi, k_lo, s];
        i += 1;
    }
    t
};

const OFFSETS32: [[f32; 3]; 12] = {
    let mut t = [[0.0; 3]; 12];
    let mut i = 0;
    while i < 12 {
        let (region, swap, x_neg) = (i / 4, i & 2 != 0, i & 1 != 0);
        let s = if swap != x_neg { -1.0 } else { 1.0 };
        let (a_hi, a_lo) = match region {
            2 => (PI_4_HI_F, PI_4_LO_F),
            1 => (ATAN_HALF_HI_F, ATAN_HALF_LO_F),
            _ => (0.0, 0.0),
        };
        let (base_hi, base_lo) = if swap {
            (PI_2_HI_F, PI_2_LO_F)
        } else if x_neg {
            (PI_HI_F, PI_LO_F)
        } else {
            (0.0, 0.0)
        };
        let (k_hi, k_lo) = offset32(s, a_hi, a_lo, base_hi, base_lo);
        t[i] = [k_hi, k_lo, s];
        i += 1;
    }
    t
};

/// The scalar twins' rare inputs (NaN, zeros, infinities, `den` beyond the common range), out of
/// line: the branch-free function itself.
#[cold]
#[inline(never)]
fn atan2_cold(y: f64, x: f64) -> f64 {
    atan2(y, x)
}

#[cold]
#[inline(never)]
fn atan2f_cold(y: f32, x: f32) -> f32 {
    atan2f(y, x)
}

/// `atan2(y, x)` in `f64`: the angle `theta` in `[-pi, pi]` with `(x, y) = r (cos theta, sin theta)`
/// for some `r >= 0`, i.e. `atan(y / x)` moved to the quadrant of `(x, y)`.
///
/// **Method**: reduction to `t = min(|x|, |y|) / max(|x|, |y|)` in `[0, 1]`; then
/// `atan(t) = A + atan(u)` with fdlibm's breakpoints (`A` = 0, `atan(1/2)` or `pi/4` for
/// `t < 7/16`, `< 11/16`, `<= 1`; `u = num/den`, `(2 num - den)/(2 den + num)` or
/// `(num - den)/(num + den)`, one division, `|u| <= 7/16`); `atan(u) = u + u z P(z)`, `z = u^2`,
/// where the result is `atan(u)` itself (`|y| <= |x|`, `x >= 0`, first region) the rounding of
/// the division corrected through the exact remainder `n - u d` (operands split at half their
/// bits, no FMA); `P` of degree 10 evaluated by Estrin's scheme, our own Chebyshev fit (mpmath
/// `chebyfit` of `(atan(sqrt z) - sqrt z) / z^(3/2)` on `[0, (7/16)^2]`, relative error 2^-55.4
/// with the coefficients rounded; `crates/elementary-accuracy/fit.py`); the quadrant
/// (`pi/2 - ..`, `pi - ..`) added with double-word constants; the sign of `y` copied last.
/// Branch-free and without FMA: the same bits on every instruction set ([module docs](self)).
///
/// **Special values** as C99 Annex F (and glibc): `atan2(+-0, +0) = +-0`, `atan2(+-0, -0) = +-pi`,
/// `atan2(+-0, x < 0) = +-pi`, `atan2(+-y, +-0) = +-pi/2` for `y > 0`,
/// `atan2(+-inf, +inf) = +-pi/4`, `atan2(+-inf, -inf) = +-3pi/4`, `atan2(+-y, -inf) = +-pi`,
/// `atan2(+-y, +inf) = +-0` for finite `y > 0`, `atan2(+-inf, x) = +-pi/2` for finite `x`, NaN if
/// either input is NaN; subnormal inputs and results are computed, not flushed.
///
/// **Accuracy**: within 1 ulp of the correctly rounded result on every input measured; largest
/// error 0.88 ulp against `atan2l` (x87, 64-bit), over 5 x 10^8 inputs (five families of 10^8:
/// the unit circle, log-uniform operands with subnormals, near the axes, near `|y| = |x|`, tiny
/// and huge ratios) plus 900 special pairs (ACCURACY.md, "Elementary functions":
/// `cargo run --release -p elementary-accuracy -- 1e8`).
///
/// ```
/// use dual_euler::elementary::atan2;
/// use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
///
/// assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
/// assert_eq!(atan2(1.0, 0.0), FRAC_PI_2);
/// assert_eq!(atan2(0.0, -1.0), PI);
/// assert_eq!(atan2(-0.0, -0.0), -PI);
/// assert_eq!(atan2(0.5, 1.0), 0.463_647_609_000_806_1); // atan(1/2), correctly rounded
/// assert_eq!(atan2(1e-310, 1.0), 1e-310);                // subnormal
/// assert!(atan2(f64::NAN, 1.0).is_nan());
/// ```
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let (num, den) = prepare64(num, den);

    let half = num > 0.4375 * den;
    let one = num > 0.6875 * den;
    // n = c - e exactly (Sterbenz), d = a + b rounded.
    let twice = half && !one;
    let c = if twice { 2.0 * num } else { num };
    let a = if twice { 2.0 * den } else { den };
    let e = if half { den } else { 0.0 };
    let b = if half { num } else { 0.0 };
    let n = c - e;
    let d = a + b;
    let u = n / d;
    let x_neg = x.is_sign_negative();
    // Where the result is atan(u) itself (the first region, not swapped, x >= 0; there n = num
    // and d = den exactly), the rounding of the division as a correction du to u: the exact
    // quotient is u + rem / d with rem = n - u d. Elsewhere the result's ulp is at least four
    // times u's (method, step 2). Below |u| = 1e-12, atan(u) = u (1 - u^2/3) leaves nothing to
    // correct, and (with the scaling above) the split products cannot underflow above it.
    let du = remainder64(n, u, d) * recip64(d);
    let du = if half || swap || x_neg || u.abs() < 1e-12 {
        0.0
    } else {
        du
    };
    let z = u * u;
    let tail = u * (z * poly64(z));

    // result = K + s atan(u), K = base + s A, s = -1 iff exactly one of (swap, x < 0).
    let s = if swap != x_neg { -1.0 } else { 1.0 };
    let a_hi = if one {
        PI_4_HI
    } else if half {
        ATAN_HALF_HI
    } else {
        0.0
    };
    let a_lo = if one {
        PI_4_LO
    } else if half {
        ATAN_HALF_LO
    } else {
        0.0
    };
    let base_hi = if swap {
        PI_2_HI
    } else if x_neg {
        PI_HI
    } else {
        0.0
    };
    let base_lo = if swap {
        PI_2_LO
    } else if x_neg {
        PI_LO
    } else {
        0.0
    };
    let (k_hi, k_lo) = offset64(s, a_hi, a_lo, base_hi, base_lo);
    let r = finish64(k_hi, k_lo, s, u, tail, du, y);
    if x.is_nan() || y.is_nan() { x + y } else { r }
}

/// [`atan2`] for scalar code: **the same bits as [`atan2`] for every input**, evaluated with
/// real branches, so that only the work of the input's region is done. The rare inputs (NaN,
/// zeros, infinities, and a larger operand beyond `[1e-270, 1e270]`, where [`atan2`] scales)
/// leave at once for [`atan2`] itself, out of line; on the others one of the three reductions
/// is computed, the polynomial once, and the remainder correction only where [`atan2`] keeps
/// it (the result `atan(u)` itself, `|u| >= 1e-12`). The arithmetic of each region is
/// [`atan2`]'s, operation for operation (the helpers of this module, shared by both), and the
/// quadrant's double-word constant is read from a table that the same operations compute at
/// compile time. About 82 instructions per call against [`atan2`]'s 141 and glibc's 146
/// (BENCHMARKS.md, "The library's own `atan2`"), but it does not vectorize: use [`atan2`] in
/// loops over lanes.
///
/// The identity is checked bit for bit (NaN results too) on 10^8 inputs per input family and on
/// the special pairs by `crates/elementary-accuracy` (ACCURACY.md, "Elementary functions").
///
/// ```
/// use dual_euler::elementary::{atan2, atan2_scalar};
///
/// for (y, x) in [(0.3, -0.7), (1.0, 1.0), (-0.0, -0.0), (1e-310, 3.0), (f64::INFINITY, -2.0)] {
///     assert_eq!(atan2_scalar(y, x).to_bits(), atan2(y, x).to_bits());
/// }
/// assert!(atan2_scalar(f64::NAN, 1.0).is_nan());
/// ```
#[inline]
pub fn atan2_scalar(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // The common range, where prepare64 is the identity; the rest (NaN: x NaN makes den NaN) is
    // the branch-free function's.
    if y.is_nan() || !(1e-270..=1e270).contains(&den) {
        return atan2_cold(y, x);
    }
    let (region, u, du) = if num > 0.6875 * den {
        // atan2's n and d of the region; no correction outside the first (see there).
        (2, (num - den) / (den + num), 0.0)
    } else if num > 0.4375 * den {
        (1, (2.0 * num - den) / (2.0 * den + num), 0.0)
    } else {
        // atan2's n = num - 0 = num and d = den + 0 = den: the same bits.
        let u = num / den;
        let du = if swap || x.is_sign_negative() || u < 1e-12 {
            0.0
        } else {
            remainder64(num, u, den) * recip64(den)
        };
        (0, u, du)
    };
    let z = u * u;
    let tail = u * (z * poly64(z));
    let [k_hi, k_lo, s] = OFFSETS64[4 * region + 2 * swap as usize + x.is_sign_negative() as usize];
    finish64(k_hi, k_lo, s, u, tail, du, y)
}

/// `atan2(y, x)` in `f32`, evaluated in `f32` throughout (so that `f32` vector lanes are twice
/// as many as `f64`): the angle in `[-pi, pi]` of the point `(x, y)`.
///
/// **Method**: that of [`atan2`] (fdlibm's breakpoints 7/16 and 11/16, one division, the
/// quadrant with double-word `f32` constants), with `P` of degree 4, our own Chebyshev fit
/// (relative error 2^-27.4 with the coefficients rounded to `f32`;
/// `crates/elementary-accuracy/fit.py`). Branch-free, no FMA, no libm; the special values of
/// [`atan2`].
///
/// **Accuracy**: within 1 `f32` ulp of the correctly rounded result on every input measured;
/// largest error 0.88 ulp against `f64` libm `atan2`, over 5 x 10^8 inputs (the five families
/// of [`atan2`]) plus 900 special pairs (ACCURACY.md, "Elementary functions":
/// `cargo run --release -p elementary-accuracy -- 1e8`).
///
/// ```
/// use dual_euler::elementary::atan2f;
/// use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
///
/// assert_eq!(atan2f(1.0, 1.0), FRAC_PI_4);
/// assert_eq!(atan2f(-1.0, 0.0), -FRAC_PI_2);
/// assert_eq!(atan2f(0.0, -0.0), PI);
/// assert_eq!(atan2f(0.5, 1.0), 0.463_647_6); // atan(1/2), correctly rounded
/// assert_eq!(atan2f(1e-40, 1.0), 1e-40);      // subnormal
/// assert!(atan2f(1.0, f32::NAN).is_nan());
/// ```
#[inline(always)]
pub fn atan2f(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let (num, den) = prepare32(num, den);

    let half = num > 0.4375 * den;
    let one = num > 0.6875 * den;
    // n = c - e exactly (Sterbenz), d = a + b rounded.
    let twice = half && !one;
    let c = if twice { 2.0 * num } else { num };
    let a = if twice { 2.0 * den } else { den };
    let e = if half { den } else { 0.0 };
    let b = if half { num } else { 0.0 };
    let n = c - e;
    let d = a + b;
    let u = n / d;
    let x_neg = x.is_sign_negative();
    // The division's correction where the result is atan(u) itself (as in `atan2`). Below
    // |u| = 1e-4, atan(u) = u (1 - u^2/3) leaves nothing to correct, and (with the scaling
    // above) the split products cannot underflow above it.
    let du = remainder32(n, u, d) * recip32(d);
    let du = if half || swap || x_neg || u.abs() < 1e-4 {
        0.0
    } else {
        du
    };
    let z = u * u;
    let tail = u * (z * poly32(z));

    let s = if swap != x_neg { -1.0 } else { 1.0 };
    let a_hi = if one {
        PI_4_HI_F
    } else if half {
        ATAN_HALF_HI_F
    } else {
        0.0
    };
    let a_lo = if one {
        PI_4_LO_F
    } else if half {
        ATAN_HALF_LO_F
    } else {
        0.0
    };
    let base_hi = if swap {
        PI_2_HI_F
    } else if x_neg {
        PI_HI_F
    } else {
        0.0
    };
    let base_lo = if swap {
        PI_2_LO_F
    } else if x_neg {
        PI_LO_F
    } else {
        0.0
    };
    let (k_hi, k_lo) = offset32(s, a_hi, a_lo, base_hi, base_lo);
    let r = finish32(k_hi, k_lo, s, u, tail, du, y);
    if x.is_nan() || y.is_nan() { x + y } else { r }
}

/// [`atan2f`] for scalar code: the same bits as [`atan2f`] for every input, with real branches
/// (as [`atan2_scalar`]; here the common range of the larger operand is `[1e-18, 1e30]` and the
/// correction is skipped below `|u| < 1e-4`, as in [`atan2f`]). Does not vectorize: use
/// [`atan2f`] in loops over lanes.
///
/// ```
/// use dual_euler::elementary::{atan2f, atan2f_scalar};
///
/// for (y, x) in [(0.3, -0.7), (1.0, 1.0), (-0.0, -0.0), (1e-40, 3.0), (f32::INFINITY, -2.0)] {
///     assert_eq!(atan2f_scalar(y, x).to_bits(), atan2f(y, x).to_bits());
/// }
/// assert!(atan2f_scalar(1.0, f32::NAN).is_nan());
/// ```
#[inline]
pub fn atan2f_scalar(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // The common range, where prepare32 is the identity; the rest (NaN: x NaN makes den NaN) is
    // the branch-free function's.
    if y.is_nan() || !(1e-18..=1e30).contains(&den) {
        return atan2f_cold(y, x);
    }
    let (region, u, du) = if num > 0.6875 * den {
        // atan2's n and d of the region; no correction outside the first (see there).
        (2, (num - den) / (den + num), 0.0)
    } else if num > 0.4375 * den {
        (1, (2.0 * num - den) / (2.0 * den + num), 0.0)
    } else {
        // atan2's n = num - 0 = num and d = den + 0 = den: the same bits.
        let u = num / den;
        let du = if swap || x.is_sign_negative() || u < 1e-4 {
            0.0
        } else {
            remainder32(num, u, den) * recip32(den)
        };
        (0, u, du)
    };
    let z = u * u;
    let tail = u * (z * poly32(z));
    let [k_hi, k_lo, s] = OFFSETS32[4 * region + 2 * swap as usize + x.is_sign_negative() as usize];
    finish32(k_hi, k_lo, s, u, tail, du, y)
}

/// `atan2` for the library's generic scalar: [`atan2`] for `f64`, [`atan2f`] for `f32`, and
/// `RealField::atan2` for any other `T`. The choice is by type (`core::any::Any`), fixed at
/// monomorphization, so for `f64` and `f32` this compiles to the direct call.
#[inline(always)]
pub(crate) fn atan2_real<T: nalgebra::RealField + Copy>(y: T, x: T) -> T {
    use core::any::Any;
    let (dy, dx) = (&y as &dyn Any, &x as &dyn Any);
    if let (Some(&y), Some(&x)) = (dy.downcast_ref::<f64>(), dx.downcast_ref::<f64>()) {
        return nalgebra::convert(atan2(y, x));
    }
    if let (Some(&y), Some(&x)) = (dy.downcast_ref::<f32>(), dx.downcast_ref::<f32>()) {
        return T::from_subset(&atan2f(y, x));
    }
    y.atan2(x)
}

/// [`atan2_real`] with the scalar twins: [`atan2_scalar`] for `f64`, [`atan2f_scalar`] for
/// `f32` (the same bits as [`atan2_real`]), `RealField::atan2` for any other `T`. For the scalar
/// paths; [`atan2_real`] where the code runs in lanes.
#[inline(always)]
pub(crate) fn atan2_real_scalar<T: nalgebra::RealField + Copy>(y: T, x: T) -> T {
    use core::any::Any;
    let (dy, dx) = (&y as &dyn Any, &x as &dyn Any);
    if let (Some(&y), Some(&x)) = (dy.downcast_ref::<f64>(), dx.downcast_ref::<f64>()) {
        return nalgebra::convert(atan2_scalar(y, x));
    }
    if let (Some(&y), Some(&x)) = (dy.downcast_ref::<f32>(), dx.downcast_ref::<f32>()) {
        return T::from_subset(&atan2f_scalar(y, x));
    }
    y.atan2(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispatch_by_type() {
        // Bit-identical to the concrete functions, not to libm.
        let (y, x) = (0.3f64, -0.7f64);
        assert_eq!(atan2_real(y, x).to_bits(), atan2(y, x).to_bits());
        assert_eq!(
            atan2_real(y as f32, x as f32).to_bits(),
            atan2f(y as f32, x as f32).to_bits()
        );
    }

    #[test]
    fn dispatch_by_type_scalar() {
        let (y, x) = (0.3f64, -0.7f64);
        assert_eq!(atan2_real_scalar(y, x).to_bits(), atan2(y, x).to_bits());
        assert_eq!(
            atan2_real_scalar(y as f32, x as f32).to_bits(),
            atan2f(y as f32, x as f32).to_bits()
        );
    }

    /// The twins on every region, quadrant and special path (the bulk comparison, 10^8 per input
    /// family, is `crates/elementary-accuracy`'s).
    #[test]
    fn scalar_twins_same_bits() {
        let mags = [
            0.0,
            5e-324,
            1e-300,
            1e-270,
            1e-12,
            0.3,
            0.4375,
            0.5,
            0.6875,
            1.0,
            3.0,
            1e270,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
        ];
        for &a in &mags {
            for &b in &mags {
                for (sa, sb) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                    let (y, x) = (sa * a, sb * b);
                    let (w, g) = (atan2(y, x), atan2_scalar(y, x));
                    assert!(
                        w.to_bits() == g.to_bits() || (w.is_nan() && g.is_nan()),
                        "atan2({y:e}, {x:e}): {w:e} vs {g:e}"
                    );
                    let (y, x) = (y as f32, x as f32);
                    let (w, g) = (atan2f(y, x), atan2f_scalar(y, x));
                    assert!(
                        w.to_bits() == g.to_bits() || (w.is_nan() && g.is_nan()),
                        "atan2f({y:e}, {x:e}): {w:e} vs {g:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn special_values_f64() {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let inf = f64::INFINITY;
        let cases = [
            (0.0, 0.0, 0.0),
            (-0.0, 0.0, -0.0),
            (0.0, -0.0, PI),
            (-0.0, -0.0, -PI),
            (0.0, -1.0, PI),
            (-0.0, -1.0, -PI),
            (0.0, 1.0, 0.0),
            (-0.0, 1.0, -0.0),
            (1.0, 0.0, FRAC_PI_2),
            (1.0, -0.0, FRAC_PI_2),
            (-1.0, 0.0, -FRAC_PI_2),
            (inf, inf, FRAC_PI_4),
            (-inf, inf, -FRAC_PI_4),
            (inf, -inf, 3.0 * FRAC_PI_4),
            (-inf, -inf, -3.0 * FRAC_PI_4),
            (1.0, -inf, PI),
            (-1.0, -inf, -PI),
            (1.0, inf, 0.0),
            (-1.0, inf, -0.0),
            (inf, 1.0, FRAC_PI_2),
            (-inf, -1.0, -FRAC_PI_2),
            (f64::MAX, f64::MAX, FRAC_PI_4),
            (5e-324, 5e-324, FRAC_PI_4),
            (-f64::MAX, -f64::MAX, -3.0 * FRAC_PI_4),
        ];
        for (y, x, want) in cases {
            let got = atan2(y, x);
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "atan2({y:e}, {x:e}) = {got:e}"
            );
        }
        assert!(atan2(f64::NAN, 0.0).is_nan() && atan2(0.0, f64::NAN).is_nan());
        assert!(atan2(inf, f64::NAN).is_nan() && atan2(f64::NAN, inf).is_nan());
    }

    #[test]
    fn special_values_f32() {
        use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let inf = f32::INFINITY;
        let cases = [
            (0.0, 0.0, 0.0),
            (-0.0, 0.0, -0.0),
            (0.0, -0.0, PI),
            (-0.0, -0.0, -PI),
            (-0.0, -1.0, -PI),
            (1.0, 0.0, FRAC_PI_2),
            (inf, inf, FRAC_PI_4),
            (inf, -inf, 3.0 * FRAC_PI_4),
            (-1.0, -inf, -PI),
            (-1.0, inf, -0.0),
            (f32::MAX, f32::MAX, FRAC_PI_4),
        ];
        for (y, x, want) in cases {
            let got = atan2f(y, x);
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "atan2f({y:e}, {x:e}) = {got:e}"
            );
        }
        assert!(atan2f(f32::NAN, 0.0).is_nan() && atan2f(0.0, f32::NAN).is_nan());
    }
}
