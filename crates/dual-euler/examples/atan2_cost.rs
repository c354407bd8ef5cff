//! Instructions per call of the library's own `atan2` (`dual_euler::elementary`) against libm's,
//! in `f64` and `f32` (BENCHMARKS.md, "The library's own `atan2`"): 10^5 calls on seeded inputs
//! in `[-1, 1]^2`, run under callgrind; subtract the `none` loop and divide by 10^5:
//!
//! ```text
//! cargo build --release --example atan2_cost
//! for w in none ours libm ours_f32 libm_f32; do valgrind --tool=callgrind \
//!     --callgrind-out-file=/dev/null target/release/examples/atan2_cost $w 2>&1 | grep Collected; done
//! ```
//! Each call is kept scalar (`black_box` on its input and a running sum), as in the library's
//! scalar paths. The accuracy is measured by `crates/elementary-accuracy` (ACCURACY.md).
use dual_euler::elementary::{atan2, atan2f};
use std::hint::black_box;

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
    let mut acc = 0.0;
    for &(y, x) in &xs {
        let y = black_box(y);
        acc += match which.as_str() {
            "ours" => atan2(y, x),
            "libm" => y.atan2(x),
            "ours_f32" => atan2f(y as f32, x as f32) as f64,
            "libm_f32" => (y as f32).atan2(x as f32) as f64,
            _ => y + x,
        };
    }
    println!("{acc}");
}
