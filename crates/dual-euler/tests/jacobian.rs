//! Jacobians of every registry problem, from known answers: random solutions composed, then
//! the analytic Jacobian (right and left) against central differences of the decomposition;
//! the lock exactly and at 1e-12..1e-4 (conditioning, the free direction, the determined
//! combinations); covariance propagation against Monte Carlo; the quaternion projection.
#![cfg(feature = "serde")]

use dual_euler::jacobian::{Perturbation, first_order_adequate, quaternion_tangent_covariance};
use dual_euler::outcome::Outcome;
use dual_euler::problem::{Description, Input, InputKind, Set, Solver, angles_set};
use dual_euler::screw::Screw;
use dual_euler::{Kind, Tolerances};
use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use rand::{Rng, SeedableRng, rngs::StdRng};
use rand_distr::{Distribution, StandardNormal};

fn descriptions() -> Vec<(Description, &'static str)> {
    [
        r#"{"problem": "euler", "convention": "ZXZ"}"#,
        r#"{"problem": "euler", "convention": "xyz"}"#,
        r#"{"problem": "davenport", "axes": [[0, 0, 1], [1, 0.3, 0], [0.2, 1, 0.1]]}"#,
        r#"{"problem": "davenport", "axes": [[0, 0, 1], [1, 0, 0], [0, 0, 1]], "extrinsic": true}"#,
        r#"{"problem": "kappa", "alpha": 0.87}"#,
        r#"{"problem": "dual_zxz"}"#,
        r#"{"problem": "screw", "lines": [
            {"direction": [0, 0, 1], "point": [0, 0, 0]},
            {"direction": [1, 0.2, 0], "point": [0, 0, 0.5]},
            {"direction": [0.1, 0.3, 1], "point": [0.4, 0, 1]}]}"#,
        r#"{"problem": "ik3c", "robot": {"degrees": true,
            "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}],
            "base": [[0, -1, 0, 10], [1, 0, 0, 5], [0, 0, 1, 2], [0, 0, 0, 1]],
            "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]]}}"#,
    ]
    .iter()
    .map(|j| (serde_json::from_str(j).expect(j), *j))
    .collect()
}

/// `Exp(h d)` applied on the chosen side (the twist's `v` the velocity at the space origin for
/// the left side): to first order in `h`, which central differences need (the second-order
/// terms cancel).
fn perturb(input: &Input<f64>, d: &Vector6<f64>, h: f64, side: Perturbation) -> Input<f64> {
    let rot = Rotation3::new(Vector3::new(d[0], d[1], d[2]) * h);
    match input {
        Input::Rotation(r) => Input::Rotation(match side {
            Perturbation::Right => r * rot,
            Perturbation::Left => rot * r,
        }),
        Input::Motion(t) => {
            let e = Isometry3::from_parts(
                Translation3::from(Vector3::new(d[3], d[4], d[5]) * h),
                UnitQuaternion::from_rotation_matrix(&rot),
            );
            Input::Motion(match side {
                Perturbation::Right => t * e,
                Perturbation::Left => e * t,
            })
        }
    }
}

fn flat(s: &Set<f64>) -> [f64; 6] {
    [
        s[0].angle, s[1].angle, s[2].angle, s[0].slide, s[1].slide, s[2].slide,
    ]
}

fn wrap(x: f64) -> f64 {
    dual_euler::angle::wrap(x)
}

/// The exact slot of `answer` nearest `near` (angles compared modulo 2 pi).
fn nearest(answer: &impl Outcome<Set = Set<f64>, Scalar = f64>, near: &Set<f64>) -> Set<f64> {
    let d = |s: &Set<f64>| {
        (0..3)
            .map(|i| wrap(s[i].angle - near[i].angle).abs() + (s[i].slide - near[i].slide).abs())
            .sum::<f64>()
    };
    let slots = answer.slots();
    *slots[..answer.exact_count().max(1)]
        .iter()
        .min_by(|a, b| d(a).total_cmp(&d(b)))
        .unwrap()
}

fn random_set(rng: &mut StdRng, slides: bool, middle: (f64, f64)) -> Set<f64> {
    let s = |rng: &mut StdRng| {
        if slides {
            rng.random_range(-2.0..2.0)
        } else {
            0.0
        }
    };
    [
        Screw::new(rng.random_range(-3.0..3.0), s(rng)),
        Screw::new(rng.random_range(middle.0..middle.1), s(rng)),
        Screw::new(rng.random_range(-3.0..3.0), s(rng)),
    ]
}

fn central_difference(
    solver: &Solver<f64>,
    input: &Input<f64>,
    set: &Set<f64>,
    d: &Vector6<f64>,
    side: Perturbation,
    h: f64,
) -> [f64; 6] {
    let at = |sign: f64| {
        let a = solver
            .decompose(&perturb(input, d, sign * h, side))
            .unwrap();
        flat(&nearest(&a, set))
    };
    let (p, m) = (at(1.0), at(-1.0));
    core::array::from_fn(|i| {
        let diff = if i < 3 {
            wrap(p[i] - m[i])
        } else {
            p[i] - m[i]
        };
        diff / (2.0 * h)
    })
}

#[test]
fn every_problem_meets_central_differences_on_both_sides() {
    let mut rng = StdRng::seed_from_u64(29);
    for (desc, json) in descriptions() {
        let solver = desc.build::<f64>(&Tolerances::default()).unwrap();
        let motion = desc.input() == InputKind::Motion;
        let n = if motion { 6 } else { 3 };
        let mut worst = 0.0f64;
        for _ in 0..60 {
            // Middle angles away from the locks of the proper sequences.
            let known = random_set(&mut rng, motion, (0.4, 1.2));
            let input = solver.compose(&known);
            let answer = solver.decompose(&input).unwrap();
            assert_eq!(answer.kind(), Kind::Regular, "{json}");
            for set in &answer.slots() {
                for side in [Perturbation::Right, Perturbation::Left] {
                    let j = solver.jacobian(&input, set, side);
                    assert!(j.is_regular(), "{json}");
                    assert_eq!(j.size, n);
                    assert!(j.conditioning > 1e-3, "{json}: {}", j.conditioning);
                    let d = Vector6::from_fn(|i, _| {
                        if i < n {
                            rng.random_range(-1.0..1.0)
                        } else {
                            0.0
                        }
                    });
                    let fd = central_difference(&solver, &input, set, &d, side, 1e-6);
                    let analytic = j.matrix * d;
                    for i in 0..n {
                        let scale = 1.0 + analytic.amax();
                        worst = worst.max((fd[i] - analytic[i]).abs() / scale);
                    }
                }
            }
        }
        assert!(worst < 1e-6, "{json}: worst relative difference {worst:e}");
    }
}

#[test]
fn at_and_near_the_lock_the_determined_combinations_stay_and_the_free_one_goes() {
    let d: Description =
        serde_json::from_str(r#"{"problem": "euler", "convention": "ZXZ"}"#).unwrap();
    let solver = d.build::<f64>(&Tolerances::default()).unwrap();
    let tol = Tolerances::<f64>::default();
    // Exactly at the lock: singular, free (1, 0, -1) / sqrt 2 (a1 - a3 moves nothing at b = 0).
    let input = solver.compose(&angles_set([0.3, 0.0, 0.2]));
    let set = solver.decompose(&input).unwrap().slots()[0];
    let j = solver.jacobian(&input, &set, Perturbation::Right);
    let free = j.free.expect("a lock has a free direction");
    let h = 0.5f64.sqrt();
    assert!(
        (free[0].abs() - h).abs() < 1e-12 && free[1].abs() < 1e-12,
        "{free:?}"
    );
    assert!((free[0] + free[2]).abs() < 1e-12, "{free:?}");
    assert!(j.conditioning < 1e-15);
    // The determined rows (the middle angle, a1 + a3) of the minimum-norm map are those of the
    // exact derivatives of those combinations.
    let mut rng = StdRng::seed_from_u64(290);
    for e in [1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
        for b in [e, std::f64::consts::PI - e] {
            let input = solver.compose(&angles_set([0.3, b, 0.2]));
            let answer = solver.decompose(&input).unwrap();
            let set = nearest(&answer, &angles_set([0.3, b, 0.2]));
            let j = solver.jacobian(&input, &set, Perturbation::Left);
            // The conditioning is the distance to the lock, to first order.
            let dist = b.min(std::f64::consts::PI - b);
            if answer.kind() == Kind::Regular {
                assert!(
                    j.conditioning > 0.5 * dist && j.conditioning < 2.0 * dist,
                    "{e}: {}",
                    j.conditioning
                );
            }
            assert_eq!(j.is_regular(), j.conditioning > tol.rank, "{e}");
            // The sum (b near 0) or difference (b near pi) and the middle angle: smooth, against
            // central differences with a step well within the distance... or not: the
            // combinations are smooth through the lock, so any small step serves.
            let s = if b < 1.0 { 1.0 } else { -1.0 };
            for _ in 0..20 {
                let dv = Vector6::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    0.0,
                    0.0,
                    0.0,
                );
                let h = 1e-7;
                let at = |sign: f64| {
                    let r = match perturb(&input, &dv, sign * h, Perturbation::Left) {
                        Input::Rotation(r) => r,
                        _ => unreachable!(),
                    };
                    // The combination from the matrix directly (an independent oracle):
                    // a1 + s a3 = atan2(R01 s-signed...) via ZXZ: R = Rz(a) Rx(b) Rz(c).
                    let m = r.matrix();
                    let comb = if s > 0.0 {
                        // Near b = 0: R00 = cos(a+c) - ..., use the upper-left 2x2 block.
                        (m[(1, 0)] - m[(0, 1)]).atan2(m[(0, 0)] + m[(1, 1)])
                    } else {
                        (m[(1, 0)] + m[(0, 1)]).atan2(m[(0, 0)] - m[(1, 1)])
                    };
                    (comb, m[(2, 2)].clamp(-1.0, 1.0).acos())
                };
                let (cp, bp) = at(1.0);
                let (cm, bm) = at(-1.0);
                let want_comb = wrap(cp - cm) / (2.0 * h);
                let got_comb = (j.matrix.row(0) + j.matrix.row(2) * s) * dv;
                assert!(
                    (got_comb[0] - want_comb).abs() < 1e-5,
                    "{e} {b}: {} vs {want_comb}",
                    got_comb[0]
                );
                // The middle angle's derivative where acos is well conditioned (b not within the
                // step of 0 or pi).
                if dist > 1e-3 {
                    let want_b = (bp - bm) / (2.0 * h);
                    let got_b = (j.matrix.row(1) * dv)[0];
                    assert!((got_b - want_b).abs() < 1e-5, "{e}: {got_b} vs {want_b}");
                }
            }
        }
    }
}

#[test]
fn propagated_covariance_meets_monte_carlo() {
    let mut rng = StdRng::seed_from_u64(2900);
    for (desc, json) in descriptions() {
        let solver = desc.build::<f64>(&Tolerances::default()).unwrap();
        let motion = desc.input() == InputKind::Motion;
        let n = if motion { 6 } else { 3 };
        let known = random_set(&mut rng, motion, (0.5, 1.1));
        let input = solver.compose(&known);
        let set = nearest(&solver.decompose(&input).unwrap(), &known);
        // A covariance with correlations: A A^T, sigma about 1e-4.
        let a = Matrix6::from_fn(|i, k| {
            if i < n && k < n {
                1e-4 * rng.random_range(-1.0..1.0)
            } else {
                0.0
            }
        });
        let s = a * a.transpose();
        for side in [Perturbation::Right, Perturbation::Left] {
            let j = solver.jacobian(&input, &set, side);
            let predicted = j.propagate(&s);
            assert!(first_order_adequate(&s, j.conditioning), "{json}");
            let samples = 20_000;
            let mut sum = Matrix6::<f64>::zeros();
            let base = flat(&set);
            for _ in 0..samples {
                let z = Vector6::from_fn(|i, _| {
                    if i < n {
                        StandardNormal.sample(&mut rng)
                    } else {
                        0.0
                    }
                });
                let d = a * z;
                let got = flat(&nearest(
                    &solver.decompose(&perturb(&input, &d, 1.0, side)).unwrap(),
                    &set,
                ));
                let x = Vector6::from_fn(|i, _| {
                    if i < 3 {
                        wrap(got[i] - base[i])
                    } else {
                        got[i] - base[i]
                    }
                });
                sum += x * x.transpose();
            }
            let sample = sum / samples as f64;
            let scale = predicted.amax();
            let diff = (sample - predicted).view((0, 0), (n, n)).amax();
            assert!(
                diff < 0.05 * scale,
                "{json} {side:?}: {diff:e} against {scale:e}"
            );
        }
    }
}

#[test]
fn a_quaternion_covariance_projects_onto_the_tangent() {
    let mut rng = StdRng::seed_from_u64(4);
    let q = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0);
    let a = Matrix3::from_fn(|_, _| 1e-3 * rng.random_range(-1.0..1.0));
    let s3 = a * a.transpose();
    for side in [Perturbation::Right, Perturbation::Left] {
        let mut sum = Matrix4::<f64>::zeros();
        let n = 20_000;
        for _ in 0..n {
            let z = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let e = UnitQuaternion::from_scaled_axis(a * z);
            let p = match side {
                Perturbation::Right => q * e,
                Perturbation::Left => e * q,
            };
            // [x, y, z, w] as SciPy's.
            let dq = nalgebra::Vector4::new(p.i - q.i, p.j - q.j, p.k - q.k, p.w - q.w);
            sum += dq * dq.transpose();
        }
        let s4 = sum / n as f64;
        let back = quaternion_tangent_covariance(&q, &s4, side);
        assert!(
            (back - s3).amax() < 0.05 * s3.amax(),
            "{side:?}: {back} vs {s3}"
        );
    }
}

#[test]
fn first_order_is_flagged_near_the_lock() {
    let s = Matrix6::from_diagonal(&Vector6::new(1e-6, 1e-6, 1e-6, 0.0, 0.0, 0.0));
    // sigma 1e-3: adequate at conditioning 1e-2 and more, not below.
    assert!(first_order_adequate(&s, 1e-2));
    assert!(!first_order_adequate(&s, 5e-3));
}
