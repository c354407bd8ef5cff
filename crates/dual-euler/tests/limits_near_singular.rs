//! Joint limits next to the singular configurations of the 3C robot: the gimbal lock (joint
//! axes 1 and 3 parallel: `alpha_2 = -alpha_1` or `pi - alpha_1` at `theta_2 = 0`,
//! `alpha_2 = alpha_1` or `alpha_1 - pi` at `theta_2 = pi`), the lock with coincident joint lines
//! 1 and 3 (`angle_free`: only `theta_1 + s theta_3` is determined), and the fold (double root:
//! coplanar joint axes at `theta_2` in `{0, pi}`), each exactly at the configuration and
//! `1e-12, 1e-10, 1e-8, 1e-6, 1e-4` from it.
//!
//! Every case is built from known joint values inside random limits (or deliberately outside
//! one), composed by the forward kinematics, and answered by `inverse`. The kind is asserted
//! first (reachable by construction), then:
//! - every accepted solution is within the limits as reported (`within_limits`, and the test's
//!   own range check), is what `outcome_in_range` reports, and composes back within
//!   [`ThreeC::is_exact`] (the documented bound, [`ThreeC::scale`]);
//! - every dropped solution is really outside: no `2 pi` shift of its angles and no member of its
//!   family (the lock's slide and angle freedom, the double root's free slides) is within the
//!   limits, by the test's own search, and its reason is in the robot's units;
//! - the generating solution, when it is within the limits, is accepted: as itself or a member
//!   of its family equal to it in the determined combination.
mod common;

use common::angle_distance;
use dual_euler::Kind;
use dual_euler::continuity::follow_three_c;
use dual_euler::generalized_dual::GeneralizedDual;
use dual_euler::screw::{Screw, motion_residual};
use dual_euler::three_c::{
    Checked, Inverse, JointLimit, Joints, Link, RobotDescription, ThreeC, Variable,
};
use nalgebra::{Isometry3, Translation3, Vector3};
use rand::Rng;
use rand::rngs::StdRng;
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

const DISTANCES: [f64; 6] = [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4];

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Geometry {
    /// Joint axes 1 and 3 parallel at the configuration.
    Lock,
    /// And joint lines 1 and 3 coincide (`a_2 = -+a_1`, `d_2 = 0`).
    Coincident,
    /// Coplanar joint axes (a double root of the orientation), no lock.
    Fold,
}

struct Case {
    robot: ThreeC<f64>,
    known: Joints<f64>,
    pose: Isometry3<f64>,
    /// `a1 + s a3` is the lock's combination.
    s: f64,
    delta: f64,
    geometry: Geometry,
    /// The limits in the robot's units (degrees for degree robots).
    limits_user: [JointLimit<f64>; 3],
    degrees: bool,
}

fn sign(g: &mut StdRng) -> f64 {
    if g.random_bool(0.5) { 1.0 } else { -1.0 }
}

fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w == -PI { PI } else { w }
}

/// `a + 2 pi k` in `r` for some `k`, shrunk by `margin` (the test's own search, by trying `k`).
fn shift_into(a: f64, r: [f64; 2], margin: f64) -> Option<f64> {
    let base = wrap(a);
    (-4..=4)
        .map(|k| base + k as f64 * TAU)
        .find(|v| r[0] + margin <= *v && *v <= r[1] - margin)
}

/// An interval around `v` that holds it with a random margin on each side.
fn around(g: &mut StdRng, v: f64) -> [f64; 2] {
    let width = g.random_range(0.02..6.0);
    let f = g.random_range(0.02..0.98);
    [v - f * width, v + (1.0 - f) * width]
}

/// An interval that does not hold `v` (for an angle: no `v + 2 pi k` either).
fn outside(g: &mut StdRng, v: f64, angle: bool) -> [f64; 2] {
    let gap = g.random_range(0.05..0.5);
    let width = if angle {
        g.random_range(0.05..TAU - 2.0 * gap - 0.05)
    } else {
        g.random_range(0.05..3.0)
    };
    let lo = v + sign(g) * gap;
    if lo > v {
        [lo, lo + width]
    } else {
        [lo - width, lo]
    }
}

fn iso(g: &mut StdRng) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(common::random_unit(g) * g.random_range(0.0..5.0)),
        common::random_quaternion(g),
    )
}

/// A random robot and joints at `delta` from `geometry`, with random limits: within them when
/// `inside`, else with one variable's limit excluding it.
fn case(g: &mut StdRng, geometry: Geometry, delta: f64, inside: bool) -> Case {
    let alpha1 = g.random_range(0.2..PI - 0.2) * sign(g);
    let at_pi = g.random_bool(0.5);
    let lock_theta2 = if at_pi { PI } else { 0.0 };
    let (alpha2, s) = match geometry {
        Geometry::Lock | Geometry::Coincident => {
            let s = sign(g);
            let a2 = match (at_pi, s > 0.0) {
                (false, true) => -alpha1,
                (false, false) => wrap(PI - alpha1),
                (true, true) => alpha1,
                (true, false) => wrap(alpha1 - PI),
            };
            (a2, s)
        }
        Geometry::Fold => loop {
            let a2 = g.random_range(0.2..PI - 0.2) * sign(g);
            if (alpha1 + a2).sin().abs() > 0.2 && (alpha1 - a2).sin().abs() > 0.2 {
                break (a2, 0.0);
            }
        },
    };
    let len = |g: &mut StdRng| g.random_range(-5.0..5.0);
    let a1 = len(g);
    let a2 = match geometry {
        // Line 3 passes through (a1 + a2, ..) at theta2 = 0 and (a1 - a2, ..) at pi.
        Geometry::Coincident => {
            if at_pi {
                a1
            } else {
                -a1
            }
        }
        _ => len(g),
    };
    let links = [
        Link::new(alpha1, a1),
        Link::new(alpha2, a2),
        Link::new(g.random_range(0.3..PI - 0.3) * sign(g), len(g)),
    ];
    let (base, tool) = (iso(g), iso(g));
    // Offsets on the outer joints (the lock's value moves with them); none on theta2, so the
    // DH angle is the lock plus delta exactly.
    let offsets = if g.random_bool(0.5) {
        Joints {
            angles: [common::random_angle(g), 0.0, common::random_angle(g)],
            slides: [len(g), len(g), len(g)],
        }
    } else {
        Joints::zero()
    };
    let mut known = Joints {
        angles: [
            common::random_angle(g),
            wrap(lock_theta2 + sign(g) * delta),
            common::random_angle(g),
        ],
        slides: [len(g), len(g), len(g)],
    };
    if geometry == Geometry::Coincident {
        known.slides[1] = -offsets.slides[1];
    }
    // Limits: each variable limited with probability 0.6, around the known value (an angle's
    // range shifted by 2 pi k, so the library has to move it there).
    let mut limits = [JointLimit::<f64>::default(); 3];
    for (i, l) in limits.iter_mut().enumerate() {
        if g.random_bool(0.6) {
            let k = g.random_range(-1..=1) as f64;
            let r = around(g, known.angles[i]);
            l.angle = Some(r.map(|x| x + k * TAU));
        }
        if g.random_bool(0.6) {
            l.slide = Some(around(g, known.slides[i]));
        }
    }
    if !inside {
        let i = g.random_range(0..3);
        if g.random_bool(0.5) {
            limits[i].angle = Some(outside(g, known.angles[i], true));
        } else {
            limits[i].slide = Some(outside(g, known.slides[i], false));
        }
    }
    let degrees = g.random_bool(0.3);
    let (robot, limits_user) = if degrees {
        // Built as a file would give it: angles and angle limits in degrees.
        let d = f64::to_degrees;
        let rows = |m: &Isometry3<f64>| {
            let h = m.to_homogeneous();
            core::array::from_fn(|r| core::array::from_fn(|c| h[(r, c)]))
        };
        let user = limits.map(|l| JointLimit {
            angle: l.angle.map(|r| r.map(d)),
            slide: l.slide,
        });
        let desc = RobotDescription {
            degrees: true,
            links: links.map(|l| Link::new(d(l.alpha), l.a)),
            base: Some(rows(&base)),
            tool: Some(rows(&tool)),
            offsets: Some(Joints {
                angles: offsets.angles.map(d),
                slides: offsets.slides,
            }),
            limits: Some(user),
        };
        (desc.build().expect("robot"), user)
    } else {
        let robot = ThreeC::new(links)
            .expect("robot")
            .with_base(base)
            .unwrap()
            .with_tool(tool)
            .unwrap()
            .with_offsets(offsets)
            .unwrap()
            .with_limits(limits)
            .unwrap();
        (robot, limits)
    };
    // The DH angle theta2 of a degree robot went through degrees: at the singular configuration
    // only to rounding, which is what `delta = 0` then means.
    let pose = robot.forward(&known);
    Case {
        robot,
        known,
        pose,
        s,
        delta,
        geometry,
        limits_user,
        degrees,
    }
}

fn joints(set: &[Screw<f64>; 3]) -> Joints<f64> {
    Joints {
        angles: set.map(|x| x.angle),
        slides: set.map(|x| x.slide),
    }
}

/// The test's own limit check, with `margin` inside every bound (angles up to `2 pi k`).
fn inside(robot: &ThreeC<f64>, j: &Joints<f64>, margin: f64) -> bool {
    robot.limits().iter().enumerate().all(|(i, l)| {
        l.angle
            .is_none_or(|r| shift_into(j.angles[i], r, margin).is_some())
            && l.slide
                .is_none_or(|r| r[0] + margin <= j.slides[i] && j.slides[i] <= r[1] - margin)
    })
}

/// The test's own search for the member `j + lambda dir` within the limits (shrunk by
/// `margin`) with the smallest `|lambda|`.
fn slide_family_member(
    robot: &ThreeC<f64>,
    j: &Joints<f64>,
    dir: [f64; 3],
    margin: f64,
) -> Option<Joints<f64>> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for (i, &v) in dir.iter().enumerate() {
        let Some(r) = robot.limits()[i].slide else {
            continue;
        };
        let (a, b) = (r[0] + margin - j.slides[i], r[1] - margin - j.slides[i]);
        if v.abs() < 1e-12 {
            if a > 0.0 || b < 0.0 {
                return None;
            }
            continue;
        }
        let (x, y) = (a / v, b / v);
        lo = lo.max(x.min(y));
        hi = hi.min(x.max(y));
    }
    if lo > hi {
        return None;
    }
    let lambda = if lo > 0.0 {
        lo
    } else if hi < 0.0 {
        hi
    } else {
        0.0
    };
    let m = Joints {
        angles: j.angles,
        slides: core::array::from_fn(|i| j.slides[i] + lambda * dir[i]),
    };
    // The angles (the slides are inside by construction, up to rounding of the margin).
    robot
        .limits()
        .iter()
        .enumerate()
        .all(|(i, l)| {
            l.angle
                .is_none_or(|r| shift_into(m.angles[i], r, margin).is_some())
        })
        .then_some(m)
}

/// Whether some member of the family of `set` in `outcome` is within the limits by `margin`
/// and composes back to the pose (the library's documented families; the angle family
/// searched on a grid and at the images of the range ends, nudged inwards). Along a slide
/// direction the residual is convex in the parameter, so the member nearest `set` is the one
/// to judge.
fn family_member_inside(
    c: &Case,
    outcome: &GeneralizedDual<f64>,
    set: &[Screw<f64>; 3],
    margin: f64,
) -> Option<Joints<f64>> {
    let robot = &c.robot;
    let exact =
        |m: &Joints<f64>| robot.is_exact(motion_residual(&robot.forward(m), &c.pose), &c.pose);
    let j = joints(set);
    match outcome {
        GeneralizedDual::GimbalLock(lock) => {
            let s: f64 = lock.rotation.combination.sign();
            let dir = [1.0, 0.0, -s];
            if !lock.angle_free {
                return slide_family_member(robot, &j, dir, margin).filter(exact);
            }
            let v = lock.rotation.value;
            let mut a1s: Vec<f64> = (0..2048).map(|k| -PI + TAU * k as f64 / 2048.0).collect();
            let lim = robot.limits();
            for r in [lim[0].angle, lim[2].angle].into_iter().flatten() {
                for e in r {
                    for nudge in [-2.0 * margin, 2.0 * margin] {
                        a1s.push(e + nudge);
                        a1s.push(v - s * (e + nudge));
                    }
                }
            }
            a1s.iter().find_map(|&a1| {
                let mut m = j;
                m.angles[0] = a1;
                m.angles[2] = s * (v - a1);
                slide_family_member(robot, &m, dir, margin).filter(exact)
            })
        }
        GeneralizedDual::DoubleRoot { free_slides, .. } => {
            slide_family_member(robot, &j, *free_slides, margin).filter(exact)
        }
        _ => inside(robot, &j, margin).then_some(j),
    }
}

/// How far the lock's determined combination of `x` is from that of `known`: `theta2`,
/// `a1 + s a3` (and `a1`, `a3` unless `angle_free`), `d2`, `d1 + s d3`.
fn lock_distance(x: &Joints<f64>, known: &Joints<f64>, s: f64, angle_free: bool) -> f64 {
    let mut d = angle_distance(x.angles[1], known.angles[1])
        .max(angle_distance(
            x.angles[0] + s * x.angles[2],
            known.angles[0] + s * known.angles[2],
        ))
        .max((x.slides[1] - known.slides[1]).abs())
        .max((x.slides[0] + s * x.slides[2] - known.slides[0] - s * known.slides[2]).abs());
    if !angle_free {
        d = d
            .max(angle_distance(x.angles[0], known.angles[0]))
            .max(angle_distance(x.angles[2], known.angles[2]));
    }
    d
}

/// Per variable: how far `x` is from `known` (angles wrapped).
fn differences(x: &Joints<f64>, known: &Joints<f64>) -> [f64; 6] {
    core::array::from_fn(|k| {
        if k < 3 {
            angle_distance(x.angles[k], known.angles[k])
        } else {
            (x.slides[k - 3] - known.slides[k - 3]).abs()
        }
    })
}

/// Per limited variable: how far inside its limit `known` is (`inf` when unlimited, negative
/// when outside).
fn margins(robot: &ThreeC<f64>, known: &Joints<f64>) -> [f64; 6] {
    core::array::from_fn(|k| {
        let l = robot.limits()[k % 3];
        let (r, v) = if k < 3 {
            (l.angle, known.angles[k])
        } else {
            (l.slide, known.slides[k - 3])
        };
        match r {
            None => f64::INFINITY,
            Some(r) if k < 3 => (-4..=4)
                .map(|n| wrap(v) + n as f64 * TAU)
                .map(|x| (x - r[0]).min(r[1] - x))
                .fold(f64::NEG_INFINITY, f64::max),
            Some(r) => (v - r[0]).min(r[1] - v),
        }
    })
}

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    kinds: BTreeMap<&'static str, usize>,
    accepted: usize,
    dropped: usize,
    /// Generating solution within the limits and found among the accepted ones.
    generating_found: usize,
    /// Generating solution within the limits by less than its own determination (the reported
    /// set's distance to it): not required.
    ambiguous: usize,
    /// Of those, dropped although the lock's slide direction holds an exact member within the
    /// limits.
    ambiguous_rescuable: usize,
    /// Accepted members of a family that are not the representative.
    moved_members: usize,
    /// Next to a singular configuration: the generating solution is within the limits, but
    /// no member of the reported family within them composes back.
    family_not_exact: usize,
}

fn failure(c: &Case, ik: &Inverse<f64>, what: String) -> String {
    format!(
        "{:?} delta {:e} s {} degrees {}: {what}\n known {:?}\n limits {:?}\n links {:?}\n offsets {:?}\n outcome {:?}\n checked {:?}",
        c.geometry,
        c.delta,
        c.s,
        c.degrees,
        c.known,
        c.robot.limits(),
        c.robot.links(),
        c.robot.offsets(),
        ik.outcome,
        ik.checked
    )
}

/// Runs every check on one case; `Err` describes the first failure.
fn judge(c: &Case, t: &mut Tally) -> Result<(), String> {
    let robot = &c.robot;
    let ik = robot.inverse(&c.pose);
    let kind = ik.outcome.kind();
    t.cases += 1;
    *t.kinds.entry(kind.name()).or_default() += 1;
    let expected: &[Kind] = match c.geometry {
        Geometry::Lock | Geometry::Coincident => &[Kind::Regular, Kind::Single, Kind::GimbalLock],
        Geometry::Fold => &[Kind::Regular, Kind::Single, Kind::DoubleRoot],
    };
    if !expected.contains(&kind) {
        return Err(failure(c, &ik, format!("kind {kind:?}")));
    }
    let sets = ik.outcome.sets();
    if sets.is_empty() {
        return Err(failure(c, &ik, "no solution".into()));
    }
    let out = ik.outcome_in_range();
    let exact = |j: &Joints<f64>| {
        let r = motion_residual(&robot.forward(j), &c.pose);
        (robot.is_exact(r, &c.pose), r)
    };
    // The slot of the generating solution: the set nearest the known values in what the pose
    // determines.
    let s_lock = match &ik.outcome {
        GeneralizedDual::GimbalLock(lock) => lock.rotation.combination.sign(),
        _ => c.s,
    };
    let angle_free = matches!(&ik.outcome, GeneralizedDual::GimbalLock(l) if l.angle_free);
    let near = |set: &[Screw<f64>; 3]| match c.geometry {
        Geometry::Fold => differences(&joints(set), &c.known)[..3]
            .iter()
            .fold(0.0f64, |m, x| m.max(*x)),
        _ => lock_distance(
            &joints(set),
            &c.known,
            s_lock,
            angle_free || c.geometry == Geometry::Coincident,
        ),
    };
    let generating = (0..sets.len())
        .min_by(|&a, &b| near(&sets[a]).total_cmp(&near(&sets[b])))
        .unwrap();
    if near(&sets[generating]) > 1e-5 {
        return Err(failure(
            c,
            &ik,
            format!(
                "the generating solution is not among the answers ({:e})",
                near(&sets[generating])
            ),
        ));
    }
    for (k, set) in sets.iter().enumerate() {
        let Some(checked) = ik.checked[k] else {
            return Err(failure(c, &ik, format!("slot {k} not checked")));
        };
        match checked {
            Checked::Accepted(j) => {
                t.accepted += 1;
                if !robot.within_limits(&j) {
                    return Err(failure(c, &ik, format!("accepted {j:?} is outside")));
                }
                // The test's own check, in the robot's units.
                for i in 0..3 {
                    let l = c.limits_user[i];
                    let a = if c.degrees {
                        j.angles[i].to_degrees()
                    } else {
                        j.angles[i]
                    };
                    let slack = if c.degrees { 1e-9 } else { 0.0 };
                    if let Some(r) = l.angle
                        && !(r[0] - slack <= a && a <= r[1] + slack)
                    {
                        return Err(failure(
                            c,
                            &ik,
                            format!("theta{} = {a} outside {r:?}", i + 1),
                        ));
                    }
                    if let Some(r) = l.slide
                        && !(r[0] <= j.slides[i] && j.slides[i] <= r[1])
                    {
                        return Err(failure(c, &ik, format!("d{} outside {r:?}", i + 1)));
                    }
                }
                let (ok, r) = exact(&j);
                if !ok {
                    return Err(failure(
                        c,
                        &ik,
                        format!(
                            "accepted {j:?} does not compose back: residual {r:e}, bound {:e} (its set: {:e})",
                            robot.tolerances().exact * robot.scale(&c.pose),
                            exact(&joints(set)).1
                        ),
                    ));
                }
                if out.sets()[k] != core::array::from_fn(|i| Screw::new(j.angles[i], j.slides[i])) {
                    return Err(failure(
                        c,
                        &ik,
                        format!("outcome_in_range differs in slot {k}"),
                    ));
                }
                let rep = joints(set);
                if (0..3).any(|i| {
                    angle_distance(j.angles[i], rep.angles[i]) > 1e-12
                        || (j.slides[i] - rep.slides[i]).abs() > 1e-12
                }) {
                    t.moved_members += 1;
                }
                // An accepted member keeps what the pose determines of its set.
                let keeps = match &ik.outcome {
                    GeneralizedDual::GimbalLock(l) => {
                        lock_distance(&j, &rep, l.rotation.combination.sign(), l.angle_free)
                    }
                    GeneralizedDual::DoubleRoot { free_slides, .. } => {
                        let dd: [f64; 3] = core::array::from_fn(|i| j.slides[i] - rep.slides[i]);
                        let along: f64 = (0..3).map(|i| dd[i] * free_slides[i]).sum();
                        (0..3).map(|i| (dd[i] - along * free_slides[i]).abs()).fold(
                            differences(&j, &rep)[..3]
                                .iter()
                                .fold(0.0, |m: f64, x| m.max(*x)),
                            f64::max,
                        )
                    }
                    // A regular or single set may move its slides only (next to a lock or a
                    // fold, along what the joint axes fix weakly): the angles stay, and the
                    // move changes the end's position to first order by `[z1 z2 z3] dd`.
                    // Next to a lock (z1, z3 within 1e-4 of parallel) a1 and a3 may move too,
                    // within what the pose fixes of them (about eps * scale / sine), and what
                    // it fixes well (a2, a1 + s a3, d2, d1 + s d3) by about the split's move
                    // times the sine (the family holds to first order): 1e-6 here, where
                    // the other root is about 1 away. Scaled to the 1e-9 below.
                    _ => {
                        let z = robot.frames(&rep).joints.map(|f| f.rotation * Vector3::z());
                        let sine = z[0].cross(&z[2]).norm();
                        let diff = differences(&j, &rep);
                        if sine < 1e-4 {
                            let s = z[0].dot(&z[2]).signum();
                            let allowed = (1e-15 / sine).max(1e-6);
                            1e-9 * (lock_distance(&j, &rep, s, true) / 1e-6)
                                .max(diff[0].max(diff[2]) / allowed)
                        } else {
                            let dd: [f64; 3] =
                                core::array::from_fn(|i| j.slides[i] - rep.slides[i]);
                            let moved = z[0] * dd[0] + z[1] * dd[1] + z[2] * dd[2];
                            diff[..3].iter().fold(moved.amax(), |m: f64, x| m.max(*x))
                        }
                    }
                };
                if keeps > 1e-9 {
                    return Err(failure(
                        c,
                        &ik,
                        format!("accepted {j:?} is not a member of slot {k}'s family ({keeps:e})"),
                    ));
                }
            }
            Checked::Dropped {
                joints: dj,
                violation,
            } => {
                t.dropped += 1;
                if dj != joints(set) {
                    return Err(failure(c, &ik, format!("dropped slot {k} is not its set")));
                }
                if let Some(m) = family_member_inside(c, &ik.outcome, set, 1e-9) {
                    return Err(failure(
                        c,
                        &ik,
                        format!(
                            "slot {k} dropped ({violation}), but {m:?} is within the limits and composes back"
                        ),
                    ));
                }
                // The reason, in the robot's units: a value outside the range it names.
                let l = c.limits_user[violation.joint];
                let range = match violation.variable {
                    Variable::Angle => l.angle,
                    Variable::Slide => l.slide,
                };
                let Some(range) = range else {
                    return Err(failure(
                        c,
                        &ik,
                        format!("{violation}: that variable is unlimited"),
                    ));
                };
                let deg = c.degrees && violation.variable == Variable::Angle;
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
                if violation.degrees != deg
                    || !close(violation.range[0], range[0])
                    || !close(violation.range[1], range[1])
                    || (range[0] <= violation.value && violation.value <= range[1])
                {
                    return Err(failure(c, &ik, format!("reason {violation} vs {range:?}")));
                }
                if violation.to_string().ends_with(" deg") != deg {
                    return Err(failure(c, &ik, format!("reason {violation}: units")));
                }
            }
        }
    }
    // The generating solution within the limits is accepted, when its margin exceeds what the
    // pose leaves undetermined of it (the reported set's distance to it, in each variable;
    // for a family only the determined combination, to 1e-6).
    let m = margins(robot, &c.known);
    if m.iter().all(|x| *x > 0.0) {
        let set = &sets[generating];
        let need: [f64; 6] = match &ik.outcome {
            GeneralizedDual::GimbalLock(_) | GeneralizedDual::DoubleRoot { .. } => [1e-6; 6],
            _ => differences(&joints(set), &c.known).map(|d| d + 1e-9),
        };
        if (0..6).all(|k| m[k] > need[k]) {
            let family = matches!(
                ik.outcome,
                GeneralizedDual::GimbalLock(_) | GeneralizedDual::DoubleRoot { .. }
            );
            if family
                && c.delta != 0.0
                && !matches!(ik.checked[generating], Some(Checked::Accepted(_)))
            {
                // Next to (not at) the singular configuration the family holds to first order
                // only: no member within the limits composes back (checked above), although
                // the generating solution (with its own angles) does.
                t.family_not_exact += 1;
                return Ok(());
            }
            let Some(Checked::Accepted(j)) = ik.checked[generating] else {
                return Err(failure(
                    c,
                    &ik,
                    format!(
                        "the generating solution (slot {generating}) is within the limits (margins {m:?}) but not accepted"
                    ),
                ));
            };
            let d = match (&ik.outcome, c.geometry) {
                (GeneralizedDual::GimbalLock(l), _) => {
                    lock_distance(&j, &c.known, l.rotation.combination.sign(), l.angle_free)
                }
                (_, Geometry::Fold) => differences(&j, &c.known)[..3]
                    .iter()
                    .fold(0.0f64, |m, x| m.max(*x)),
                _ => lock_distance(&j, &c.known, c.s, c.geometry == Geometry::Coincident),
            };
            if d > 1e-5 {
                return Err(failure(
                    c,
                    &ik,
                    format!("accepted {j:?} is {d:e} from the known"),
                ));
            }
            t.generating_found += 1;
        } else {
            t.ambiguous += 1;
            // Whether moving the reported set's slides along the lock's (1, 0, -s) would have
            // given a member within the limits that composes back (not done by the library).
            if c.geometry != Geometry::Fold
                && !matches!(ik.checked[generating], Some(Checked::Accepted(_)))
                && slide_family_member(robot, &joints(set), [1.0, 0.0, -c.s], 1e-9).is_some_and(
                    |m| robot.is_exact(motion_residual(&robot.forward(&m), &c.pose), &c.pose),
                )
            {
                t.ambiguous_rescuable += 1;
            }
        }
    }
    Ok(())
}

#[test]
fn limits_next_to_lock_coincident_lines_and_fold() {
    let mut g = common::rng(1414);
    let per = 40;
    let mut failures = Vec::new();
    let mut tallies = BTreeMap::new();
    for geometry in [Geometry::Lock, Geometry::Coincident, Geometry::Fold] {
        for &delta in &DISTANCES {
            let t: &mut Tally = tallies.entry((geometry, delta.to_bits())).or_default();
            for n in 0..per {
                let c = case(&mut g, geometry, delta, n % 3 != 2);
                if let Err(e) = judge(&c, t) {
                    failures.push(e);
                }
            }
        }
    }
    for ((geometry, delta), t) in &tallies {
        println!("{geometry:?} {:e}: {t:?}", f64::from_bits(*delta));
    }
    let n = failures.len();
    for f in &failures {
        eprintln!("{}", f.lines().next().unwrap_or(""));
    }
    if let Ok(k) = std::env::var("SHOW") {
        let k: usize = k.parse().unwrap();
        eprintln!("{}", failures[k]);
    }
    assert_eq!(n, 0, "{n} failures");
    // The counts. Every case judged once, with its kind; both checks exercised (solutions
    // accepted and dropped); the generating solution found wherever it was built inside the
    // limits, but for the known gaps,
    // bounded by what was measured with this seed (bounds, not targets):
    // - `ambiguous` (the generating solution inside by less than the reported set's distance to
    //   it): only 1e-12..1e-8 from the lock, where the split of d1 + s d3 is determined only to
    //   about eps * scale / distance^2 (16, 15, 15 of 40 measured); nowhere else;
    // - `family_not_exact` (next to, not at, the fold the double root's family holds to first
    //   order only, and no member within the limits composes back): only 1e-12..1e-8 from the
    //   fold (1, 12, 18 of 40 measured); never at a configuration, nor for a lock;
    // - `ambiguous_rescuable` (a member along the lock's slide direction inside and exact that
    //   the library did not return): none (0 measured).
    let gaps = |g: Geometry, d: f64| -> (usize, usize) {
        match (g, d) {
            (Geometry::Lock, 1e-12) => (16, 0),
            (Geometry::Lock, 1e-10 | 1e-8) => (15, 0),
            (Geometry::Fold, 1e-12) => (0, 1),
            (Geometry::Fold, 1e-10) => (0, 12),
            (Geometry::Fold, 1e-8) => (0, 18),
            _ => (0, 0),
        }
    };
    assert_eq!(tallies.len(), 3 * DISTANCES.len());
    let built_inside = (0..per).filter(|n| n % 3 != 2).count();
    let (mut accepted, mut dropped) = (0, 0);
    for ((geometry, delta), t) in &tallies {
        let d = f64::from_bits(*delta);
        let what = format!("{geometry:?} {d:e}: {t:?}");
        assert_eq!(t.cases, per, "{what}");
        assert_eq!(t.kinds.values().sum::<usize>(), per, "{what}");
        assert!(t.accepted > 0, "{what}: nothing accepted");
        // Every case built with the generating solution inside the limits (`n % 3 != 2`) has
        // it accepted, or is one of the known gaps below.
        assert_eq!(
            t.generating_found + t.ambiguous + t.family_not_exact,
            built_inside,
            "{what}: generating solutions inside the limits not accounted for"
        );
        let (ambiguous, not_exact) = gaps(*geometry, d);
        assert!(
            t.ambiguous <= ambiguous,
            "{what}: ambiguous above {ambiguous}"
        );
        assert!(
            t.family_not_exact <= not_exact,
            "{what}: family_not_exact above {not_exact}"
        );
        assert_eq!(t.ambiguous_rescuable, 0, "{what}");
        accepted += t.accepted;
        dropped += t.dropped;
    }
    assert!(
        accepted > 0 && dropped > 0,
        "accepted {accepted}, dropped {dropped}"
    );
}

/// A trajectory through the gimbal lock (`theta2` from `lock - 1e-4` to `lock + 1e-4`, through
/// `1e-6 .. 1e-12` from it and the lock itself) within limits around the path: every frame is
/// followed within the limits, composes back, keeps what the pose determines of the known
/// joints and moves continuously.
#[test]
fn following_through_the_lock_within_limits() {
    let mut g = common::rng(1415);
    let mut ts: Vec<f64> = (0..=40).map(|k| -1e-4 + 5e-6 * k as f64).collect();
    for d in [1e-6, 1e-8, 1e-10, 1e-12] {
        ts.extend([-d, d]);
    }
    ts.push(0.0);
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    let (mut frames, mut at_lock, mut lost, mut worst_split) = (0, 0, 0, 0.0f64);
    for robot_no in 0..16 {
        let c = case(&mut g, Geometry::Lock, 0.0, true);
        let lock = c.known.angles[1];
        let at = |t: f64| Joints {
            angles: [
                c.known.angles[0] + 2e3 * t,
                lock + t,
                c.known.angles[2] - 1e3 * t,
            ],
            slides: [
                c.known.slides[0] + 3e3 * t,
                c.known.slides[1] - 2e3 * t,
                c.known.slides[2] + 1e3 * t,
            ],
        };
        // Limits around the path (0.2 rad and 0.3 on each side of it), shifted by 2 pi on
        // the first angle.
        let (a, b) = (at(ts[0]), at(*ts.last().unwrap()));
        let span = |x: f64, y: f64, m: f64| [x.min(y) - m, x.max(y) + m];
        let limits: [JointLimit<f64>; 3] = core::array::from_fn(|i| JointLimit {
            angle: Some(
                span(a.angles[i], b.angles[i], 0.2).map(|x| if i == 0 { x + TAU } else { x }),
            ),
            slide: Some(span(a.slides[i], b.slides[i], 0.3)),
        });
        let robot = c.robot.with_limits(limits).unwrap();
        let mut prev = at(ts[0]);
        prev.angles[0] += TAU;
        for &t in &ts {
            let known = at(t);
            let pose = robot.forward(&known);
            let ik = robot.inverse(&pose);
            let kind = ik.outcome.kind();
            assert!(
                [Kind::Regular, Kind::Single, Kind::GimbalLock].contains(&kind),
                "robot {robot_no}, t {t:e}: {kind:?}"
            );
            at_lock += usize::from(kind == Kind::GimbalLock);
            let Some(j) = follow_three_c(&robot, &prev, &ik) else {
                // The known gap (see the first test's `ambiguous`): 1e-12 .. 1e-8 from the lock
                // the answer is regular or single, and its split of d1 + s d3 is determined
                // only to about eps * scale / t^2: the reported set can lie outside the limits
                // while the generating solution is inside. The library moves the slides along
                // the joint axes' weak direction into the limits and polishes the other five
                // variables with the slide put on its limit held there, keeping the member when
                // it composes back (89 such frames of 784 before, 9 now, held below); for the
                // rest the polish finds no such member. Then nothing is accepted; anything else
                // is a failure.
                assert!(
                    t != 0.0 && t.abs() <= 1e-8 && ik.accepted().next().is_none(),
                    "robot {robot_no}, t {t:e}: nothing within the limits: {ik:?}"
                );
                let split = ik
                    .outcome
                    .sets()
                    .iter()
                    .map(|x| (x[0].slide - known.slides[0]).abs())
                    .fold(f64::INFINITY, f64::min);
                worst_split = worst_split.max(split);
                lost += 1;
                continue;
            };
            assert!(robot.within_limits(&j), "robot {robot_no}, t {t:e}: {j:?}");
            let r = motion_residual(&robot.forward(&j), &pose);
            assert!(
                robot.is_exact(r, &pose),
                "robot {robot_no}, t {t:e}: {j:?} residual {r:e}"
            );
            let d = lock_distance(&j, &known, c.s, false);
            assert!(
                d < 1e-6,
                "robot {robot_no}, t {t:e}: {j:?} is {d:e} from {known:?}"
            );
            for i in 0..3 {
                assert!(
                    (j.angles[i] - prev.angles[i]).abs() < 0.05,
                    "robot {robot_no}, t {t:e}: angle {i} jumps from {prev:?} to {j:?}"
                );
            }
            prev = j;
            frames += 1;
        }
    }
    println!(
        "{frames} frames, {at_lock} at the lock, {lost} with no accepted answer (d1 off by up to {worst_split:e})"
    );
    assert!(at_lock >= 16, "the lock was crossed {at_lock} times");
    assert!(
        lost <= 9,
        "{lost} frames with no accepted answer (9 measured)"
    );
}
