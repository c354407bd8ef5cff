//! The near-lock study: Davenport angles, screws about three lines and the 3C robot with the
//! middle joint `0` (exact lock) or `1e-12..1e-4` rad from the configuration where joint axes 1
//! and 3 line up. Every case is composed from known joint values; the answer must be regular or a
//! lock family, every returned solution must compose back (the crate's exactness predicate), and
//! one of them must be the generating solution (within the problem's conditioning: near a lock
//! `a1`, `a3` are known individually only to about `eps / distance`, and the split of `d1 +- d3`
//! only to about `eps / distance^2`, as moving it changes the pose only to second order).
//!
//! ```text
//! cargo run --release --example near_lock -- 10000
//! ```
//!
//! Families: `davenport` (random axes admitting a lock, `n3 = R_n2(phi) (s n1)`), `screw/parallel`
//! (line 3 parallel to line 1), `screw/general` (directions as in `davenport`, random points up to
//! 10), `3c` (random links with `alpha_2 = +-alpha_1`, lengths up to 10, random base and tool).
use dual_euler::Davenport;
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{DavenportSolver, rotation::residual};
use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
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

const DISTANCES: [f64; 10] = [0.0, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4];

#[derive(Default)]
struct Tally {
    kinds: BTreeMap<&'static str, usize>,
    unreachable: usize,
    missing: usize,
    not_exact: usize,
    worst: f64,
    cases: usize,
}

impl Tally {
    fn line(&self, name: &str) {
        let kinds: Vec<String> = self.kinds.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "| {name} | {} | {} | {} | {} | {:.1e} | {} |",
            self.cases,
            self.unreachable,
            self.missing,
            self.not_exact,
            self.worst,
            kinds.join(", ")
        );
    }
}

/// Whether `set` is the generating solution up to the conditioning next to a lock.
fn matches(set: &[Screw<f64>; 3], known: &[Screw<f64>; 3], s: f64, delta: f64, scale: f64) -> bool {
    let loose = (1e-13 / delta.max(1e-300)).clamp(1e-7, 1.0);
    let comb = |x: &[Screw<f64>; 3]| x[0].angle + s * x[2].angle;
    let slide_comb = |x: &[Screw<f64>; 3]| x[0].slide + s * x[2].slide;
    dist(set[1].angle, known[1].angle) < 1e-7
        && dist(comb(set), comb(known)) < 1e-7
        && dist(set[0].angle, known[0].angle) < loose
        && (slide_comb(set) - slide_comb(known)).abs() < 1e-6 * scale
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

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let mut g = StdRng::seed_from_u64(13);
    println!(
        "| family | cases | unreachable | missing the generating solution | not exact | largest residual | kinds |"
    );
    println!("|---|---|---|---|---|---|---|");

    // Davenport.
    let mut t = Tally::default();
    for k in 0..n {
        let delta = DISTANCES[k % DISTANCES.len()] * if g.random_bool(0.5) { 1.0 } else { -1.0 };
        let (axes, s, lock) = lock_axes(&mut g);
        let known = [angle(&mut g), lock + delta, angle(&mut g)];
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
    t.line("davenport");

    // Screws about three lines.
    for parallel in [true, false] {
        let mut t = Tally::default();
        for k in 0..n {
            let delta =
                DISTANCES[k % DISTANCES.len()] * if g.random_bool(0.5) { 1.0 } else { -1.0 };
            let (mut dirs, mut s, mut lock) = lock_axes(&mut g);
            if parallel {
                s = if g.random_bool(0.5) { 1.0 } else { -1.0 };
                dirs[2] = dirs[0] * s;
                lock = 0.0;
            }
            let point = |g: &mut StdRng| unit(g) * g.random_range(0.0..10.0);
            let lines = dirs.map(|d| Line::new(d, point(&mut g)).expect("line"));
            let solver = GeneralizedDualSolver::new(lines).expect("lines");
            let slide = |g: &mut StdRng| g.random_range(-10.0..10.0);
            let known = [
                Screw::new(angle(&mut g), slide(&mut g)),
                Screw::new(lock + delta, slide(&mut g)),
                Screw::new(angle(&mut g), slide(&mut g)),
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
        t.line(if parallel {
            "screw / line 3 parallel to line 1"
        } else {
            "screw / general lock geometry"
        });
    }

    // The 3C robot.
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
            Link::new(alpha1, len(&mut g)),
            Link::new(alpha2, len(&mut g)),
            Link::new(angle(&mut g), len(&mut g)),
        ];
        let iso = |g: &mut StdRng| {
            Isometry3::from_parts(
                Translation3::from(unit(g) * g.random_range(0.0..10.0)),
                UnitQuaternion::from_axis_angle(&Unit::new_normalize(unit(g)), angle(g)),
            )
        };
        let robot = ThreeC::new(links)
            .expect("robot")
            .with_base(iso(&mut g))
            .with_tool(iso(&mut g));
        let slide = |g: &mut StdRng| g.random_range(-10.0..10.0);
        let j = Joints {
            angles: [angle(&mut g), lock + delta, angle(&mut g)],
            slides: [slide(&mut g), slide(&mut g), slide(&mut g)],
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
    t.line("3C");
}
