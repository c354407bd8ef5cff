//! The nearest solution in the pose metric (`dual_euler::nearest`): the issue's 3C example,
//! exact inputs returned exactly, families of unreachable poses made by perturbing composed
//! ones (each answer composed back and bounded by the known generating solution above and by
//! the rotation's reachability gap below), non-finite input, the metric itself and `f32`.
mod common;

use common::*;
use dual_euler::davenport::DavenportSolver;
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::nearest::{PoseFit, PoseMetric, SLIDE_RANGE};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Error, Kind};
use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::rngs::StdRng;
use std::f64::consts::PI;

/// The metric written out on the homogeneous matrices, independent of `PoseMetric::distance`.
fn metric_distance(a: &Isometry3<f64>, b: &Isometry3<f64>, length: f64) -> f64 {
    let d: Matrix4<f64> = a.to_homogeneous() - b.to_homogeneous();
    let mut sum = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            sum += d[(r, c)] * d[(r, c)];
        }
        sum += (d[(r, 3)] / length).powi(2);
    }
    sum.sqrt()
}

/// The largest entry of the difference of two poses' homogeneous matrices: the test's own
/// measure of composing back, independent of `motion_residual` and `is_exact`.
fn pose_gap(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous()).amax()
}

/// A fit reported exact composes back to its target within this, in [`pose_gap`]: the
/// families' lengths are below 20 (links, base and tool up to 2, slides up to 3 and the
/// perturbation), and composing back rounds to about `1e-14` there; the library's own bound
/// (`4096 eps` times the problem's scale) is about `1e-11`. Fixed: it does not grow with the
/// answer.
const EXACT_GAP: f64 = 1e-10;

/// A fit composing back within this is exact whatever the problem's scale (the library's bound
/// is `4096 eps` times a scale of at least 1: about `9e-13`).
const INEXACT_GAP: f64 = 1e-12;

/// A lower bound of the distance from a rotation `r` to every rotation
/// `R_n1(a1) R_n2(a2) R_n3(a3)`: those have `n1 . R' n3` within `s` of `c`
/// (`c = (n1.n2)(n2.n3)`, `s = |n1 x n2||n2 x n3|`), and `|n1^T (R - R') n3| <= |R - R'|_F`.
fn rotation_gap(n: [Vector3<f64>; 3], r: &Rotation3<f64>) -> f64 {
    let n = n.map(|v| v.normalize());
    let c = n[0].dot(&n[1]) * n[1].dot(&n[2]);
    let s = n[0].cross(&n[1]).norm() * n[1].cross(&n[2]).norm();
    ((n[0].dot(&(r * n[2])) - c).abs() - s).max(0.0)
}

/// A small random motion of size about `size` (rotation angle `size`, translation up to
/// `3 size`).
fn perturbation(rng: &mut StdRng, size: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
    let dq = UnitQuaternion::from_scaled_axis(random_unit(rng) * size);
    let dt = random_unit(rng) * size * rng.random_range(0.0..3.0);
    (dq, dt)
}

fn perturbed(t: &Isometry3<f64>, dq: UnitQuaternion<f64>, dt: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(t.translation.vector + dt),
        dq * t.rotation,
    )
}

fn issue_robot() -> ThreeC<f64> {
    ThreeC::new([
        Link::new(0.1, 1.0),
        Link::new(0.2, 1.0),
        Link::new(0.3, 1.0),
    ])
    .unwrap()
}

/// What every fit must satisfy: its figures are those of its solution composed back, it is
/// never farther than the orientation-first answer, its slides are within the bound (unless it
/// is the orientation-first answer), its angles are wrapped.
fn check_fit<S>(
    fit: &PoseFit<f64, S>,
    composed: &Isometry3<f64>,
    target: &Isometry3<f64>,
    metric: &PoseMetric<f64>,
    slides: [f64; 3],
    angles: [f64; 3],
    is_first: bool,
) {
    let d = metric_distance(composed, target, metric.length());
    assert!(
        (fit.distance - d).abs() <= 1e-12 * (1.0 + d),
        "distance {} composes back to {d}",
        fit.distance
    );
    assert_eq!(fit.residual, motion_residual(composed, target));
    assert!(fit.distance <= fit.orientation_first_distance);
    assert!(angles.iter().all(|a| a.abs() <= PI));
    if !is_first {
        assert!(slides.iter().all(|s| s.abs() <= metric.max_slide()));
    }
    let bound = slides
        .iter()
        .any(|s| s.abs() >= metric.max_slide() * (1.0 - f64::EPSILON.sqrt()));
    assert_eq!(fit.at_slide_bound, bound);
}

#[test]
fn issue_3c_identity_pose() {
    let robot = issue_robot();
    let pose = Isometry3::identity();
    let ik = robot.inverse(&pose);
    let GeneralizedDual::Unreachable { nearest, residual } = ik.outcome else {
        panic!(
            "the identity pose is unreachable for this robot: {:?}",
            ik.outcome
        )
    };
    assert!(
        (residual - 1.0).abs() < 1e-9,
        "orientation-first residual {residual}"
    );
    let metric = PoseMetric::of_robot(&robot, &pose);
    assert_eq!(metric.length(), 4.0);
    assert_eq!(metric.max_slide(), 4.0 * SLIDE_RANGE);
    let fit = robot.nearest_in_pose(&pose, &metric);
    assert_eq!(fit.orientation_first, Kind::Unreachable);
    let first = Joints {
        angles: nearest.map(|s| s.angle),
        slides: nearest.map(|s| s.slide),
    };
    let first_distance = metric_distance(&robot.forward(&first), &pose, 4.0);
    assert!((fit.orientation_first_distance - first_distance).abs() < 1e-15);
    let composed = robot.forward(&fit.solution);
    check_fit(
        &fit,
        &composed,
        &pose,
        &metric,
        fit.solution.slides,
        fit.solution.angles,
        false,
    );
    println!(
        "issue example: orientation first residual {residual:e}, distance {first_distance:e}; \
         pose fit distance {:e}, residual {:e}, slides {:?}",
        fit.distance, fit.residual, fit.solution.slides
    );
    assert!(fit.distance < 1e-6 && fit.residual < 1e-6, "{fit:?}");
    assert!(fit.residual < residual * 1e-5);
    assert!(!fit.exact && fit.at_slide_bound);
    // The rotation is on the reachability boundary (alpha_3 = alpha_1 + alpha_2): the infimum
    // is 0, not attained. Longer slides come nearer, like 1 / max_slide^2.
    let mut last = f64::INFINITY;
    for max_slide in [10.0, 100.0, 1000.0, 4096.0, 16384.0] {
        let m = metric.with_max_slide(max_slide).unwrap();
        let f = robot.nearest_in_pose(&pose, &m);
        let composed = robot.forward(&f.solution);
        check_fit(
            &f,
            &composed,
            &pose,
            &m,
            f.solution.slides,
            f.solution.angles,
            false,
        );
        println!(
            "max_slide {max_slide}: distance {:e}, residual {:e} {:?}",
            f.distance, f.residual, f.solution.slides
        );
        assert!(f.at_slide_bound && f.distance < last);
        if max_slide >= 100.0 {
            let ratio = f.distance * max_slide * max_slide / 16.0;
            assert!(
                (0.3..3.0).contains(&ratio),
                "distance * (max_slide/L)^2 = {ratio}"
            );
        }
        last = f.distance;
    }
    // The same problem as screws about the joint lines: the target is `(X_1 X_2 X_3)^-1`
    // (the pose is `Z_1 X_1 Z_2 X_2 Z_3 X_3`). Unreachable orientation first, near in the pose
    // metric (another one: its moving frame's origin is another point of the end link).
    let solver = GeneralizedDualSolver::new(robot.joint_lines()).unwrap();
    let t = robot.forward(&Joints::zero()).inverse();
    let metric = PoseMetric::of_solver(&solver, &t);
    let sf = solver.nearest_in_pose(&t, &metric);
    assert_eq!(sf.orientation_first, Kind::Unreachable);
    assert!(sf.orientation_first_distance > 0.1);
    let back = solver.compose(sf.solution);
    check_fit(
        &sf,
        &back,
        &t,
        &metric,
        sf.solution.map(|s| s.slide),
        sf.solution.map(|s| s.angle),
        false,
    );
    assert!(sf.distance < 1e-6 && sf.at_slide_bound, "{sf:?}");
}

/// Random robots with both twists away from 0 and pi/2 (whose reachable orientations are
/// limited), random base and tool.
fn random_robot(rng: &mut StdRng) -> ThreeC<f64> {
    let twist = |rng: &mut StdRng| {
        let a = rng.random_range(0.15..1.4);
        if rng.random_bool(0.5) { a } else { -a }
    };
    let links = [
        Link::new(twist(rng), rng.random_range(-2.0..2.0)),
        Link::new(twist(rng), rng.random_range(-2.0..2.0)),
        Link::new(rng.random_range(-PI..PI), rng.random_range(-2.0..2.0)),
    ];
    let mut robot = ThreeC::new(links).unwrap();
    if rng.random_bool(0.5) {
        let base = Isometry3::from_parts(
            Translation3::from(random_unit(rng) * rng.random_range(0.0..2.0)),
            random_quaternion(rng),
        );
        let tool = Isometry3::from_parts(
            Translation3::from(random_unit(rng) * rng.random_range(0.0..2.0)),
            random_quaternion(rng),
        );
        robot = robot.with_base(base).unwrap().with_tool(tool).unwrap();
    }
    robot
}

fn random_joints(rng: &mut StdRng) -> Joints<f64> {
    Joints {
        angles: [0, 1, 2].map(|_| random_angle(rng)),
        slides: [0, 1, 2].map(|_| rng.random_range(-3.0..3.0)),
    }
}

/// The joint axes at the zero configuration and the pose's rotation in that frame.
fn robot_rotation_problem(
    robot: &ThreeC<f64>,
    pose: &Isometry3<f64>,
) -> ([Vector3<f64>; 3], Rotation3<f64>) {
    let l = robot.links();
    let rx = |a: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), a);
    let z = Vector3::z();
    let axes = [z, rx(l[0].alpha) * z, rx(l[0].alpha + l[1].alpha) * z];
    let r = robot.base().rotation.to_rotation_matrix().inverse()
        * pose.rotation.to_rotation_matrix()
        * robot.tool().rotation.to_rotation_matrix().inverse()
        * rx(-(l[0].alpha + l[1].alpha + l[2].alpha));
    (axes, r)
}

/// Counts over a family of unreachable poses.
#[derive(Default)]
struct Stats {
    /// Cases with the default bound, and with `max_slide = 10`.
    default_bound: usize,
    short_bound: usize,
    /// Nearer than the orientation-first answer by more than 0.1%.
    improved: usize,
    /// Found an exact solution.
    exact: usize,
    /// A slide at the bound.
    at_bound: usize,
    /// With the default bound: within 0.1% of the rotation-only distance of the orientation-first
    /// answer (the translation met at almost no cost, as the module docs say it can be).
    rotation_only: usize,
    /// Poses farther from every reachable rotation than the test's own lower bound
    /// (`rotation_gap`) allows an exact fit.
    beyond_reach: usize,
    /// `distance / orientation_first_distance`, sorted at the end.
    ratios: Vec<f64>,
}

impl Stats {
    fn add<S>(&mut self, fit: &PoseFit<f64, S>, first_rotation: f64, short: bool) {
        if short {
            self.short_bound += 1;
        } else {
            self.default_bound += 1;
            if fit.distance <= first_rotation * 1.001 + 1e-12 {
                self.rotation_only += 1;
            }
        }
        self.improved += usize::from(fit.distance < fit.orientation_first_distance * 0.999);
        self.exact += usize::from(fit.exact);
        self.at_bound += usize::from(fit.at_slide_bound);
        self.ratios
            .push(fit.distance / fit.orientation_first_distance);
    }

    fn report(&mut self, what: &str, n: usize, tries: usize) {
        self.ratios.sort_by(f64::total_cmp);
        let q = |p: f64| self.ratios[((self.ratios.len() - 1) as f64 * p) as usize];
        println!(
            "{what}: {n} unreachable of {tries} perturbed ({} default bound, {} max_slide 10); \
             nearer than orientation first by > 0.1%: {}; exact: {}; at the slide bound: {}; \
             default bound within 0.1% of the orientation-first rotation distance: {}; \
             distance / orientation-first distance: median {:.2e}, 90% {:.2e}, max {:.2e}",
            self.default_bound,
            self.short_bound,
            self.improved,
            self.exact,
            self.at_bound,
            self.rotation_only,
            q(0.5),
            q(0.9),
            q(1.0)
        );
        assert!(self.improved > n / 2);
        // Every case counted once, a quarter of them with `max_slide = 10`.
        assert_eq!(self.default_bound + self.short_bound, n);
        assert_eq!(self.short_bound, n / 4);
        assert_eq!(self.ratios.len(), n);
        println!(
            "{what}: {} beyond reach by the test's own bound",
            self.beyond_reach
        );
        assert!(self.beyond_reach > 0);
        assert!(
            q(1.0) <= 1.0,
            "a fit farther than the orientation-first answer"
        );
    }
}

#[test]
fn unreachable_3c_poses() {
    let mut rng = rng(0x3c_5eed);
    let (mut n, mut tries) = (0, 0);
    let mut stats = Stats::default();
    while n < 200 {
        tries += 1;
        assert!(tries < 20_000, "too few unreachable poses");
        let robot = random_robot(&mut rng);
        let known = random_joints(&mut rng);
        let composed = robot.forward(&known);
        let size = 10f64.powf(rng.random_range(-6.0..0.3));
        let (dq, dt) = perturbation(&mut rng, size);
        let pose = perturbed(&composed, dq, dt);
        let ik = robot.inverse(&pose);
        let GeneralizedDual::Unreachable { nearest, .. } = ik.outcome else {
            continue;
        };
        n += 1;
        let metric = if n % 4 == 0 {
            PoseMetric::of_robot(&robot, &pose)
                .with_max_slide(10.0)
                .unwrap()
        } else {
            PoseMetric::of_robot(&robot, &pose)
        };
        let fit = robot.nearest_in_pose(&pose, &metric);
        assert_eq!(fit.orientation_first, Kind::Unreachable);
        let first = Joints {
            angles: nearest.map(|s| s.angle),
            slides: nearest.map(|s| s.slide),
        };
        let first_distance = metric_distance(&robot.forward(&first), &pose, metric.length());
        assert!(
            (fit.orientation_first_distance - first_distance).abs()
                <= 1e-12 * (1.0 + first_distance)
        );
        let back = robot.forward(&fit.solution);
        check_fit(
            &fit,
            &back,
            &pose,
            &metric,
            fit.solution.slides,
            fit.solution.angles,
            fit.solution == first,
        );
        // Known answers: the generating joints (slides within the bound) are at the
        // perturbation's distance, and no rotation about the joint axes is nearer than the gap.
        let generating = metric_distance(&composed, &pose, metric.length());
        assert!(
            fit.distance <= generating * (1.0 + 1e-9) + 1e-14,
            "fit {} farther than the generating joints {generating}",
            fit.distance
        );
        let (axes, r) = robot_rotation_problem(&robot, &pose);
        let gap = rotation_gap(axes, &r);
        assert!(
            fit.distance >= gap - 1e-12,
            "fit {} below the gap {gap}",
            fit.distance
        );
        // The test's own oracle for `exact`: composed back, the solution is the target
        // (within `EXACT_GAP`) when reported exact, and is not (above `INEXACT_GAP`) when not;
        // and a pose whose rotation is farther from every reachable one than the test's own
        // lower bound allows (`rotation_gap`, in the Frobenius norm: at most 3 times the
        // largest entry) is never reported exact.
        let back_gap = pose_gap(&back, &pose);
        if fit.exact {
            assert!(
                back_gap < EXACT_GAP,
                "reported exact, composes back to {back_gap:e}: {fit:?}"
            );
        } else {
            assert!(
                back_gap > INEXACT_GAP,
                "reported inexact, composes back to {back_gap:e}: {fit:?}"
            );
        }
        if gap > 3.0 * EXACT_GAP {
            assert!(
                !fit.exact,
                "exact although {gap:e} from every reachable rotation"
            );
            stats.beyond_reach += 1;
        }
        let first_rotation = metric_distance(&robot.forward(&first), &pose, f64::INFINITY);
        stats.add(&fit, first_rotation, metric.max_slide() == 10.0);
    }
    stats.report("3C", n, tries);
}

/// Random lines whose consecutive directions are neither parallel nor orthogonal.
fn random_lines(rng: &mut StdRng) -> [Line<f64>; 3] {
    let n = random_axes(rng, 0.2);
    n.map(|d| {
        let p = Vector3::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        );
        Line::new(d, p).unwrap()
    })
}

#[test]
fn unreachable_screw_motions() {
    let mut rng = rng(0x5c_7e35);
    let (mut n, mut tries) = (0, 0);
    let mut stats = Stats::default();
    while n < 200 {
        tries += 1;
        assert!(tries < 20_000, "too few unreachable motions");
        let lines = random_lines(&mut rng);
        let Ok(solver) = GeneralizedDualSolver::new(lines) else {
            continue;
        };
        let known =
            [0, 1, 2].map(|_| Screw::new(random_angle(&mut rng), rng.random_range(-3.0..3.0)));
        let composed = solver.compose(known);
        let size = 10f64.powf(rng.random_range(-6.0..0.3));
        let (dq, dt) = perturbation(&mut rng, size);
        let t = perturbed(&composed, dq, dt);
        let GeneralizedDual::Unreachable { nearest, .. } = solver.decompose(&t) else {
            continue;
        };
        n += 1;
        let metric = if n % 4 == 0 {
            PoseMetric::of_solver(&solver, &t)
                .with_max_slide(10.0)
                .unwrap()
        } else {
            PoseMetric::of_solver(&solver, &t)
        };
        let fit = solver.nearest_in_pose(&t, &metric);
        assert_eq!(fit.orientation_first, Kind::Unreachable);
        let first_distance = metric_distance(&solver.compose(nearest), &t, metric.length());
        assert!(
            (fit.orientation_first_distance - first_distance).abs()
                <= 1e-12 * (1.0 + first_distance)
        );
        let back = solver.compose(fit.solution);
        check_fit(
            &fit,
            &back,
            &t,
            &metric,
            fit.solution.map(|s| s.slide),
            fit.solution.map(|s| s.angle),
            fit.solution == nearest,
        );
        let generating = metric_distance(&composed, &t, metric.length());
        assert!(
            fit.distance <= generating * (1.0 + 1e-9) + 1e-14,
            "fit {} farther than the generating screws {generating}",
            fit.distance
        );
        let gap = rotation_gap(
            lines.map(|l| l.direction().into_inner()),
            &t.rotation.to_rotation_matrix(),
        );
        assert!(
            fit.distance >= gap - 1e-12,
            "fit {} below the gap {gap}",
            fit.distance
        );
        // The test's own oracle for `exact`: composed back, the solution is the target
        // (within `EXACT_GAP`) when reported exact, and is not (above `INEXACT_GAP`) when not;
        // and a pose whose rotation is farther from every reachable one than the test's own
        // lower bound allows (`rotation_gap`, in the Frobenius norm: at most 3 times the
        // largest entry) is never reported exact.
        let back_gap = pose_gap(&back, &t);
        if fit.exact {
            assert!(
                back_gap < EXACT_GAP,
                "reported exact, composes back to {back_gap:e}: {fit:?}"
            );
        } else {
            assert!(
                back_gap > INEXACT_GAP,
                "reported inexact, composes back to {back_gap:e}: {fit:?}"
            );
        }
        if gap > 3.0 * EXACT_GAP {
            assert!(
                !fit.exact,
                "exact although {gap:e} from every reachable rotation"
            );
            stats.beyond_reach += 1;
        }
        let first_rotation = metric_distance(&solver.compose(nearest), &t, f64::INFINITY);
        stats.add(&fit, first_rotation, metric.max_slide() == 10.0);
    }
    stats.report("screws", n, tries);
}

#[test]
fn exact_inputs_are_returned_exactly() {
    let mut rng = rng(0xe4ac7);
    for _ in 0..200 {
        let robot = random_robot(&mut rng);
        let known = random_joints(&mut rng);
        let pose = robot.forward(&known);
        let ik = robot.inverse(&pose);
        let metric = PoseMetric::of_robot(&robot, &pose);
        let fit = robot.nearest_in_pose(&pose, &metric);
        assert_eq!(fit.orientation_first, ik.outcome.kind());
        assert!(fit.orientation_first.is_exact(), "{:?}", ik.outcome);
        assert!(fit.exact, "{fit:?}");
        assert!(ik.accepted().any(|j| *j == fit.solution));
        assert_eq!(fit.distance, fit.orientation_first_distance);
        assert!(fit.distance < 1e-12, "{fit:?}");
        let back = robot.forward(&fit.solution);
        let gap = pose_gap(&back, &pose);
        assert!(gap < 1e-11, "composes back to {gap:e}: {fit:?}");
        check_fit(
            &fit,
            &back,
            &pose,
            &metric,
            fit.solution.slides,
            fit.solution.angles,
            true,
        );
    }
    for _ in 0..200 {
        let Ok(solver) = GeneralizedDualSolver::new(random_lines(&mut rng)) else {
            continue;
        };
        let known =
            [0, 1, 2].map(|_| Screw::new(random_angle(&mut rng), rng.random_range(-3.0..3.0)));
        let t = solver.compose(known);
        let d = solver.decompose(&t);
        let metric = PoseMetric::of_solver(&solver, &t);
        let fit = solver.nearest_in_pose(&t, &metric);
        assert_eq!(fit.orientation_first, d.kind());
        assert!(fit.orientation_first.is_exact(), "{d:?}");
        assert!(fit.exact, "{fit:?}");
        assert!(d.sets().contains(&fit.solution));
        assert!(fit.distance < 1e-12, "{fit:?}");
        let back = solver.compose(fit.solution);
        let gap = pose_gap(&back, &t);
        assert!(gap < 1e-11, "composes back to {gap:e}: {fit:?}");
        check_fit(
            &fit,
            &back,
            &t,
            &metric,
            fit.solution.map(|s| s.slide),
            fit.solution.map(|s| s.angle),
            true,
        );
    }
}

#[test]
fn non_finite_input_is_an_infinite_distance() {
    let robot = issue_robot();
    let metric = PoseMetric::new(4.0).unwrap();
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    let fit = robot.nearest_in_pose(&nan, &metric);
    assert!(fit.distance.is_infinite() && !fit.exact && fit.residual.is_nan());
    // The default metric skips a NaN coordinate, as the robot's scale does.
    assert_eq!(PoseMetric::of_robot(&robot, &nan).length(), 4.0);
    let solver = GeneralizedDualSolver::new(robot.joint_lines()).unwrap();
    let fit = solver.nearest_in_pose(&nan, &metric);
    assert!(fit.distance.is_infinite() && !fit.exact && fit.residual.is_nan());
    let mut m = Matrix4::identity();
    m[(0, 3)] = f64::INFINITY;
    assert!(matches!(
        solver.nearest_in_pose_matrix(&m, &metric),
        Err(Error::NonFinite { .. })
    ));
    let ok = solver
        .nearest_in_pose_matrix(&Matrix4::identity(), &metric)
        .unwrap();
    assert!(ok.exact && ok.orientation_first.is_exact());
    for bad in [0.0, -1.0] {
        assert!(matches!(
            PoseMetric::new(bad),
            Err(Error::BadTolerance { .. })
        ));
        assert!(matches!(
            metric.with_max_slide(bad),
            Err(Error::BadTolerance { .. })
        ));
    }
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(matches!(PoseMetric::new(bad), Err(Error::NonFinite { .. })));
        assert!(matches!(
            metric.with_max_slide(bad),
            Err(Error::NonFinite { .. })
        ));
    }
}

#[test]
fn the_metric() {
    let mut rng = rng(0x3e7);
    let metric = PoseMetric::new(2.5).unwrap();
    for _ in 0..100 {
        let a = Isometry3::from_parts(
            Translation3::from(random_unit(&mut rng) * 3.0),
            random_quaternion(&mut rng),
        );
        let b = Isometry3::from_parts(
            Translation3::from(random_unit(&mut rng) * 3.0),
            random_quaternion(&mut rng),
        );
        let g = Isometry3::from_parts(
            Translation3::from(random_unit(&mut rng) * 5.0),
            random_quaternion(&mut rng),
        );
        let d = metric.distance(&a, &b);
        assert!((d - metric_distance(&a, &b, 2.5)).abs() < 1e-14);
        assert!((d - metric.distance(&b, &a)).abs() < 1e-14);
        assert!(metric.distance(&a, &a) == 0.0);
        // Left-invariant; right-invariant under rotations only.
        assert!((metric.distance(&(g * a), &(g * b)) - d).abs() < 1e-13);
        let rot = Isometry3::from_parts(Translation3::identity(), g.rotation);
        assert!((metric.distance(&(a * rot), &(b * rot)) - d).abs() < 1e-13);
        // Known answers: a pure rotation by theta, a pure translation by v.
        let theta = rng.random_range(0.0..PI);
        let r = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_scaled_axis(random_unit(&mut rng) * theta),
        );
        let chord = 2.0 * 2f64.sqrt() * (theta / 2.0).sin();
        assert!((metric.distance(&a, &(a * r)) - chord).abs() < 1e-14);
        let v = random_unit(&mut rng) * rng.random_range(0.0..4.0);
        let t = Isometry3::from_parts(Translation3::from(v), UnitQuaternion::identity());
        assert!((metric.distance(&a, &(t * a)) - v.norm() / 2.5).abs() < 1e-14);
    }
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(metric.distance(&nan, &nan).is_infinite());
}

#[test]
fn default_length_is_the_problems_own() {
    let mut rng = rng(0x1e57);
    for _ in 0..50 {
        let robot = random_robot(&mut rng)
            .with_offsets(Joints {
                angles: [0.1, -0.2, 0.3],
                slides: [0.5, -1.5, 0.25],
            })
            .unwrap();
        let pose = robot.forward(&random_joints(&mut rng));
        let axes = robot.joint_lines().map(|l| l.direction().into_inner());
        let rot_scale = DavenportSolver::new(axes).unwrap().scale();
        let length = PoseMetric::of_robot(&robot, &pose).length();
        let expected = robot.scale(&pose) / rot_scale;
        assert!(
            (length - expected).abs() <= 1e-12 * expected,
            "{length} {expected}"
        );
        let solver = GeneralizedDualSolver::new(random_lines(&mut rng)).unwrap();
        let t = solver.compose([
            Screw::new(0.3, 1.0),
            Screw::new(-1.0, 2.0),
            Screw::new(2.0, -1.0),
        ]);
        let length = PoseMetric::of_solver(&solver, &t).length();
        let expected = solver.scale(&t) / solver.rotation_solver().scale();
        assert!(
            (length - expected).abs() <= 1e-12 * expected,
            "{length} {expected}"
        );
    }
}

#[test]
fn f32_issue_example() {
    let robot = ThreeC::new([
        Link::new(0.1f32, 1.0),
        Link::new(0.2, 1.0),
        Link::new(0.3, 1.0),
    ])
    .unwrap();
    let pose = Isometry3::identity();
    let metric = PoseMetric::of_robot(&robot, &pose);
    let fit = robot.nearest_in_pose(&pose, &metric);
    println!("f32: {fit:?}");
    assert_eq!(fit.orientation_first, Kind::Unreachable);
    assert!(fit.distance <= fit.orientation_first_distance);
    assert!(fit.distance < 1e-3, "{fit:?}");
    let back = robot.forward(&fit.solution);
    assert_eq!(fit.residual, motion_residual(&back, &pose));
}

#[test]
fn exact_answer_within_the_limits_first() {
    // The paper's robot and pose (Section 4): theta_1 = 43.16 or 136.84 degrees; a limit on
    // theta_1 keeps the second, and the fit returns it.
    let d = f64::to_radians;
    let links = [
        Link::new(d(-30.0), 35.0),
        Link::new(d(70.0), 0.0),
        Link::new(0.0, 30.0),
    ];
    #[rustfmt::skip]
    let e = Matrix4::new(0.0, 0.0, -1.0, -115.0,
                         0.0, 1.0,  0.0,   25.0,
                         1.0, 0.0,  0.0,   85.0,
                         0.0, 0.0,  0.0,    1.0);
    let limits = [
        dual_euler::three_c::JointLimit {
            angle: Some([d(90.0), d(180.0)]),
            slide: None,
        },
        Default::default(),
        Default::default(),
    ];
    let robot = ThreeC::new(links)
        .unwrap()
        .with_tool(Isometry3::translation(0.0, 0.0, 50.0))
        .unwrap()
        .with_limits(limits)
        .unwrap();
    let pose = dual_euler::screw::check_rigid(&e, &Default::default()).unwrap();
    let fit = robot.nearest_in_pose(&pose, &PoseMetric::of_robot(&robot, &pose));
    assert_eq!(fit.orientation_first, Kind::Regular);
    assert!(fit.exact);
    // Composed back, the pose (lengths up to about 140 here, rounding about 1e-13).
    let gap = pose_gap(&robot.forward(&fit.solution), &pose);
    assert!(gap < 1e-9, "composes back to {gap:e}: {fit:?}");
    assert!(
        (fit.solution.angles[0].to_degrees() - 136.84).abs() < 0.01,
        "{fit:?}"
    );
}

#[test]
fn unreachable_3c_poses_f32() {
    let mut rng = rng(0xf32);
    let (mut n, mut tries, mut improved) = (0, 0, 0);
    while n < 100 {
        tries += 1;
        assert!(tries < 20_000);
        let r64 = random_robot(&mut rng);
        let links = r64.links().map(|l| Link::new(l.alpha as f32, l.a as f32));
        let robot = ThreeC::new(links).unwrap();
        let known = random_joints(&mut rng);
        let known = Joints {
            angles: known.angles.map(|a| a as f32),
            slides: known.slides.map(|s| s as f32),
        };
        let composed = robot.forward(&known);
        let size = 10f64.powf(rng.random_range(-3.0..0.3));
        let (dq, dt) = perturbation(&mut rng, size);
        let pose = Isometry3::from_parts(
            Translation3::from(composed.translation.vector + dt.map(|x| x as f32)),
            dq.cast::<f32>() * composed.rotation,
        );
        if robot.inverse(&pose).outcome.is_reachable() {
            continue;
        }
        n += 1;
        let metric = PoseMetric::of_robot(&robot, &pose);
        let fit = robot.nearest_in_pose(&pose, &metric);
        assert!(fit.distance <= fit.orientation_first_distance);
        let back = robot.forward(&fit.solution);
        assert_eq!(fit.residual, motion_residual(&back, &pose));
        assert_eq!(fit.distance, metric.distance(&back, &pose));
        assert!(
            fit.solution
                .slides
                .iter()
                .all(|s| s.abs() <= metric.max_slide())
        );
        improved += usize::from(fit.distance < fit.orientation_first_distance * 0.999);
    }
    println!("f32 3C: {n} unreachable of {tries}; nearer than orientation first: {improved}");
    assert!(improved > n / 2);
}
