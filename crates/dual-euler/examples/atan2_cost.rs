//! What a cheaper `atan2` would buy (BENCHMARKS.md, the targets of issue 6): a Cephes-style
//! `atan2` (range reduction to `[0, 1]`, then `atan` as Cephes' rational `P(z)/Q(z)` of degree
//! 4/5, with the `pi/4` reduction above 0.66) against libm's, in accuracy (ulps on 2e7 inputs)
//! and in instructions per call (run under callgrind; subtract the `none` loop):
//!
//! ```text
//! cargo build --release --example atan2_cost
//! target/release/examples/atan2_cost accuracy
//! for w in none fast libm; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/atan2_cost $w 2>&1 | grep Collected; done
//! ```
//! The library does not use it: see BENCHMARKS.md for why.

const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136_2e2,
    -6.485_021_904_942_025e1,
];
const Q: [f64; 5] = [
    2.485_846_490_142_306_3e1,
    1.650_270_098_316_988_6e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];
/// `pi/2 - fl(pi/2)`.
const MOREBITS: f64 = 6.123_233_995_736_766e-17;

#[inline(never)]
fn fast_atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    if den.is_nan() || den == 0.0 || den == f64::INFINITY || num.is_nan() {
        return y.atan2(x);
    }
    let t = num / den;
    let big = t > 0.66;
    let u = if big { (t - 1.0) / (t + 1.0) } else { t };
    let z = u * u;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let mut r = u + u * (z * p / q);
    if big {
        r = FRAC_PI_4 + (r + 0.5 * MOREBITS);
    }
    // The quadrant, with the low part of pi/2 and pi kept.
    r = match (swap, x.is_sign_negative()) {
        (false, false) => r,
        (true, false) => FRAC_PI_2 + (MOREBITS - r),
        (true, true) => FRAC_PI_2 + (MOREBITS + r),
        (false, true) => PI + (2.0 * MOREBITS - r),
    };
    if y.is_sign_negative() { -r } else { r }
}

fn ulps(a: f64, b: f64) -> u64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        0
    } else {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let mut s: u64 = 88_172_645_463_325_252;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    if which == "accuracy" {
        let mut hist = [0u64; 4];
        for i in 0..20_000_000u64 {
            let (y, x) = if i % 3 == 0 {
                (rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0)
            } else {
                let (e1, e2) = ((rnd() * 40.0 - 20.0).exp2(), (rnd() * 40.0 - 20.0).exp2());
                ((rnd() * 2.0 - 1.0) * e1, (rnd() * 2.0 - 1.0) * e2)
            };
            hist[(ulps(fast_atan2(y, x), y.atan2(x)) as usize).min(3)] += 1;
        }
        let mut special = 0;
        for y in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            5e-324,
            f64::INFINITY,
            f64::NAN,
        ] {
            for x in [
                0.0,
                -0.0,
                1.0,
                -1.0,
                1e-300,
                -5e-324,
                f64::NEG_INFINITY,
                f64::NAN,
            ] {
                special += ulps(fast_atan2(y, x), y.atan2(x));
            }
        }
        println!(
            "ulps from libm over 2e7 inputs: 0: {}, 1: {}, 2: {}, more: {}",
            hist[0], hist[1], hist[2], hist[3]
        );
        println!(
            "total ulps over 64 special pairs (zeros, infinities, NaN, subnormals): {special}"
        );
        return;
    }
    let xs: Vec<(f64, f64)> = (0..100_000)
        .map(|_| (rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0))
        .collect();
    let mut acc = 0.0;
    for &(y, x) in &xs {
        let y = std::hint::black_box(y);
        acc += match which.as_str() {
            "fast" => fast_atan2(y, x),
            "libm" => y.atan2(x),
            _ => y + x,
        };
    }
    println!("{acc}");
}
