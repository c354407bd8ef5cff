//! Time per decomposition: standard conventions (from a matrix and from a quaternion) and
//! generalized Euler angles with a prebuilt solver, next to nalgebra's `euler_angles` and a
//! floor of only the inverse-trigonometric calls the answer needs, on the same seeded inputs.
//!
//! ```text
//! cargo bench -p dual-euler --bench decompose
//! ```
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dual_euler::{Convention, DavenportSolver};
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

fn standard(c: &mut Criterion) {
    let rs = inputs();
    let qs: Vec<_> = rs
        .iter()
        .map(UnitQuaternion::from_rotation_matrix)
        .collect();
    let mut group = c.benchmark_group("standard");
    group.throughput(Throughput::Elements(N as u64));
    for name in ["ZXZ", "xyz"] {
        let conv: Convention = name.parse().unwrap();
        group.bench_function(BenchmarkId::new("ours_matrix", name), |b| {
            b.iter(|| {
                for r in &rs {
                    black_box(conv.decompose(black_box(r)));
                }
            })
        });
        group.bench_function(BenchmarkId::new("ours_quaternion", name), |b| {
            b.iter(|| {
                for q in &qs {
                    black_box(conv.decompose_quaternion(black_box(q)));
                }
            })
        });
    }
    // nalgebra's roll-pitch-yaw is extrinsic xyz.
    group.bench_function(BenchmarkId::new("nalgebra_euler_angles", "xyz"), |b| {
        b.iter(|| {
            for r in &rs {
                black_box(black_box(r).euler_angles());
            }
        })
    });
    // Floor: the three atan2 of a ZXZ decomposition and nothing else.
    group.bench_function(BenchmarkId::new("floor_3_atan2", "ZXZ"), |b| {
        b.iter(|| {
            for r in &rs {
                let m = black_box(r).matrix();
                black_box((
                    m[(0, 2)].atan2(-m[(1, 2)]),
                    m[(2, 0)].hypot(m[(2, 1)]).atan2(m[(2, 2)]),
                    m[(2, 0)].atan2(m[(2, 1)]),
                ));
            }
        })
    });
    group.finish();
}

fn davenport(c: &mut Criterion) {
    let rs = inputs();
    let axes = [
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ];
    let solver = DavenportSolver::new(axes).unwrap();
    let mut group = c.benchmark_group("davenport");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("ours_prebuilt_solver", |b| {
        b.iter(|| {
            for r in &rs {
                black_box(solver.decompose(black_box(r)));
            }
        })
    });
    // Floor: six atan2 on entries of each input.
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
    group.bench_function("build_solver", |b| {
        b.iter(|| black_box(DavenportSolver::new(black_box(axes)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, standard, davenport);
criterion_main!(benches);
