//! Time per decomposition: standard conventions (from a matrix and from a quaternion) and
//! generalized Euler angles with a prebuilt solver, next to nalgebra's `euler_angles` and a
//! floor of only the inverse-trigonometric calls the answer needs, on the same seeded inputs;
//! dual ZXZ angles, generalized dual Euler angles and 3C inverse kinematics on poses of the
//! paper's robot, next to a Gauss-Newton solve on the forward kinematics.
//!
//! The `bulk` group is issue 16's: one million row-major matrices (and quaternions) through the
//! per-item batch entry points on every instruction set the CPU has (forced through
//! `batch::Kernels::new`), next to the scalar loop, glam's loop over the same array and a stream
//! of the same bytes (the memory bound); Davenport's batch next to six libm `atan2` per rotation.
//!
//! ```text
//! cargo bench -p dual-euler --bench decompose
//! cargo bench -p dual-euler --bench decompose -- bulk
//! ```
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dual_euler::generalized_dual::GeneralizedDualSolver;
use dual_euler::screw::{Line, dual_zxz};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Convention, DavenportSolver};
use nalgebra::{Isometry3, Matrix6, Quaternion, Rotation3, UnitQuaternion, Vector3, Vector6};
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
    // glam on the same inputs: `ZXZ` is ours `ZXZ`; glam's intrinsic `ZYX` is ours extrinsic
    // `xyz` (both R = R_z R_y R_x).
    let gm: Vec<glam::DMat3> = rs
        .iter()
        .map(|r| glam::DMat3::from_cols_slice(r.matrix().as_slice()))
        .collect();
    let gq: Vec<glam::DQuat> = qs
        .iter()
        .map(|q| glam::DQuat::from_xyzw(q.i, q.j, q.k, q.w))
        .collect();
    for (name, rot) in [("ZXZ", glam::EulerRot::ZXZ), ("xyz", glam::EulerRot::ZYX)] {
        group.bench_function(BenchmarkId::new("glam_matrix", name), |b| {
            b.iter(|| {
                for m in &gm {
                    black_box(black_box(m).to_euler(rot));
                }
            })
        });
        group.bench_function(BenchmarkId::new("glam_quaternion", name), |b| {
            b.iter(|| {
                for q in &gq {
                    black_box(black_box(*q).to_euler(rot));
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
                    (m[(2, 0)] * m[(2, 0)] + m[(2, 1)] * m[(2, 1)])
                        .sqrt()
                        .atan2(m[(2, 2)]),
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

fn paper_robot() -> ThreeC<f64> {
    let d = f64::to_radians;
    ThreeC::new([
        Link::new(d(-30.0), 35.0),
        Link::new(d(70.0), 0.0),
        Link::new(0.0, 30.0),
    ])
    .unwrap()
    .with_tool(Isometry3::translation(0.0, 0.0, 50.0))
    .unwrap()
}

/// Seeded reachable poses of the paper's robot.
fn robot_poses(robot: &ThreeC<f64>) -> Vec<Isometry3<f64>> {
    let mut g = StdRng::seed_from_u64(8);
    let pi = std::f64::consts::PI;
    (0..N)
        .map(|_| {
            robot.forward(&Joints {
                angles: [0; 3].map(|_| g.random_range(-pi..pi)),
                slides: [0; 3].map(|_| g.random_range(0.0..100.0)),
            })
        })
        .collect()
}

/// The numerical peer: Levenberg-Marquardt on the forward kinematics from the zero configuration,
/// with a central-difference Jacobian, up to 200 steps; one solution at best.
fn numerical_ik(robot: &ThreeC<f64>, pose: &Isometry3<f64>) -> Option<Joints<f64>> {
    let error = |j: &Joints<f64>| {
        let now = robot.forward(j);
        let w = (pose.rotation * now.rotation.inverse()).scaled_axis();
        let dt = pose.translation.vector - now.translation.vector;
        Vector6::new(w.x, w.y, w.z, dt.x, dt.y, dt.z)
    };
    let mut j = Joints::<f64>::zero();
    let mut err = error(&j);
    let mut lambda = 1e-2;
    for _ in 0..200 {
        if err.amax() < 1e-10 {
            return Some(j);
        }
        // Columns by central differences of the pose.
        let mut jac = Matrix6::zeros();
        let h = 1e-6;
        for k in 0..6 {
            let mut plus = j;
            let mut minus = j;
            if k < 3 {
                plus.angles[k] += h;
                minus.angles[k] -= h;
            } else {
                plus.slides[k - 3] += h;
                minus.slides[k - 3] -= h;
            }
            let (p, m) = (robot.forward(&plus), robot.forward(&minus));
            let dw = (p.rotation * m.rotation.inverse()).scaled_axis() / (2.0 * h);
            let dv = (p.translation.vector - m.translation.vector) / (2.0 * h);
            for r in 0..3 {
                jac[(r, k)] = dw[r];
                jac[(r + 3, k)] = dv[r];
            }
        }
        // Levenberg-Marquardt: the zero configuration and others on the way can be singular.
        let jt = jac.transpose();
        let step = (jt * jac + Matrix6::identity() * lambda)
            .cholesky()?
            .solve(&(jt * err));
        let mut next = j;
        for k in 0..3 {
            next.angles[k] += step[k];
            next.slides[k] += step[k + 3];
        }
        let next_err = error(&next);
        if next_err.norm() < err.norm() {
            (j, err) = (next, next_err);
            lambda = (lambda * 0.1).max(1e-12);
        } else {
            lambda *= 10.0;
        }
    }
    None
}

fn screws(c: &mut Criterion) {
    let robot = paper_robot();
    let poses = robot_poses(&robot);
    let lines = [
        Line::new(Vector3::new(0.3, 0.2, 1.0), Vector3::new(1.0, 0.0, 0.0)).unwrap(),
        Line::new(Vector3::new(1.0, 0.4, -0.1), Vector3::new(0.0, 2.0, 0.0)).unwrap(),
        Line::new(Vector3::new(-0.2, 1.0, 0.5), Vector3::new(0.0, 0.0, 3.0)).unwrap(),
    ];
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let mut group = c.benchmark_group("screw");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("dual_zxz", |b| {
        b.iter(|| {
            for p in &poses {
                black_box(dual_zxz(black_box(p)));
            }
        })
    });
    group.bench_function("generalized_dual_prebuilt_solver", |b| {
        b.iter(|| {
            for p in &poses {
                black_box(solver.decompose(black_box(p)));
            }
        })
    });
    group.bench_function("three_c_inverse", |b| {
        b.iter(|| {
            for p in &poses {
                black_box(robot.inverse(black_box(p)));
            }
        })
    });
    group.finish();
    let mut group = c.benchmark_group("screw_numerical");
    group.throughput(Throughput::Elements(64));
    group.sample_size(10);
    group.bench_function("three_c_levenberg_marquardt", |b| {
        b.iter(|| {
            for p in &poses[..64] {
                black_box(numerical_ik(&robot, black_box(p)));
            }
        })
    });
    group.finish();
    let found = poses
        .iter()
        .filter(|p| numerical_ik(&robot, p).is_some())
        .count();
    let ours: usize = poses
        .iter()
        .map(|p| robot.inverse(p).accepted().count())
        .sum();
    println!("solutions found on {N} poses: ours {ours}, Levenberg-Marquardt {found}");
}

/// Inputs per bulk measurement: about 72 MB of matrices, far beyond the caches.
const BULK: usize = 1_000_000;

fn bulk(c: &mut Criterion) {
    use dual_euler::batch::{Isa, Kernels, Kind};
    let mut g = StdRng::seed_from_u64(11);
    let qs: Vec<[f64; 4]> = (0..BULK)
        .map(|_| {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
            ));
            [q.i, q.j, q.k, q.w]
        })
        .collect();
    let ms: Vec<[f64; 9]> = qs
        .iter()
        .map(|q| {
            let r = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]))
                .to_rotation_matrix();
            std::array::from_fn(|k| r[(k / 3, k % 3)])
        })
        .collect();
    let zxz: Convention = "ZXZ".parse().unwrap();
    let tol = dual_euler::Tolerances::default();
    let mut out = vec![[[0.0; 3]; 2]; BULK];
    let mut kinds = vec![Kind::Regular; BULK];
    let mut residuals = vec![0.0; BULK];
    let mut group = c.benchmark_group("bulk");
    group.throughput(Throughput::Elements(BULK as u64));
    group.sample_size(10);
    // The memory bound: read the same bytes, write as many bytes as the answers take.
    group.bench_function("stream_same_bytes", |b| {
        b.iter(|| {
            for (m, o) in ms.iter().zip(out.iter_mut()) {
                let s = m[0] + m[1] + m[2] + m[3] + m[4] + m[5] + m[6] + m[7] + m[8];
                *o = [[s; 3]; 2];
            }
            black_box(&out);
        })
    });
    for isa in Isa::ALL {
        let Some(k) = Kernels::new(isa) else { continue };
        group.bench_function(BenchmarkId::new("euler_ZXZ_matrix", isa.name()), |b| {
            b.iter(|| k.euler_each(zxz, black_box(&ms), &tol, &mut out, &mut kinds))
        });
        group.bench_function(BenchmarkId::new("euler_ZXZ_quaternion", isa.name()), |b| {
            b.iter(|| {
                k.euler_quaternions_each(zxz, black_box(&qs), false, &tol, &mut out, &mut kinds)
            })
        });
    }
    // f32 lanes: twice as many per vector.
    let ms32: Vec<[f32; 9]> = ms.iter().map(|m| m.map(|x| x as f32)).collect();
    let tol32 = dual_euler::Tolerances::<f32>::default();
    let mut out32 = vec![[[0.0f32; 3]; 2]; BULK];
    for isa in Isa::ALL {
        let Some(k) = Kernels::new(isa) else { continue };
        group.bench_function(BenchmarkId::new("euler_ZXZ_matrix_f32", isa.name()), |b| {
            b.iter(|| k.euler_each(zxz, black_box(&ms32), &tol32, &mut out32, &mut kinds))
        });
    }
    group.bench_function(BenchmarkId::new("euler_ZXZ_matrix", "scalar_loop"), |b| {
        b.iter(|| {
            for (m, o) in ms.iter().zip(out.iter_mut()) {
                let m = nalgebra::Matrix3::from_row_slice(black_box(m));
                if let Ok(e) = zxz.decompose_matrix(&m, &tol) {
                    *o = [e.primary(), e.alternate().unwrap_or([0.0; 3])];
                }
            }
        })
    });
    group.bench_function(BenchmarkId::new("euler_ZXZ_matrix", "glam_loop"), |b| {
        b.iter(|| {
            for (m, o) in ms.iter().zip(out.iter_mut()) {
                // Row-major in, so glam's columns are our rows: transpose.
                let g = glam::DMat3::from_cols_array(black_box(m)).transpose();
                let (a, b, c) = g.to_euler(glam::EulerRot::ZXZ);
                o[0] = [a, b, c];
            }
        })
    });
    // SciPy's `as_davenport` axes (n1 _|_ n2 _|_ n3, n1 . n3 = 0.6: every rotation reachable)
    // and the general axes of the `davenport` group (a part of the rotations is unreachable,
    // answered by the scalar path's least squares).
    let n1 = Vector3::new(0.0, 0.0, 1.0);
    let n2 = Vector3::new(1.0, 0.0, 0.0);
    let n3 = Vector3::new(0.0, 0.8, 0.6);
    let general = [
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ];
    for (name, axes) in [("scipy_axes", [n1, n2, n3]), ("general_axes", general)] {
        let solver = DavenportSolver::new(axes).unwrap();
        for isa in Isa::ALL {
            let Some(k) = Kernels::new(isa) else { continue };
            let id = BenchmarkId::new(format!("davenport_{name}"), isa.name());
            group.bench_function(id, |b| {
                b.iter(|| {
                    k.davenport_each(
                        &solver,
                        black_box(&ms),
                        &mut out,
                        &mut kinds,
                        &mut residuals,
                    )
                })
            });
        }
    }
    group.bench_function(
        BenchmarkId::new("davenport_matrix", "floor_6_libm_atan2"),
        |b| {
            b.iter(|| {
                for (m, o) in ms.iter().zip(out.iter_mut()) {
                    let m = black_box(m);
                    *o = [
                        [m[2].atan2(m[5]), m[6].atan2(m[7]), m[1].atan2(m[4])],
                        [m[3].atan2(m[0]), m[8].atan2(m[5]), m[0].atan2(m[6])],
                    ];
                }
            })
        },
    );
    group.finish();
}

criterion_group!(benches, standard, davenport, screws, bulk);
criterion_main!(benches);
