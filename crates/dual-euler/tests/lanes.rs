//! The vector kernels of the per-item batch entry points (`batch::*_each`, `batch::Kernels`):
//! on every instruction set the CPU has, every kind and every angle is the scalar path's, bit
//! for bit, on random and near-degenerate inputs (gimbal lock exactly and 1e-12..1e-4 from it,
//! the fold of Davenport reachability, matrices that need projecting, non-rotations, non-finite
//! entries); invalid items get `Kind::Invalid` and NaN without disturbing the others; regular
//! answers compose back.
//!
//! `DUAL_EULER_LANES_N` sets the number of inputs per family (default 4000; the study
//! runs 1e7 in all: `DUAL_EULER_LANES_N=400000 cargo test --release --test lanes`).
mod common;

use common::*;
use dual_euler::batch::{self, Isa, Kernels, Kind};
use dual_euler::{Convention, Davenport, DavenportSolver, EulerAngles, Tolerances};
use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::rngs::StdRng;

fn per_family() -> usize {
    std::env::var("DUAL_EULER_LANES_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4000)
}

/// Whether the machine has `isa`, detected here (`is_x86_feature_detected!`), independently of
/// the library's `Isa::is_available`: the instruction sets the kernels need (AVX2 with FMA;
/// AVX-512 F, VL and DQ), nothing beyond the baseline off x86-64.
fn machine_has(isa: Isa) -> bool {
    match isa {
        Isa::Baseline => true,
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma"),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => {
            std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512vl")
                && std::is_x86_feature_detected!("avx512dq")
        }
        #[cfg(not(target_arch = "x86_64"))]
        _ => false,
    }
}

/// The kernels of every instruction set the machine has. Fails when the machine has one that is
/// not run (the library's detection, or this list, dropping it); the ones the machine lacks are
/// skipped, and named.
fn kernels() -> Vec<Kernels> {
    let k: Vec<Kernels> = Isa::ALL.into_iter().filter_map(Kernels::new).collect();
    let run: Vec<Isa> = k.iter().map(Kernels::isa).collect();
    for isa in Isa::ALL {
        if machine_has(isa) {
            assert!(
                run.contains(&isa),
                "the machine has {} but its kernels are not run (run: {run:?})",
                isa.name()
            );
        } else {
            assert!(
                !run.contains(&isa),
                "{} run without the machine having it",
                isa.name()
            );
            eprintln!("lanes: skipped {}: the machine lacks it", isa.name());
        }
    }
    assert_eq!(run[0], Isa::Baseline);
    k
}

#[test]
fn every_instruction_set_of_the_machine_is_run() {
    let run: Vec<&str> = kernels().iter().map(|k| k.isa().name()).collect();
    let skipped: Vec<&str> = Isa::ALL
        .into_iter()
        .filter(|i| !machine_has(*i))
        .map(Isa::name)
        .collect();
    println!("lanes: instruction sets run: {run:?}; skipped (the machine lacks them): {skipped:?}");
    assert_eq!(
        run.len(),
        Isa::ALL.iter().filter(|i| machine_has(**i)).count()
    );
}

fn row_major<T: RealField + Copy>(m: &Matrix3<T>) -> [T; 9] {
    std::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// A rotation `R_n1(a) R_n2(b) R_n3(c)` with `b` at `offset` from a lock of the sequence.
fn near_lock(conv: Convention, g: &mut StdRng, offset: f64) -> Rotation3<f64> {
    let lock = if conv.is_proper() {
        if g.random::<bool>() {
            0.0
        } else {
            std::f64::consts::PI
        }
    } else if g.random::<bool>() {
        std::f64::consts::FRAC_PI_2
    } else {
        -std::f64::consts::FRAC_PI_2
    };
    let sign = if g.random::<bool>() { 1.0 } else { -1.0 };
    conv.compose([random_angle(g), lock + sign * offset, random_angle(g)])
}

/// The families of matrices every kernel is checked on, as f64 row-major matrices.
fn matrices(conv: Convention, n: usize, seed: u64) -> Vec<[f64; 9]> {
    let mut g = rng(seed);
    let mut out = Vec::with_capacity(8 * n);
    for _ in 0..n {
        out.push(row_major(random_rotation(&mut g).matrix()));
    }
    for e in [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
        for _ in 0..n / 4 {
            out.push(row_major(near_lock(conv, &mut g, e).matrix()));
        }
    }
    for _ in 0..n / 4 {
        // Orthonormal within the tolerance, not to rounding: projected by the scalar path.
        let mut m = *random_rotation(&mut g).matrix();
        m[(g.random_range(0..3), g.random_range(0..3))] += g.random_range(-1e-9..1e-9);
        out.push(row_major(&m));
        // Exactly at the rounding threshold's neighbourhood.
        let mut m = *random_rotation(&mut g).matrix();
        m[(0, 0)] += g.random_range(-1e-13..1e-13);
        out.push(row_major(&m));
        // Not a rotation: reflected, scaled, non-finite.
        let m = random_rotation(&mut g).matrix() * -1.0;
        out.push(row_major(&m));
        out.push(row_major(&(random_rotation(&mut g).matrix() * 1.1)));
        let mut m = row_major(random_rotation(&mut g).matrix());
        m[g.random_range(0..9)] =
            [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][g.random_range(0..3)];
        out.push(m);
    }
    out
}

fn same_bits<T: RealField + Copy + Into<f64>>(a: &[[T; 3]; 2], b: &[[T; 3]; 2]) -> bool {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| (*x).into().to_bits() == (*y).into().to_bits())
}

fn euler_reference<T: RealField + Copy>(
    conv: Convention,
    m: &[T; 9],
    tol: &Tolerances<T>,
) -> Option<([[T; 3]; 2], Kind)> {
    let e = conv
        .decompose_matrix(&Matrix3::from_row_slice(m), tol)
        .ok()?;
    Some(match e {
        EulerAngles::Regular { primary, alternate } => ([primary, alternate], Kind::Regular),
        EulerAngles::GimbalLock(l) => ([l.representative; 2], Kind::GimbalLock),
    })
}

/// Runs every kernel on `input` and compares each item with the scalar path.
fn check_euler<T: RealField + Copy + Into<f64>>(
    conv: Convention,
    input: &[[T; 9]],
    tol: &Tolerances<T>,
) -> [usize; 3] {
    let n = input.len();
    let mut counts = [0; 3];
    for k in kernels() {
        let mut out = vec![[[T::zero(); 3]; 2]; n];
        let mut kinds = vec![Kind::Regular; n];
        k.euler_each(conv, input, tol, &mut out, &mut kinds)
            .unwrap();
        // The primary-only output (`[T; 3]` per item) holds the same kinds and first sets.
        let mut primary = vec![[T::zero(); 3]; n];
        let mut primary_kinds = vec![Kind::Regular; n];
        k.euler_each(conv, input, tol, &mut primary, &mut primary_kinds)
            .unwrap();
        assert_eq!(primary_kinds, kinds, "{conv} {:?}", k.isa());
        for i in 0..n {
            let (p, o) = ([primary[i]; 2], [out[i][0]; 2]);
            assert!(same_bits(&p, &o), "{conv} {:?} item {i}", k.isa());
        }
        counts = [0; 3];
        for i in 0..n {
            match euler_reference(conv, &input[i], tol) {
                Some((sets, kind)) => {
                    assert_eq!(kinds[i], kind, "{conv} {:?} item {i}", k.isa());
                    assert!(
                        same_bits(&out[i], &sets),
                        "{conv} {:?} item {i}: {:?} vs {:?}",
                        k.isa(),
                        out[i].map(|s| s.map(Into::into)),
                        sets.map(|s| s.map(Into::into))
                    );
                    counts[(kind == Kind::GimbalLock) as usize] += 1;
                }
                None => {
                    assert_eq!(kinds[i], Kind::Invalid, "{conv} {:?} item {i}", k.isa());
                    assert!(out[i].iter().flatten().all(|x| (*x).into().is_nan()));
                    counts[2] += 1;
                }
            }
        }
    }
    counts
}

#[test]
fn euler_matrices_match_the_scalar_path_bit_for_bit() {
    let tol = Tolerances::default();
    let mut totals = [0; 3];
    for (c, conv) in Convention::all().into_iter().enumerate() {
        let input = matrices(conv, per_family() / 8, c as u64);
        let counts = check_euler(conv, &input, &tol);
        // Every family is present: regular, gimbal lock, invalid.
        assert!(counts.iter().all(|&k| k > 0), "{conv}: {counts:?}");
        totals = std::array::from_fn(|k| totals[k] + counts[k]);
        // SciPy's looser lock tolerance moves the kind boundary: the kernels follow.
        check_euler(conv, &input, &Tolerances::scipy());
    }
    eprintln!("euler matrices: regular, gimbal_lock, invalid = {totals:?}");
}

#[test]
fn euler_f32_matches_the_scalar_path_bit_for_bit() {
    let tol = Tolerances::<f32>::default();
    for (c, conv) in Convention::all().into_iter().enumerate() {
        let input: Vec<[f32; 9]> = matrices(conv, per_family() / 16, 100 + c as u64)
            .iter()
            .map(|m| m.map(|x| x as f32))
            .collect();
        let counts = check_euler(conv, &input, &tol);
        assert!(counts[0] > 0 && counts[2] > 0, "{conv}: {counts:?}");
    }
}

#[test]
fn regular_answers_compose_back() {
    let tol = Tolerances::default();
    for conv in Convention::all() {
        let input = matrices(conv, 400, 7);
        let mut out = vec![[[0.0; 3]; 2]; input.len()];
        let mut kinds = vec![Kind::Regular; input.len()];
        batch::euler_each(conv, &input, &tol, &mut out, &mut kinds).unwrap();
        let mut regular = 0;
        for i in 0..input.len() {
            if kinds[i] != Kind::Regular {
                continue;
            }
            regular += 1;
            let m = Matrix3::from_row_slice(&input[i]);
            let exact = dual_euler::rotation::check_rotation(&m, &tol).unwrap();
            // A matrix decomposed as given is a rotation only to within its deviation.
            let bound = 1e-14 + 2.0 * dual_euler::rotation::orthonormality_deviation(&m);
            for set in out[i] {
                let r = residual(&conv.compose(set), &exact);
                assert!(r < bound, "{conv} {i}: {r:e} > {bound:e}");
            }
        }
        assert!(regular > 400, "{conv}: {regular}");
    }
}

#[test]
fn euler_quaternions_match_the_scalar_path_bit_for_bit() {
    let tol = Tolerances::default();
    for (c, conv) in Convention::all().into_iter().enumerate() {
        let mut g = rng(200 + c as u64);
        let n = per_family() / 8;
        let mut qs: Vec<[f64; 4]> = Vec::new();
        let mut push = |q: &Quaternion<f64>| qs.push([q.i, q.j, q.k, q.w]);
        for _ in 0..n {
            push(random_quaternion(&mut g).quaternion());
        }
        for e in [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
            for _ in 0..n / 4 {
                let r = near_lock(conv, &mut g, e);
                push(UnitQuaternion::from_rotation_matrix(&r).quaternion());
            }
        }
        for _ in 0..n / 4 {
            let q = *random_quaternion(&mut g).quaternion();
            push(&(q * (1.0 + g.random_range(-1e-6..1e-6))));
            push(&(q * 1.5));
            push(&Quaternion::new(f64::NAN, q.i, q.j, q.k));
        }
        for scalar_first in [false, true] {
            let input: Vec<[f64; 4]> = if scalar_first {
                qs.iter().map(|q| [q[3], q[0], q[1], q[2]]).collect()
            } else {
                qs.clone()
            };
            let mut seen = [0; 3];
            for k in kernels() {
                let len = input.len();
                let mut out = vec![[[0.0; 3]; 2]; len];
                let mut kinds = vec![Kind::Regular; len];
                k.euler_quaternions_each(conv, &input, scalar_first, &tol, &mut out, &mut kinds)
                    .unwrap();
                let mut primary = vec![[0.0; 3]; len];
                let mut primary_kinds = vec![Kind::Regular; len];
                k.euler_quaternions_each(
                    conv,
                    &input,
                    scalar_first,
                    &tol,
                    &mut primary,
                    &mut primary_kinds,
                )
                .unwrap();
                assert_eq!(primary_kinds, kinds, "{conv} {:?}", k.isa());
                for i in 0..len {
                    let (p, o) = ([primary[i]; 2], [out[i][0]; 2]);
                    assert!(same_bits(&p, &o), "{conv} {:?} {i}", k.isa());
                }
                for i in 0..len {
                    let [x, y, z, w] = qs[i];
                    let q = Quaternion::new(w, x, y, z);
                    match conv.decompose_quaternion_checked(&q, &tol) {
                        Ok(e) => {
                            let (sets, kind) = match e {
                                EulerAngles::Regular { primary, alternate } => {
                                    ([primary, alternate], Kind::Regular)
                                }
                                EulerAngles::GimbalLock(l) => {
                                    ([l.representative; 2], Kind::GimbalLock)
                                }
                            };
                            assert_eq!(kinds[i], kind, "{conv} {:?} {i}", k.isa());
                            assert!(same_bits(&out[i], &sets), "{conv} {:?} {i}", k.isa());
                            seen[(kind == Kind::GimbalLock) as usize] += 1;
                        }
                        Err(_) => {
                            assert_eq!(kinds[i], Kind::Invalid);
                            seen[2] += 1;
                        }
                    }
                }
            }
            assert!(seen.iter().all(|&s| s > 0), "{conv}: {seen:?}");
        }
    }
}

/// What the batch entry points store for a Davenport answer: both slots, kind, residual.
fn davenport_parts<T: RealField + Copy>(d: Davenport<T>) -> ([[T; 3]; 2], Kind, T) {
    let kind = d.kind();
    match d {
        Davenport::Regular { sets } => (sets, kind, T::zero()),
        Davenport::DoubleRoot { set } => ([set; 2], kind, T::zero()),
        Davenport::GimbalLock(l) => ([l.representative; 2], kind, l.residual),
        Davenport::Unreachable { nearest, residual } => ([nearest; 2], kind, residual),
    }
}

fn davenport_reference<T: RealField + Copy>(
    s: &DavenportSolver<T>,
    m: &[T; 9],
) -> Option<([[T; 3]; 2], Kind, T)> {
    Some(davenport_parts(
        s.decompose_matrix(&Matrix3::from_row_slice(m)).ok()?,
    ))
}

type DavenportRun<'a, T, I> = &'a dyn Fn(&Kernels, &[I], &mut [[[T; 3]; 2]], &mut [Kind], &mut [T]);

/// Every kernel's Davenport answers (`run`) against the scalar path (`reference`, `None` for an
/// invalid item), bit for bit; the kinds seen.
fn davenport_kernels_match<T: RealField + Copy + Into<f64>, I>(
    input: &[I],
    run: DavenportRun<'_, T, I>,
    reference: impl Fn(&I) -> Option<([[T; 3]; 2], Kind, T)>,
    label: &str,
    kinds_seen: &mut std::collections::BTreeMap<&'static str, usize>,
) {
    for k in kernels() {
        let len = input.len();
        let mut out = vec![[[T::zero(); 3]; 2]; len];
        let mut kinds = vec![Kind::Regular; len];
        let mut res = vec![T::zero(); len];
        run(&k, input, &mut out, &mut kinds, &mut res);
        for i in 0..len {
            let res_i: f64 = res[i].into();
            match reference(&input[i]) {
                Some((sets, kind, r)) => {
                    assert_eq!(kinds[i], kind, "{label} {:?} {i}", k.isa());
                    assert!(same_bits(&out[i], &sets), "{label} {:?} {i}", k.isa());
                    assert_eq!(res_i.to_bits(), r.into().to_bits(), "{label} {i}");
                    *kinds_seen.entry(kind.name()).or_insert(0) += 1;
                }
                None => {
                    assert_eq!(kinds[i], Kind::Invalid, "{label} {i}");
                    assert!(res_i.is_nan());
                    *kinds_seen.entry("invalid").or_insert(0) += 1;
                }
            }
        }
    }
}

/// Davenport angles of row-major matrices through every kernel against the scalar path.
fn davenport_matrices_match<T: RealField + Copy + Into<f64>>(
    solver: &DavenportSolver<T>,
    input: &[[T; 9]],
    label: &str,
    kinds_seen: &mut std::collections::BTreeMap<&'static str, usize>,
) {
    let run: DavenportRun<'_, T, [T; 9]> =
        &|k, input, out, kinds, res| k.davenport_each(solver, input, out, kinds, res).unwrap();
    let reference = |m: &[T; 9]| davenport_reference(solver, m);
    davenport_kernels_match(input, run, reference, label, kinds_seen);
}

/// Every kind in `kinds` was seen.
fn assert_seen(kinds_seen: &std::collections::BTreeMap<&'static str, usize>, kinds: &[&str]) {
    for kind in kinds {
        assert!(
            kinds_seen.get(kind).copied().unwrap_or(0) > 0,
            "{kind}: {kinds_seen:?}"
        );
    }
}

#[test]
fn davenport_matches_the_scalar_path_bit_for_bit() {
    let mut g = rng(300);
    let mut kinds_seen = std::collections::BTreeMap::new();
    for case in 0..16 {
        // Proper Euler axes, general axes, nearly parallel (ill-conditioned) axes, and axes with
        // `n1.n2 = n2.n3 = 0` exactly (SciPy's; proper ZYZ), whose second set is the first's
        // half turns.
        let axes = match case % 4 {
            0 => {
                let n1 = random_unit(&mut g);
                let n2 = n1.cross(&random_unit(&mut g)).normalize();
                [n1, n2, n1]
            }
            1 => random_axes(&mut g, 0.2),
            2 => random_axes(&mut g, 0.01),
            _ if case % 8 == 3 => [Vector3::z(), Vector3::x(), Vector3::new(0.0, 0.6, 0.8)],
            _ => [Vector3::z(), Vector3::y(), Vector3::z()],
        };
        // Both frames: the extrinsic sets are stored in the reverse order.
        let solver = if (case / 4) % 2 == 0 {
            DavenportSolver::new(axes).unwrap()
        } else {
            DavenportSolver::extrinsic(axes).unwrap()
        };
        let n = per_family() / 4;
        let mut input = Vec::new();
        for _ in 0..n {
            input.push(row_major(random_rotation(&mut g).matrix()));
        }
        for e in [0.0, 1e-12, 1e-8, 1e-4] {
            for _ in 0..n / 8 {
                // Near a lock (R n3 = +-n1): a2 at the axes' lock angle plus e.
                let set = [
                    random_angle(&mut g),
                    random_angle(&mut g),
                    random_angle(&mut g),
                ];
                let r = solver.compose(set);
                let pull = Rotation3::rotation_between(&(r * axes[2]), &axes[0])
                    .unwrap_or_else(Rotation3::identity);
                let tilt = Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_normalize(random_unit(&mut g)),
                    e,
                );
                input.push(row_major((tilt * pull * r).matrix()));
            }
        }
        for _ in 0..n / 4 {
            let mut m = *random_rotation(&mut g).matrix();
            m[(1, 2)] += 1e-9;
            input.push(row_major(&m));
            input.push(row_major(&(random_rotation(&mut g).matrix() * -1.0)));
            let mut m = row_major(random_rotation(&mut g).matrix());
            m[4] = f64::NAN;
            input.push(m);
        }
        davenport_matrices_match(&solver, &input, &format!("case {case}"), &mut kinds_seen);
        // The same inputs in f32, on f32 lanes.
        let axes32 = axes.map(|a| a.map(|x| x as f32));
        let solver32 = if case % 2 == 0 {
            DavenportSolver::new(axes32).unwrap()
        } else {
            DavenportSolver::extrinsic(axes32).unwrap()
        };
        let input32: Vec<[f32; 9]> = input.iter().map(|m| m.map(|x| x as f32)).collect();
        let label = format!("f32 case {case}");
        davenport_matrices_match(&solver32, &input32, &label, &mut kinds_seen);
    }
    eprintln!("davenport kinds: {kinds_seen:?}");
    assert_seen(&kinds_seen, &["regular", "gimbal_lock", "invalid"]);
}

#[test]
fn davenport_quaternions_match_the_scalar_path_bit_for_bit() {
    let mut g = rng(301);
    let mut kinds_seen = std::collections::BTreeMap::new();
    for case in 0..6 {
        let axes = match case % 3 {
            0 => [Vector3::z(), Vector3::x(), Vector3::z()],
            1 => random_axes(&mut g, 0.2),
            _ => random_axes(&mut g, 0.01),
        };
        let solver = if case % 2 == 0 {
            DavenportSolver::new(axes).unwrap()
        } else {
            DavenportSolver::extrinsic(axes).unwrap()
        };
        let mut input: Vec<[f64; 4]> = Vec::new();
        for i in 0..per_family() / 2 {
            let u = if i % 5 == 0 {
                // Next to or at a lock: a2 at the axes' lock angle plus 0, 1e-12 .. 1e-4.
                let r = solver.compose([random_angle(&mut g), 0.0, random_angle(&mut g)]);
                let pull = Rotation3::rotation_between(&(r * axes[2]), &axes[0])
                    .unwrap_or_else(Rotation3::identity);
                let e = [0.0, 1e-12, 1e-8, 1e-4][(i / 5) % 4];
                let tilt = Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_normalize(random_unit(&mut g)),
                    e,
                );
                UnitQuaternion::from_rotation_matrix(&(tilt * pull * r))
            } else {
                UnitQuaternion::from_rotation_matrix(&random_rotation(&mut g))
            };
            let q = [u.i, u.j, u.k, u.w];
            // Unit within the tolerance but not to rounding (the scalar path), not unit,
            // not finite.
            let scale = match i % 7 {
                1 => 1.0 + 1e-9,
                2 => 1.1,
                _ => 1.0,
            };
            let mut q = q.map(|x| x * scale);
            if i % 11 == 3 {
                q[2] = f64::NAN;
            }
            input.push(q);
        }
        for scalar_first in [false, true] {
            let input: Vec<[f64; 4]> = if scalar_first {
                input.iter().map(|q| [q[3], q[0], q[1], q[2]]).collect()
            } else {
                input.clone()
            };
            let run: DavenportRun<'_, f64, [f64; 4]> = &|k, input, out, kinds, res| {
                k.davenport_quaternions_each(&solver, input, scalar_first, out, kinds, res)
                    .unwrap()
            };
            let reference = |q: &[f64; 4]| {
                let [w, x, y, z] = if scalar_first {
                    *q
                } else {
                    [q[3], q[0], q[1], q[2]]
                };
                let q = Quaternion::new(w, x, y, z);
                let u =
                    dual_euler::rotation::check_unit_quaternion(&q, solver.tolerances()).ok()?;
                Some(davenport_parts(solver.decompose_quaternion(&u)))
            };
            let label = format!("quaternions case {case} {scalar_first}");
            davenport_kernels_match(&input, run, reference, &label, &mut kinds_seen);
        }
    }
    eprintln!("davenport quaternion kinds: {kinds_seen:?}");
    assert_seen(&kinds_seen, &["regular", "gimbal_lock", "invalid"]);
}

#[test]
fn one_bad_item_changes_nothing_else() {
    let conv = Convention::parse("ZXZ").unwrap();
    let tol = Tolerances::default();
    let good: Vec<[f64; 9]> = matrices(conv, 800, 9)
        .into_iter()
        .filter(|m| euler_reference(conv, m, &tol).is_some())
        .collect();
    let mut bad = good.clone();
    bad[123][4] = f64::NAN;
    let run = |input: &[[f64; 9]]| {
        let mut out = vec![[[0.0; 3]; 2]; input.len()];
        let mut kinds = vec![Kind::Regular; input.len()];
        batch::euler_each(conv, input, &tol, &mut out, &mut kinds).unwrap();
        (out, kinds)
    };
    let (a, ka) = run(&good);
    let (b, kb) = run(&bad);
    assert_eq!(kb[123], Kind::Invalid);
    for i in (0..good.len()).filter(|&i| i != 123) {
        assert_eq!(ka[i], kb[i]);
        assert!(same_bits(&a[i], &b[i]));
    }
    // The stop-at-the-first-error entry point names it.
    let mut out = vec![[[0.0; 3]; 2]; bad.len()];
    let mut kinds = vec![Kind::Regular; bad.len()];
    let err = batch::euler(conv, &bad, &tol, &mut out, &mut kinds).unwrap_err();
    assert_eq!(err.0, 123);
    assert!(
        matches!(err.1, dual_euler::Error::NonFinite { index: 4, .. }),
        "{:?}",
        err.1
    );
}

#[test]
fn lengths_are_checked() {
    let conv = Convention::parse("ZXZ").unwrap();
    let input = vec![[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 3];
    let mut out = vec![[[0.0; 3]; 2]; 2];
    let mut kinds = vec![Kind::Regular; 3];
    let e = batch::euler_each(conv, &input, &Tolerances::default(), &mut out, &mut kinds);
    assert!(matches!(
        e,
        Err(dual_euler::Error::LengthMismatch { what: "out", .. })
    ));
}

#[test]
fn the_best_kernels_are_available() {
    let best = Kernels::best();
    assert!(best.isa().is_available());
    assert_eq!(Kernels::new(best.isa()), Some(best));
    let _ = Vector3::<f64>::zeros();
}
