//! Fixed work for callgrind: generalized Euler angles of 1024 seeded rotations, 10 times, by
//! `ours` or `ik_geo` (`none`: input generation only). See BENCHMARKS.md.
use dual_euler::DavenportSolver;
use dual_euler_peers::ik_geo_sets;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use std::hint::black_box;

fn main() {
    let op = std::env::args().nth(1).unwrap_or_else(|| "none".into());
    let mut g = StdRng::seed_from_u64(7);
    let rs: Vec<_> = (0..1024)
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
    let rs32: Vec<_> = rs
        .iter()
        .map(|r| {
            nalgebra32::Rotation3::from_matrix_unchecked(nalgebra32::Matrix3::from_column_slice(
                r.matrix().as_slice(),
            ))
        })
        .collect();
    let axes = [
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ]
    .map(|v| v.normalize());
    let axes32 = axes.map(|v| nalgebra32::Vector3::new(v.x, v.y, v.z));
    let solver = DavenportSolver::new(axes).unwrap();
    for _ in 0..10 {
        match op.as_str() {
            "ours" => rs.iter().for_each(|r| {
                black_box(solver.decompose(black_box(r)));
            }),
            "ik_geo" => rs32.iter().for_each(|r| {
                black_box(ik_geo_sets(&axes32, black_box(r)));
            }),
            _ => {}
        }
    }
}
