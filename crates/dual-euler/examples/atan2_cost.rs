//! Instructions per call of the library's own `atan2` (`dual_euler::elementary`), branch-free and
//! its scalar twin, against libm's, in `f64` and `f32` (BENCHMARKS.md, "The library's own
//! `atan2`"): 10^5 calls on seeded inputs in `[-1, 1]^2`, run under callgrind; subtract the
//! `none` loop and divide by 10^5:
//!
//! ```text
//! cargo build --release --example atan2_cost
//! for w in none ours scalar libm ours_f32 scalar_f32 libm_f32; do valgrind --tool=callgrind \
//!     --callgrind-out-file=/dev/null target/release/examples/atan2_cost $w 2>&1 | grep Collected; done
//! ```
//! `target/release/examples/atan2_cost time` prints ns per call of each (the same inputs,
//! 100 passes over them, the best of 5 runs; the empty loop not subtracted).
//!
//! Each call is kept scalar (`black_box` on its input and a running sum), as in the library's
//! scalar paths. The accuracy is measured by `crates/elementary-accuracy` (ACCURACY.md).
use dual_euler::elementary::{atan2, atan2_scalar, atan2f, atan2f_scalar};
use std::hint::black_box;
use std::time::Instant;

const WHICH: [&str; 7] = [
    "none",
    "ours",
    "scalar",
    "libm",
    "ours_f32",
    "scalar_f32",
    "libm_f32",
];

fn pass(xs: &[(f64, f64)], f: impl Fn(f64, f64) -> f64) -> f64 {
    let mut acc = 0.0;
    for &(y, x) in xs {
        acc += f(black_box(y), x);
    }
    acc
}

/// One pass of `which` over the inputs (the dispatch outside the loop).
fn run(which: &str, xs: &[(f64, f64)]) -> f64 {
    match which {
        "ours" => pass(xs, atan2),
        "scalar" => pass(xs, atan2_scalar),
        "libm" => pass(xs, f64::atan2),
        "ours_f32" => pass(xs, |y, x| atan2f(y as f32, x as f32) as f64),
        "scalar_f32" => pass(xs, |y, x| atan2f_scalar(y as f32, x as f32) as f64),
        "libm_f32" => pass(xs, |y, x| (y as f32).atan2(x as f32) as f64),
        _ => pass(xs, |y, x| y + x),
    }
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let mut s: u64 = 88_172_645_463_325_252;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let xs: Vec<(f64, f64)> = (0..100_000).map(|_| (rnd(), rnd())).collect();
    if which == "time" {
        for w in WHICH {
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let t = Instant::now();
                for _ in 0..100 {
                    black_box(run(w, &xs));
                }
                best = best.min(t.elapsed().as_secs_f64() / (100.0 * xs.len() as f64));
            }
            println!("{w}: {:.2} ns per call", best * 1e9);
        }
        return;
    }
    println!("{}", run(&which, &xs));
}
