//! The near-lock families of the study (`examples/near_lock.rs`) and of `tests/near_lock.rs`:
//! cases composed from known joint values with the middle joint at or next to the configuration
//! where joint axes 1 and 3 line up, and the judgement of each answer.
#![allow(dead_code)]

use dual_euler::Davenport;
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{DavenportSolver, rotation::residual};
use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::Rng;
use rand::rngs::StdRng;
use rand_distr::StandardNormal;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn unit(g: &mut StdRng) -> Vector3<f64> {
    Vector3::new(
        g.sample(StandardNormal),
        g.sample(StandardNormal),
        g.sample(StandardNormal),
    )
    .normalize()
}

fn angle(g: &mut StdRng) -> f64 {
    g.random_range(-PI..PI)
}

fn dist(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// Lock-capable axes: `n3 = R_n2(phi) (s n1)`, locked at `a2 = -phi`.
fn lock_axes(g: &mut StdRng) -> ([Vector3<f64>; 3], f64, f64) {
    loop {
        let n1 = unit(g);
        let n2 = unit(g);
        let s = if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let phi = angle(g);
        let n3 = Rotation3::from_axis_angle(&Unit::new_normalize(n2), phi) * (n1 * s);
        if n1.cross(&n2).norm() > 0.1 && n2.cross(&n3).norm() > 0.1 {
            return ([n1, n2, n3], s, -phi);
        }
    }
}

pub const DISTANCES: [f64; 10] = [0.0, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4];

#[derive(Default)]
pub struct Tally {
    pub kinds: BTreeMap<&'static str, usize>,
    pub unreachable: usize,
    pub missing: usize,
    pub not_exact: usize,
    /// Regular answers whose two sets are one root (within `1e-6`, the solver's own gap for
    /// one double root): one root held twice, the other lost.
    pub doubled: usize,
    pub worst: f64,
    pub cases: usize,
}

impl Tally {
    pub fn line(&self, name: &str) {
        let kinds: Vec<String> = self.kinds.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "| {name} | {} | {} | {} | {} | {} | {:.1e} | {} |",
            self.cases,
            self.unreachable,
            self.missing,
            self.not_exact,
            self.doubled,
            self.worst,
            kinds.join(", ")
        );
    }
}

/// Whether `set` is the generating solution up to the conditioning next to a lock.
pub fn matches(
    set: &[Screw<f64>; 3],
    known: &[Screw<f64>; 3],
    s: f64,
    delta: f64,
    scale: f64,
) -> bool {
    let loose = (1e-13 / delta.max(1e-300)).clamp(1e-7, 1.0);
    let comb = |x: &[Screw<f64>; 3]| x[0].angle + s * x[2].angle;
    let slide_comb = |x: &[Screw<f64>; 3]| x[0].slide + s * x[2].slide;
    dist(set[1].angle, known[1].angle) < 1e-7
        && dist(comb(set), comb(known)) < 1e-7
        && dist(set[0].angle, known[0].angle) < loose
        // d1 +- d3 is determined, but (1, 0, +-1) leans by the distance towards the near-null
        // direction: eps * scale / distance.
        && (slide_comb(set) - slide_comb(known)).abs() < 1e-6 * scale + 1e-13 * scale / delta.max(1e-300)
        // The split of d1 +- d3 (with a1, a3 moving by about the split times the distance) is
        // a near-null direction of the pose whose singular value is about distance^2: it is
        // determined only to about eps * scale / distance^2.
        && [0, 1].iter().all(|&i| {
            (set[i].slide - known[i].slide).abs()
                < 1e-6 * scale + 1e-12 * scale / (delta * delta).max(1e-300)
        })
}

/// Whether a lock family holds the generating solution.
fn lock_holds(
    lock: &dual_euler::generalized_dual::DualGimbalLock<f64>,
    known: &[Screw<f64>; 3],
    scale: f64,
) -> bool {
    let s: f64 = lock.rotation.combination.sign();
    lock.sets.iter().any(|m| {
        let angles = if lock.angle_free {
            dist(m[1].angle, known[1].angle) < 1e-7
                && dist(
                    m[0].angle + s * m[2].angle,
                    known[0].angle + s * known[2].angle,
                ) < 1e-7
        } else {
            dist(m[1].angle, known[1].angle) < 1e-7
                && dist(m[0].angle, known[0].angle) < 1e-6
                && dist(m[2].angle, known[2].angle) < 1e-6
        };
        angles
            && (m[1].slide - known[1].slide).abs() < 1e-6 * scale
            && (m[0].slide + s * m[2].slide - known[0].slide - s * known[2].slide).abs()
                < 1e-6 * scale
    })
}

fn judge_dual(
    t: &mut Tally,
    out: &GeneralizedDual<f64>,
    known: &[Screw<f64>; 3],
    s: f64,
    delta: f64,
    residual_of: &dyn Fn(&[Screw<f64>; 3]) -> f64,
    exact: &dyn Fn(f64) -> bool,
) {
    t.cases += 1;
    *t.kinds.entry(out.kind().name()).or_default() += 1;
    if !out.is_reachable() {
        t.unreachable += 1;
        if std::env::var_os("NEAR_LOCK_DEBUG").is_some() && t.unreachable <= 4 {
            eprintln!("unreachable: delta {delta:e} known {known:?}\n  answer {out:?}");
        }
        return;
    }
    // The lengths of every family are up to 10.
    let scale = 10.0;
    let mut found = false;
    for set in out.sets() {
        let r = residual_of(set);
        t.worst = t.worst.max(r);
        if !exact(r) {
            t.not_exact += 1;
        }
        found |= matches(set, known, s, delta, scale);
    }
    if let GeneralizedDual::GimbalLock(lock) = out {
        found |= lock_holds(lock, known, scale);
    }
    if let GeneralizedDual::Regular { sets } = out
        && (0..3).all(|i| dist(sets[0][i].angle, sets[1][i].angle) < 1e-6)
    {
        t.doubled += 1;
    }
    if !found {
        t.missing += 1;
        if std::env::var_os("NEAR_LOCK_DEBUG").is_some() && t.missing <= 4 {
            let rs: Vec<f64> = out.sets().iter().map(residual_of).collect();
            eprintln!(
                "missing: delta {delta:e} known {known:?} (residual {:e})\n  answer {out:?}\n  residuals {rs:?}",
                residual_of(known)
            );
        }
    }
}

/// Davenport angles about axes admitting a lock.
pub fn davenport(n: usize, g: &mut StdRng) -> Tally {
    let mut t = Tally::default();
    for k in 0..n {
        let delta = DISTANCES[k % DISTANCES.len()] * if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let (axes, s, lock) = lock_axes(g);
        let known = [angle(g), lock + delta, angle(g)];
        let solver = DavenportSolver::new(axes).expect("axes");
        let r = solver.compose(known);
        let out = solver.decompose(&r);
        t.cases += 1;
        *t.kinds.entry(out.kind().name()).or_default() += 1;
        if !out.is_reachable() {
            t.unreachable += 1;
            continue;
        }
        let mut found = false;
        for set in out.sets() {
            let res = residual(solver.compose(*set).matrix(), r.matrix());
            t.worst = t.worst.max(res);
            if !solver.is_exact(res) {
                t.not_exact += 1;
            }
            let loose = (1e-13 / delta.abs().max(1e-300)).clamp(1e-7, 1.0);
            found |= dist(set[1], known[1]) < 1e-7
                && dist(set[0] + s * set[2], known[0] + s * known[2]) < 1e-7
                && dist(set[0], known[0]) < loose;
        }
        if let Davenport::GimbalLock(l) = &out {
            found |= dist(l.representative[1], known[1]) < 1e-7
                && dist(l.value, known[0] + s * known[2]) < 1e-7;
        } else if delta != 0.0 && out.sets().len() < 2 {
            found = false;
        }
        if !found {
            t.missing += 1;
        }
    }
    t
}

/// Screws about three lines: line 3 parallel to line 1, or general lock geometry.
pub fn screw(n: usize, parallel: bool, g: &mut StdRng) -> Tally {
    {
        let mut t = Tally::default();
        for k in 0..n {
            let delta =
                DISTANCES[k % DISTANCES.len()] * if g.random_bool(0.5) { 1.0 } else { -1.0 };
            let (mut dirs, mut s, mut lock) = lock_axes(g);
            if parallel {
                s = if g.random_bool(0.5) { 1.0 } else { -1.0 };
                dirs[2] = dirs[0] * s;
                lock = 0.0;
            }
            let point = |g: &mut StdRng| unit(g) * g.random_range(0.0..10.0);
            let lines = dirs.map(|d| Line::new(d, point(g)).expect("line"));
            let solver = GeneralizedDualSolver::new(lines).expect("lines");
            let slide = |g: &mut StdRng| g.random_range(-10.0..10.0);
            let known = [
                Screw::new(angle(g), slide(g)),
                Screw::new(lock + delta, slide(g)),
                Screw::new(angle(g), slide(g)),
            ];
            let pose = solver.compose(known);
            let out = solver.decompose(&pose);
            judge_dual(
                &mut t,
                &out,
                &known,
                s,
                delta.abs(),
                &|set| motion_residual(&solver.compose(*set), &pose),
                &|r| solver.is_exact(r, &pose),
            );
        }
        t
    }
}

/// The 3C robot with `alpha_2 = +-alpha_1`, random lengths, base and tool.
pub fn three_c(n: usize, g: &mut StdRng) -> Tally {
    let mut t = Tally::default();
    for k in 0..n {
        let delta = DISTANCES[k % DISTANCES.len()] * if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let alpha1 = g.random_range(0.2..PI - 0.2) * if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let same = g.random_bool(0.5);
        let (alpha2, lock) = if same { (alpha1, PI) } else { (-alpha1, 0.0) };
        let len = |g: &mut StdRng| {
            if g.random_bool(0.2) {
                0.0
            } else {
                g.random_range(-10.0..10.0)
            }
        };
        let links = [
            Link::new(alpha1, len(g)),
            Link::new(alpha2, len(g)),
            Link::new(angle(g), len(g)),
        ];
        let iso = |g: &mut StdRng| {
            Isometry3::from_parts(
                Translation3::from(unit(g) * g.random_range(0.0..10.0)),
                UnitQuaternion::from_axis_angle(&Unit::new_normalize(unit(g)), angle(g)),
            )
        };
        let robot = ThreeC::new(links)
            .expect("robot")
            .with_base(iso(g))
            .unwrap()
            .with_tool(iso(g))
            .unwrap();
        let slide = |g: &mut StdRng| g.random_range(-10.0..10.0);
        let j = Joints {
            angles: [angle(g), lock + delta, angle(g)],
            slides: [slide(g), slide(g), slide(g)],
        };
        let pose = robot.forward(&j);
        let ik = robot.inverse(&pose);
        let known = core::array::from_fn(|i| Screw::new(j.angles[i], j.slides[i]));
        // Joint axes 1 and 3 at the generating configuration: same or opposite direction.
        let f = robot.frames(&j);
        let z1 = f.base.rotation * Vector3::z();
        let z3 = f.links[1].rotation * Vector3::z();
        let s = z1.dot(&z3).signum();
        let as_joints = |set: &[Screw<f64>; 3]| Joints {
            angles: set.map(|x| x.angle),
            slides: set.map(|x| x.slide),
        };
        judge_dual(
            &mut t,
            &ik.outcome,
            &known,
            s,
            delta.abs(),
            &|set| motion_residual(&robot.forward(&as_joints(set)), &pose),
            &|r| robot.is_exact(r, &pose),
        );
    }
    t
}
