//! Lines, screws, rigid-motion checks and dual ZXZ Euler angles, composed back.
mod common;

use common::*;
use dual_euler::Error;
use dual_euler::Tolerances;
use dual_euler::euler::Combination;
use dual_euler::screw::{DualZxz, Line, Screw, check_rigid, compose_dual_zxz, dual_zxz};
use nalgebra::{Isometry3, Matrix4, Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

fn iso_residual(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous())
        .iter()
        .fold(0.0, |m, x| m.max(x.abs()))
}

fn tz(s: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, s)
}

fn tx(s: f64) -> Isometry3<f64> {
    Isometry3::translation(s, 0.0, 0.0)
}

fn rz(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a),
    )
}

#[test]
fn paper_dual_zxz_identity() {
    // E of equation (8); E T_x(-30) T_z(-50) = R_z(-90) T_z(55) R_x(90) T_x(-25) R_z(90) T_z(65).
    #[rustfmt::skip]
    let e = Matrix4::new(
        0.0, 0.0, -1.0, -115.0,
        0.0, 1.0, 0.0, 25.0,
        1.0, 0.0, 0.0, 85.0,
        0.0, 0.0, 0.0, 1.0,
    );
    let e = check_rigid(&e, &Tolerances::default()).unwrap();
    let target = e * tx(-30.0) * tz(-50.0);
    let d = |x: f64| x.to_radians();
    let expected = [
        Screw::new(d(-90.0), 55.0),
        Screw::new(d(90.0), -25.0),
        Screw::new(d(90.0), 65.0),
    ];
    assert!(iso_residual(&compose_dual_zxz(expected), &target) < 1e-12);
    let DualZxz::Regular { sets } = dual_zxz(&target) else {
        panic!("regular")
    };
    let found = sets.iter().any(|s| {
        (0..3).all(|k| {
            angle_distance(s[k].angle, expected[k].angle) < 1e-12
                && (s[k].slide - expected[k].slide).abs() < 1e-12
        })
    });
    assert!(found, "{sets:?}");
    for s in sets {
        assert!(iso_residual(&compose_dual_zxz(s), &target) < 1e-12);
    }
}

#[test]
fn random_motions_compose_back_and_contain_the_known_screws() {
    let mut g = rng(31);
    let mut worst = 0.0f64;
    for _ in 0..100_000 {
        let known = [0; 3].map(|_| Screw::new(random_angle(&mut g), g.random_range(-10.0..10.0)));
        let t = compose_dual_zxz(known);
        let DualZxz::Regular { sets } = dual_zxz(&t) else {
            panic!("random motion parallel")
        };
        assert!((0.0..=std::f64::consts::PI).contains(&sets[0][1].angle));
        for s in &sets {
            worst = worst.max(iso_residual(&compose_dual_zxz(*s), &t));
        }
        let found = sets.iter().any(|s| {
            (0..3).all(|k| {
                angle_distance(s[k].angle, known[k].angle) < 1e-8
                    && (s[k].slide - known[k].slide).abs() < 1e-6
            })
        });
        assert!(found, "{known:?} {sets:?}");
    }
    assert!(worst < 1e-12, "worst {worst:e}");
}

#[test]
fn parallel_axes_give_a_family_that_composes_back() {
    let mut g = rng(32);
    for g_angle in [0.0, std::f64::consts::PI] {
        for coaxial in [false, true] {
            for _ in 0..100 {
                let sg = if coaxial {
                    0.0
                } else {
                    g.random_range(0.5..5.0)
                };
                let known = [
                    Screw::new(random_angle(&mut g), g.random_range(-5.0..5.0)),
                    Screw::new(g_angle, sg),
                    Screw::new(random_angle(&mut g), g.random_range(-5.0..5.0)),
                ];
                let t = compose_dual_zxz(known);
                let DualZxz::GimbalLock(fam) = dual_zxz(&t) else {
                    panic!("parallel expected")
                };
                assert_eq!(fam.coaxial, coaxial);
                let s: f64 = fam.combination.sign();
                assert_eq!(
                    fam.combination,
                    if g_angle == 0.0 {
                        Combination::Sum
                    } else {
                        Combination::Difference
                    }
                );
                assert!(
                    angle_distance(fam.angle_value, known[0].angle + s * known[2].angle) < 1e-12
                );
                assert!((fam.slide_value - (known[0].slide + s * known[2].slide)).abs() < 1e-12);
                assert!(
                    iso_residual(&compose_dual_zxz(fam.representative), &t) < 1e-12,
                    "{fam:?}"
                );
            }
        }
    }
}

#[test]
fn walk_toward_parallel_axes() {
    // g stepped toward 0: the slides grow like 1/sin^2 g (the common normal's feet move away),
    // and the answer still composes back, to within eps times the slides' size.
    let mut g_angle = 0.5f64;
    while g_angle > 1e-12 {
        let known = [
            Screw::new(0.7, 1.0),
            Screw::new(g_angle, 2.0),
            Screw::new(-0.4, 3.0),
        ];
        let t = compose_dual_zxz(known);
        match dual_zxz(&t) {
            DualZxz::Regular { sets } => {
                for s in sets {
                    let scale = 1.0 + s.iter().fold(0.0f64, |m, x| m.max(x.slide.abs()));
                    let res = iso_residual(&compose_dual_zxz(s), &t);
                    assert!(
                        res < 1e-14 * scale.max(1.0) * 16.0,
                        "g {g_angle:e}: {res:e} {s:?}"
                    );
                }
            }
            DualZxz::GimbalLock(fam) => {
                assert!(iso_residual(&compose_dual_zxz(fam.representative), &t) < 1e-12);
            }
        }
        g_angle *= 0.5;
    }
}

#[test]
fn lines_validate_and_move_points_correctly() {
    assert!(matches!(
        Line::<f64>::new(Vector3::zeros(), Vector3::x()),
        Err(Error::ZeroAxis { .. })
    ));
    assert!(matches!(
        Line::new(Vector3::z(), Vector3::new(0.0, f64::NAN, 0.0)),
        Err(Error::NonFinite {
            what: "line point",
            index: 1
        })
    ));
    let line = Line::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(1.0, 2.0, 7.0)).unwrap();
    assert_eq!(line.point(), Vector3::new(1.0, 2.0, 0.0));
    let (d, m) = line.plucker();
    assert_eq!(d, Vector3::z());
    assert_eq!(m, Vector3::new(1.0, 2.0, 0.0).cross(&Vector3::z()));
    // A point on the line moves only along it; the screw is R about the line then the slide.
    let motion = line.motion(Screw::new(0.9, 0.5));
    let p = Point3::new(1.0, 2.0, -3.0);
    assert!((motion * p - Point3::new(1.0, 2.0, -2.5)).norm() < 1e-15);
    let q = Point3::new(2.0, 2.0, 0.0);
    let moved = motion * q;
    assert!((moved - Point3::new(1.0 + 0.9f64.cos(), 2.0 + 0.9f64.sin(), 0.5)).norm() < 1e-15);
    // The z axis screw is Z(theta, s).
    let zs = Line::z_axis().motion(Screw::new(0.3, 0.2));
    assert!(iso_residual(&zs, &(rz(0.3) * tz(0.2))) < 1e-15);
}

#[test]
fn homogeneous_matrices_are_checked() {
    let tol = Tolerances::default();
    let mut m = Matrix4::identity();
    m[(3, 0)] = 0.1;
    assert!(
        matches!(check_rigid(&m, &tol), Err(Error::NotHomogeneous { deviation, .. }) if (deviation - 0.1).abs() < 1e-12)
    );
    let mut m = Matrix4::identity();
    m[(0, 0)] = -1.0;
    assert!(matches!(
        check_rigid(&m, &tol),
        Err(Error::NotProperRotation { .. })
    ));
    let mut m = Matrix4::identity();
    m[(1, 3)] = f64::INFINITY;
    assert!(matches!(
        check_rigid(&m, &tol),
        Err(Error::NonFinite {
            what: "transform",
            index: 7
        })
    ));
    let mut m = Matrix4::identity();
    m[(0, 1)] = 0.01;
    assert!(matches!(
        check_rigid(&m, &tol),
        Err(Error::NotOrthonormal { .. })
    ));
}
