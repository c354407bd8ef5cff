//! ZXZ from a matrix, ours (`Convention::decompose`) against glam's `DMat3::to_euler(ZXZ)`,
//! interleaved: 200 rounds, each timing 20 passes over the same 1024 seeded rotations with ours
//! and then with glam, so that both see the same load on this shared machine. Prints the
//! minimum and the median ns per rotation of each, glam's minimum over ours, and the median of
//! the per-round ratios (BENCHMARKS.md, "The library's own `atan2`"):
//!
//! ```text
//! cargo run --release -p dual-euler --example glam_interleaved
//! ```
use dual_euler::Convention;
use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let mut g = StdRng::seed_from_u64(7);
    let rs: Vec<Rotation3<f64>> = (0..1024)
        .map(|_| {
            UnitQuaternion::from_quaternion(Quaternion::new(
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
            ))
            .to_rotation_matrix()
        })
        .collect();
    let gm: Vec<glam::DMat3> = rs
        .iter()
        .map(|r| glam::DMat3::from_cols_slice(r.matrix().as_slice()))
        .collect();
    let conv: Convention = "ZXZ".parse().unwrap();
    let (mut ours, mut theirs) = (vec![], vec![]);
    for _ in 0..200 {
        ours.push(time(|| {
            for r in &rs {
                black_box(conv.decompose(black_box(r)));
            }
        }));
        theirs.push(time(|| {
            for m in &gm {
                black_box(black_box(m).to_euler(glam::EulerRot::ZXZ));
            }
        }));
    }
    let ratios: Vec<f64> = ours.iter().zip(&theirs).map(|(a, b)| b / a).collect();
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[0], v[v.len() / 2])
    };
    let (o, t, mut r) = (med(&mut ours), med(&mut theirs), ratios);
    println!(
        "ours min {:.1} med {:.1} ns, glam min {:.1} med {:.1} ns; glam/ours: of the minima {:.2}, median of the rounds {:.2}",
        o.0,
        o.1,
        t.0,
        t.1,
        t.0 / o.0,
        med(&mut r).1
    );
}

/// ns per rotation of 20 passes of `pass` over the 1024 rotations. Generic, so that each pass
/// is compiled into it: through a `&mut dyn FnMut()` (this harness as first written) ours ran at
/// 57 ns, against 31 to 33 ns in criterion's loop and in this one.
fn time(mut pass: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    for _ in 0..20 {
        pass();
    }
    t0.elapsed().as_secs_f64() / 20.0 / 1024.0 * 1e9
}
