//! Time per item of the batch entry points on 10^6 random rotations (medians of 5 runs):
//! `cargo run --release --example batch_timing`.
use dual_euler::batch::{self, Kind};
use dual_euler::{Convention, DavenportSolver, Tolerances};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;
use std::time::Instant;

fn median(mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..5)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[2]
}

fn main() {
    let n = 1_000_000;
    let mut g = StdRng::seed_from_u64(1);
    let rows: Vec<[f64; 9]> = (0..n)
        .map(|_| {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
                g.sample(StandardNormal),
            ));
            let m = q.to_rotation_matrix();
            std::array::from_fn(|k| m[(k / 3, k % 3)])
        })
        .collect();
    let mut out = vec![[[0.0; 3]; 2]; n];
    let mut kinds = vec![Kind::Regular; n];
    let mut res = vec![0.0; n];
    let tol = Tolerances::default();
    let conv = Convention::parse("ZXZ").unwrap();
    let t = median(|| batch::euler(conv, &rows, &tol, &mut out, &mut kinds).unwrap());
    println!("batch::euler ZXZ: {:.1} ns/rotation", t * 1e9 / n as f64);
    let solver =
        DavenportSolver::new([Vector3::z(), Vector3::x(), Vector3::new(0.0, 0.6, 0.8)]).unwrap();
    let t = median(|| batch::davenport(&solver, &rows, &mut out, &mut kinds, &mut res).unwrap());
    println!("batch::davenport: {:.1} ns/rotation", t * 1e9 / n as f64);
    // The same rotations by their case in the kernel (`c1 = n1 . R n3`): the closed form alone,
    // `a3` refitted (`sin^2 g1 < 1/4`), and the refitted lanes next to a lock (`sin^2 g1 <
    // 0.01`, polished on the scalar path until the rewritten closure terms made that needless).
    let (n1, n3) = (Vector3::<f64>::z(), Vector3::<f64>::new(0.0, 0.6, 0.8));
    let c1 = |m: &[f64; 9]| {
        (0..3)
            .map(|i| n1[i] * (0..3).map(|j| m[3 * i + j] * n3[j]).sum::<f64>())
            .sum::<f64>()
    };
    for (name, lo, hi) in [
        ("closed form", 0.0, 0.866),
        ("a3 refitted", 0.867, 0.995),
        ("a3 refitted, sin^2 g1 < 0.01", 0.9951, 1.0),
    ] {
        let band: Vec<[f64; 9]> = rows
            .iter()
            .filter(|m| (lo..=hi).contains(&c1(m).abs()))
            .copied()
            .collect();
        let k = band.len();
        let t = median(|| {
            batch::davenport(
                &solver,
                &band,
                &mut out[..k],
                &mut kinds[..k],
                &mut res[..k],
            )
            .unwrap()
        });
        println!(
            "batch::davenport, {name} ({k} rotations): {:.1} ns/rotation",
            t * 1e9 / k as f64
        );
    }
    let general = DavenportSolver::new([
        Vector3::new(0.36, 0.48, 0.8),
        Vector3::x(),
        Vector3::new(0.0, 0.28, 0.96),
    ])
    .unwrap();
    let t = median(|| batch::davenport(&general, &rows, &mut out, &mut kinds, &mut res).unwrap());
    println!(
        "batch::davenport, general axes: {:.1} ns/rotation",
        t * 1e9 / n as f64
    );
    let _ = g.random::<f64>();
    let t = median(|| {
        for (i, m) in rows.iter().enumerate() {
            let r =
                nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_row_slice(m));
            out[i][0] = conv.decompose_with(&r, &tol).primary();
        }
    });
    println!("decompose_with only: {:.1} ns/rotation", t * 1e9 / n as f64);
    let t = median(|| {
        for m in rows.iter() {
            std::hint::black_box(
                dual_euler::rotation::check_rotation(&nalgebra::Matrix3::from_row_slice(m), &tol)
                    .is_ok(),
            );
        }
    });
    println!("check_rotation only: {:.1} ns/rotation", t * 1e9 / n as f64);
}
