//! Fixed work for instruction counting: `OP` over 1024 seeded rotations, 10 times. Run under
//! callgrind and subtract the count of `none` (input generation only); see BENCHMARKS.md and
//! `scripts/callgrind.sh`.
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/callgrind zxz_matrix
//! ```
use dual_euler::batch::{Isa, Kernels, Kind};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Convention, DavenportSolver, Tolerances};
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use std::hint::black_box;

fn main() {
    let op = std::env::args().nth(1).unwrap_or_else(|| "none".into());
    let mut g = StdRng::seed_from_u64(7);
    let qs: Vec<UnitQuaternion<f64>> = (0..1024)
        .map(|_| {
            UnitQuaternion::from_quaternion(Quaternion::new(
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
            ))
        })
        .collect();
    let rs: Vec<_> = qs.iter().map(|q| q.to_rotation_matrix()).collect();
    let gm: Vec<glam::DMat3> = rs
        .iter()
        .map(|r| glam::DMat3::from_cols_slice(r.matrix().as_slice()))
        .collect();
    let gq: Vec<glam::DQuat> = qs
        .iter()
        .map(|q| glam::DQuat::from_xyzw(q.i, q.j, q.k, q.w))
        .collect();
    let zxz = Convention::parse("ZXZ").unwrap();
    let xyz = Convention::parse("xyz").unwrap();
    let solver = DavenportSolver::new([
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ])
    .unwrap();
    let d = f64::to_radians;
    let robot = ThreeC::new([
        Link::new(d(-30.0), 35.0),
        Link::new(d(70.0), 0.0),
        Link::new(0.0, 30.0),
    ])
    .unwrap()
    .with_tool(Isometry3::translation(0.0, 0.0, 50.0))
    .unwrap();
    let poses: Vec<_> = (0..1024)
        .map(|_| {
            robot.forward(&Joints {
                angles: [0; 3].map(|_| g.random_range(-3.0..3.0)),
                slides: [0; 3].map(|_| g.random_range(0.0..100.0)),
            })
        })
        .collect();
    // The batch kernels' inputs and outputs (valgrind runs AVX2, not AVX-512).
    let rows: Vec<[f64; 9]> = rs
        .iter()
        .map(|r| std::array::from_fn(|k| r[(k / 3, k % 3)]))
        .collect();
    let mut sets = vec![[[0.0; 3]; 2]; rows.len()];
    let mut kinds = vec![Kind::Regular; rows.len()];
    let mut residuals = vec![0.0; rows.len()];
    let tol = Tolerances::default();
    let kernels = |isa| Kernels::new(isa).expect("the CPU has this instruction set");
    for _ in 0..10 {
        match op.as_str() {
            "none" => {}
            "zxz_matrix" => rs.iter().for_each(|r| {
                black_box(zxz.decompose(black_box(r)));
            }),
            "xyz_matrix" => rs.iter().for_each(|r| {
                black_box(xyz.decompose(black_box(r)));
            }),
            "zxz_quaternion" => qs.iter().for_each(|q| {
                black_box(zxz.decompose_quaternion(black_box(q)));
            }),
            "glam_zxz_matrix" => gm.iter().for_each(|m| {
                black_box(black_box(m).to_euler(glam::EulerRot::ZXZ));
            }),
            "glam_xyz_matrix" => gm.iter().for_each(|m| {
                black_box(black_box(m).to_euler(glam::EulerRot::ZYX));
            }),
            "glam_zxz_quaternion" => gq.iter().for_each(|q| {
                black_box(black_box(*q).to_euler(glam::EulerRot::ZXZ));
            }),
            "nalgebra_xyz" => rs.iter().for_each(|r| {
                black_box(black_box(r).euler_angles());
            }),
            "floor_3_atan2" => rs.iter().for_each(|r| {
                let m = black_box(r).matrix();
                black_box((
                    m[(0, 2)].atan2(-m[(1, 2)]),
                    (m[(2, 0)] * m[(2, 0)] + m[(2, 1)] * m[(2, 1)])
                        .sqrt()
                        .atan2(m[(2, 2)]),
                    m[(2, 0)].atan2(m[(2, 1)]),
                ));
            }),
            "davenport" => rs.iter().for_each(|r| {
                black_box(solver.decompose(black_box(r)));
            }),
            "floor_6_atan2" => rs.iter().for_each(|r| {
                let m = black_box(r).matrix();
                black_box((
                    m[(0, 2)].atan2(m[(1, 2)]),
                    m[(2, 0)].atan2(m[(2, 1)]),
                    m[(0, 1)].atan2(m[(1, 1)]),
                    m[(1, 0)].atan2(m[(0, 0)]),
                    m[(2, 2)].atan2(m[(1, 2)]),
                    m[(0, 0)].atan2(m[(2, 0)]),
                ));
            }),
            "three_c_inverse" => poses.iter().for_each(|p| {
                black_box(robot.inverse(black_box(p)));
            }),
            "batch_euler_zxz_avx2" => kernels(Isa::Avx2)
                .euler_each(zxz, black_box(&rows), &tol, &mut sets, &mut kinds)
                .unwrap(),
            "batch_davenport_avx2" => kernels(Isa::Avx2)
                .davenport_each(
                    &solver,
                    black_box(&rows),
                    &mut sets,
                    &mut kinds,
                    &mut residuals,
                )
                .unwrap(),
            other => panic!("unknown op {other}"),
        }
    }
}
