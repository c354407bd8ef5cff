//! Time from a `.c3d` file to CSV for a long synthetic trial: `cargo run --release -p
//! dual-euler-mocap --example throughput [FRAMES]` (default 120,000 frames: 10 minutes at
//! 200 Hz) with hip, knee and ankle on both sides.

use dual_euler::jcs::{Joint, Side};
use dual_euler_mocap::{Capture, EXAMPLE_MAP_TOML, MarkerMap, Trial, isb, synthetic};
use std::time::Instant;

fn main() {
    let frames: usize = std::env::args()
        .nth(1)
        .map_or(120_000, |s| s.parse().expect("FRAMES is a number"));
    let isb = isb();
    let map = MarkerMap::from_toml(EXAMPLE_MAP_TOML, "example").unwrap();
    let names = ["hip", "knee", "ankle"];
    let joints: Vec<Joint> = names.iter().map(|n| Joint::new(n, &isb).unwrap()).collect();
    let (capture, _) = synthetic::capture(&joints, &map, frames, 200.0).unwrap();
    let dir = std::env::temp_dir();
    let c3d = dir.join("dual-euler-mocap-throughput.c3d");
    let csv = dir.join("dual-euler-mocap-throughput.csv");
    capture.write_c3d(&c3d).unwrap();
    let t0 = Instant::now();
    let back = Capture::read_c3d(&c3d).unwrap();
    let t1 = Instant::now();
    let trial = Trial::run(&back, &map, &names, &Side::ALL, &isb).unwrap();
    let t2 = Instant::now();
    let f = std::io::BufWriter::new(std::fs::File::create(&csv).unwrap());
    trial.write_csv(f).unwrap();
    let t3 = Instant::now();
    println!(
        "{frames} frames, {} markers: read {:.3} s, decompose {:.3} s, CSV {:.3} s, total {:.3} s",
        back.labels.len(),
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        (t3 - t2).as_secs_f64(),
        (t3 - t0).as_secs_f64()
    );
}
