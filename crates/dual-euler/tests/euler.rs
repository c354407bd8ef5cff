//! Standard Euler angles: SciPy's tables, round trips, gimbal lock, parsing.
mod common;

use common::*;
use dual_euler::euler::{Axis, Combination, Convention, EulerAngles, Frame};
use dual_euler::{Error, Tolerances};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};
use std::io::Read;

fn read_gz(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut s = String::new();
    flate2::read::GzDecoder::new(file)
        .read_to_string(&mut s)
        .unwrap();
    s
}

/// SciPy's definition, written out independently of the crate: intrinsic "IJK" is
/// R_I(a) R_J(b) R_K(c), extrinsic "ijk" is R_k(c) R_j(b) R_i(a).
fn scipy_compose(conv: &str, angles: [f64; 3]) -> Rotation3<f64> {
    let axis = |c: char| match c.to_ascii_lowercase() {
        'x' => nalgebra::Vector3::x_axis(),
        'y' => nalgebra::Vector3::y_axis(),
        _ => nalgebra::Vector3::z_axis(),
    };
    let ch: Vec<char> = conv.chars().collect();
    let r = |k: usize| Rotation3::from_axis_angle(&axis(ch[k]), angles[k]);
    if ch[0].is_ascii_uppercase() {
        r(0) * r(1) * r(2)
    } else {
        r(2) * r(1) * r(0)
    }
}

fn close(a: &[f64; 3], b: &[f64; 3], tol: f64) -> bool {
    set_distance(a, b) <= tol
}

#[test]
fn grid_matches_scipy_in_all_24_conventions() {
    let table = read_gz("scipy_grid.csv.gz");
    let mut rows = 0;
    let mut locks = 0;
    let mut worst = 0.0f64;
    for line in table.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let conv: Convention = f[0].parse().unwrap();
        let deg: Vec<f64> = f[1..4].iter().map(|x| x.parse().unwrap()).collect();
        let scipy: [f64; 3] = [
            f[4].parse().unwrap(),
            f[5].parse().unwrap(),
            f[6].parse().unwrap(),
        ];
        let lock = f[7] == "1";
        let r = scipy_compose(f[0], [deg[0], deg[1], deg[2]].map(f64::to_radians));
        let q = UnitQuaternion::from_rotation_matrix(&r);
        for ours in [conv.decompose(&r), conv.decompose_quaternion(&q)] {
            assert_eq!(ours.is_gimbal_lock(), lock, "{line}: {ours:?}");
            let primary = ours.primary();
            assert!(close(&primary, &scipy, 1e-9), "{line}: ours {primary:?}");
            worst = worst.max(residual(&conv.compose(primary), &r));
            if let Some(alt) = ours.alternate() {
                worst = worst.max(residual(&conv.compose(alt), &r));
            }
        }
        rows += 1;
        locks += lock as usize;
    }
    assert_eq!(rows, 24 * 25 * 25 * 25);
    assert!(locks > 0);
    assert!(worst < 4e-15, "worst residual {worst:e}");
}

#[test]
fn random_rotations_match_scipy_in_all_24_conventions() {
    let table = read_gz("scipy_random.csv.gz");
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let mut rows = 0;
    for line in table.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let q = UnitQuaternion::new_unchecked(Quaternion::new(v[0], v[1], v[2], v[3]));
        let m = Matrix3::from_row_slice(&v[4..13]);
        for (k, conv) in Convention::all().iter().enumerate() {
            assert_eq!(header[13 + 3 * k], format!("{}_0", conv.name()));
            let scipy = [v[13 + 3 * k], v[14 + 3 * k], v[15 + 3 * k]];
            let from_m = conv.decompose_matrix(&m, &Tolerances::default()).unwrap();
            let from_q = conv.decompose_quaternion(&q);
            assert!(
                close(&from_m.primary(), &scipy, 1e-12),
                "{conv} {from_m:?} {scipy:?}"
            );
            assert!(
                close(&from_q.primary(), &scipy, 1e-12),
                "{conv} {from_q:?} {scipy:?}"
            );
            let r = Rotation3::from_matrix_unchecked(m);
            assert!(residual(&conv.compose(from_m.primary()), &r) < 4e-15);
        }
        rows += 1;
    }
    assert_eq!(rows, 500);
}

fn check_ranges(conv: &Convention, e: &EulerAngles<f64>) {
    let pi = std::f64::consts::PI;
    let p = e.primary();
    assert!(p.iter().all(|x| (-pi..=pi).contains(x)), "{conv} {p:?}");
    if conv.is_proper() {
        assert!((0.0..=pi).contains(&p[1]), "{conv} {p:?}");
    } else {
        assert!((-pi / 2.0..=pi / 2.0).contains(&p[1]), "{conv} {p:?}");
    }
}

#[test]
fn random_round_trips_f64_and_quaternion_paths() {
    let mut g = rng(11);
    let mut worst = 0.0f64;
    for conv in Convention::all() {
        for _ in 0..5000 {
            let q = random_quaternion(&mut g);
            let r = q.to_rotation_matrix();
            let known = [
                random_angle(&mut g),
                random_angle(&mut g),
                random_angle(&mut g),
            ];
            let rk = conv.compose(known);
            assert!(residual(&rk, &scipy_compose(conv.name(), known)) < 1e-15);
            assert!(residual(&conv.compose_quaternion(known).to_rotation_matrix(), &rk) < 1e-15);
            for rot in [r, rk] {
                let quat = UnitQuaternion::from_rotation_matrix(&rot);
                for e in [conv.decompose(&rot), conv.decompose_quaternion(&quat)] {
                    check_ranges(&conv, &e);
                    let EulerAngles::Regular { primary, alternate } = e else {
                        panic!("random rotation at lock")
                    };
                    worst = worst.max(residual(&conv.compose(primary), &rot));
                    worst = worst.max(residual(&conv.compose(alternate), &rot));
                }
            }
            // The known set is one of the two.
            let e = conv.decompose(&rk);
            let found =
                close(&e.primary(), &known, 1e-9) || close(&e.alternate().unwrap(), &known, 1e-9);
            assert!(found, "{conv} {known:?} {e:?}");
        }
    }
    assert!(worst < 4e-15, "worst residual {worst:e}");
}

#[test]
fn random_round_trips_f32() {
    let mut g = rng(12);
    let mut worst = 0.0f32;
    for conv in Convention::all() {
        for _ in 0..2000 {
            let r: Rotation3<f32> = nalgebra::convert(random_rotation(&mut g));
            let q = UnitQuaternion::from_rotation_matrix(&r);
            for e in [conv.decompose(&r), conv.decompose_quaternion(&q)] {
                for set in [Some(e.primary()), e.alternate()].into_iter().flatten() {
                    worst = worst.max(residual(&conv.compose(set), &r));
                }
            }
        }
    }
    assert!(worst < 1e-5, "worst f32 residual {worst:e}");
}

/// The middle angle stepped ulp by ulp toward its singular value: the lock is reported only
/// within the tolerance, and every answer composes back within 1e-14 (the lock representative ignores a middle-angle offset below `16 eps`).
#[test]
fn walk_toward_gimbal_lock() {
    let mut g = rng(13);
    for conv in Convention::all() {
        let singular: &[f64] = if conv.is_proper() {
            &[0.0, std::f64::consts::PI]
        } else {
            &[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2]
        };
        for &s in singular {
            for _ in 0..5 {
                let (a, c) = (random_angle(&mut g), random_angle(&mut g));
                let mut b = if s >= 0.0 { s - 1e-3 } else { s + 1e-3 };
                let mut step = 1e-3;
                // Geometric approach to the singular value, then single ulps.
                while step > 1e-17 {
                    let r = conv.compose([a, b, c]);
                    for e in [
                        conv.decompose(&r),
                        conv.decompose_quaternion(&UnitQuaternion::from_rotation_matrix(&r)),
                    ] {
                        let res = residual(&conv.compose(e.primary()), &r);
                        assert!(res < 1e-14, "{conv} b = {b:e}: {res:e} {e:?}");
                        if let EulerAngles::GimbalLock(lock) = e {
                            assert!((b - s).abs() < 1e-14, "{conv}: lock at b = {b}");
                            // Every member of the family composes back.
                            for t in [-2.0, 0.5, 3.0] {
                                let res = residual(&conv.compose(lock.member(t)), &r);
                                assert!(res < 1e-14, "{conv} member {t}: {res:e}");
                            }
                        }
                    }
                    step *= 0.5;
                    b = if s >= 0.0 { s - step } else { s + step };
                }
                for k in 0..64 {
                    // k ulps from the singular value, on the side inside the range.
                    let b = if s == 0.0 {
                        f64::from_bits(k)
                    } else {
                        f64::from_bits(s.to_bits() - k)
                    };
                    let r = conv.compose([a, b, c]);
                    let e = conv.decompose(&r);
                    let res = residual(&conv.compose(e.primary()), &r);
                    assert!(res < 1e-14, "{conv} b = {b:e}: {res:e}");
                }
            }
        }
    }
}

#[test]
fn exact_gimbal_lock_reports_the_combination() {
    for conv in Convention::all() {
        let singular = if conv.is_proper() {
            0.0
        } else {
            std::f64::consts::FRAC_PI_2
        };
        for (a, c) in [(0.3, 0.5), (-2.0, 1.0), (3.0, 3.0)] {
            let r = conv.compose([a, singular, c]);
            let EulerAngles::GimbalLock(lock) = conv.decompose(&r) else {
                panic!("{conv}: no lock")
            };
            assert_eq!(lock.representative[2], 0.0);
            let s: f64 = lock.combination.sign();
            assert!(
                angle_distance(a + s * c, lock.value) < 1e-12,
                "{conv} {lock:?}"
            );
            assert!(residual(&conv.compose(lock.representative), &r) < 4e-15);
        }
        if conv.is_proper() {
            let r = conv.compose([0.3, std::f64::consts::PI, 0.5]);
            let EulerAngles::GimbalLock(lock) = conv.decompose(&r) else {
                panic!("{conv}: no lock at pi")
            };
            assert_eq!(lock.combination, Combination::Difference);
            assert!(angle_distance(lock.value, 0.3 - 0.5) < 1e-12);
        }
    }
}

#[test]
fn scipy_tolerance_sets_third_angle_to_zero_near_lock() {
    let conv: Convention = "ZXZ".parse().unwrap();
    let r = conv.compose([0.3f64, 1e-9, 0.5]);
    assert!(!conv.decompose(&r).is_gimbal_lock());
    let e = conv.decompose_with(&r, &Tolerances::scipy());
    assert!(e.is_gimbal_lock());
    assert!((e.primary()[0] - 0.8).abs() < 1e-12);
}

#[test]
fn conventions_parse_and_name() {
    let all = Convention::all();
    for (k, c) in all.iter().enumerate() {
        assert_eq!(c.name().parse::<Convention>().unwrap(), *c);
        assert_eq!(c.to_string(), c.name());
        assert_eq!(c.frame() == Frame::Intrinsic, k < 12);
        for d in &all[..k] {
            assert_ne!(c, d);
        }
    }
    for bad in ["", "XX", "XXY", "XYY", "xYz", "ABC", "XYZX", "Zxz", "xyzé"] {
        let err = Convention::parse(bad).unwrap_err();
        assert!(matches!(err, Error::UnknownConvention { .. }), "{bad}");
        assert!(err.to_string().contains("not one of the 24"));
    }
    assert!(Convention::new([Axis::X, Axis::X, Axis::Y], Frame::Intrinsic).is_none());
}

#[test]
fn matrices_that_are_not_rotations_are_refused() {
    let conv: Convention = "XYZ".parse().unwrap();
    let tol = Tolerances::default();
    let mut m = Matrix3::identity();
    m[(0, 1)] = 1e-3;
    assert!(matches!(
        conv.decompose_matrix(&m, &tol),
        Err(Error::NotOrthonormal { deviation, .. }) if (deviation - 1e-3).abs() < 1e-9
    ));
    let refl = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, -1.0));
    assert!(matches!(
        conv.decompose_matrix(&refl, &tol),
        Err(Error::NotProperRotation { determinant, .. }) if determinant == -1.0
    ));
    let mut nan = Matrix3::identity();
    nan[(2, 1)] = f64::NAN;
    assert_eq!(
        conv.decompose_matrix(&nan, &tol),
        Err(Error::NonFinite {
            what: "rotation matrix",
            index: 7
        })
    );
    let q = Quaternion::new(1.0, 0.1, 0.0, 0.0);
    assert!(matches!(
        conv.decompose_quaternion_checked(&q, &tol),
        Err(Error::NotUnitQuaternion { .. })
    ));
    let q = Quaternion::new(f64::INFINITY, 0.0, 0.0, 0.0);
    assert!(matches!(
        conv.decompose_quaternion_checked(&q, &tol),
        Err(Error::NonFinite {
            what: "quaternion",
            index: 0
        })
    ));
}

/// The benchmark compares us with glam convention by convention: check that the pairs it
/// uses (`ZXZ` = glam `ZXZ`, `xyz` = glam `ZYX`) describe the same rotations.
#[test]
fn glam_conventions_used_by_the_benchmark_match() {
    let mut g = common::rng(99);
    for _ in 0..1000 {
        let r = common::random_rotation(&mut g);
        let m = glam::DMat3::from_cols_slice(r.matrix().as_slice());
        for (name, rot) in [("ZXZ", glam::EulerRot::ZXZ), ("xyz", glam::EulerRot::ZYX)] {
            let conv = Convention::parse(name).unwrap();
            let (a, b, c) = m.to_euler(rot);
            // glam lists the angles in the order of its rotation axes: for `ZYX` that is z, y,
            // x, while our extrinsic `xyz` lists x, y, z.
            let angles = if name == "xyz" { [c, b, a] } else { [a, b, c] };
            let ours = conv.compose(angles);
            assert!(common::residual(&ours, &r) < 1e-12, "{name}");
        }
    }
}

/// A trajectory through an exact gimbal lock: followed frame by frame, the angles have no jumps
/// and every frame composes back (the lock frame through the family member nearest the previous
/// one).
#[test]
fn trajectory_through_gimbal_lock_has_no_jumps() {
    use dual_euler::continuity::follow_euler;
    for name in ["ZXZ", "xyz", "YXY"] {
        let conv = Convention::parse(name).unwrap();
        let lock_middle = if conv.is_proper() {
            0.0
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let path = |t: f64| [2.0 * t + 3.0, lock_middle + t, -3.0 * t + 2.5];
        let mut prev = path(-0.3);
        let steps = 600;
        for k in 0..=steps {
            let t = -0.3 + 0.6 * f64::from(k) / f64::from(steps);
            // Hit the lock exactly at the middle step.
            let t = if k == steps / 2 { 0.0 } else { t };
            let r = conv.compose(path(t));
            let e = conv.decompose(&r);
            if k == steps / 2 {
                assert!(e.is_gimbal_lock(), "{name}");
            }
            let next = follow_euler(prev, &e);
            let jump = (0..3)
                .map(|i| (next[i] - prev[i]).abs())
                .fold(0.0, f64::max);
            assert!(jump < 0.02, "{name}, step {k}: {prev:?} -> {next:?}");
            assert!(residual(&conv.compose(next), &r) < 1e-14);
            prev = next;
        }
    }
}
