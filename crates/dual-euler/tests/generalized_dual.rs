//! Generalized dual Euler angles about three lines: constructed answers composed back, the
//! paper's route against an independent space-frame solve, and the singular cases.
mod common;

use common::*;
use dual_euler::Error;
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::screw::{Line, Screw, motion_residual};
use dual_euler::{Davenport, DavenportSolver};
use nalgebra::{Isometry3, Matrix3, Matrix4, Vector3, Vector6};
use rand::Rng;
use rand::rngs::StdRng;

fn random_point(rng: &mut StdRng, radius: f64) -> Vector3<f64> {
    random_unit(rng) * rng.random_range(0.0..radius)
}

fn random_lines(rng: &mut StdRng) -> [Line<f64>; 3] {
    let axes = random_axes(rng, 0.05);
    axes.map(|n| Line::new(n, random_point(rng, 10.0)).unwrap())
}

fn random_screw(rng: &mut StdRng) -> Screw<f64> {
    Screw::new(random_angle(rng), rng.random_range(-10.0..10.0))
}

/// The screw motion as a 4x4 matrix, written out independently of `Line::motion`.
fn screw_matrix(n: &Vector3<f64>, p: &Vector3<f64>, s: Screw<f64>) -> Matrix4<f64> {
    let r = rot(n, s.angle);
    let t = p - r * p + n * s.slide;
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    m
}

fn product(lines: &[Line<f64>; 3], s: [Screw<f64>; 3]) -> Matrix4<f64> {
    (0..3).fold(Matrix4::identity(), |acc, i| {
        acc * screw_matrix(&lines[i].direction(), &lines[i].point(), s[i])
    })
}

fn residual4(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The joint axes of `product(lines, s)` in the space frame: line `i` moved by the screws
/// before it (direction `w_i`, a point `q_i`).
fn moved_axes(lines: &[Line<f64>; 3], s: [Screw<f64>; 3]) -> [(Vector3<f64>, Vector3<f64>); 3] {
    let mut acc = Matrix4::identity();
    let mut out = [(Vector3::zeros(), Vector3::zeros()); 3];
    for i in 0..3 {
        let (n, p) = (lines[i].direction().into_inner(), lines[i].point());
        let r = Matrix3::from(acc.fixed_view::<3, 3>(0, 0));
        out[i] = (r * n, r * p + acc.fixed_view::<3, 1>(0, 3));
        acc *= screw_matrix(&n, &p, s[i]);
    }
    out
}

fn as_vector(s: &[Screw<f64>; 3]) -> Vector6<f64> {
    Vector6::new(
        s[0].angle, s[1].angle, s[2].angle, s[0].slide, s[1].slide, s[2].slide,
    )
}

/// `x - known` with the angles wrapped to `(-pi, pi]`.
fn difference(x: &[Screw<f64>; 3], known: &[Screw<f64>; 3]) -> Vector6<f64> {
    let wrap = |a: f64| {
        (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    let mut d = as_vector(x) - as_vector(known);
    for k in 0..3 {
        d[k] = wrap(d[k]);
    }
    d
}

/// The independent method: Newton's method on the whole pose, all six unknowns at once (the
/// product of the test's own screw matrices against the target, six residuals as the twist
/// that closes the gap, velocities at the origin), each step the SVD solve of the full 6x6
/// linearised system. The library's answers come from equation (6) (the paper's route) or the
/// 3x3 space-frame slide system, with its own Gauss-Newton only as a polish where those do not
/// compose back. Returns the root Newton converges to from `start`, if its residual is at
/// rounding.
fn newton(
    lines: &[Line<f64>; 3],
    target: &Matrix4<f64>,
    start: [Screw<f64>; 3],
) -> Option<[Screw<f64>; 3]> {
    let mut x = start;
    for _ in 0..30 {
        let e = twist_error(target, &product(lines, x));
        let j = common::joint_jacobian(&moved_axes(lines, x));
        if !e.iter().chain(j.iter()).all(|x| x.is_finite()) {
            return None;
        }
        // `svd` (convergence threshold 5 eps), not `try_svd` with eps: nalgebra 0.35's SVD at
        // a threshold of eps itself can return a decomposition that does not recompose.
        let step = j.svd(true, true).solve(&e, 0.0).ok()?;
        x = [0, 1, 2].map(|i| Screw::new(x[i].angle + step[i], x[i].slide + step[i + 3]));
        if step.amax() < 1e-15 * (1.0 + as_vector(&x).amax()) {
            break;
        }
    }
    let size = 1.0 + target.fixed_view::<3, 1>(0, 3).amax() + as_vector(&x).amax();
    (residual4(&product(lines, x), target) < 1e-13 * size).then_some(x)
}

/// Whether `x` is the generating solution `known` up to the pose's conditioning
/// ([`conditioned_match`]); the number of slide directions the pose does not resolve when it is.
fn matches_known(
    lines: &[Line<f64>; 3],
    target: &Matrix4<f64>,
    x: &[Screw<f64>; 3],
    known: &[Screw<f64>; 3],
) -> Result<usize, String> {
    let (at_known, at_x) = (moved_axes(lines, *known), moved_axes(lines, *x));
    let composed = product(lines, *x);
    let t = Vector3::from(target.fixed_view::<3, 1>(0, 3));
    let lever = at_known
        .iter()
        .chain(&at_x)
        .fold(0.0f64, |m, (_, q)| m.max((t - q).norm()));
    let lengths = lines
        .iter()
        .fold(t.amax(), |m, l| m.max(l.point().amax()))
        .max(known.iter().fold(0.0f64, |m, s| m.max(s.slide.abs())));
    let slack = Slack {
        rotation: twist_error(target, &composed).fixed_rows::<3>(0).norm() + 1e-14,
        translation: (t - composed.fixed_view::<3, 1>(0, 3)).norm() + 1e-14 * (1.0 + lengths),
        lever: 1.0 + lever,
    };
    let d = difference(x, known);
    conditioned_match(
        &at_known.map(|(w, _)| w),
        &at_x.map(|(w, _)| w),
        &d.fixed_rows::<3>(0).into_owned(),
        &d.fixed_rows::<3>(3).into_owned(),
        &slack,
    )
}

fn same(a: &[Screw<f64>; 3], b: &[Screw<f64>; 3], tol: f64) -> bool {
    (0..3).all(|i| {
        angle_distance(a[i].angle, b[i].angle) < tol
            && (a[i].slide - b[i].slide).abs() < tol * (1.0 + b[i].slide.abs())
    })
}

fn iso(m: &Matrix4<f64>) -> Isometry3<f64> {
    dual_euler::screw::check_rigid(m, &Default::default()).unwrap()
}

#[test]
fn constructed_answers_are_found_and_compose_back() {
    let mut rng = rng(31);
    let mut worst: f64 = 0.0;
    let mut unresolved_cases = 0;
    for case in 0..20_000 {
        let lines = random_lines(&mut rng);
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let known = [0; 3].map(|_| random_screw(&mut rng));
        let m = product(&lines, known);
        let t = iso(&m);
        let out = solver.decompose(&t);
        let GeneralizedDual::Regular { sets } = out else {
            panic!("case {case}: {out:?}");
        };
        for set in &sets {
            let res = residual4(&product(&lines, *set), &m);
            worst = worst.max(res);
            assert!(res < 1e-10, "case {case}: residual {res:e}, {set:?}");
            assert!(motion_residual(&solver.compose(*set), &t) < 1e-10);
        }
        // The known answer, up to the conditioning of the pose at it (next to a double root
        // the slides are determined only to about eps / separation^2, along one direction):
        // every direction the pose resolves to better than 1e-3 is checked.
        let found = sets
            .iter()
            .map(|s| matches_known(&lines, &m, s, &known))
            .collect::<Vec<_>>();
        let Some(unresolved) = found.iter().filter_map(|r| r.as_ref().ok()).min() else {
            panic!("case {case}: {known:?} not in {sets:?}: {found:?}");
        };
        assert!(*unresolved <= 1, "case {case}: {found:?}");
        unresolved_cases += usize::from(*unresolved > 0);
    }
    println!("largest residual {worst:e}, {unresolved_cases} cases with an unresolved direction");
}

#[test]
fn paper_route_agrees_with_the_independent_method() {
    let mut rng = rng(32);
    let (mut compared, mut unresolved_cases) = (0, 0);
    let cases = 50_000;
    for case in 0..cases {
        let lines = random_lines(&mut rng);
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        // Built from known screws; the independent method finds both roots: from the known
        // answer, and from the other angle set of the orientation with slides zero (the angles
        // by `DavenportSolver`, itself checked against an independent closed form in
        // tests/davenport.rs; Newton refines all six unknowns, so the start need not be exact).
        let known = [0; 3].map(|_| random_screw(&mut rng));
        let m = product(&lines, known);
        let ours = solver.decompose(&iso(&m));
        let GeneralizedDual::Regular { sets } = ours else {
            panic!("case {case}: {ours:?}");
        };
        let n = lines.map(|l| l.direction().into_inner());
        let rot3 =
            nalgebra::Rotation3::from_matrix_unchecked(Matrix3::from(m.fixed_view::<3, 3>(0, 0)));
        let angles = DavenportSolver::new(n).unwrap().decompose(&rot3);
        let Davenport::Regular { sets: angle_sets } = angles else {
            panic!("case {case}: {angles:?}");
        };
        let known_angles = known.map(|s| s.angle);
        let other = *angle_sets
            .iter()
            .max_by(|a, b| {
                set_distance(a, &known_angles).total_cmp(&set_distance(b, &known_angles))
            })
            .unwrap();
        let theirs = [
            newton(&lines, &m, known)
                .unwrap_or_else(|| panic!("case {case}: Newton from the known answer")),
            newton(&lines, &m, other.map(|a| Screw::new(a, 0.0)))
                .unwrap_or_else(|| panic!("case {case}: Newton from {other:?}")),
        ];
        // The two roots are distinct, and each of ours is one of them, up to the pose's
        // conditioning at that root.
        assert!(
            set_distance(&theirs[0].map(|s| s.angle), &theirs[1].map(|s| s.angle)) > 1e-9,
            "case {case}: Newton found one root twice: {theirs:?}"
        );
        let mut unresolved = 0;
        let mut matched = [0; 2];
        for (k, root) in theirs.iter().enumerate() {
            let hits = sets
                .iter()
                .map(|s| matches_known(&lines, &m, s, root))
                .collect::<Vec<_>>();
            let ok: Vec<usize> = (0..2).filter(|&i| hits[i].is_ok()).collect();
            assert_eq!(
                ok.len(),
                1,
                "case {case}: independent root {k} {root:?} vs {sets:?}: {hits:?}"
            );
            matched[k] = ok[0];
            unresolved = unresolved.max(*hits[ok[0]].as_ref().unwrap());
        }
        assert_ne!(
            matched[0], matched[1],
            "case {case}: one of ours is both roots"
        );
        assert!(
            unresolved <= 1,
            "case {case}: {unresolved} unresolved directions"
        );
        unresolved_cases += usize::from(unresolved > 0);
        compared += 1;
    }
    println!("compared {compared}, {unresolved_cases} with an unresolved direction");
    assert_eq!(compared, cases);
}

/// `a2` at which `R_n2(a2) n3` lies in the plane of `n1` and `n2`: the joint axes are coplanar.
fn coplanar_a2(n: &[Vector3<f64>; 3]) -> f64 {
    let m = n[0].cross(&n[1]);
    (-m.dot(&n[2])).atan2(m.dot(&n[1].cross(&n[2])))
}

#[test]
fn double_root_has_free_slides_and_composes_back() {
    let mut rng = rng(33);
    let (mut seen, mut off_unreachable, mut off_inside) = (0, 0, 0);
    for case in 0..2_000 {
        let lines = random_lines(&mut rng);
        let n = lines.map(|l| l.direction().into_inner());
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let mut known = [0; 3].map(|_| random_screw(&mut rng));
        known[1].angle = coplanar_a2(&n);
        let m = product(&lines, known);
        let t = iso(&m);
        match solver.decompose(&t) {
            GeneralizedDual::DoubleRoot { set, free_slides } => {
                seen += 1;
                assert!((Vector3::from(free_slides).norm() - 1.0).abs() < 1e-12);
                for lambda in [0.0, 1.0, -7.5] {
                    let moved = [0, 1, 2]
                        .map(|i| Screw::new(set[i].angle, set[i].slide + lambda * free_slides[i]));
                    let res = residual4(&product(&lines, moved), &m);
                    assert!(res < 1e-9, "case {case}: lambda {lambda}: {res:e}");
                }
                // A translation off the plane of the joint axes cannot be reached.
                let r1 = rot(&n[0], set[0].angle);
                let normal = n[0].cross(&(r1 * n[1])).normalize();
                let mut off = m;
                for k in 0..3 {
                    off[(k, 3)] += 1e-3 * normal[k];
                }
                let off_t = iso(&off);
                let off_out = solver.decompose(&off_t);
                match &off_out {
                    // The nearest trades a little rotation for the translation: at most the
                    // offset.
                    GeneralizedDual::Unreachable { residual, .. } => {
                        off_unreachable += 1;
                        assert!(*residual > 0.0 && *residual < 1e-3 * 1.01, "{residual:e}")
                    }
                    // Rounding may put the orientation a hair inside, where every translation
                    // is reached with very long slides: two sets (or one double root), each
                    // composing back within the problem's bound, `exact` (4096 eps) times
                    // `GeneralizedDualSolver::scale`, which does not grow with the answer.
                    GeneralizedDual::Regular { .. }
                    | GeneralizedDual::Single { .. }
                    | GeneralizedDual::DoubleRoot { .. } => {
                        off_inside += 1;
                        let bound = solver.tolerances().exact * solver.scale(&off_t);
                        for set in off_out.sets() {
                            let res = residual4(&product(&lines, *set), &off);
                            assert!(
                                res < bound,
                                "case {case}: {res:e} (bound {bound:e}) {set:?}"
                            );
                        }
                    }
                    other => panic!("case {case}: off the plane: {other:?}"),
                }
            }
            // Rounding may leave the orientation a hair inside: two sets that compose back.
            GeneralizedDual::Regular { sets } => {
                for set in sets {
                    let res = residual4(&product(&lines, set), &m);
                    assert!(res < 1e-9, "case {case}: {res:e}");
                }
            }
            other => panic!("case {case}: {other:?}"),
        }
    }
    println!(
        "{seen} double roots; off the plane: {off_unreachable} unreachable, {off_inside} inside"
    );
    assert!(seen > 1_000, "{seen}");
    assert_eq!(off_unreachable + off_inside, seen);
}

#[test]
fn b_stepped_toward_zero() {
    // The diagonal entry b = sin g1 sin g2 sin t1 of equation (6) goes to zero as the middle
    // angle approaches the coplanar configuration; the slides grow (the other root's to about
    // 6e3 here) and still compose back.
    let mut rng = rng(34);
    let mut tally = std::collections::BTreeMap::new();
    for case in 0..200 {
        let lines = random_lines(&mut rng);
        let n = lines.map(|l| l.direction().into_inner());
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let base = [0; 3].map(|_| random_screw(&mut rng));
        for k in 1..=12 {
            let mut known = base;
            known[1].angle = coplanar_a2(&n) + 10f64.powi(-k);
            let m = product(&lines, known);
            let out = solver.decompose(&iso(&m));
            // Built from known screws next to the fold, away from a lock: two roots, one, or
            // the double root; never unreachable, never a lock.
            assert!(
                matches!(
                    out,
                    GeneralizedDual::Regular { .. }
                        | GeneralizedDual::Single { .. }
                        | GeneralizedDual::DoubleRoot { .. }
                ),
                "case {case}, step {k}: {out:?}"
            );
            // Every set composes back within the solver's promised bound (which does not grow
            // with the answer's own slides, up to about 6e3 here next to the double root) and
            // within 1e-11 in the test's own product (largest seen: 1.9e-12).
            let t = iso(&m);
            for set in out.sets() {
                let res = residual4(&product(&lines, *set), &m);
                assert!(res < 1e-11, "case {case}, step {k}: {res:e} {set:?}");
                let res = motion_residual(&solver.compose(*set), &t);
                assert!(
                    solver.is_exact(res, &t),
                    "case {case}, step {k}: {res:e} {set:?}"
                );
            }
            // The known answer, up to the conditioning of the pose at it: the slides along the
            // near-null direction of the Jacobian (det = det[n1, R1 n2, R1 R2 n3]^2, so about
            // eps / sep^2) are unresolved next to the double root; every direction resolved to
            // better than 1e-3 is checked. A double root's family `set + lambda free_slides`
            // is checked at the member nearest the known slides.
            let candidates: Vec<[Screw<f64>; 3]> = match out {
                GeneralizedDual::DoubleRoot { set, free_slides } => {
                    let v = Vector3::from(free_slides);
                    let d = Vector3::from(set.map(|s| s.slide));
                    let lambda = (Vector3::from(known.map(|s| s.slide)) - d).dot(&v);
                    vec![[0, 1, 2].map(|i| Screw::new(set[i].angle, d[i] + lambda * v[i]))]
                }
                ref other => other.sets().to_vec(),
            };
            let found = candidates
                .iter()
                .map(|s| matches_known(&lines, &m, s, &known))
                .collect::<Vec<_>>();
            let Some(u) = found.iter().filter_map(|r| r.as_ref().ok()).min() else {
                panic!("case {case}, step {k}: {known:?} not in {out:?}: {found:?}");
            };
            assert!(*u <= 1, "case {case}, step {k}: {found:?}");
            *tally.entry((k, out.kind().name(), *u)).or_insert(0usize) += 1;
        }
    }
    for ((k, kind, u), count) in &tally {
        println!("step 1e-{k}: {count} {kind}, {u} unresolved");
    }
}

/// The largest wrapped angle difference between two angle triples.
fn angle_gap(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).fold(0.0, |m, i| {
        let d = (a[i] - b[i]).rem_euclid(std::f64::consts::TAU);
        m.max(d.min(std::f64::consts::TAU - d))
    })
}

#[test]
fn both_roots_next_to_the_fold_are_kept_apart() {
    // 1e-9..1e-6 from the coplanar configuration the orientation's two sets are still apart
    // (by more than the 1e-6 at which the solver takes them for one double root), and each is
    // exact with its own slides, some long. The polish of all six variables could carry one
    // set to the other's root: a regular answer holding one root twice (before `unmerge`:
    // 6 of 816 regular answers of 2000 cases built as ACCURACY.md's boundary family, and here
    // a first failure at 3.7e-7 from the fold). Every regular answer's sets must be at least
    // half as far apart as the orientation's.
    let mut rng = rng(36);
    let (mut regular, mut checked) = (0, 0);
    for case in 0..3000 {
        let lines = random_lines(&mut rng);
        let n = lines.map(|l| l.direction().into_inner());
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let davenport = DavenportSolver::new(n).unwrap();
        let mut known = [0; 3].map(|_| random_screw(&mut rng));
        let off = 10f64.powf(rng.random_range(-9.0..-6.0));
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        known[1].angle = coplanar_a2(&n) + sign * off;
        let m = product(&lines, known);
        let t = iso(&m);
        let out = solver.decompose(&t);
        assert!(
            matches!(
                out,
                GeneralizedDual::Regular { .. }
                    | GeneralizedDual::Single { .. }
                    | GeneralizedDual::DoubleRoot { .. }
            ),
            "case {case}: {out:?}"
        );
        for set in out.sets() {
            let res = motion_residual(&solver.compose(*set), &t);
            assert!(solver.is_exact(res, &t), "case {case}: {res:e} {set:?}");
        }
        let Davenport::Regular { sets: orientation } = davenport.decompose(&t.rotation.into())
        else {
            continue;
        };
        let apart = angle_gap(orientation[0], orientation[1]);
        if let GeneralizedDual::Regular { sets } = out {
            regular += 1;
            if apart >= 1e-6 {
                checked += 1;
                let gap = angle_gap(sets[0].map(|s| s.angle), sets[1].map(|s| s.angle));
                assert!(
                    2.0 * gap >= apart,
                    "case {case}, {off:e} off the fold: sets {gap:e} apart, orientation {apart:e}: {sets:?}"
                );
            }
        }
    }
    println!("{regular} regular answers, {checked} with the orientation's sets apart");
    assert!(checked > 500, "{checked}");
}

#[test]
fn gimbal_lock_fixes_the_angle_split_by_the_translation() {
    let mut rng = rng(35);
    for case in 0..2_000 {
        // n3 = n1 and a2 = 0 put joint axes 1 and 3 parallel (R n3 = n1); distinct points.
        let n1 = random_unit(&mut rng);
        let n2 = random_axes(&mut rng, 0.05)[1];
        if n1.cross(&n2).norm() < 0.05 {
            continue;
        }
        let lines = [
            Line::new(n1, random_point(&mut rng, 10.0)).unwrap(),
            Line::new(n2, random_point(&mut rng, 10.0)).unwrap(),
            Line::new(n1, random_point(&mut rng, 10.0)).unwrap(),
        ];
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let mut known = [0; 3].map(|_| random_screw(&mut rng));
        known[1].angle = 0.0;
        let m = product(&lines, known);
        let out = solver.decompose(&iso(&m));
        let GeneralizedDual::GimbalLock(lock) = out else {
            panic!("case {case}: {out:?}");
        };
        assert!(!lock.angle_free);
        let s: f64 = lock.rotation.combination.sign();
        for set in &lock.sets {
            for lambda in [0.0, 3.0] {
                let moved = [0, 1, 2]
                    .map(|i| Screw::new(set[i].angle, set[i].slide + lambda * lock.free_slides[i]));
                let res = residual4(&product(&lines, moved), &m);
                assert!(res < 1e-10, "case {case}: {res:e}");
            }
        }
        // The known split of the angles is one of the two roots, with d1 + s d3 and d2.
        assert!(
            lock.sets.iter().any(|set| {
                angle_distance(set[0].angle, known[0].angle) < 1e-7
                    && angle_distance(set[2].angle, known[2].angle) < 1e-7
                    && (set[0].slide + s * set[2].slide - known[0].slide - s * known[2].slide).abs()
                        < 1e-7
                    && (set[1].slide - known[1].slide).abs() < 1e-7
            }),
            "case {case}: {known:?} not in {:?}",
            lock.sets
        );
    }
}

#[test]
fn gimbal_lock_with_coincident_joint_lines_frees_the_angles() {
    let mut rng = rng(36);
    for case in 0..500 {
        let n1 = random_unit(&mut rng);
        let n2 = random_axes(&mut rng, 0.05)[1];
        if n1.cross(&n2).norm() < 0.05 {
            continue;
        }
        let p1 = random_point(&mut rng, 10.0);
        let lines = [
            Line::new(n1, p1).unwrap(),
            Line::new(n2, random_point(&mut rng, 10.0)).unwrap(),
            Line::new(-n1, p1 + n1 * 3.0).unwrap(),
        ];
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let known = [
            random_screw(&mut rng),
            Screw::new(0.0, 0.0),
            random_screw(&mut rng),
        ];
        let m = product(&lines, known);
        let out = solver.decompose(&iso(&m));
        let GeneralizedDual::GimbalLock(lock) = out else {
            panic!("case {case}: {out:?}");
        };
        assert!(lock.angle_free, "case {case}");
        let s: f64 = lock.rotation.combination.sign();
        assert_eq!(s, -1.0, "n3 = -n1 locks the difference");
        let set = lock.sets[0];
        for third in [0.0, 1.0, -2.5] {
            let angles = lock.rotation.member(third);
            let member = [0, 1, 2].map(|i| Screw::new(angles[i], set[i].slide));
            let res = residual4(&product(&lines, member), &m);
            assert!(res < 1e-10, "case {case}: third {third}: {res:e}");
        }
    }
}

#[test]
fn gimbal_lock_off_the_reachable_translations_is_unreachable() {
    let mut rng = rng(37);
    let n1 = Vector3::new(0.2, -0.3, 1.0).normalize();
    let n2 = Vector3::new(1.0, 0.4, 0.1);
    let lines = [
        Line::new(n1, Vector3::new(1.0, 0.0, 0.0)).unwrap(),
        Line::new(n2, Vector3::new(0.0, 2.0, 0.0)).unwrap(),
        Line::new(n1, Vector3::new(0.0, -1.0, 3.0)).unwrap(),
    ];
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let known = [
        random_screw(&mut rng),
        Screw::new(0.0, 1.0),
        random_screw(&mut rng),
    ];
    let m = product(&lines, known);
    // With k = t - p1 + R p3 along n1, P = Q = 0 in P cos a1 + Q sin a1 = C, and C != 0 here.
    let r = nalgebra::Rotation3::from_matrix_unchecked(Matrix3::from(m.fixed_view::<3, 3>(0, 0)));
    let target = lines[0].point() - r * lines[2].point() + n1 * 5.0;
    let mut off = m;
    for k in 0..3 {
        off[(k, 3)] = target[k];
    }
    let out = solver.decompose(&iso(&off));
    let GeneralizedDual::Unreachable { nearest, residual } = out else {
        panic!("{out:?}");
    };
    assert!(residual > 1e-3, "{residual:e}");
    assert!((residual4(&product(&lines, nearest), &off) - residual).abs() < 1e-9);
}

#[test]
fn intersecting_lines_are_a_wrist_with_slides() {
    // All three lines through one point (zero link lengths).
    let mut rng = rng(38);
    for case in 0..2_000 {
        let c = random_point(&mut rng, 10.0);
        let lines = random_axes(&mut rng, 0.05).map(|n| Line::new(n, c).unwrap());
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let known = [0; 3].map(|_| random_screw(&mut rng));
        let m = product(&lines, known);
        let out = solver.decompose(&iso(&m));
        let GeneralizedDual::Regular { sets } = out else {
            panic!("case {case}: {out:?}");
        };
        for set in &sets {
            assert!(residual4(&product(&lines, *set), &m) < 1e-10, "case {case}");
        }
        assert!(sets.iter().any(|s| same(s, &known, 1e-7)), "case {case}");
    }
}

#[test]
fn parallel_consecutive_lines_are_rejected() {
    let p = Vector3::new(0.0, 1.0, 0.0);
    let lines = [
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::new(0.0, 0.0, -2.0), p).unwrap(),
        Line::new(Vector3::x(), p).unwrap(),
    ];
    let err = GeneralizedDualSolver::new(lines).unwrap_err();
    assert!(matches!(err, Error::ParallelAxes { first: 0, .. }), "{err}");
    let lines = [
        lines[2],
        lines[0],
        Line::new(Vector3::z() * 1e-3, p).unwrap(),
    ];
    let err = GeneralizedDualSolver::new(lines).unwrap_err();
    assert!(matches!(err, Error::ParallelAxes { first: 1, .. }), "{err}");
}

#[test]
fn bad_transforms_are_refused() {
    let lines = [
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::x(), Vector3::y()).unwrap(),
        Line::new(Vector3::z(), Vector3::x()).unwrap(),
    ];
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let mut m = Matrix4::<f64>::identity();
    m[(3, 0)] = 0.5;
    assert!(matches!(
        solver.decompose_matrix(&m),
        Err(Error::NotHomogeneous { .. })
    ));
    let mut m = Matrix4::<f64>::identity();
    m[(1, 3)] = f64::NAN;
    assert!(matches!(
        solver.decompose_matrix(&m),
        Err(Error::NonFinite { .. })
    ));
    let mut m = Matrix4::<f64>::identity();
    m[(0, 0)] = 2.0;
    assert!(matches!(
        solver.decompose_matrix(&m),
        Err(Error::NotOrthonormal { .. })
    ));
}

/// Follows a trajectory of known screws with `continuity::follow_dual` from its first frame and
/// returns the outcome kinds met; every frame composes back and no step jumps.
fn follow_trajectory(
    lines: [Line<f64>; 3],
    truth: impl Fn(f64) -> [Screw<f64>; 3],
    step_bound: f64,
) -> Vec<&'static str> {
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let mut prev = truth(0.0);
    let mut kinds = vec![];
    for k in 0..=200 {
        let t = f64::from(k) / 200.0;
        let pose = solver.compose(truth(t));
        let d = solver.decompose(&pose);
        kinds.push(d.kind().name());
        let next = dual_euler::continuity::follow_dual(&solver, &pose, prev, &d);
        let res = motion_residual(&solver.compose(next), &pose);
        assert!(
            res < 1e-9,
            "t = {t}: {next:?} composes back to {res:e} ({d:?})"
        );
        let jump = (0..3).fold(0.0f64, |m, i| {
            m.max((next[i].angle - prev[i].angle).abs())
                .max((next[i].slide - prev[i].slide).abs())
        });
        assert!(
            jump < step_bound,
            "t = {t}: jump {jump} from {prev:?} to {next:?} ({d:?})"
        );
        prev = next;
    }
    kinds
}

#[test]
fn follow_dual_through_a_lock_with_coincident_lines_and_through_a_double_root() {
    // Joint lines 1 and 3 coincide at a2 = 0: every split of a1 + a3 and of d1 + d3 is exact.
    let lines = [
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::x(), Vector3::new(0.0, 0.0, 1.0)).unwrap(),
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
    ];
    let truth = |t: f64| {
        [
            Screw::new(0.3 + t, 0.2 + t),
            Screw::new(t - 0.5, 0.1),
            Screw::new(1.0 - t, -t),
        ]
    };
    let kinds = follow_trajectory(lines, truth, 0.05);
    assert_eq!(kinds[100], "gimbal_lock", "{:?}", &kinds[95..105]);
    // Non-orthogonal axes: the joint axes are coplanar (a double root, singular slides) where
    // det[n1, n2, R_n2(a2) n3] = 0 away from a lock; found here by bisection.
    let (n1, n2, n3) = (
        Vector3::z(),
        Vector3::new(1.0, 0.0, 0.5).normalize(),
        Vector3::new(0.2, 0.6, 0.8).normalize(),
    );
    let f = |a: f64| {
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(n2), a);
        n1.dot(&n2.cross(&(r * n3)))
    };
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for k in 0..3600 {
        let (a, b) = (f64::from(k) * 1e-3 * 1.75, f64::from(k + 1) * 1e-3 * 1.75);
        if f(a) * f(b) < 0.0 {
            (lo, hi) = (a, b);
            break;
        }
    }
    assert!(hi > lo, "a sign change of the determinant");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let star = 0.5 * (lo + hi);
    let lines = [
        Line::new(n1, Vector3::new(0.1, 0.0, 0.0)).unwrap(),
        Line::new(n2, Vector3::new(0.0, 0.3, 1.0)).unwrap(),
        Line::new(n3, Vector3::new(1.0, 0.0, 0.0)).unwrap(),
    ];
    let truth = |t: f64| {
        [
            Screw::new(0.3 + t, 0.2 + t),
            Screw::new(star + 0.4 * (t - 0.5), 0.1 * t),
            Screw::new(1.0 - t, 0.5 - t),
        ]
    };
    let kinds = follow_trajectory(lines, truth, 0.05);
    assert!(
        kinds.contains(&"double_root"),
        "the trajectory meets the double root: {:?}",
        &kinds[95..105]
    );
}
