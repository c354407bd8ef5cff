//! Accuracy of `dual_euler::elementary` against a higher-precision reference.
//!
//! - `f64` [`atan2`] against `atan2l` (C, `csrc/reference.c`):
//!   on x86-64 Linux the x87 80-bit format (64-bit significand), where glibc's `atan2l` is the
//!   `fpatan` instruction, within 1 ulp of 64 bits, i.e. 2^-11 `f64` ulp. The error of our result
//!   is measured against that value (not against it rounded to `f64`), in `long double`
//!   arithmetic, so it is in fractions of an ulp, within +-2^-11 ulp. [`check_reference`] refuses a `long double` of less than 64 bits.
//! - `f32` [`atan2f`] against `f64` libm `atan2` (within 1 `f64`
//!   ulp: 2^-29 `f32` ulp).
//!
//! The unit is the ulp of the reference's binade (`2^(e - 52)` for `f64`, `2^(e - 23)` for `f32`,
//! with `e` at least the smallest normal exponent, so subnormal results count in the subnormal
//! spacing). The input families are in [`Family`]; the binary runs 10^8 per family, the test
//! command (`tests/accuracy.rs`) 2 x 10^5 per family and every special pair.
//!
//! The scalar twins [`atan2_scalar`] and [`atan2f_scalar`] are compared with [`atan2`] and
//! [`atan2f`] bit for bit ([`twins`], [`twin_specials64`], [`twin_specials32`]): on every family
//! of [`Family::TWINS`] (the five above and [`Family::Breakpoints`]) and on every special pair.

use dual_euler::elementary::{atan2, atan2_scalar, atan2f, atan2f_scalar};

unsafe extern "C" {
    fn reference_mant_dig() -> i32;
    fn reference_atan2(y: f64, x: f64, hi: *mut f64, lo: *mut f64);
    fn reference_error(y: f64, x: f64, ours: f64, ulp: f64) -> f64;
}

/// Panics unless the C `long double` has at least a 64-bit significand.
pub fn check_reference() {
    // SAFETY: a C function without arguments returning an int.
    let dig = unsafe { reference_mant_dig() };
    assert!(
        dig >= 64,
        "long double has a {dig}-bit significand here: atan2l is no reference for f64"
    );
}

/// `atan2(y, x)` as a double-word `hi + lo` from `atan2l` (see the crate docs).
pub fn reference(y: f64, x: f64) -> (f64, f64) {
    let (mut hi, mut lo) = (0.0, 0.0);
    // SAFETY: the C function writes one double through each of two valid pointers.
    unsafe { reference_atan2(y, x, &mut hi, &mut lo) };
    (hi, lo)
}

fn ulp64(r: f64) -> f64 {
    let e = ((r.abs().to_bits() >> 52) as i32 - 1023).max(-1022);
    // 2^e times 2^-52: exact, also when the product is subnormal.
    f64::from_bits(((e + 1023) as u64) << 52) * f64::from_bits((1023 - 52) << 52)
}

fn ulp32(r: f64) -> f64 {
    // The f32 binade of r, in f64.
    let r32 = (r as f32).abs();
    let e = ((r32.to_bits() >> 23) as i32 - 127).max(-126);
    f64::from_bits(((e - 23 + 1023) as u64) << 52)
}

/// One evaluation: our result, the error in ulps against the reference and the distance in
/// whole ulps from the reference rounded to the format (`u64::MAX` for a special-value mismatch).
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// `y`.
    pub y: f64,
    /// `x`.
    pub x: f64,
    /// Our result (an `f32` widened, for `atan2f`).
    pub ours: f64,
    /// The error in ulps against the reference.
    pub ulps: f64,
    /// Whole ulps from the reference rounded to the format (0: correctly rounded).
    pub steps: u64,
}

fn special(ours: f64, want: f64) -> Option<(f64, u64)> {
    if want.is_nan() || ours.is_nan() || want.is_infinite() || ours.is_infinite() || want == 0.0 {
        let same = (want.is_nan() && ours.is_nan()) || ours.to_bits() == want.to_bits();
        return Some(if same {
            (0.0, 0)
        } else {
            (f64::INFINITY, u64::MAX)
        });
    }
    None
}

fn steps64(a: f64, b: f64) -> u64 {
    if a.is_sign_negative() != b.is_sign_negative() {
        return u64::MAX;
    }
    a.to_bits().abs_diff(b.to_bits())
}

/// `atan2` on `(y, x)` against `atan2l`.
pub fn sample64(y: f64, x: f64) -> Sample {
    let ours = atan2(y, x);
    let (hi, _) = reference(y, x);
    let (ulps, steps) = special(ours, hi).unwrap_or_else(|| {
        // SAFETY: a C function of four doubles returning a double.
        let e = unsafe { reference_error(y, x, ours, ulp64(hi)) };
        (e.abs(), steps64(ours, hi))
    });
    Sample {
        y,
        x,
        ours,
        ulps,
        steps,
    }
}

/// `atan2f` on `(y, x)` (both exactly `f32`) against `f64` libm.
pub fn sample32(y: f32, x: f32) -> Sample {
    let ours = atan2f(y, x);
    let want = (y as f64).atan2(x as f64);
    let (ulps, steps) = special(ours as f64, want as f32 as f64).unwrap_or_else(|| {
        let d = ours as f64 - want;
        let w = want as f32;
        let steps = if ours.is_sign_negative() != w.is_sign_negative() {
            u64::MAX
        } else {
            ours.to_bits().abs_diff(w.to_bits()) as u64
        };
        ((d / ulp32(want)).abs(), steps)
    });
    Sample {
        y: y as f64,
        x: x as f64,
        ours: ours as f64,
        ulps,
        steps,
    }
}

/// A small fast generator (SplitMix64), seeded, so every run sees the same inputs.
pub struct Rng(u64);

impl Rng {
    /// The generator with a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    /// 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[lo, hi]` (integers).
    pub fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as i64
    }
    fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }
}

/// The input families (the same for both precisions; for `f32` the pairs are drawn in `f32`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// `(sin t, cos t)` with `t` uniform in `[-pi, pi]`.
    Circle,
    /// `|y|` and `|x|` log-uniform and independent over the whole exponent range (a uniform
    /// exponent field, subnormals included, and a random significand), random signs.
    LogUniform,
    /// Near the axes: `|small / large|` log-uniform in `[2^-60, 2^-4]`, the pair at a
    /// log-uniform scale, either order, random signs.
    Axes,
    /// Near the diagonals: `|y| = |x| (1 + d)`, `|d|` log-uniform in `[2^-56, 2^-3]` with a random
    /// sign, log-uniform scale, random signs.
    Diagonal,
    /// Tiny and huge ratios: exponents apart by 20 to 1100 (results that are subnormal, or
    /// within an ulp or so of `0`, `+-pi/2`, `+-pi`), random significands, either order.
    Ratios,
    /// Where the scalar twins branch (for [`twins`]; not in [`Family::ALL`]): the ratio at
    /// `7/16`, `11/16` (the reductions) and `1/2` (`u = 0` in the middle one), the larger operand
    /// at the common range's ends (`1e+-270` for `f64`, `1e-18` and `1e30` for `f32`), and the
    /// ratio at the correction's cutoff (`1e-12`, `1e-4`); each times `1 + d`, `|d|` log-uniform
    /// in `[2^-60, 2^-2]` or (one in eight) `d = 0`, random signs, either order.
    Breakpoints,
}

impl Family {
    /// Every family, in report order.
    pub const ALL: [Family; 5] = [
        Family::Circle,
        Family::LogUniform,
        Family::Axes,
        Family::Diagonal,
        Family::Ratios,
    ];

    /// The families of the twins' comparison: [`Family::ALL`] and [`Family::Breakpoints`].
    pub const TWINS: [Family; 6] = [
        Family::Circle,
        Family::LogUniform,
        Family::Axes,
        Family::Diagonal,
        Family::Ratios,
        Family::Breakpoints,
    ];

    /// The family's name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Family::Circle => "circle",
            Family::LogUniform => "log-uniform",
            Family::Axes => "near axes",
            Family::Diagonal => "near |y| = |x|",
            Family::Ratios => "tiny/huge ratios",
            Family::Breakpoints => "breakpoints",
        }
    }

    /// One `f64` pair `(y, x)`.
    pub fn pair64(self, rng: &mut Rng) -> (f64, f64) {
        self.pair(rng, 1023, 1074)
    }

    /// One `f32` pair `(y, x)`.
    pub fn pair32(self, rng: &mut Rng) -> (f32, f32) {
        loop {
            let (y, x) = match self {
                Family::LogUniform => {
                    let mut any = || {
                        let b =
                            (rng.int(0, 254) as u32) << 23 | (rng.next_u64() as u32 & 0x7F_FFFF);
                        f32::from_bits(b | ((rng.next_u64() as u32) << 31))
                    };
                    (any(), any())
                }
                _ => {
                    let (y, x) = self.pair(rng, 127, 149);
                    (y as f32, x as f32)
                }
            };
            if y.is_finite() && x.is_finite() {
                return (y, x);
            }
        }
    }

    /// `emax`: largest exponent; `emin`: the exponent of the smallest subnormal, negated.
    fn pair(self, rng: &mut Rng, emax: i64, emin: i64) -> (f64, f64) {
        let scale = |rng: &mut Rng, lo: i64, hi: i64| (rng.int(lo, hi) as f64).exp2();
        let (y, x) = match self {
            Family::Circle => {
                let t = (rng.unit() * 2.0 - 1.0) * core::f64::consts::PI;
                return (t.sin(), t.cos());
            }
            Family::LogUniform => {
                let mut any = || {
                    let b = (rng.int(0, 2046) as u64) << 52 | (rng.next_u64() >> 12);
                    f64::from_bits(b | (rng.next_u64() << 63))
                };
                return (any(), any());
            }
            Family::Axes => {
                let r = (-(rng.unit() * 56.0 + 4.0)).exp2() * (1.0 + rng.unit());
                let s = scale(rng, -emax / 2, emax / 2) * (1.0 + rng.unit());
                (s * r, s)
            }
            Family::Diagonal => {
                let d = (-(rng.unit() * 53.0 + 3.0)).exp2() * rng.sign();
                let s = scale(rng, -emax / 2, emax / 2) * (1.0 + rng.unit());
                (s * (1.0 + d), s)
            }
            Family::Ratios => {
                let gap = rng.int(20, 1100.min(emax + emin - 2));
                let lo = rng.int(-emin, emax - gap);
                let small = (lo as f64).exp2() * (1.0 + rng.unit());
                let large = ((lo + gap) as f64).exp2() * (1.0 + rng.unit());
                (small, large)
            }
            Family::Breakpoints => {
                let d = if rng.next_u64() & 7 == 0 {
                    0.0
                } else {
                    (-(rng.unit() * 58.0 + 2.0)).exp2() * rng.sign()
                };
                let wide = emax > 127;
                let s = scale(rng, -emax / 4, emax / 4) * (1.0 + rng.unit());
                match rng.int(0, 4) {
                    0 => (s * 0.4375 * (1.0 + d), s),
                    1 => (s * 0.6875 * (1.0 + d), s),
                    2 => (s * 0.5 * (1.0 + d), s),
                    3 => {
                        let ends = if wide { [1e-270, 1e270] } else { [1e-18, 1e30] };
                        let den = ends[(rng.next_u64() & 1) as usize] * (1.0 + d);
                        (den * rng.unit(), den)
                    }
                    _ => (s * if wide { 1e-12 } else { 1e-4 } * (1.0 + d), s),
                }
            }
        };
        let (y, x) = if rng.next_u64() & 1 == 0 {
            (y, x)
        } else {
            (x, y)
        };
        (y * rng.sign(), x * rng.sign())
    }
}

/// The special pairs: every combination of signed zeros, subnormals, ones, the largest finite,
/// infinities and NaN, plus the axes and the diagonals at several scales.
pub fn special_pairs() -> Vec<(f64, f64)> {
    let mags = [
        0.0,
        f64::from_bits(1),
        f64::from_bits(0x000F_FFFF_FFFF_FFFF),
        f64::MIN_POSITIVE,
        1e-300,
        0.5,
        1.0,
        3.0,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    let mut v = Vec::new();
    for &a in &mags {
        for &b in &mags {
            for (sa, sb) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                v.push((sa * a, sb * b));
            }
        }
    }
    v
}

/// Special pairs for `f32` (the same list, in `f32` magnitudes).
pub fn special_pairs32() -> Vec<(f32, f32)> {
    let mags = [
        0.0,
        f32::from_bits(1),
        f32::from_bits(0x007F_FFFF),
        f32::MIN_POSITIVE,
        1e-30,
        0.5,
        1.0,
        3.0,
        1e30,
        f32::MAX,
        f32::INFINITY,
        f32::NAN,
    ];
    let mut v = Vec::new();
    for &a in &mags {
        for &b in &mags {
            for (sa, sb) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                v.push((sa * a, sb * b));
            }
        }
    }
    v
}

fn is_special(v: f64) -> bool {
    v == 0.0 || !v.is_finite()
}

/// The special pairs: those with a zero, infinite or NaN input are checked against libm bit for
/// bit (NaN as NaN) and returned when they differ; the others (subnormals, the largest finite,
/// the axes and diagonals) are measured against the reference into the summary.
pub fn special64() -> (Summary, Vec<(f64, f64, f64, f64)>) {
    let mut sum = Summary::new(5);
    let mut bad = Vec::new();
    for (y, x) in special_pairs() {
        if is_special(y) || is_special(x) {
            let (a, b) = (atan2(y, x), y.atan2(x));
            if !((a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()) {
                bad.push((y, x, a, b));
            }
        } else {
            sum.add(sample64(y, x));
        }
    }
    (sum, bad)
}

/// The same for `atan2f` (libm: `f64` `atan2` rounded to `f32`).
pub fn special32() -> (Summary, Vec<(f32, f32, f32, f32)>) {
    let mut sum = Summary::new(5);
    let mut bad = Vec::new();
    for (y, x) in special_pairs32() {
        if is_special(y as f64) || is_special(x as f64) {
            let (a, b) = (atan2f(y, x), (y as f64).atan2(x as f64) as f32);
            if !((a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()) {
                bad.push((y, x, a, b));
            }
        } else {
            sum.add(sample32(y, x));
        }
    }
    (sum, bad)
}

/// The summary of one family: count, largest error (ulps), the inputs that gave it, the
/// histogram of whole ulps from the rounded reference (0, 1, 2, more) and the `keep` worst.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Samples.
    pub n: u64,
    /// Largest error in ulps.
    pub max_ulps: f64,
    /// Whole ulps from the rounded reference: 0, 1, 2, more.
    pub steps: [u64; 4],
    /// The worst samples, worst first.
    pub worst: Vec<Sample>,
    keep: usize,
}

impl Summary {
    /// An empty summary keeping the `keep` worst samples.
    pub fn new(keep: usize) -> Self {
        Summary {
            keep,
            ..Default::default()
        }
    }
    /// Adds one sample.
    pub fn add(&mut self, s: Sample) {
        self.n += 1;
        self.steps[(s.steps.min(3)) as usize] += 1;
        if s.ulps > self.max_ulps || s.ulps.is_nan() {
            self.max_ulps = if s.ulps.is_nan() {
                f64::INFINITY
            } else {
                s.ulps
            };
        }
        if self.keep > 0
            && (self.worst.len() < self.keep || s.ulps > self.worst[self.worst.len() - 1].ulps)
        {
            let at = self.worst.partition_point(|w| w.ulps >= s.ulps);
            self.worst.insert(at, s);
            self.worst.truncate(self.keep);
        }
    }
}

/// Runs `n` samples of a family for `f64` (`wide = true`) or `f32`, from a seed.
pub fn run(family: Family, wide: bool, n: u64, seed: u64, keep: usize) -> Summary {
    let mut rng = Rng::new(seed ^ (family as u64 + 1).wrapping_mul(0x9E37_79B9));
    let mut sum = Summary::new(keep);
    for _ in 0..n {
        let s = if wide {
            let (y, x) = family.pair64(&mut rng);
            sample64(y, x)
        } else {
            let (y, x) = family.pair32(&mut rng);
            sample32(y, x)
        };
        sum.add(s);
    }
    sum
}

/// The scalar twin against the branch-free function on one family: samples, how many differ in
/// any bit, and the first that did `(y, x, branch-free bits, twin bits)`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Twins {
    /// Samples.
    pub n: u64,
    /// Results that differ in any bit (NaN results included: compared bit for bit too).
    pub differ: u64,
    /// The first difference: `y`, `x`, the branch-free result's bits, the twin's bits.
    pub first: Option<(f64, f64, u64, u64)>,
}

impl Twins {
    fn add(&mut self, y: f64, x: f64, want: u64, got: u64) {
        self.n += 1;
        if want != got {
            self.differ += 1;
            self.first.get_or_insert((y, x, want, got));
        }
    }
}

/// Compares [`atan2_scalar`] with [`atan2`] (`wide = true`) or [`atan2f_scalar`] with
/// [`atan2f`] bit for bit on `n` pairs of a family, from a seed.
pub fn twins(family: Family, wide: bool, n: u64, seed: u64) -> Twins {
    let mut rng = Rng::new(seed ^ (family as u64 + 1).wrapping_mul(0x9E37_79B9));
    let mut t = Twins::default();
    for _ in 0..n {
        if wide {
            let (y, x) = family.pair64(&mut rng);
            t.add(y, x, atan2(y, x).to_bits(), atan2_scalar(y, x).to_bits());
        } else {
            let (y, x) = family.pair32(&mut rng);
            t.add(
                y as f64,
                x as f64,
                atan2f(y, x).to_bits() as u64,
                atan2f_scalar(y, x).to_bits() as u64,
            );
        }
    }
    t
}

/// NaNs of both signs, quiet and signalling, with several payloads.
fn nans64() -> [f64; 6] {
    [
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7FF8_0000_0000_0001),
        f64::from_bits(0xFFFC_DEAD_BEEF_0000),
        f64::from_bits(0x7FF0_0000_0000_0001),
        f64::from_bits(0xFFF4_0000_0000_0000),
    ]
}

/// The twins' special pairs for `f64`: [`special_pairs`], every NaN of a set (both signs, quiet
/// and signalling payloads) against every special magnitude and against each other, and the
/// common range's ends (`1e+-270` and their neighbours) against several ratios.
pub fn twin_pairs64() -> Vec<(f64, f64)> {
    let mut v = special_pairs();
    let mags = [
        0.0,
        -0.0,
        5e-324,
        1.0,
        -3.0,
        f64::MAX,
        f64::INFINITY,
        -f64::INFINITY,
    ];
    for a in nans64() {
        for b in mags.into_iter().chain(nans64()) {
            v.push((a, b));
            v.push((b, a));
        }
    }
    for end in [1e-270f64, 1e270] {
        for den in [
            f64::from_bits(end.to_bits() - 1),
            end,
            f64::from_bits(end.to_bits() + 1),
        ] {
            for r in [0.0, 1e-300, 0.3, 0.4375, 0.5, 0.6875, 0.9, 1.0] {
                for (sy, sx) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                    v.push((sy * den * r, sx * den));
                    v.push((sy * den, sx * den * r));
                }
            }
        }
    }
    v
}

/// The same for `f32` ([`special_pairs32`], NaNs, the ends `1e-18` and `1e30`).
pub fn twin_pairs32() -> Vec<(f32, f32)> {
    let mut v = special_pairs32();
    let nans = [
        f32::NAN,
        -f32::NAN,
        f32::from_bits(0x7FC0_0001),
        f32::from_bits(0xFFE0_BEEF),
        f32::from_bits(0x7F80_0001),
        f32::from_bits(0xFFA0_0000),
    ];
    let mags = [
        0.0,
        -0.0,
        1e-45,
        1.0,
        -3.0,
        f32::MAX,
        f32::INFINITY,
        -f32::INFINITY,
    ];
    for a in nans {
        for b in mags.into_iter().chain(nans) {
            v.push((a, b));
            v.push((b, a));
        }
    }
    for end in [1e-18f32, 1e30] {
        for den in [
            f32::from_bits(end.to_bits() - 1),
            end,
            f32::from_bits(end.to_bits() + 1),
        ] {
            for r in [0.0, 1e-30, 0.3, 0.4375, 0.5, 0.6875, 0.9, 1.0] {
                for (sy, sx) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                    v.push((sy * den * r, sx * den));
                    v.push((sy * den, sx * den * r));
                }
            }
        }
    }
    v
}

/// The twins bit for bit on [`twin_pairs64`].
pub fn twin_specials64() -> Twins {
    let mut t = Twins::default();
    for (y, x) in twin_pairs64() {
        t.add(y, x, atan2(y, x).to_bits(), atan2_scalar(y, x).to_bits());
    }
    t
}

/// The twins bit for bit on [`twin_pairs32`].
pub fn twin_specials32() -> Twins {
    let mut t = Twins::default();
    for (y, x) in twin_pairs32() {
        let (a, b) = (atan2f(y, x).to_bits(), atan2f_scalar(y, x).to_bits());
        t.add(y as f64, x as f64, a as u64, b as u64);
    }
    t
}
