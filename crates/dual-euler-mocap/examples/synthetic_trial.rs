//! Writes a synthetic lower-limb trial (hip, knee, ankle on both sides from known joint
//! angles and translations, labelled by the example map, foot strikes at its start and end) as
//! a C3D file: `cargo run -p dual-euler-mocap --example synthetic_trial -- OUT.c3d [FRAMES]`.
//! The repository's `examples/walk.c3d` is its output with 100 frames at 100 Hz.

use dual_euler::jcs::Joint;
use dual_euler_mocap::{EXAMPLE_MAP_TOML, Event, MarkerMap, isb, synthetic};

fn main() {
    let mut args = std::env::args().skip(1);
    let out = args
        .next()
        .expect("usage: synthetic_trial OUT.c3d [FRAMES]");
    let frames: usize = args.next().map_or(100, |s| s.parse().expect("FRAMES"));
    let isb = isb();
    let map = MarkerMap::from_toml(EXAMPLE_MAP_TOML, "example").unwrap();
    let joints: Vec<Joint> = ["hip", "knee", "ankle"]
        .iter()
        .map(|n| Joint::new(n, &isb).unwrap())
        .collect();
    let rate = 100.0;
    let (mut capture, _) = synthetic::capture(&joints, &map, frames, rate).unwrap();
    let end = (frames - 1) as f64 / rate;
    for context in ["Right", "Left"] {
        for time in [0.0, end] {
            capture.events.push(Event {
                label: "Foot Strike".into(),
                context: context.into(),
                time,
            });
        }
    }
    capture.write_c3d(&out).unwrap();
}
