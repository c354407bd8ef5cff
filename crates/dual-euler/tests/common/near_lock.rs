//! The near-lock families of the study (`examples/near_lock.rs`) and of `tests/near_lock.rs`:
//! cases composed from known joint values with the middle joint at or next to the configuration
//! where joint axes 1 and 3 line up, and the judgement of each answer.
#![allow(dead_code)]

use dual_euler::Davenport;
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{DavenportSolver, rotation::residual};
use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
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

/// What every returned solution composes back to, at most, in [`pose_gap`]: the families'
/// lengths are up to 10 (3C: links, base, tool and slides, a pose within about 60), where
/// composing back rounds to about `1e-13`, and the far root's slides next to a lock (up to about
/// `1e7`) to about `1e-9`. Fixed: it does not grow with the answer's own slides.
pub const COMPOSE_BACK: f64 = 1e-8;

/// What every returned Davenport set composes back to, at most, in the largest entry of the
/// rotation matrices' difference (rounding about `1e-15`; the library's bound, `4096 eps` over
/// the axes' smallest sine, at most about `1e-11` here).
pub const ROTATION_BACK: f64 = 1e-11;

/// The determined angles, `a2` and `a1 + s a3`, of the generating solution: what the
/// orientation fixes at every distance from the lock (rounding next to it about `1e-15`).
pub const ANGLE_TOL: f64 = 1e-9;

/// At the lock the determined slides, `d2` and `d1 + s d3`, of a family's member against the
/// generating solution's (rounding about `1e-13` at lengths up to 10).
pub const LOCK_SLIDE_TOL: f64 = 1e-9;

/// A returned set against the generating family's member with the set's own split (see
/// [`pinned_solve`]): every angle and slide (rounding about `1e-12`).
pub const MEMBER_TOL: f64 = 1e-8;

/// A set composed into its homogeneous matrix.
type Compose<'a> = &'a dyn Fn(&[Screw<f64>; 3]) -> Matrix4<f64>;

/// The largest entry of the difference of two homogeneous matrices.
pub fn pose_gap(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).amax()
}

/// The six variables `(a1, a2, a3, d1, d2, d3)` of a set.
fn vars(x: &[Screw<f64>; 3]) -> [f64; 6] {
    [
        x[0].angle, x[1].angle, x[2].angle, x[0].slide, x[1].slide, x[2].slide,
    ]
}

fn screws(v: &[f64; 6]) -> [Screw<f64>; 3] {
    [0, 1, 2].map(|i| Screw::new(v[i], v[i + 3]))
}

/// The twist error `(omega, v)` from `m` to `target` ([`crate::common::twist_error`] written
/// again here, as this file is shared with the example, which has no `common`).
fn twist_error(target: &Matrix4<f64>, m: &Matrix4<f64>) -> nalgebra::Vector6<f64> {
    let rt = m.fixed_view::<3, 3>(0, 0).transpose();
    let e = target.fixed_view::<3, 3>(0, 0) * rt;
    let w = Vector3::new(
        e[(2, 1)] - e[(1, 2)],
        e[(0, 2)] - e[(2, 0)],
        e[(1, 0)] - e[(0, 1)],
    ) * 0.5;
    let v = target.fixed_view::<3, 1>(0, 3) - e * m.fixed_view::<3, 1>(0, 3);
    nalgebra::Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

/// The second method: Gauss-Newton on the whole pose (the test's own, with a central-difference
/// Jacobian and an SVD least-squares step) from `start`, moving only the variables in `free`
/// (indices into `(a1, a2, a3, d1, d2, d3)`; the others held at `start`'s). Next to a lock the
/// split of `a1 +- a3` (singular value about the distance) and of `d1 +- d3` (about its square)
/// are what the pose leaves ill-determined; with `a1` and `d1` held the other four are
/// well-determined, so the solve from the generating solution with a returned set's `a1` and
/// `d1` is the generating family's member with that set's split, to rounding. `None` if it does
/// not compose back within [`COMPOSE_BACK`].
pub fn pinned_solve(
    compose: &dyn Fn(&[Screw<f64>; 3]) -> Matrix4<f64>,
    target: &Matrix4<f64>,
    start: [f64; 6],
    free: &[usize],
) -> Option<[f64; 6]> {
    let mut x = start;
    let h = 1e-6;
    for _ in 0..40 {
        let e = twist_error(target, &compose(&screws(&x)));
        let mut j = nalgebra::DMatrix::<f64>::zeros(6, free.len());
        for (c, &k) in free.iter().enumerate() {
            let (mut p, mut m) = (x, x);
            p[k] += h;
            m[k] -= h;
            // d twist_error / dx = -(d pose / dx): the step solves J dx = e.
            let col = (twist_error(target, &compose(&screws(&m)))
                - twist_error(target, &compose(&screws(&p))))
                / (2.0 * h);
            j.set_column(c, &col);
        }
        if !j.iter().chain(e.iter()).all(|v| v.is_finite()) {
            return None;
        }
        let step = j
            .svd(true, true)
            .solve(&nalgebra::DVector::from_column_slice(e.as_slice()), 1e-12)
            .ok()?;
        for (c, &k) in free.iter().enumerate() {
            x[k] += step[c];
        }
        if step.amax() < 1e-16 * (1.0 + x.iter().fold(0.0f64, |m, v| m.max(v.abs()))) {
            break;
        }
    }
    (pose_gap(&compose(&screws(&x)), target) < COMPOSE_BACK).then_some(x)
}

/// Whether `set` is the generating solution, by what the pose determines: `a2` and
/// `a1 + s a3` within [`ANGLE_TOL`] (the orientation's root), and every variable within
/// [`MEMBER_TOL`] of the generating family's member with `set`'s own `a1` and `d1`
/// ([`pinned_solve`] from `known`; at the distances where the split is well-conditioned that
/// member is `known` itself, so this is the generating solution; next to the lock the split is
/// not compared, as the pose does not determine it).
pub fn matches(
    set: &[Screw<f64>; 3],
    known: &[Screw<f64>; 3],
    s: f64,
    compose: &dyn Fn(&[Screw<f64>; 3]) -> Matrix4<f64>,
    target: &Matrix4<f64>,
) -> bool {
    let comb = |x: &[Screw<f64>; 3]| x[0].angle + s * x[2].angle;
    if !(dist(set[1].angle, known[1].angle) < ANGLE_TOL && dist(comb(set), comb(known)) < ANGLE_TOL)
    {
        return false;
    }
    let (x, mut start) = (vars(set), vars(known));
    // The angles of the set's branch (a1 as the set's, a3 from the combination).
    start[0] = known[0].angle + wrap(set[0].angle - known[0].angle);
    start[3] = x[3];
    let Some(member) = pinned_solve(compose, target, start, &[1, 2, 4, 5]) else {
        return false;
    };
    (0..6).all(|k| {
        let d = if k < 3 {
            dist(member[k], x[k])
        } else {
            (member[k] - x[k]).abs()
        };
        d < MEMBER_TOL
    })
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// Whether a lock family holds the generating solution.
fn lock_holds(
    lock: &dual_euler::generalized_dual::DualGimbalLock<f64>,
    known: &[Screw<f64>; 3],
    slide_tol: f64,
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
            && (m[1].slide - known[1].slide).abs() < slide_tol
            && (m[0].slide + s * m[2].slide - known[0].slide - s * known[2].slide).abs() < slide_tol
    })
}

fn judge_dual(
    t: &mut Tally,
    out: &GeneralizedDual<f64>,
    known: &[Screw<f64>; 3],
    s: f64,
    delta: f64,
    (compose, target): (Compose, &Matrix4<f64>),
    exact: &dyn Fn(&[Screw<f64>; 3]) -> bool,
) {
    let residual_of = |x: &[Screw<f64>; 3]| pose_gap(&compose(x), target);
    t.cases += 1;
    *t.kinds.entry(out.kind().name()).or_default() += 1;
    if !out.is_reachable() {
        t.unreachable += 1;
        if std::env::var_os("NEAR_LOCK_DEBUG").is_some() && t.unreachable <= 4 {
            eprintln!("unreachable: delta {delta:e} known {known:?}\n  answer {out:?}");
        }
        return;
    }
    let mut found = false;
    for set in out.sets() {
        // Composed back by the test (its own measure, a fixed bound) and by the library's
        // promise (`is_exact`): both must hold.
        let r = residual_of(set);
        t.worst = t.worst.max(r);
        if !(r < COMPOSE_BACK && exact(set)) {
            t.not_exact += 1;
        }
        found |= matches(set, known, s, compose, target);
    }
    if let GeneralizedDual::GimbalLock(lock) = out {
        // At the lock the family is exact: the determined slides to rounding. Next to it (a
        // lock reported within the lock threshold) the family holds to first order: 1e-5 at
        // the lengths here (10).
        let slide_tol = if delta == 0.0 { LOCK_SLIDE_TOL } else { 1e-5 };
        found |= lock_holds(lock, known, slide_tol);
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
            for set in out.sets() {
                let mut start = vars(known);
                start[0] = known[0].angle + wrap(set[0].angle - known[0].angle);
                start[3] = set[0].slide;
                let m = pinned_solve(compose, target, start, &[1, 2, 4, 5]);
                eprintln!("  set {:?}\n  member {m:?}", vars(set));
            }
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
        let rotation = |x: &[Screw<f64>; 3]| solver.compose(x.map(|s| s.angle)).to_homogeneous();
        let target = r.to_homogeneous();
        let as_screws = |x: &[f64; 3]| x.map(|a| Screw::new(a, 0.0));
        for set in out.sets() {
            let res = residual(solver.compose(*set).matrix(), r.matrix());
            t.worst = t.worst.max(res);
            if !(res < ROTATION_BACK && solver.is_exact(res)) {
                t.not_exact += 1;
            }
            // The orientation's root (a2, a1 + s a3), and a2, a3 those of the generating
            // family's member with the set's a1 (the slides are zero and held).
            found |= matches(&as_screws(set), &as_screws(&known), s, &rotation, &target);
        }
        if let Davenport::GimbalLock(l) = &out {
            found |= dist(l.representative[1], known[1]) < ANGLE_TOL
                && dist(l.value, known[0] + s * known[2]) < ANGLE_TOL;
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
                (
                    &|set| solver.compose(*set).to_homogeneous(),
                    &pose.to_homogeneous(),
                ),
                &|set| solver.is_exact(motion_residual(&solver.compose(*set), &pose), &pose),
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
            (
                &|set| robot.forward(&as_joints(set)).to_homogeneous(),
                &pose.to_homogeneous(),
            ),
            &|set| {
                robot.is_exact(
                    motion_residual(&robot.forward(&as_joints(set)), &pose),
                    &pose,
                )
            },
        );
    }
    t
}
