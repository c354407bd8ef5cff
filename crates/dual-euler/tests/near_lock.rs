//! Right answers near gimbal lock (issue 13): poses composed from known joint values with the
//! middle joint at the lock or `1e-12..1e-4` from it. Every answer must be exact (regular, single
//! or a lock family), every returned solution must compose back within the solver's exactness
//! bound, and one of them must be the generating solution. The kinds are asserted first: a
//! loop over the sets of an unreachable answer would pass vacuously.
mod common;
#[path = "common/near_lock.rs"]
mod near_lock;

use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Davenport, DavenportSolver, Kind};
use nalgebra::{Matrix3, Vector3};

fn assert_clean(t: &near_lock::Tally, family: &str, must: &[&str]) {
    assert_eq!(
        t.unreachable, 0,
        "{family}: unreachable answers, kinds {:?}",
        t.kinds
    );
    assert_eq!(
        t.missing, 0,
        "{family}: generating solution missing, kinds {:?}",
        t.kinds
    );
    assert_eq!(t.not_exact, 0, "{family}: a returned solution is not exact");
    assert_eq!(
        t.doubled, 0,
        "{family}: a regular answer holds one root twice"
    );
    for k in must {
        assert!(
            t.kinds.get(k).copied().unwrap_or(0) > 0,
            "{family}: no {k} answer in {:?}",
            t.kinds
        );
    }
}

#[test]
fn families_near_lock() {
    let mut g = common::rng(1313);
    let n = 400;
    let t = near_lock::davenport(n, &mut g);
    assert_clean(&t, "davenport", &["regular", "gimbal_lock"]);
    let t = near_lock::screw(n, true, &mut g);
    assert_clean(&t, "screw, parallel", &["regular", "single", "gimbal_lock"]);
    let t = near_lock::screw(n, false, &mut g);
    assert_clean(&t, "screw, general", &["regular", "single", "gimbal_lock"]);
    let t = near_lock::three_c(n, &mut g);
    assert_clean(&t, "3C", &["regular", "single", "gimbal_lock"]);
}

/// The issue's screw example: angles (2.1, 1e-9, 0.8), slides (0, -2, 0), answered unreachable
/// with residual 4.0 before.
#[test]
fn issue_screw_example() {
    let line = |d: [f64; 3], p: [f64; 3]| Line::new(Vector3::from(d), Vector3::from(p)).unwrap();
    let lines = [
        line([0., 0., 1.], [0., -1., -3.]),
        line([1., 0., 0.], [-1., 0., 1.]),
        line([0., 0., 1.], [0., 2., 1.]),
    ];
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let known = [
        Screw::new(2.1, 0.0),
        Screw::new(1e-9, -2.0),
        Screw::new(0.8, 0.0),
    ];
    let t = solver.compose(known);
    let out = solver.decompose(&t);
    assert!(
        matches!(out.kind(), Kind::Regular | Kind::Single),
        "{out:?}"
    );
    for s in out.sets() {
        assert!(
            solver.is_exact(motion_residual(&solver.compose(*s), &t), &t),
            "{s:?}"
        );
        // And in the test's own measure, at a fixed bound.
        let gap = near_lock::pose_gap(&solver.compose(*s).to_homogeneous(), &t.to_homogeneous());
        assert!(
            gap < near_lock::COMPOSE_BACK,
            "{s:?} composes back to {gap:e}"
        );
    }
    // The generating solution: the well-determined combinations match.
    assert!(
        out.sets().iter().any(|s| (s[1].angle - 1e-9).abs() < 1e-12
            && (s[1].slide + 2.0).abs() < 1e-6
            && (s[0].angle + s[2].angle - 2.9).abs() < 1e-9
            && (s[0].slide + s[2].slide).abs() < 1e-6),
        "{out:?}"
    );
}

/// The issue's 3C robot: links (20, 0), (20, 20), (60, 0) deg at theta = (120, 180 - e, 140) deg,
/// d = (0, -10, -20): unreachable (residual 29.3) at e = 1e-6 deg and a wrong `singular_slides`
/// at 1e-5 deg before; now exact, with the generating solution.
#[test]
fn issue_three_c_robot() {
    let d = f64::to_radians;
    let robot = ThreeC::new([
        Link::new(d(20.), 0.),
        Link::new(d(20.), 20.),
        Link::new(d(60.), 0.),
    ])
    .unwrap();
    for e in [0.0, 1e-8, 1e-6, 1e-5, 1e-3] {
        let j = Joints {
            angles: [d(120.), d(180. - e), d(140.)],
            slides: [0., -10., -20.],
        };
        let pose = robot.forward(&j);
        let ik = robot.inverse(&pose);
        let out = &ik.outcome;
        assert!(out.kind().is_exact(), "e = {e}: {out:?}");
        for s in out.sets() {
            let jj = Joints {
                angles: s.map(|x| x.angle),
                slides: s.map(|x| x.slide),
            };
            let res = motion_residual(&robot.forward(&jj), &pose);
            assert!(
                robot.is_exact(res, &pose),
                "e = {e}: residual {res:e} of {s:?}"
            );
        }
        // Every answer composes back in the test's own measure, at a fixed bound.
        let compose = |s: &[Screw<f64>; 3]| {
            robot
                .forward(&Joints {
                    angles: s.map(|x| x.angle),
                    slides: s.map(|x| x.slide),
                })
                .to_homogeneous()
        };
        let target = pose.to_homogeneous();
        for s in out.sets() {
            let gap = near_lock::pose_gap(&compose(s), &target);
            assert!(
                gap < near_lock::COMPOSE_BACK,
                "e = {e}: {s:?} composes back to {gap:e}"
            );
        }
        let known = core::array::from_fn(|i| Screw::new(j.angles[i], j.slides[i]));
        // At the lock only a2, theta1 + theta3 (axes 1 and 3 point the same way), d2 and
        // d1 + d3 are determined: compared with the generating values at fixed bounds. Next to
        // it the split of d1 + d3 (and of theta1 + theta3) is ill-conditioned: the set must be
        // the generating family's member with its own split (`near_lock::matches`, a second
        // solve by the test), every variable within a fixed bound.
        let at_lock = |s: &[Screw<f64>; 3]| {
            near_lock::matches(s, &known, 1.0, &compose, &target)
                && (s[1].slide - j.slides[1]).abs() < near_lock::LOCK_SLIDE_TOL
                && (s[0].slide + s[2].slide - j.slides[0] - j.slides[2]).abs()
                    < near_lock::LOCK_SLIDE_TOL
        };
        let close = |s: &[Screw<f64>; 3]| {
            if e == 0.0 {
                at_lock(s)
            } else {
                near_lock::matches(s, &known, 1.0, &compose, &target)
            }
        };
        let found = out.sets().iter().any(close)
            || matches!(out, GeneralizedDual::GimbalLock(l) if l.sets.iter().any(close));
        assert!(found, "e = {e}: generating solution missing from {out:?}");
    }
}

/// The issue's Davenport example, R_z(0.3) R_x(1e-8) R_z(-0.7): two sets, differing by pi,
/// as the standard ZXZ decomposition gives (was a `double_root` with one set).
#[test]
fn issue_davenport_example() {
    #[rustfmt::skip]
    let m = Matrix3::new(
        0.9210609940028851, 0.3894183423086504, 2.9552020666133954e-09,
        -0.3894183423086504, 0.9210609940028851, -9.55336489125606e-09,
        -6.442176872376911e-09, 7.648421872844885e-09, 1.0,
    );
    let solver = DavenportSolver::<f64>::new([Vector3::z(), Vector3::x(), Vector3::z()]).unwrap();
    let d = solver.decompose_matrix(&m).unwrap();
    let Davenport::Regular { sets } = d else {
        panic!("regular expected: {d:?}")
    };
    for s in sets {
        let res = dual_euler::rotation::residual(solver.compose(s).matrix(), &m);
        assert!(solver.is_exact(res) && res < 1e-15, "{s:?}: {res:e}");
    }
    assert!((sets[0][0] - sets[1][0]).abs() > 3.0f64, "{sets:?}");
}

/// A far root next to a lock (slides about 1e6..2e7) whose residual computed in `f64` passed
/// the bound while its 50-digit residual (3.6e-10) did not (the accuracy study's 3C lock family):
/// every returned solution must be certifiable, its residual plus the rounding of composing its
/// slides (`4 eps |d|`) within the bound.
#[test]
fn far_roots_next_to_a_lock_are_not_certified_by_rounding() {
    let links = [
        Link::new(-2.097648730173177, 7.545883050554686),
        Link::new(2.097648730173177, 4.777785763880493),
        Link::new(0.5099798167614069, 1.6304504106408508),
    ];
    let robot = ThreeC::new(links).unwrap();
    let m = nalgebra::Matrix4::new(
        -0.6159525551378087,
        -0.6875382798298392,
        0.3845693222136038,
        -6.228510553658099,
        0.7877832504752182,
        -0.5375788182761646,
        0.3006768438232349,
        13.00110927466602,
        9.481793962609104e-06,
        0.48815994091017767,
        0.8727541876156582,
        -6.012926918361947,
        0.0,
        0.0,
        0.0,
        1.0,
    );
    let ik = robot.inverse_matrix(&m).unwrap();
    assert!(ik.outcome.kind().is_exact(), "{ik:?}");
    let pose = dual_euler::screw::check_rigid(&m, robot.tolerances()).unwrap();
    assert!(!ik.outcome.sets().is_empty());
    for s in ik.outcome.sets() {
        let j = Joints {
            angles: s.map(|x| x.angle),
            slides: s.map(|x| x.slide),
        };
        let res = motion_residual(&robot.forward(&j), &pose);
        let d = j.slides.iter().fold(0.0f64, |a, x: &f64| a.max(x.abs()));
        assert!(
            robot.is_exact(res + 4.0 * f64::EPSILON * d, &pose),
            "{s:?}: residual {res:e}, slides {d:e}"
        );
    }
}
