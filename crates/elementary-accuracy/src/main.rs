//! `cargo run --release -p elementary-accuracy -- [N] [f64|f32|both]`: N samples per input family
//! (default 10^8) of `dual_euler::elementary::{atan2, atan2f}` against the reference (crate docs),
//! then the special pairs against libm bit for bit. Prints, per family, the largest error in ulps
//! and the histogram of whole ulps from the rounded reference, then the 20 worst `f64` inputs as
//! `y x ours` lines (`{:?}`, exact round trip) for `spot_check.py` (mpmath, 50 digits).
//!
//! `cargo run --release -p elementary-accuracy -- [N] twins`: instead, the scalar twins
//! (`atan2_scalar`, `atan2f_scalar`) against the branch-free functions bit for bit, N pairs per
//! family of `Family::TWINS` and every twin special pair, in both precisions.
use elementary_accuracy::{
    Family, Summary, Twins, check_reference, run, special32, special64, twin_specials32,
    twin_specials64, twins,
};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).map_or(100_000_000, |s| {
        s.parse::<f64>().expect("N: a number of samples per family") as u64
    });
    let which = args.get(2).map_or("both", String::as_str);
    if which == "twins" {
        compare_twins(n);
        return;
    }
    check_reference();
    for (wide, name) in [(true, "atan2 (f64)"), (false, "atan2f (f32)")] {
        if (wide && which == "f32") || (!wide && which == "f64") {
            continue;
        }
        println!("{name}: {n} inputs per family");
        println!("| family | max ulps | 0 | 1 | 2 | more | seconds |");
        println!("|---|---|---|---|---|---|---|");
        let mut all = Summary::new(20);
        for (i, fam) in Family::ALL.into_iter().enumerate() {
            let t = Instant::now();
            let s = run(fam, wide, n, 0x5EED_0000 + i as u64, 20);
            println!(
                "| {} | {:.4} | {} | {} | {} | {} | {:.1} |",
                fam.name(),
                s.max_ulps,
                s.steps[0],
                s.steps[1],
                s.steps[2],
                s.steps[3],
                t.elapsed().as_secs_f64()
            );
            for w in s.worst {
                all.add(w);
            }
        }
        let (special, bad) = if wide {
            let (s, b) = special64();
            (s, b.len())
        } else {
            let (s, b) = special32();
            (s, b.len())
        };
        println!(
            "special pairs: zero/inf/NaN differing from libm: {bad}; the other {}: max {:.4} ulps",
            special.n, special.max_ulps
        );
        println!("worst (y x ours ulps):");
        for w in &all.worst {
            println!("{:?} {:?} {:?} {:.4}", w.y, w.x, w.ours, w.ulps);
        }
    }
}

fn show(t: &Twins) -> String {
    match t.first {
        None => format!("{} / {}", t.differ, t.n),
        Some((y, x, a, b)) => format!(
            "{} / {} (first: ({y:?}, {x:?}): {a:#x} vs {b:#x})",
            t.differ, t.n
        ),
    }
}

fn compare_twins(n: u64) {
    println!("scalar twins against the branch-free functions, bit for bit: {n} pairs per family");
    println!("| family | `atan2` differing / compared | `atan2f` differing / compared | seconds |");
    println!("|---|---|---|---|");
    let mut differ = 0;
    for (i, fam) in Family::TWINS.into_iter().enumerate() {
        let t = Instant::now();
        let seed = 0x7_1115_0000 + i as u64;
        let (a, b) = (twins(fam, true, n, seed), twins(fam, false, n, seed));
        differ += a.differ + b.differ;
        println!(
            "| {} | {} | {} | {:.1} |",
            fam.name(),
            show(&a),
            show(&b),
            t.elapsed().as_secs_f64()
        );
    }
    let (a, b) = (twin_specials64(), twin_specials32());
    differ += a.differ + b.differ;
    println!("| special pairs | {} | {} | |", show(&a), show(&b));
    println!("differing in all: {differ}");
}
