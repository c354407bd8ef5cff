//! Issue 31's singular families, built from known joint values and decomposed: every answer's
//! kind asserted first (an input composed from known values is never unreachable), then every
//! returned set composed back against the input with the library's bound, the reported residual
//! against the one measured here.
//!
//! 1. 3C robots with both twists tiny (`1e-7..1e-5`, joint lines nearly parallel) and `theta2`
//!    at and `1e-12..1e-1` from `pi`: the orientation is a double root of its Davenport
//!    sub-problem within rounding, and the slides must find the roots the translation fixes.
//! 2. Loosened lock tolerances (`gimbal_lock` `1e-10..1e-6`, and `Tolerances::scipy`): inputs at
//!    and `1e-12..` the threshold from a lock are the lock with their true residual (within
//!    `Tolerances::is_lock_exact`), or regular and exact; never unreachable, never residual 0
//!    off the lock.
//! 3. Following screws and the 3C robot along a path passing `1e-8` and `1e-10` from a lock:
//!    the follower stays on the path (the member nearest the previous frame).
//!
//! The sizes are the test command's; `DUAL_EULER_FAMILY_N=10000` runs ACCURACY.md's (release).

mod common;

use common::rng;
use dual_euler::continuity::{follow_dual, follow_three_c};
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::rotation::residual;
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Convention, Davenport, DavenportSolver, EulerAngles, Frame, Kind, Tolerances};
use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::Rng;
use rand::rngs::StdRng;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Cases per family: the test command's size, or `DUAL_EULER_FAMILY_N`.
fn cases(small: usize) -> usize {
    std::env::var("DUAL_EULER_FAMILY_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(small)
}

fn sign(g: &mut StdRng) -> f64 {
    if g.random_bool(0.5) { 1.0 } else { -1.0 }
}

fn angle(g: &mut StdRng) -> f64 {
    g.random_range(-PI..PI)
}

/// `10^u` for `u` uniform in `[lo, hi)`.
fn log_uniform(g: &mut StdRng, lo: f64, hi: f64) -> f64 {
    10f64.powf(g.random_range(lo..hi))
}

fn as_joints(set: &[Screw<f64>; 3]) -> Joints<f64> {
    Joints {
        angles: set.map(|x| x.angle),
        slides: set.map(|x| x.slide),
    }
}

/// Counts per decade of the distance and the failures, with the first few failures described.
#[derive(Default)]
struct Study {
    kinds: BTreeMap<(i32, &'static str), usize>,
    failures: Vec<String>,
    failed: usize,
    cases: usize,
}

impl Study {
    fn decade(d: f64) -> i32 {
        if d == 0.0 {
            -99
        } else {
            d.abs().log10().floor() as i32
        }
    }
    fn kind(&mut self, d: f64, k: Kind) {
        self.cases += 1;
        *self.kinds.entry((Self::decade(d), k.name())).or_default() += 1;
    }
    fn fail(&mut self, what: String) {
        self.failed += 1;
        if self.failures.len() < 8 {
            self.failures.push(what);
        }
    }
    fn check(&self, name: &str) {
        eprintln!("{name}: {} cases, {} wrong", self.cases, self.failed);
        for ((d, k), n) in &self.kinds {
            eprintln!("  decade 1e{d}: {k} {n}");
        }
        assert!(self.cases > 0, "{name}: no cases");
        assert_eq!(self.failed, 0, "{name}: {:#?}", self.failures);
    }
}

/// Family 1: twists `1e-7..1e-5` (either sign), `theta2` at and `1e-12..1e-1` from `pi`.
#[test]
fn three_c_with_two_tiny_twists_is_exact() {
    let mut g = rng(3101);
    let mut study = Study::default();
    let distances = [
        0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1,
    ];
    for k in 0..cases(600) {
        let d = distances[k % distances.len()] * g.random_range(1.0..3.0);
        let links = [
            Link::new(
                sign(&mut g) * log_uniform(&mut g, -7.0, -5.0),
                3.0 * angle(&mut g) / PI,
            ),
            Link::new(
                sign(&mut g) * log_uniform(&mut g, -7.0, -5.0),
                3.0 * angle(&mut g) / PI,
            ),
            Link::new(angle(&mut g), angle(&mut g) / PI),
        ];
        let robot = ThreeC::new(links).expect("robot");
        let j = Joints {
            angles: [angle(&mut g), PI - sign(&mut g) * d, angle(&mut g)],
            slides: [0.0; 3].map(|_| 3.0 * angle(&mut g) / PI),
        };
        let pose = robot.forward(&j);
        let ik = robot.inverse(&pose);
        study.kind(d, ik.kind());
        let describe = || format!("{links:?} {j:?}: {:?}", ik.outcome);
        if !ik.kind().is_exact() {
            study.fail(format!("{}: {}", ik.kind(), describe()));
            continue;
        }
        for set in ik.accepted() {
            let r = motion_residual(&robot.forward(set), &pose);
            if !robot.is_exact(r, &pose) {
                study.fail(format!("residual {r:e}: {}", describe()));
            }
        }
    }
    study.check("3C, two tiny twists");
}

/// Lock-capable axes: `n3 = R_n2(phi) (s n1)`, locked at `a2 = -phi`; SciPy's ZXZ half the time.
fn lock_axes(g: &mut StdRng) -> ([Vector3<f64>; 3], f64) {
    if g.random_bool(0.3) {
        return ([Vector3::z(), Vector3::x(), Vector3::z()], 0.0);
    }
    loop {
        let n1 = common::random_unit(g);
        let n2 = common::random_unit(g);
        let phi = angle(g);
        let n3 = Rotation3::from_axis_angle(&Unit::new_normalize(n2), phi) * (n1 * sign(g));
        if n1.cross(&n2).norm() > 0.1 && n2.cross(&n3).norm() > 0.1 {
            return ([n1, n2, n3], -phi);
        }
    }
}

/// The loosened tolerances: `gimbal_lock` from `1e-10` to `1e-6`, and SciPy's preset.
fn loosened(k: usize) -> Tolerances<f64> {
    match k % 6 {
        5 => Tolerances::scipy(),
        e => Tolerances {
            gimbal_lock: 10f64.powi(-10 + e as i32),
            ..Tolerances::default()
        },
    }
}

/// Distance from the lock in the middle angle: zero, or `1e-12` up to the threshold over the
/// axes' conditioning (where it still reads as a lock) and a decade past it (where it is regular).
fn lock_distance(g: &mut StdRng, k: usize, tol: &Tolerances<f64>) -> f64 {
    if k.is_multiple_of(7) {
        return 0.0;
    }
    let hi = (tol.gimbal_lock * 10.0).log10();
    sign(g) * log_uniform(g, -12.0, hi)
}

/// The largest lock residual seen, in units of `gimbal_lock * scale` (`LOCK_SLACK`'s measure).
#[derive(Default)]
struct Slack(f64);

impl Slack {
    fn see(&mut self, residual: f64, tol: &Tolerances<f64>, scale: f64) {
        self.0 = self
            .0
            .max((residual - tol.exact * scale).max(0.0) / (tol.gimbal_lock * scale));
    }
    fn check(&self, name: &str) {
        eprintln!(
            "{name}: largest lock residual {:.3} gimbal_lock * scale",
            self.0
        );
        assert!(
            self.0 <= dual_euler::tolerance::LOCK_SLACK,
            "{name}: {}",
            self.0
        );
    }
}

/// Family 2, standard Euler angles: a lock answer reports the residual its representative
/// composes back with (not zero off the lock), within the lock's bound.
#[test]
fn euler_locks_with_loosened_tolerances_report_their_residual() {
    let mut g = rng(3102);
    let mut study = Study::default();
    let mut slack = Slack::default();
    let names = ["ZXZ", "XYX", "zyz", "XYZ", "zyx", "YXZ", "xzy"];
    for k in 0..cases(1400) {
        let tol = loosened(k);
        let conv = Convention::parse(names[k % names.len()]).unwrap();
        let d = lock_distance(&mut g, k, &tol);
        // The singular middle angle: 0 or pi for proper axes, +-pi/2 for Tait-Bryan ones.
        let lock = if conv.is_proper() {
            if g.random_bool(0.5) { 0.0 } else { PI }
        } else {
            sign(&mut g) * PI / 2.0
        };
        let r = conv.compose([angle(&mut g), lock + d, angle(&mut g)]);
        for (from, e) in [
            ("matrix", conv.decompose_with(&r, &tol)),
            (
                "quaternion",
                conv.decompose_quaternion_with(&UnitQuaternion::from_rotation_matrix(&r), &tol),
            ),
        ] {
            study.kind(d, e.kind());
            let sets = match e {
                EulerAngles::Regular { primary, alternate } => vec![primary, alternate],
                EulerAngles::GimbalLock(l) => {
                    let own = residual(conv.compose(l.representative).matrix(), r.matrix());
                    if (own - l.residual).abs() > 8.0 * f64::EPSILON {
                        study.fail(format!(
                            "{conv} {from} d={d:e}: residual {} measured {own:e}",
                            l.residual
                        ));
                    }
                    if d.abs() > 1e-12 && l.residual == 0.0 {
                        study.fail(format!("{conv} {from} d={d:e}: residual 0 off the lock"));
                    }
                    slack.see(own, &tol, 1.0);
                    continue;
                }
            };
            for set in sets {
                let res = residual(conv.compose(set).matrix(), r.matrix());
                if !tol.is_exact(res, 1.0) {
                    study.fail(format!(
                        "{conv} {from} d={d:e}: regular set residual {res:e}"
                    ));
                }
            }
        }
    }
    study.check("Euler, loosened gimbal_lock");
    slack.check("Euler");
}

/// Family 2, Davenport angles about SciPy's and oblique lockable axes, both frames.
#[test]
fn davenport_with_loosened_tolerances_is_never_unreachable() {
    let mut g = rng(3103);
    let mut study = Study::default();
    let mut slack = Slack::default();
    for k in 0..cases(1400) {
        let tol = loosened(k);
        let (axes, lock) = lock_axes(&mut g);
        let frame = if k % 2 == 0 {
            Frame::Intrinsic
        } else {
            Frame::Extrinsic
        };
        let solver = DavenportSolver::with_tolerances(axes, frame, &tol).expect("axes");
        let d = lock_distance(&mut g, k, &tol);
        let known = [angle(&mut g), lock + d, angle(&mut g)];
        // `compose` takes the output order: the middle angle is the middle either way.
        let r = solver.compose(known);
        let out = solver.decompose(&r);
        study.kind(d, out.kind());
        let what = || {
            format!(
                "{axes:?} {frame:?} d={d:e} gl={:e}: {out:?}",
                tol.gimbal_lock
            )
        };
        match &out {
            Davenport::Unreachable { .. } => study.fail(what()),
            Davenport::GimbalLock(l) => {
                let own = residual(solver.compose(l.representative).matrix(), r.matrix());
                if (own - l.residual).abs() > 16.0 * f64::EPSILON * solver.scale() {
                    study.fail(format!(
                        "residual {:e} measured {own:e}: {}",
                        l.residual,
                        what()
                    ));
                }
                if !tol.is_lock_exact(own, solver.scale()) {
                    study.fail(format!("lock residual {own:e}: {}", what()));
                }
                slack.see(own, &tol, solver.scale());
            }
            _ => {
                for set in out.sets() {
                    let res = residual(solver.compose(*set).matrix(), r.matrix());
                    if !solver.is_exact(res) {
                        study.fail(format!("set residual {res:e}: {}", what()));
                    }
                }
            }
        }
    }
    study.check("Davenport, loosened gimbal_lock");
    slack.check("Davenport");
}

fn point(g: &mut StdRng) -> Vector3<f64> {
    common::random_unit(g) * g.random_range(0.0..5.0)
}

/// Judges a motion answer: exact kind, every set within the bound (a lock's within the lock's),
/// a lock's reported residual the measured one.
#[allow(clippy::too_many_arguments)]
fn judge_motion(
    study: &mut Study,
    slack: &mut Slack,
    d: f64,
    out: &GeneralizedDual<f64>,
    res: &dyn Fn(&[Screw<f64>; 3]) -> f64,
    tol: &Tolerances<f64>,
    scale: f64,
    what: &dyn Fn() -> String,
) {
    study.kind(d, out.kind());
    if !out.kind().is_exact() {
        study.fail(format!("{}: {}", out.kind(), what()));
        return;
    }
    let lock = matches!(out, GeneralizedDual::GimbalLock(_));
    let mut largest: f64 = 0.0;
    for set in out.sets() {
        let r = res(set);
        largest = largest.max(r);
        let ok = if lock {
            tol.is_lock_exact(r, scale)
        } else {
            tol.is_exact(r, scale)
        };
        if !ok {
            study.fail(format!(
                "set residual {r:e} (bound {:e}): {}",
                tol.exact * scale,
                what()
            ));
        }
    }
    if let GeneralizedDual::GimbalLock(l) = out {
        slack.see(largest, tol, scale);
        // The solver's judge composes in its own order: rounding apart.
        if (l.residual - largest).abs() > 1e-3 * largest + 16.0 * f64::EPSILON * scale {
            study.fail(format!(
                "lock residual {:e} measured {largest:e}: {}",
                l.residual,
                what()
            ));
        }
    }
}

/// Family 2, screws about lockable lines.
#[test]
fn screws_with_loosened_tolerances_are_never_unreachable() {
    let mut g = rng(3104);
    let mut study = Study::default();
    let mut slack = Slack::default();
    for k in 0..cases(900) {
        let tol = loosened(k);
        let (dirs, lock) = lock_axes(&mut g);
        let lines = dirs.map(|n| Line::new(n, point(&mut g)).expect("line"));
        let solver = GeneralizedDualSolver::with_tolerances(lines, &tol).expect("lines");
        let d = lock_distance(&mut g, k, &tol);
        let mut slide = || g.random_range(-5.0..5.0);
        let known = [
            Screw::new(0.7, slide()),
            Screw::new(lock + d, slide()),
            Screw::new(-2.1, slide()),
        ];
        let t = solver.compose(known);
        let out = solver.decompose(&t);
        let what = || format!("{lines:?} {known:?} gl={:e}: {out:?}", tol.gimbal_lock);
        let res = |s: &[Screw<f64>; 3]| motion_residual(&solver.compose(*s), &t);
        judge_motion(
            &mut study,
            &mut slack,
            d,
            &out,
            &res,
            &tol,
            solver.scale(&t),
            &what,
        );
    }
    study.check("screws, loosened gimbal_lock");
    slack.check("screws");
}

/// A random isometry with translation up to 5.
fn isometry(g: &mut StdRng) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(point(g)),
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(common::random_unit(g)), angle(g)),
    )
}

/// A lockable 3C robot (`alpha2 = +-alpha1`), locked at `theta2 = pi` or `0`.
fn lockable_robot(g: &mut StdRng, tol: &Tolerances<f64>) -> (ThreeC<f64>, f64) {
    let alpha1 = sign(g) * g.random_range(0.2..PI - 0.2);
    let (alpha2, lock) = if g.random_bool(0.5) {
        (alpha1, PI)
    } else {
        (-alpha1, 0.0)
    };
    let links = [
        Link::new(alpha1, g.random_range(-5.0..5.0)),
        Link::new(alpha2, g.random_range(-5.0..5.0)),
        Link::new(angle(g), g.random_range(-5.0..5.0)),
    ];
    let robot = ThreeC::with_tolerances(links, tol)
        .expect("robot")
        .with_base(isometry(g))
        .unwrap()
        .with_tool(isometry(g))
        .unwrap();
    (robot, lock)
}

/// Family 2, the 3C robot.
#[test]
fn three_c_with_loosened_tolerances_is_never_unreachable() {
    let mut g = rng(3105);
    let mut study = Study::default();
    let mut slack = Slack::default();
    for k in 0..cases(900) {
        let tol = loosened(k);
        let (robot, lock) = lockable_robot(&mut g, &tol);
        let d = lock_distance(&mut g, k, &tol);
        let j = Joints {
            angles: [angle(&mut g), lock + d, angle(&mut g)],
            slides: [0.0; 3].map(|_| g.random_range(-5.0..5.0)),
        };
        let pose = robot.forward(&j);
        let ik = robot.inverse(&pose);
        let what = || {
            format!(
                "{:?} {j:?} gl={:e}: {:?}",
                robot.links(),
                tol.gimbal_lock,
                ik.outcome
            )
        };
        let res = |s: &[Screw<f64>; 3]| motion_residual(&robot.forward(&as_joints(s)), &pose);
        judge_motion(
            &mut study,
            &mut slack,
            d,
            &ik.outcome,
            &res,
            &tol,
            robot.scale(&pose),
            &what,
        );
    }
    study.check("3C, loosened gimbal_lock");
    slack.check("3C");
}

/// Family 2, following: Davenport angles along a path through a near-lock with a loosened
/// threshold answer every frame (lock or regular), as `follow_euler` does.
#[test]
fn follow_davenport_with_loosened_tolerances_answers_every_frame() {
    let tol = Tolerances {
        gimbal_lock: 1e-7,
        ..Tolerances::default()
    };
    let mut g = rng(3106);
    let mut study = Study::default();
    for _ in 0..cases(40).div_ceil(10) {
        let (axes, lock) = lock_axes(&mut g);
        let solver = DavenportSolver::with_tolerances(axes, Frame::Intrinsic, &tol).unwrap();
        let (a, c) = (angle(&mut g), angle(&mut g));
        let mut prev = None;
        for f in 0..=200 {
            let s = f64::from(f - 100) / 100.0;
            // 1e-10 from the lock at the frames next to the middle one, 1e-6 at the ends: a
            // third of the path within the threshold.
            let d = 1e-10 * f64::from((f - 100) * (f - 100_i32).abs());
            let r = solver.compose([a + s, lock + d, c - s]);
            let out = solver.decompose(&r);
            study.kind(d.abs(), out.kind());
            if !out.is_reachable() {
                study.fail(format!("frame {f}: {out:?}"));
            }
            let next = match prev {
                None => dual_euler::continuity::first_davenport(&out),
                Some(p) => dual_euler::continuity::follow_davenport(p, &out),
            };
            prev = Some(next);
        }
    }
    study.check("follow_davenport, gimbal_lock 1e-7");
}

/// How close the followed paths pass to the lock: through it, and `1e-12..1e-4` either side
/// (the cases are `1e-8` and `1e-10`).
const CLOSEST: [f64; 11] = [
    0.0, 1e-12, -1e-12, 1e-10, -1e-10, 1e-8, -1e-8, 1e-6, -1e-6, 1e-4, -1e-4,
];

/// Screws along a smooth path whose middle angle passes `closest` from the lock at frame 100.
fn lock_path(lock: f64, closest: f64, f: i32) -> [Screw<f64>; 3] {
    let s = f64::from(f - 100) / 100.0;
    [
        Screw::new(0.4 + s, 1.0 + 0.5 * s),
        Screw::new(lock + closest + 0.5 * s * s, -0.3 + s),
        Screw::new(-1.2 + 0.7 * s, 0.8 - 0.4 * s),
    ]
}

/// The largest slide distance of a followed path from the one composed.
fn slide_error(a: &[Screw<f64>; 3], b: &[Screw<f64>; 3]) -> f64 {
    (0..3).fold(0.0f64, |m, i| m.max((a[i].slide - b[i].slide).abs()))
}

/// Family 3: `follow_dual` along a path passing through and `1e-12..1e-4` from a lock stays on it
/// (the path's per-frame step in the slides is about `0.01`).
#[test]
fn follow_dual_stays_on_a_path_through_a_near_lock() {
    let mut g = rng(3107);
    let mut study = Study::default();
    for k in 0..cases(60).div_ceil(4) {
        let closest = CLOSEST[k % CLOSEST.len()];
        let (dirs, lock) = lock_axes(&mut g);
        let lines = dirs.map(|n| Line::new(n, point(&mut g)).expect("line"));
        let solver = GeneralizedDualSolver::new(lines).expect("lines");
        let mut prev = lock_path(lock, closest, 0);
        let mut worst: f64 = 0.0;
        for f in 1..=200 {
            let known = lock_path(lock, closest, f);
            let t = solver.compose(known);
            let out = solver.decompose(&t);
            study.kind(closest.abs(), out.kind());
            let next = follow_dual(&solver, &t, prev, &out);
            let r = motion_residual(&solver.compose(next), &t);
            if !solver.is_exact(r, &t) {
                study.fail(format!("frame {f}: followed residual {r:e}"));
            }
            worst = worst.max(slide_error(&next, &known));
            if slide_error(&next, &known) > 0.01 && std::env::var("DEBUG31").is_ok() {
                eprintln!(
                    "frame {f} {:?} prev {:?} next {:?} known {:?} out {:?}",
                    out.kind(),
                    prev,
                    next,
                    known,
                    out
                );
            }
            prev = next;
        }
        if worst > 0.05 {
            study.fail(format!(
                "{lines:?} closest {closest:e}: off the path by {worst:e}"
            ));
        }
    }
    study.check("follow_dual through a near-lock");
}

/// Family 3 for the 3C robot.
#[test]
fn follow_three_c_stays_on_a_path_through_a_near_lock() {
    let mut g = rng(3108);
    let mut study = Study::default();
    for k in 0..cases(60).div_ceil(4) {
        let closest = CLOSEST[k % CLOSEST.len()];
        let (robot, lock) = lockable_robot(&mut g, &Tolerances::default());
        let path = |f: i32| as_joints(&lock_path(lock, closest, f));
        let mut prev = path(0);
        let mut worst: f64 = 0.0;
        for f in 1..=200 {
            let known = path(f);
            let pose = robot.forward(&known);
            let ik = robot.inverse(&pose);
            study.kind(closest.abs(), ik.kind());
            let Some(next) = follow_three_c(&robot, &prev, &ik) else {
                study.fail(format!("frame {f}: no solution, {:?}", ik.outcome));
                continue;
            };
            let r = motion_residual(&robot.forward(&next), &pose);
            if !robot.is_exact(r, &pose) {
                study.fail(format!("frame {f}: followed residual {r:e}"));
            }
            let e = (0..3).fold(0.0f64, |m, i| {
                m.max((next.slides[i] - known.slides[i]).abs())
            });
            worst = worst.max(e);
            prev = next;
        }
        if worst > 0.05 {
            study.fail(format!(
                "{:?} closest {closest:e}: off the path by {worst:e}",
                robot.links()
            ));
        }
    }
    study.check("follow_three_c through a near-lock");
}
