//! The near-lock study: Davenport angles, screws about three lines and the 3C robot with the
//! middle joint `0` (exact lock) or `1e-12..1e-4` rad from the configuration where joint axes 1
//! and 3 line up. Every case is composed from known joint values; the answer must be regular or a
//! lock family, every returned solution must compose back (the crate's exactness predicate), and
//! one of them must be the generating solution (within the problem's conditioning: near a lock
//! `a1`, `a3` are known individually only to about `eps / distance`, and the split of `d1 +- d3`
//! only to about `eps / distance^2`, as moving it changes the pose only to second order).
//!
//! ```text
//! cargo run --release --example near_lock -- 10000
//! ```
//!
//! Families: `davenport` (random axes admitting a lock, `n3 = R_n2(phi) (s n1)`), `screw/parallel`
//! (line 3 parallel to line 1), `screw/general` (directions as in `davenport`, random points up to
//! 10), `3c` (random links with `alpha_2 = +-alpha_1`, lengths up to 10, random base and tool).
#[path = "../tests/common/near_lock.rs"]
mod near_lock;

use rand::SeedableRng;
use rand::rngs::StdRng;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let mut g = StdRng::seed_from_u64(13);
    println!(
        "| family | cases | unreachable | missing the generating solution | not exact | one root twice | largest residual | kinds |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    near_lock::davenport(n, &mut g).line("davenport");
    near_lock::screw(n, true, &mut g).line("screw / line 3 parallel to line 1");
    near_lock::screw(n, false, &mut g).line("screw / general lock geometry");
    near_lock::three_c(n, &mut g).line("3C");
}
