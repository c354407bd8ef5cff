//! Kappa goniometer settings, from known answers: random settings composed, then decomposed;
//! the kappa angle checked against the closed form `|kappa| = 2 asin(sin(chi / 2) / sin alpha)`
//! (an independent oracle: only the phi axis's tilt `chi`); the lock at `kappa = 0` and the
//! reach boundary `chi = 2 alpha` exactly and at 1e-12..1e-4 from them.

use dual_euler::kappa::KappaGoniometer;
use dual_euler::{Davenport, Error, Kind};
use nalgebra::{Rotation3, Vector3};
use rand::{Rng, SeedableRng, rngs::StdRng};

const ALPHAS: [f64; 4] = [50.0, 30.0, 60.0, 90.0];

fn residual(g: &KappaGoniometer<f64>, s: [f64; 3], r: &Rotation3<f64>) -> f64 {
    (g.compose(s).matrix() - r.matrix()).abs().max()
}

/// `|kappa|` from the tilt of the phi axis alone.
fn kappa_oracle(alpha: f64, r: &Rotation3<f64>) -> f64 {
    let chi = (r * Vector3::z())
        .dot(&Vector3::z())
        .clamp(-1.0, 1.0)
        .acos();
    2.0 * ((chi / 2.0).sin() / alpha.sin()).min(1.0).asin()
}

#[test]
fn random_settings_come_back() {
    let mut rng = StdRng::seed_from_u64(50);
    for deg in ALPHAS {
        let alpha = deg.to_radians();
        let g = KappaGoniometer::new(alpha).unwrap();
        let mut seen = 0;
        for _ in 0..2000 {
            let s = [
                rng.random_range(-3.1..3.1),
                rng.random_range(-3.1..3.1),
                rng.random_range(-3.1..3.1),
            ];
            let r = g.compose(s);
            let d = g.decompose(&r);
            let Davenport::Regular { sets } = d else {
                panic!("alpha {deg}: {s:?} gave {:?}", d.kind());
            };
            seen += 1;
            let oracle = kappa_oracle(alpha, &r);
            for set in sets {
                assert!(residual(&g, set, &r) < 1e-12, "{set:?}");
                assert!((set[1].abs() - oracle).abs() < 1e-6, "{set:?} vs {oracle}");
            }
            // The known settings are one of the two.
            assert!(
                sets.iter()
                    .any(|set| residual(&g, set.map(|x| x), &g.compose(s)) < 1e-12
                        && (0..3).all(|i| dual_euler::angle::wrap(set[i] - s[i]).abs() < 1e-9)),
                "{s:?} not in {sets:?}"
            );
        }
        assert_eq!(seen, 2000);
    }
}

#[test]
fn kappa_zero_is_the_lock_and_near_it_every_answer_composes_back() {
    for deg in ALPHAS {
        let g = KappaGoniometer::new(deg.to_radians()).unwrap();
        let r = g.compose([0.4, 0.0, 0.7]);
        let Davenport::GimbalLock(lock) = g.decompose(&r) else {
            panic!("alpha {deg}: kappa 0 is not a lock")
        };
        assert!(
            (lock.value - 1.1).abs() < 1e-12,
            "omega + phi: {}",
            lock.value
        );
        assert!(residual(&g, lock.member(0.3), &r) < 1e-12);
        for e in [1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
            for kappa in [e, -e] {
                let r = g.compose([0.4, kappa, 0.7]);
                let d = g.decompose(&r);
                assert!(d.kind().is_exact(), "{kappa}: {:?}", d.kind());
                let sets: Vec<[f64; 3]> = match d {
                    Davenport::Regular { sets } => sets.to_vec(),
                    Davenport::DoubleRoot { set } => vec![set],
                    Davenport::GimbalLock(l) => vec![l.representative],
                    Davenport::Unreachable { .. } => unreachable!(),
                };
                for s in sets {
                    assert!(residual(&g, s, &r) < 1e-12, "{kappa}: {s:?}");
                }
            }
        }
    }
}

#[test]
fn the_reach_is_twice_alpha() {
    for deg in [30.0f64, 50.0, 60.0] {
        let alpha = deg.to_radians();
        let g = KappaGoniometer::new(alpha).unwrap();
        // Fully open: kappa = pi tilts the phi axis by exactly 2 alpha.
        let r = g.compose([0.2, core::f64::consts::PI, -0.3]);
        let d = g.decompose(&r);
        assert!(d.kind().is_exact(), "{:?}", d.kind());
        for e in [1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
            let tilt = |chi: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), chi);
            let inside = tilt(2.0 * alpha - e);
            let d = g.decompose(&inside);
            assert!(d.kind().is_exact(), "{deg} {e}: {:?}", d.kind());
            let outside = tilt(2.0 * alpha + e);
            match g.decompose(&outside) {
                Davenport::Unreachable {
                    nearest,
                    residual: res,
                } => {
                    // The nearest setting opens kappa fully; its residual is the gap's order.
                    assert!((nearest[1].abs() - core::f64::consts::PI).abs() < 1e-3);
                    assert!(res <= 2.0 * e && res > 0.0, "{e}: {res}");
                }
                // Within rounding of the boundary the exact answer stands (and composes back).
                other => {
                    assert!(e < 1e-7, "{deg} {e}: {:?}", other.kind());
                    let s = match other {
                        Davenport::DoubleRoot { set } => set,
                        Davenport::Regular { sets } => sets[0],
                        _ => panic!("{:?}", other.kind()),
                    };
                    assert!(residual(&g, s, &outside) < 1e-7);
                }
            }
        }
        let far = Rotation3::from_axis_angle(&Vector3::x_axis(), 2.0 * alpha + 0.3);
        assert_eq!(g.decompose(&far).kind(), Kind::Unreachable);
    }
}

#[test]
fn alpha_outside_its_range_is_refused_by_name() {
    for alpha in [0.0, -0.1, core::f64::consts::PI, f64::NAN, 4.0] {
        match KappaGoniometer::new(alpha) {
            Err(e @ Error::OutOfRange { .. }) => {
                assert!(e.to_string().contains("kappa alpha"), "{e}")
            }
            other => panic!("{alpha}: {other:?}"),
        }
    }
}

/// With SciPy's loosened lock threshold the family near `kappa = 0` is the lock, reported with
/// the residual it really has (about the distance to the lock), never unreachable; beyond the
/// threshold the settings are regular and compose back.
#[test]
fn a_loosened_lock_threshold_reports_the_lock_with_its_residual() {
    let tol = dual_euler::Tolerances::<f64>::scipy();
    let g = KappaGoniometer::with_tolerances(50f64.to_radians(), &tol).unwrap();
    for e in [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
        let r = g.compose([0.4, e, 0.7]);
        match g.decompose(&r) {
            Davenport::GimbalLock(lock) => {
                assert!(e < 1e-6, "{e}: a lock beyond the threshold");
                assert!((lock.value - 1.1).abs() < 1e-6, "{e}: {}", lock.value);
                let res = residual(&g, lock.representative, &r);
                assert!(
                    (lock.residual - res).abs() <= 1e-15 + 1e-9 * res,
                    "{e}: {lock:?} {res}"
                );
                assert!(res <= 2.0 * e + 1e-15, "{e}: {res}");
            }
            Davenport::Regular { sets } => {
                assert!(e > 1e-8, "{e}: regular inside the loosened threshold");
                for s in sets {
                    assert!(residual(&g, s, &r) < 1e-12, "{e}: {s:?}");
                }
            }
            other => panic!("{e}: {:?}", other.kind()),
        }
    }
}
