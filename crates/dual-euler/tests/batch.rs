//! The batch entry points: every item composes back, kinds and residuals are filled, length
//! mismatches and bad items are reported with their index, and the rayon versions agree.
mod common;

use common::*;
use dual_euler::batch::{self, Kind};
use dual_euler::generalized_dual::GeneralizedDualSolver;
use dual_euler::screw::{Line, Screw};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Convention, DavenportSolver, Error, Tolerances};
use nalgebra::Vector3;

fn rows(n: usize, seed: u64) -> Vec<[f64; 9]> {
    let mut g = rng(seed);
    (0..n)
        .map(|_| {
            let r = random_rotation(&mut g);
            std::array::from_fn(|k| r[(k / 3, k % 3)])
        })
        .collect()
}

fn matrix(m: &[f64; 9]) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_row_slice(m)
}

#[test]
fn euler_and_compose() {
    let input = rows(10_000, 1);
    let conv = Convention::parse("zyz").unwrap();
    let mut out = vec![[[0.0; 3]; 2]; input.len()];
    let mut kinds = vec![Kind::Regular; input.len()];
    batch::euler(conv, &input, &Tolerances::default(), &mut out, &mut kinds).unwrap();
    let primaries: Vec<[f64; 3]> = out.iter().map(|o| o[0]).collect();
    let mut back = vec![[0.0; 9]; input.len()];
    batch::compose_euler(conv, &primaries, &mut back).unwrap();
    for i in 0..input.len() {
        assert_eq!(kinds[i], Kind::Regular);
        for set in out[i] {
            let r = conv.compose(set);
            assert!((r.matrix() - matrix(&input[i])).abs().max() < 1e-14);
        }
        assert!((matrix(&back[i]) - matrix(&input[i])).abs().max() < 1e-14);
    }
    // A gimbal lock stores the representative twice.
    let eye = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]];
    let (mut o, mut k) = ([[[9.0; 3]; 2]], [Kind::Regular]);
    batch::euler(conv, &eye, &Tolerances::default(), &mut o, &mut k).unwrap();
    assert_eq!(k[0], Kind::GimbalLock);
    assert_eq!(o[0][0], o[0][1]);
}

#[test]
fn errors_carry_the_index() {
    let mut input = rows(100, 2);
    input[37][4] = f64::NAN;
    input[60][0] = 3.0;
    let conv = Convention::parse("ZXZ").unwrap();
    let mut out = vec![[[0.0; 3]; 2]; 100];
    let mut kinds = vec![Kind::Regular; 100];
    let (i, e) =
        batch::euler(conv, &input, &Tolerances::default(), &mut out, &mut kinds).unwrap_err();
    assert_eq!(i, 37);
    assert!(matches!(e, Error::NonFinite { index: 4, .. }), "{e}");
    let mut short = vec![Kind::Regular; 99];
    let (_, e) =
        batch::euler(conv, &input, &Tolerances::default(), &mut out, &mut short).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LengthMismatch {
                what: "kinds",
                expected: 100,
                got: 99
            }
        ),
        "{e}"
    );
    let mut back = vec![[0.0; 9]; 2];
    let (i, _) =
        batch::compose_euler(conv, &[[0.0; 3], [f64::INFINITY, 0.0, 0.0]], &mut back).unwrap_err();
    assert_eq!(i, 1);
}

#[test]
fn davenport_kinds_and_residuals() {
    let input = rows(20_000, 3);
    let solver = DavenportSolver::new([
        Vector3::new(0.3, 0.2, 1.0),
        Vector3::new(1.0, 0.4, -0.1),
        Vector3::new(-0.2, 1.0, 0.5),
    ])
    .unwrap();
    let n = input.len();
    let (mut out, mut kinds, mut res) =
        (vec![[[0.0; 3]; 2]; n], vec![Kind::Regular; n], vec![0.0; n]);
    batch::davenport(&solver, &input, &mut out, &mut kinds, &mut res).unwrap();
    let mut unreachable = 0;
    for i in 0..n {
        let m = matrix(&input[i]);
        for set in out[i] {
            let r = (solver.compose(set).matrix() - m).abs().max();
            match kinds[i] {
                Kind::Regular => assert!(r < 1e-13 && res[i] == 0.0),
                Kind::Unreachable => assert!((r - res[i]).abs() < 1e-12 && res[i] > 0.0),
                k => panic!("{k:?}"),
            }
        }
        unreachable += (kinds[i] == Kind::Unreachable) as usize;
    }
    // For these axes about 3.5% of random rotations are out of reach.
    assert!(
        unreachable > n / 100 && unreachable < n / 10,
        "{unreachable}"
    );
}

#[test]
fn screws_and_three_c() {
    let mut g = rng(4);
    let lines = random_axes(&mut g, 0.1).map(|a| Line::new(a, random_unit(&mut g) * 3.0).unwrap());
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let known: Vec<[Screw<f64>; 3]> = (0..2000)
        .map(|_| [0; 3].map(|_| Screw::new(random_angle(&mut g), random_angle(&mut g))))
        .collect();
    let transforms: Vec<[f64; 16]> = known
        .iter()
        .map(|k| {
            let h = solver.compose(*k).to_homogeneous();
            std::array::from_fn(|i| h[(i / 4, i % 4)])
        })
        .collect();
    let n = transforms.len();
    let (mut a, mut s) = (vec![[[0.0; 3]; 2]; n], vec![[[0.0; 3]; 2]; n]);
    let (mut kinds, mut res) = (vec![Kind::Regular; n], vec![0.0; n]);
    batch::screw(&solver, &transforms, &mut a, &mut s, &mut kinds, &mut res).unwrap();
    for i in 0..n {
        assert_eq!(kinds[i], Kind::Regular);
        for k in 0..2 {
            let set = [0, 1, 2].map(|j| Screw::new(a[i][k][j], s[i][k][j]));
            let h = solver.compose(set).to_homogeneous();
            let t = nalgebra::Matrix4::from_row_slice(&transforms[i]);
            assert!((h - t).abs().max() < 1e-10);
        }
    }
    let robot = ThreeC::new([
        Link::new(0.5, 1.0),
        Link::new(-1.0, 2.0),
        Link::new(1.3, 0.5),
    ])
    .unwrap();
    let angles: Vec<[f64; 3]> = (0..500)
        .map(|_| [0; 3].map(|_| random_angle(&mut g)))
        .collect();
    let slides: Vec<[f64; 3]> = (0..500)
        .map(|_| [0; 3].map(|_| random_angle(&mut g)))
        .collect();
    let mut poses = vec![[0.0; 16]; 500];
    batch::three_c_forward(&robot, &angles, &slides, &mut poses).unwrap();
    let (mut a, mut s) = (vec![[[0.0; 3]; 2]; 500], vec![[[0.0; 3]; 2]; 500]);
    let (mut kinds, mut res) = (vec![Kind::Regular; 500], vec![0.0; 500]);
    batch::three_c_inverse(&robot, &poses, &mut a, &mut s, &mut kinds, &mut res).unwrap();
    for i in 0..500 {
        // Built from known joint values: never unreachable (the slots below would then hold
        // the nearest solution, and a tiny residual would pass unnoticed).
        assert!(kinds[i].is_exact(), "{i}: {:?}", kinds[i]);
        for k in 0..2 {
            let p = robot
                .forward(&Joints {
                    angles: a[i][k],
                    slides: s[i][k],
                })
                .to_homogeneous();
            assert!(
                (p - nalgebra::Matrix4::from_row_slice(&poses[i]))
                    .abs()
                    .max()
                    < 1e-10
            );
        }
    }
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_versions_agree_and_report_the_first_error() {
    let mut input = rows(50_000, 5);
    let conv = Convention::parse("XYZ").unwrap();
    let n = input.len();
    let tol = Tolerances::default();
    let (mut a, mut ka) = (vec![[[0.0; 3]; 2]; n], vec![Kind::Regular; n]);
    let (mut b, mut kb) = (vec![[[0.0; 3]; 2]; n], vec![Kind::Regular; n]);
    batch::euler(conv, &input, &tol, &mut a, &mut ka).unwrap();
    batch::par::euler(conv, &input, &tol, &mut b, &mut kb).unwrap();
    assert_eq!(a, b);
    assert_eq!(ka, kb);
    // The primary-only output, on all cores: the first sets of the two-set one.
    let (mut p, mut kp) = (vec![[0.0; 3]; n], vec![Kind::Invalid; n]);
    batch::par::euler(conv, &input, &tol, &mut p, &mut kp).unwrap();
    assert!(p.iter().zip(&a).all(|(p, a)| *p == a[0]));
    assert_eq!(kp, ka);
    let solver =
        DavenportSolver::new([Vector3::z(), Vector3::x(), Vector3::new(0.0, 1.0, 1.0)]).unwrap();
    let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
    batch::davenport(&solver, &input, &mut a, &mut ka, &mut ra).unwrap();
    batch::par::davenport(&solver, &input, &mut b, &mut kb, &mut rb).unwrap();
    assert_eq!((a.clone(), ka.clone(), ra), (b.clone(), kb.clone(), rb));
    input[45_000][2] = f64::NAN;
    input[9_000][2] = f64::NAN;
    let (i, _) = batch::par::euler(conv, &input, &tol, &mut b, &mut kb).unwrap_err();
    assert_eq!(i, 9_000);
}
