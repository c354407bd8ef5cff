//! Generalized Euler angles, both sets, with a prebuilt solver: ours against the `ik-geo`
//! crate's subproblems (SP4 then SP1, as its spherical-wrist solver does) and against a floor of
//! only the six `atan2` both sets need, on the same seeded inputs.
//!
//! ```text
//! cd benches/peers && cargo bench --bench peers -- --warm-up-time 1 --measurement-time 3
//! ```
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dual_euler::DavenportSolver;
use dual_euler_peers::ik_geo_sets;
use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use std::hint::black_box;

const N: usize = 1024;

fn inputs() -> Vec<Rotation3<f64>> {
    let mut g = StdRng::seed_from_u64(7);
    (0..N)
        .map(|_| {
            let q = Quaternion::new(
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
            );
            UnitQuaternion::from_quaternion(q).to_rotation_matrix()
        })
        .collect()
}

fn to32(r: &Rotation3<f64>) -> nalgebra32::Rotation3<f64> {
    nalgebra32::Rotation3::from_matrix_unchecked(nalgebra32::Matrix3::from_column_slice(
        r.matrix().as_slice(),
    ))
}

fn davenport(c: &mut Criterion) {
    let axes = [
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ]
    .map(|v| v.normalize());
    let axes32 = axes.map(|v| nalgebra32::Vector3::new(v.x, v.y, v.z));
    let solver = DavenportSolver::new(axes).unwrap();
    let rs = inputs();
    let rs32: Vec<_> = rs.iter().map(to32).collect();
    // Both must solve the same problem: every ik-geo set of a reachable rotation is one of ours.
    let mut agree = 0;
    for (r, r32) in rs.iter().zip(&rs32) {
        let ours = solver.decompose(r);
        if let dual_euler::Davenport::Regular { .. } = ours {
            for s in ik_geo_sets(&axes32, r32) {
                let back = solver.compose(s);
                if (back.matrix() - r.matrix()).abs().max() < 1e-9 {
                    agree += 1;
                }
            }
        }
    }
    println!("ik-geo sets that compose back on reachable inputs: {agree}");
    let mut group = c.benchmark_group("davenport_peers");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("ours_prebuilt_solver", |b| {
        b.iter(|| {
            for r in &rs {
                black_box(solver.decompose(black_box(r)));
            }
        })
    });
    group.bench_function("ik_geo_sp4_sp1", |b| {
        b.iter(|| {
            for r in &rs32 {
                black_box(ik_geo_sets(&axes32, black_box(r)));
            }
        })
    });
    group.bench_function("floor_6_atan2", |b| {
        b.iter(|| {
            for r in &rs {
                let m = black_box(r).matrix();
                black_box((
                    m[(0, 2)].atan2(m[(1, 2)]),
                    m[(2, 0)].atan2(m[(2, 1)]),
                    m[(0, 1)].atan2(m[(1, 1)]),
                    m[(1, 0)].atan2(m[(0, 0)]),
                    m[(2, 2)].atan2(m[(1, 2)]),
                    m[(0, 0)].atan2(m[(2, 0)]),
                ));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, davenport);
criterion_main!(benches);
