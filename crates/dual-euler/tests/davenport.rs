//! Generalized Euler angles about arbitrary axes: the paper's example, constructed answers, an
//! independent closed-form method, every outcome, walks toward singularities, validation.
mod common;

use common::*;
use dual_euler::euler::{Combination, Frame};
use dual_euler::{Davenport, DavenportSolver, Error, Kind, Tolerances};
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::Rng;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn paper_axes() -> [Vector3<f64>; 3] {
    [
        Vector3::new(
            deg(80.).cos() * deg(45.).cos(),
            deg(80.).cos() * deg(45.).sin(),
            deg(80.).sin(),
        ),
        Vector3::new(deg(60.).sin(), deg(60.).cos(), 0.0),
        Vector3::x(),
    ]
}

fn paper_rotation() -> Rotation3<f64> {
    let n = Vector3::new(
        deg(50.).cos() * deg(25.).cos(),
        deg(50.).cos() * deg(25.).sin(),
        deg(50.).sin(),
    );
    rot(&n, deg(60.))
}

#[test]
fn paper_section_2_example() {
    let solver = DavenportSolver::new(paper_axes()).unwrap();
    let r = paper_rotation();
    let Davenport::Regular { sets } = solver.decompose(&r) else {
        panic!("regular expected")
    };
    // PAPER-NOTES.md: the paper prints its sets in reverse order of equation (1).
    let expected = [[48.64, -4.50, 33.73], [-12.21, 179.27, -139.79]];
    for (set, want) in sets.iter().zip(expected) {
        for k in 0..3 {
            assert!(
                (set[k].to_degrees() - want[k]).abs() < 0.01,
                "{set:?} vs {want:?}"
            );
        }
        assert!(residual(&solver.compose(*set), &r) < 1e-14);
    }
}

/// Independent method, for the tests only (Shuster and Markley 2003): the middle angle from
/// `n1.R n3 - (n1.n2)(n2.n3) = a cos a2 + b sin a2`, then the outer angles by rotating one vector
/// onto another (subproblem 1). Returns the sets, or None when not well conditioned.
fn closed_form(axes: &[Vector3<f64>; 3], r: &Rotation3<f64>) -> Option<Vec<[f64; 3]>> {
    let [n1, n2, n3] = axes.map(|v| v.normalize());
    let c = n1.dot(&(r * n3)) - n1.dot(&n2) * n2.dot(&n3);
    let a = n1.dot(&n3) - n1.dot(&n2) * n2.dot(&n3);
    let b = n1.dot(&n2.cross(&n3));
    let h = a.hypot(b);
    let ratio = c / h;
    if ratio.abs() > 1.0 - 1e-6 || (r * n3).cross(&n1).norm() < 1e-3 {
        return None;
    }
    let phi = b.atan2(a);
    let sp1 = |k: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>| {
        (k.dot(&p.cross(q))).atan2(p.dot(q) - k.dot(p) * k.dot(q))
    };
    let mut out = vec![];
    for sign in [1.0, -1.0] {
        let a2 = phi + sign * ratio.acos();
        let p = rot(&n2, a2) * n3;
        let a1 = sp1(&n1, &p, &(r * n3));
        let p3 = rot(&n2, -a2) * n1;
        let a3 = -sp1(&n3, &p3, &(r.inverse() * n1));
        out.push([a1, a2, a3]);
    }
    Some(out)
}

#[test]
fn constructed_answers_and_independent_method_f64() {
    let mut g = rng(21);
    let mut worst = 0.0f64;
    let mut compared = 0;
    let cases = 100_000;
    for case in 0..cases {
        let axes = random_axes(&mut g, 0.05);
        let frame = if case % 4 == 3 {
            Frame::Extrinsic
        } else {
            Frame::Intrinsic
        };
        let solver = DavenportSolver::with_tolerances(axes, frame, &Tolerances::default()).unwrap();
        let known = [
            random_angle(&mut g),
            random_angle(&mut g),
            random_angle(&mut g),
        ];
        let r = solver.compose(known);
        let d = solver.decompose(&r);
        assert!(d.is_reachable(), "{d:?}");
        let sets = d.sets();
        assert!(!sets.is_empty());
        for set in sets {
            worst = worst.max(residual(&solver.compose(*set), &r));
        }
        if !matches!(d, Davenport::GimbalLock(_)) {
            assert!(
                sets.iter().any(|s| set_distance(s, &known) < 1e-6),
                "known {known:?} not in {d:?}"
            );
        }
        // The independent method (written for intrinsic order) agrees on both sets.
        if frame == Frame::Intrinsic
            && let (Some(ind), Davenport::Regular { sets }) = (closed_form(&axes, &r), d)
        {
            for s in &ind {
                let c = rot(&axes[0], s[0]) * rot(&axes[1], s[1]) * rot(&axes[2], s[2]);
                assert!(residual(&c, &r) < 1e-9);
                assert!(
                    sets.iter().any(|t| set_distance(s, t) < 1e-7),
                    "independent {ind:?} vs {sets:?}"
                );
            }
            compared += 1;
        }
    }
    assert!(compared > cases / 2, "compared only {compared}");
    assert!(worst < 1e-13, "worst residual {worst:e}");
}

#[test]
fn random_rotations_reachability_and_nearest() {
    // About 60% of random rotations are reachable about random axes (PAPER-NOTES.md).
    let mut g = rng(22);
    let (mut reachable, total) = (0, 20_000);
    for _ in 0..total {
        let axes = random_axes(&mut g, 0.05);
        let solver = DavenportSolver::new(axes).unwrap();
        let r = random_rotation(&mut g);
        let [n1, n2, n3] = axes;
        let w = n1.dot(&(r * n3)) - n1.dot(&n2) * n2.dot(&n3);
        let lhs = w.abs();
        let rhs = n1.cross(&n2).norm() * n2.cross(&n3).norm();
        match solver.decompose(&r) {
            Davenport::Unreachable {
                nearest,
                residual: res,
            } => {
                assert!(lhs > rhs);
                // The reported residual is that of the returned set.
                let composed = solver.compose(nearest);
                assert!((residual(&composed, &r) - res).abs() < 1e-14);
                // a2 attains the extreme of n1 . R_n2(a2) n3 nearest to n1 . R n3.
                let reached = n1.dot(&(rot(&n2, nearest[1]) * n3)) - n1.dot(&n2) * n2.dot(&n3);
                assert!((reached.abs() - rhs).abs() < 1e-12 && reached * w > 0.0);
                // No small change of the angles does better (a local least-squares optimum
                // in the Frobenius norm of the difference).
                let frob = |s: [f64; 3]| (solver.compose(s).matrix() - r.matrix()).norm();
                let base = frob(nearest);
                for k in 0..3 {
                    for h in [-1e-4, 1e-4] {
                        let mut p = nearest;
                        p[k] += h;
                        assert!(frob(p) >= base - 1e-9, "not a local optimum");
                    }
                }
                assert!(res > 0.0);
            }
            d => {
                assert!(lhs <= rhs + 1e-12, "{d:?}");
                if let Davenport::Regular { sets } = d {
                    // The documented order: sin(a2 - phi) >= 0 first, or <= 0 first when
                    // n1.(n2 x n3) > sqrt(eps) (SciPy's range, generalized).
                    let det = n1.dot(&n2.cross(&n3));
                    let phi = det.atan2(n1.dot(&n3) - n1.dot(&n2) * n2.dot(&n3));
                    let s = if det > f64::EPSILON.sqrt() { -1.0 } else { 1.0 };
                    assert!(
                        s * (sets[0][1] - phi).sin() >= 0.0 && s * (sets[1][1] - phi).sin() <= 0.0
                    );
                }
                reachable += 1;
                for set in d.sets() {
                    assert!(residual(&solver.compose(*set), &r) < 1e-13);
                }
            }
        }
    }
    let frac = reachable as f64 / total as f64;
    assert!((0.5..0.7).contains(&frac), "reachable fraction {frac}");
}

#[test]
fn constructed_answers_f32() {
    let mut g = rng(23);
    let mut worst = 0.0f32;
    let mut kinds = std::collections::BTreeMap::new();
    for case in 0..20_000 {
        let axes = random_axes(&mut g, 0.05).map(|v| v.cast::<f32>());
        let solver = DavenportSolver::new(axes).unwrap();
        let known = [
            random_angle(&mut g),
            random_angle(&mut g),
            random_angle(&mut g),
        ]
        .map(|x| x as f32);
        let r = solver.compose(known);
        let d = solver.decompose(&r);
        // Reachable by construction: an unreachable answer is a failure, not a case to skip.
        assert!(
            d.kind().is_exact(),
            "case {case}: axes {axes:?}, known {known:?}: {d:?}"
        );
        *kinds.entry(d.kind().name()).or_insert(0usize) += 1;
        assert!(!d.sets().is_empty(), "case {case}: {d:?}");
        for set in d.sets() {
            worst = worst.max(residual(&solver.compose(*set), &r));
        }
    }
    println!("kinds {kinds:?}, largest residual {worst:e}");
    assert!(worst < 1e-5, "worst f32 residual {worst:e}");
}

#[test]
fn standard_axes_reproduce_standard_euler() {
    // ZXZ axes: the Davenport sets are the two Euler sets.
    let conv: dual_euler::Convention = "ZXZ".parse().unwrap();
    let solver = DavenportSolver::new([Vector3::z(), Vector3::x(), Vector3::z()]).unwrap();
    let mut g = rng(24);
    for _ in 0..1000 {
        let r = random_rotation(&mut g);
        let e = conv.decompose(&r);
        let Davenport::Regular { sets } = solver.decompose(&r) else {
            panic!()
        };
        for euler in [e.primary(), e.alternate().unwrap()] {
            assert!(sets.iter().any(|s| set_distance(s, &euler) < 1e-12));
        }
    }
}

#[test]
fn gimbal_lock_family() {
    // n1 = n3 (proper), and a non-orthogonal triple with n1.n2 = n2.n3.
    let tilted = [
        Vector3::new(0.0, 0.3, 1.0),
        Vector3::new(1.0, 0.2, 0.1),
        Vector3::new(0.0, 0.3, 1.0),
    ];
    for axes in [tilted, [Vector3::z(), Vector3::x(), Vector3::z()]] {
        for frame in [Frame::Intrinsic, Frame::Extrinsic] {
            let solver =
                DavenportSolver::with_tolerances(axes, frame, &Tolerances::default()).unwrap();
            // R n3 = -n1 needs n1.n2 = -n2.n3: only for the orthogonal triple here.
            let middles: &[f64] = if axes[0].dot(&axes[1]) == 0.0 {
                &[0.0, std::f64::consts::PI]
            } else {
                &[0.0]
            };
            for (a1, a3) in [(0.4, 1.1), (-2.5, 0.3)] {
                for &a2 in middles {
                    let r = solver.compose([a1, a2, a3]);
                    let Davenport::GimbalLock(lock) = solver.decompose(&r) else {
                        panic!("lock expected: {:?}", solver.decompose(&r))
                    };
                    let expect = if a2 == 0.0 {
                        Combination::Sum
                    } else {
                        Combination::Difference
                    };
                    assert_eq!(lock.combination, expect);
                    let s: f64 = lock.combination.sign();
                    assert!(angle_distance(lock.value, a1 + s * a3) < 1e-12, "{lock:?}");
                    assert_eq!(lock.representative[2], 0.0);
                    for t in [-1.0, 0.0, 2.0] {
                        assert!(residual(&solver.compose(lock.member(t)), &r) < 1e-14);
                    }
                }
            }
        }
    }
}

#[test]
fn double_root_on_the_boundary() {
    let solver = DavenportSolver::new(paper_axes()).unwrap();
    let [n1, n2, n3] = solver.axes().map(|u| u.into_inner());
    // t2 = 0 puts n1 . R_n2(a2) n3 at its extreme: a2 with X2 + iY on the real axis.
    let mut found = 0;
    for k in 0..20000 {
        let a2 = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / 20000.0;
        let w = n1.dot(&(rot(&n2, a2) * n3)) - n1.dot(&n2) * n2.dot(&n3);
        let rhs = n1.cross(&n2).norm() * n2.cross(&n3).norm();
        if (w.abs() - rhs).abs() < 1e-8 {
            // Refine a2 to the extreme by the closed form of a cos a2 + b sin a2.
            let a = n1.dot(&n3) - n1.dot(&n2) * n2.dot(&n3);
            let b = n1.dot(&n2.cross(&n3));
            let ext = if w > 0.0 {
                b.atan2(a)
            } else {
                b.atan2(a) + std::f64::consts::PI
            };
            let r = solver.compose([0.3, ext, -1.2]);
            let d = solver.decompose(&r);
            let Davenport::DoubleRoot { set } = d else {
                panic!("double root expected: {d:?}")
            };
            assert!(residual(&solver.compose(set), &r) < 1e-14);
            assert!(set_distance(&set, &[0.3, ext, -1.2]) < 1e-6);
            found += 1;
            break;
        }
    }
    assert_eq!(found, 1);
}

/// Rotations stepped toward the reachability boundary: the two sets merge, and every answer
/// composes back within 1e-13 until the double root.
#[test]
fn walk_toward_the_boundary_and_toward_lock() {
    let mut g = rng(25);
    for _ in 0..200 {
        let axes = random_axes(&mut g, 0.2);
        let solver = DavenportSolver::new(axes).unwrap();
        let [n1, n2, n3] = solver.axes().map(|u| u.into_inner());
        let a = n1.dot(&n3) - n1.dot(&n2) * n2.dot(&n3);
        let b = n1.dot(&n2.cross(&n3));
        let ext = b.atan2(a);
        let (a1, a3) = (random_angle(&mut g), random_angle(&mut g));
        let mut step = 0.1;
        while step > 1e-16 {
            for a2 in [ext + step, ext - step, ext + std::f64::consts::PI + step] {
                let r = solver.compose([a1, a2, a3]);
                let d = solver.decompose(&r);
                assert!(d.is_reachable(), "step {step:e}: {d:?}");
                for set in d.sets() {
                    let res = residual(&solver.compose(*set), &r);
                    assert!(res < 1e-13, "step {step:e}: residual {res:e}");
                }
            }
            step *= 0.5;
        }
    }
    // Toward a lock: the proper axes n1 = n3 with the middle angle stepped toward 0.
    let axes = [
        Vector3::new(0.1, 0.3, 1.0),
        Vector3::new(1.0, -0.2, 0.4),
        Vector3::new(0.1, 0.3, 1.0),
    ];
    let solver = DavenportSolver::new(axes).unwrap();
    let mut a2 = 0.1f64;
    let mut kinds = std::collections::BTreeMap::new();
    while a2 > 0.0 {
        let r = solver.compose([0.9, a2, -2.0]);
        let d = solver.decompose(&r);
        // Reachable by construction, and near (not at) a lock both sets exist: the kind first,
        // or the loop below passes on an empty `sets()`.
        assert!(
            matches!(d.kind(), Kind::Regular | Kind::GimbalLock),
            "a2 {a2:e}: {d:?}"
        );
        *kinds.entry(d.kind().name()).or_insert(0usize) += 1;
        for set in d.sets() {
            let res = residual(&solver.compose(*set), &r);
            assert!(res < 1e-14, "a2 {a2:e}: residual {res:e} {d:?}");
        }
        // The generating set: the middle angle and the locked sum a1 + a3 are well determined
        // (a1 and a3 alone only to about eps / a2).
        let hit = |s: &[f64; 3]| {
            (s[1] - a2).abs() < 1e-14 && angle_distance(s[0] + s[2], 0.9 - 2.0) < 1e-13
        };
        match d {
            Davenport::GimbalLock(lock) => {
                assert!(a2 < 1e-14, "lock at a2 {a2:e}");
                assert!(angle_distance(lock.value, 0.9 - 2.0) < 1e-13, "{lock:?}");
            }
            _ => assert!(d.sets().iter().any(hit), "a2 {a2:e}: {d:?}"),
        }
        a2 = if a2 > 1e-300 { a2 * 0.5 } else { 0.0 };
    }
    // Exactly a2 = 0: the lock.
    let r = solver.compose([0.9, 0.0, -2.0]);
    assert_eq!(solver.decompose(&r).kind(), Kind::GimbalLock);
    println!("lock walk kinds {kinds:?}");
    assert!(kinds.get("regular").copied().unwrap_or(0) > 30, "{kinds:?}");
}

#[test]
fn invalid_axes_are_refused() {
    let z = Vector3::z();
    let x = Vector3::x();
    assert_eq!(
        DavenportSolver::new([z, Vector3::zeros(), x]).unwrap_err(),
        Error::ZeroAxis {
            axis: 1,
            magnitude: 0.0
        }
    );
    assert!(matches!(
        DavenportSolver::new([z, x, Vector3::new(f64::NAN, 0.0, 1.0)]),
        Err(Error::NonFinite {
            what: "axis n3",
            index: 0
        })
    ));
    assert!(matches!(
        DavenportSolver::new([z, z * -3.0, x]),
        Err(Error::ParallelAxes { first: 0, .. })
    ));
    let err = DavenportSolver::new([z, x, Vector3::new(1.0, 1e-10, 0.0)]).unwrap_err();
    assert!(
        matches!(err, Error::ParallelAxes { first: 1, sine, .. } if (sine - 1e-10).abs() < 1e-15)
    );
    assert!(err.to_string().contains("n2 and n3"), "{err}");
    // n1 = n3 is proper Euler and allowed; huge and tiny norms are normalized.
    assert!(DavenportSolver::new([z, x, z]).is_ok());
    let s =
        DavenportSolver::new([z * 1e300, x * 1e-300, Vector3::new(0.0, 1e-310, 1e-310)]).unwrap();
    assert!((s.axes()[2].into_inner() - Vector3::new(0.0, 1.0, 1.0).normalize()).norm() < 1e-15);
    let bad = Tolerances {
        parallel: -1.0,
        ..Tolerances::default()
    };
    assert!(matches!(
        DavenportSolver::with_tolerances([z, x, z], Frame::Intrinsic, &bad),
        Err(Error::BadTolerance {
            what: "parallel",
            ..
        })
    ));
    let solver = DavenportSolver::new([z, x, z]).unwrap();
    let mut m = Matrix3::identity();
    m[(1, 1)] = 1.01;
    assert!(matches!(
        solver.decompose_matrix(&m),
        Err(Error::NotOrthonormal { .. })
    ));
    assert!(matches!(
        solver.decompose_matrix(&-Matrix3::identity()),
        Err(Error::NotProperRotation { .. })
    ));
}

#[test]
fn nearly_orthonormal_input_and_projection() {
    let solver = DavenportSolver::new(paper_axes()).unwrap();
    let r = paper_rotation();
    let mut m = *r.matrix();
    m[(0, 0)] += 1e-9;
    let d = solver.decompose_matrix(&m).unwrap();
    assert_eq!(d.sets().len(), 2);
    m[(0, 0)] += 1e-4;
    let err = solver.decompose_matrix(&m).unwrap_err();
    assert!(matches!(err, Error::NotOrthonormal { deviation, .. } if deviation > 1e-4));
    let p = dual_euler::rotation::nearest_rotation(&m).unwrap();
    assert!(dual_euler::rotation::orthonormality_deviation(p.matrix()) < 1e-15);
    assert!((p.matrix().determinant() - 1.0).abs() < 1e-15);
    assert!(residual(&p, &r) < 1e-4);
    // A reflection projects onto a rotation too; a rank-one matrix has no unique answer.
    let refl = Matrix3::from_diagonal(&Vector3::new(1.0f64, 1.0, -1.0));
    assert!(
        (dual_euler::rotation::nearest_rotation(&refl)
            .unwrap()
            .matrix()
            .determinant()
            - 1.0)
            .abs()
            < 1e-15
    );
    let rank1 = Vector3::new(1.0, 2.0, 3.0) * Vector3::new(1.0, 0.0, 1.0).transpose();
    assert!(matches!(
        dual_euler::rotation::nearest_rotation(&rank1),
        Err(Error::NoNearestRotation { .. })
    ));
}

#[test]
fn nearly_parallel_consecutive_axes_compose_back() {
    // |n1 x n2| or |n2 x n3| between 1e-7 and 0.05: rounding in the closed form is amplified by
    // 1 / |n_a x n_b|, and the polished sets still compose back to rounding.
    let mut g = rng(77);
    let mut worst: f64 = 0.0;
    let mut kinds = std::collections::BTreeMap::new();
    for case in 0..20_000 {
        let n1 = random_unit(&mut g);
        let close = 10f64.powf(rand::Rng::random_range(&mut g, -7.0..-1.3));
        let n2 = (n1 + random_unit(&mut g) * close).normalize();
        let n3 = random_unit(&mut g);
        let axes = if case % 2 == 0 {
            [n1, n2, n3]
        } else {
            [n3, n2, n1]
        };
        let Ok(solver) = DavenportSolver::new(axes) else {
            continue;
        };
        let r = solver.compose([0; 3].map(|_| random_angle(&mut g)));
        let d = solver.decompose(&r);
        // Reachable by construction: the kind first (an unreachable answer has no sets).
        assert!(d.is_reachable(), "case {case}: {d:?}");
        *kinds.entry(d.kind().name()).or_insert(0usize) += 1;
        for set in d.sets() {
            let res = residual(&solver.compose(*set), &r);
            worst = worst.max(res);
            assert!(res < 1e-14, "case {case}: {res:e}");
        }
    }
    println!("kinds {kinds:?}, largest residual {worst:e}");
}

/// Nearly proper Euler axes (`n1` within `e1` of `n3`, `n2` within `e2` of perpendicular to both)
/// and a rotation with `R n3 = -n3`, next to a lock. The reachable set is
/// `angle(n1, R n3) <= angle(n1, n2) + angle(n2, n3)`; its gap, measured here independently, is
/// far below what the closed form's cosines resolve. The answer must follow the geometry: a
/// gap means `Unreachable` with a residual of the gap's size (a rotation by `gap` moves no entry
/// by more than `gap`, and some entry by at least `gap / sqrt 3`), never a `DoubleRoot` that does
/// not compose back; inside, or within rounding outside, sets that compose back. (Two fuzz findings, now in `fuzz/regressions/davenport`.)
#[test]
fn sliver_outside_the_boundary_next_to_a_lock() {
    let mut rng = rng(41);
    let angle = |a: &Vector3<f64>, b: &Vector3<f64>| a.cross(b).norm().atan2(a.dot(b));
    let (mut outside, mut inside) = (0, 0);
    for k in 0..4000 {
        let e1 = 10f64.powf(rng.random_range(-12.0..-8.0));
        let e2 = 10f64.powf(rng.random_range(-12.0..-8.0));
        let axes = [
            Vector3::new(e1, 0.0, 1.0),
            Vector3::new(0.0, 1.0, e2),
            Vector3::z(),
        ];
        // A half turn about a horizontal axis: R z = -z.
        let phi: f64 = if k < 4 {
            [0.0, 0.25, 0.5, 1.0][k] * std::f64::consts::PI
        } else {
            rng.random_range(-3.2..3.2)
        };
        let r = Rotation3::from_axis_angle(
            &nalgebra::Unit::new_normalize(Vector3::new(phi.cos(), phi.sin(), 0.0)),
            std::f64::consts::PI,
        );
        let u = axes.map(|a| a.normalize());
        let gap = angle(&u[0], &(r * u[2])) - angle(&u[0], &u[1]) - angle(&u[1], &u[2]);
        for solver in [
            DavenportSolver::new(axes).unwrap(),
            DavenportSolver::extrinsic([axes[2], axes[1], axes[0]]).unwrap(),
        ] {
            let d = solver.decompose(&r);
            match d {
                Davenport::Unreachable {
                    nearest,
                    residual: reported,
                } => {
                    let actual = residual(&solver.compose(nearest), &r);
                    assert!((actual - reported).abs() < 1e-15);
                    assert!(gap > 0.0, "unreachable at gap {gap:e}: {d:?}");
                    assert!(
                        reported >= gap / 3f64.sqrt() - 1e-15 && reported <= 2.0 * gap + 1e-15,
                        "residual {reported:e} for a gap of {gap:e}"
                    );
                    outside += 1;
                }
                d => {
                    for s in d.sets() {
                        let res = residual(&solver.compose(*s), &r);
                        assert!(res < 1e-12, "{d:?} composes back to {res:e} (gap {gap:e})");
                    }
                    // Within the double root's acceptance (about 1e-12) either answer is right,
                    // and the set composes back within it.
                    assert!(gap < 2e-12, "answered {d:?} across a gap of {gap:e}");
                    inside += 1;
                }
            }
        }
    }
    // Both sides were visited.
    assert!(
        outside > 1000 && inside > 1000,
        "{outside} outside, {inside} inside"
    );
}

/// Axes with `n1.n2 = n2.n3 = 0` exactly (SciPy's `as_davenport` axes, proper Euler axes): the
/// solver forms the second set from the first (half turns of `a1`, `a3`, `a2` mirrored) without
/// its own `atan2`. Built from known angles, at random and `1e-12..0.5` from a lock: the answer
/// is regular, both sets compose back, they are distinct, one is the known set (to the problem's
/// conditioning next to the lock), and away from the lock both agree with the general path,
/// reached through the same problem seen in a rotated frame (`Q n_i`, `Q R Q^T`: the dot
/// products are no longer exactly zero).
#[test]
fn half_turn_axes_give_both_sets() {
    let mut g = rng(31);
    let axes_list: [[Vector3<f64>; 3]; 3] = [
        [Vector3::z(), Vector3::x(), Vector3::new(0.0, 0.6, 0.8)],
        [Vector3::x(), Vector3::y(), Vector3::x()],
        [Vector3::y(), Vector3::z(), Vector3::new(0.8, 0.6, 0.0)],
    ];
    let mut compared = 0;
    let mut worst = [0.0f64; 2];
    for (case, axes) in axes_list.iter().enumerate() {
        for frame in [Frame::Intrinsic, Frame::Extrinsic] {
            let tol = Tolerances::default();
            let solver = DavenportSolver::with_tolerances(*axes, frame, &tol).unwrap();
            // The lock's a2: R_n2(a2) takes the product order's last axis to +-its first.
            let (p1, p3) = match frame {
                Frame::Intrinsic => (axes[0], axes[2]),
                Frame::Extrinsic => (axes[2], axes[0]),
            };
            let lock = axes[1].dot(&p3.cross(&p1)).atan2(p3.dot(&p1));
            for i in 0..2000 {
                let near = i % 2 == 1;
                let d = 10f64.powf(g.random_range(-12.0..-0.3));
                let a2 = if near {
                    let sign = if g.random::<bool>() { 1.0 } else { -1.0 };
                    let half = if g.random::<bool>() {
                        std::f64::consts::PI
                    } else {
                        0.0
                    };
                    angle_wrap(lock + half + sign * d)
                } else {
                    random_angle(&mut g)
                };
                let known = [random_angle(&mut g), a2, random_angle(&mut g)];
                let r = solver.compose(known);
                let Davenport::Regular { sets } = solver.decompose(&r) else {
                    panic!(
                        "case {case} {frame:?} {known:?}: {:?}",
                        solver.decompose(&r)
                    )
                };
                for (k, set) in sets.iter().enumerate() {
                    let e = residual(&solver.compose(*set), &r);
                    worst[k] = worst[k].max(e);
                    // Unit axes, one well-conditioned problem: 2.4e-15 at most, measured both
                    // with six `atan2` and with the second set formed from the first.
                    assert!(
                        e < 4e-15,
                        "case {case} {frame:?} {known:?}: {sets:?} residual {e:e}"
                    );
                }
                assert!(set_distance(&sets[0], &sets[1]) > 1.0, "{sets:?}");
                // Next to a lock a1, a3 are fixed individually only to about eps / sin g1.
                let sin_g1 = p1.cross(&(r * p3)).norm();
                let conditioning = (4e-15 / sin_g1).max(1e-13);
                assert!(
                    sets.iter().any(|s| set_distance(s, &known) < conditioning),
                    "case {case} {frame:?}: known {known:?} not in {sets:?}"
                );
                if !near && (r * p3).dot(&p1).abs() < 0.9 {
                    let q = random_rotation(&mut g);
                    let general =
                        DavenportSolver::with_tolerances(axes.map(|a| q * a), frame, &tol).unwrap();
                    let Davenport::Regular { sets: other } =
                        general.decompose(&(q * r * q.inverse()))
                    else {
                        panic!("rotated frame: not regular")
                    };
                    for k in 0..2 {
                        let gap = set_distance(&sets[k], &other[k]);
                        assert!(gap < 1e-13, "case {case} {frame:?}: {sets:?} vs {other:?}");
                    }
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 3000, "compared {compared}");
    eprintln!(
        "worst residuals of the two sets: {:e}, {:e}",
        worst[0], worst[1]
    );
}

fn angle_wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// Rotations `sin^2 g1` from `1e-8` to `0.25` of a lock, about SciPy's axes (Tait-Bryan),
/// proper Euler axes and random axes that admit a lock (`n3 = R_n2(phi) n1`), built from known
/// angles: regular, and both sets compose back to rounding. These are answered by the closed
/// form with `a3` refitted and `D`, `X_k` rewritten from `sin^2 g1`, not polished; before the
/// rewrite `a2` carried an error of about `eps / sin g1` (130 eps of residual at
/// `sin^2 g1 = 0.001`, 45 at `0.02`).
#[test]
fn next_to_a_lock_the_closed_form_composes_back_to_rounding() {
    let mut g = rng(2026);
    let mut worst: f64 = 0.0;
    for case in 0..12_000 {
        let frame = rot(&random_unit(&mut g), random_angle(&mut g));
        let (axes, lock_a2) = match case % 3 {
            0 => (
                [Vector3::x(), Vector3::y(), Vector3::z()],
                std::f64::consts::FRAC_PI_2,
            ),
            1 => ([Vector3::z(), Vector3::x(), Vector3::z()], 0.0),
            _ => {
                let (n1, n2) = (random_unit(&mut g), random_unit(&mut g));
                if n1.cross(&n2).norm() < 0.2 {
                    continue;
                }
                let phi = random_angle(&mut g);
                ([n1, n2, rot(&n2, phi) * n1], -phi)
            }
        };
        let solver = DavenportSolver::new(axes.map(|n| frame * n)).unwrap();
        if solver.is_ill_conditioned() {
            continue;
        }
        // sin g1 about |sin(a2 - lock)| |n1 x n2|: a distance log-uniform over the band.
        let sin_sq = 10f64.powf(g.random_range(-8.0..-0.6));
        let side = if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let a2 = lock_a2
            + side * sin_sq.sqrt().asin()
            + if g.random_bool(0.5) {
                0.0
            } else {
                std::f64::consts::PI
            };
        let known = [random_angle(&mut g), a2, random_angle(&mut g)];
        let r = solver.compose(known);
        let d = solver.decompose(&r);
        let Davenport::Regular { sets } = d else {
            panic!("case {case}: {d:?}")
        };
        for set in sets {
            let res = residual(&solver.compose(set), &r);
            worst = worst.max(res);
            assert!(
                res < 10.0 * f64::EPSILON,
                "case {case}: sin^2 {sin_sq:e}: {res:e}"
            );
        }
    }
    println!("largest residual {:.2} eps", worst / f64::EPSILON);
}
