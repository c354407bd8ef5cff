//! The properties every fuzz target checks, as functions of the raw input bytes: no panic, and
//! every solution an entry point returns composes back within the documented bound. The fuzz
//! targets in `fuzz/` call these; `tests/replay.rs` replays the kept corpora through them.
//!
//! Bounds (documented in ACCURACY.md):
//! - rotations: `residual <= 8 dev + 1e-13`, where `dev` is the input's orthonormality deviation
//!   (inputs are accepted up to `dev = 1e-6`, and an accepted matrix is decomposed as given);
//! - rigid motions and 3C poses with lengths up to [`DOMAIN`] (`1e12`; beyond it only totality is
//!   checked): residual `<= 1e-7 * scale` with `scale = 1 + |t| + sum |p_i|`
//!   (lengths of the translation and of the lines' points or links), plus the rotation term above
//!   times `scale`. The `1e-7` is the worst case next to parallel axes (about
//!   `4 sqrt(eps)`, see the docs of `dual_euler::screw`); away from them the residual is
//!   rounding.

use dual_euler::batch::{Isa, Kernels, Kind};
use dual_euler::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use dual_euler::rotation::{orthonormality_deviation, residual};
use dual_euler::screw::{
    DualZxz, Line, Screw, check_rigid, compose_dual_zxz, dual_zxz, motion_residual,
};
use dual_euler::three_c::{Joints, Link, ThreeC};
use dual_euler::{Convention, Davenport, DavenportSolver, Tolerances};
use nalgebra::{Isometry3, Matrix3, Matrix4, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// Reads numbers from the fuzzer's bytes; past the end it yields zeros.
pub struct Reader<'a> {
    data: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// One byte.
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    /// Any f64 bit pattern: NaN, infinities, subnormals and negative zero included.
    pub fn raw(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.byte();
        }
        f64::from_le_bytes(b)
    }

    /// A finite value in [-1, 1] from two bytes, or (one time in eight) a raw value.
    pub fn unit(&mut self) -> f64 {
        if self.byte().is_multiple_of(8) {
            return self.raw();
        }
        let v = u16::from_le_bytes([self.byte(), self.byte()]);
        f64::from(v) / 32767.5 - 1.0
    }

    /// A rotation from four values (Gaussian-free, but covering every direction), possibly
    /// perturbed in one entry by a tiny raw amount, as a plain matrix.
    pub fn rotation(&mut self) -> Matrix3<f64> {
        let q = Quaternion::new(self.unit(), self.unit(), self.unit(), self.unit());
        let mut m = if q.norm() > 1e-3 && q.norm().is_finite() {
            UnitQuaternion::from_quaternion(q)
                .to_rotation_matrix()
                .into_inner()
        } else {
            Matrix3::identity()
        };
        match self.byte() % 4 {
            0 => {
                let k = usize::from(self.byte() % 9);
                m[(k / 3, k % 3)] += self.unit() * 1e-7;
            }
            1 => {
                // Snap to an exact signed permutation: gimbal locks and exact double roots.
                m = m.map(|x| x.round());
            }
            _ => {}
        }
        m
    }

    /// A 3-vector of [`Reader::unit`] values times `scale`.
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.unit(), self.unit(), self.unit()) * scale
    }

    /// A length scale: 1, 10, 1e3, 1e6 or 1e-6.
    pub fn scale(&mut self) -> f64 {
        [1.0, 10.0, 1e3, 1e6, 1e-6][usize::from(self.byte() % 5)]
    }
}

fn rotation_bound(m: &Matrix3<f64>) -> f64 {
    8.0 * orthonormality_deviation(m) + 1e-13
}

/// The conditioning term of nearly parallel consecutive axes: rounding is amplified by about
/// `1 / min |n_a x n_b|` (unit axes), so the bound grows by `1e-15 / min |n_a x n_b|`.
fn axes_term(axes: &[Vector3<f64>; 3]) -> f64 {
    let u = axes.map(|a| a / a.amax()).map(|a| a.normalize());
    let s = u[0].cross(&u[1]).norm().min(u[1].cross(&u[2]).norm());
    1e-15 / s
}

/// The exactness bound the library promises for every answer it calls exact
/// (`Tolerances::exact` times the problem's scale, `(1 + length) / min |n_a x n_b|`), computed
/// here from the inputs alone. `size` is `1 + length` with Euclidean norms, at least the
/// library's sum of max-abs coordinates. It does not grow with the answer's own slides.
fn exactness_bound(axes: &[Vector3<f64>; 3], size: f64) -> f64 {
    let u = axes.map(|a| a / a.amax()).map(|a| a.normalize());
    let s = u[0].cross(&u[1]).norm().min(u[1].cross(&u[2]).norm());
    4096.0 * f64::EPSILON * size / s
}

fn check_rotation_sets(
    what: &str,
    sets: &[[f64; 3]],
    compose: impl Fn([f64; 3]) -> Rotation3<f64>,
    m: &Matrix3<f64>,
    extra: f64,
) {
    let bound = rotation_bound(m) + extra;
    for s in sets {
        assert!(
            s.iter().all(|x| x.is_finite()),
            "{what}: non-finite angles {s:?}"
        );
        let r = residual(compose(*s).matrix(), m);
        assert!(
            r <= bound,
            "{what}: residual {r:e} > {bound:e} for {s:?} of {m}"
        );
    }
}

/// Standard Euler angles: a raw or structured matrix and quaternion through every checked entry
/// point of one convention.
pub fn euler(data: &[u8]) {
    let mut r = Reader::new(data);
    let conv = Convention::all()[usize::from(r.byte() % 24)];
    let tol = Tolerances::default();
    let m = if r.byte().is_multiple_of(4) {
        Matrix3::from_fn(|_, _| r.raw())
    } else {
        r.rotation()
    };
    let expected = conv
        .decompose_matrix(&m, &tol)
        .map_or(Kind::Invalid, |e| e.kind());
    same_in_every_kernel("euler", &m, expected, |k, rows, out, kinds| {
        let residuals = vec![0.0; rows.len()];
        k.euler_each(conv, rows, &tol, out, kinds).unwrap();
        residuals
    });
    primary_only_is_the_first_set(conv, &m, &tol);
    if let Ok(e) = conv.decompose_matrix(&m, &tol) {
        let sets: Vec<[f64; 3]> = [Some(e.primary()), e.alternate()]
            .into_iter()
            .flatten()
            .collect();
        check_rotation_sets("euler", &sets, |s| conv.compose(s), &m, 0.0);
    }
    let q = Quaternion::new(r.unit(), r.unit(), r.unit(), r.unit());
    if let Ok(e) = conv.decompose_quaternion_checked(&q, &tol) {
        let uq = UnitQuaternion::new_unchecked(q);
        let target = uq.to_rotation_matrix().into_inner();
        let bound = 8.0 * (q.norm() - 1.0).abs() + 1e-13;
        let res = residual(conv.compose(e.primary()).matrix(), &target);
        assert!(
            res <= bound,
            "euler quaternion: residual {res:e} > {bound:e}"
        );
    }
}

/// The Euler kernels' primary-only output (`[T; 3]` per item) holds the kinds and the first sets
/// of their two-set output, bit for bit, for a block of `m` (long enough for the vector path).
fn primary_only_is_the_first_set(conv: Convention, m: &Matrix3<f64>, tol: &Tolerances<f64>) {
    let rows = vec![core::array::from_fn::<f64, 9, _>(|k| m[(k / 3, k % 3)]); 20];
    for isa in Isa::ALL {
        let Some(k) = Kernels::new(isa) else { continue };
        let (mut both, mut kinds) = (vec![[[0.0; 3]; 2]; 20], vec![Kind::Regular; 20]);
        let (mut primary, mut primary_kinds) = (vec![[0.0; 3]; 20], vec![Kind::Regular; 20]);
        k.euler_each(conv, &rows, tol, &mut both, &mut kinds)
            .unwrap();
        k.euler_each(conv, &rows, tol, &mut primary, &mut primary_kinds)
            .unwrap();
        assert_eq!(kinds, primary_kinds, "euler primary-only kinds ({isa:?})");
        for (b, p) in both.iter().zip(&primary) {
            let bits = |s: &[f64; 3]| s.map(f64::to_bits);
            assert_eq!(bits(&b[0]), bits(p), "euler primary-only set ({isa:?})");
        }
    }
}

/// The batch kernels of every instruction set the CPU has give the baseline kernel's kinds,
/// angles and residuals bit for bit for `m`, alone and at every position of a block of other
/// inputs; and the baseline kernel gives the single-item path's kind (`Invalid` where it fails).
fn same_in_every_kernel(
    what: &str,
    m: &Matrix3<f64>,
    expected: Kind,
    run: impl Fn(&Kernels, &[[f64; 9]], &mut [[[f64; 3]; 2]], &mut [Kind]) -> Vec<f64>,
) {
    let row: [f64; 9] = core::array::from_fn(|k| m[(k / 3, k % 3)]);
    // The input at positions 0, 5 and 66 (across the 64-lane block boundary), among rotations.
    let mut rows: Vec<[f64; 9]> = (0..70)
        .map(|i| {
            let r = nalgebra::Rotation3::from_euler_angles(0.1 * i as f64, 0.2, -0.3);
            core::array::from_fn(|k| r[(k / 3, k % 3)])
        })
        .collect();
    for at in [0, 5, 66] {
        rows[at] = row;
    }
    let answer = |k: &Kernels| {
        let mut out = vec![[[0.0; 3]; 2]; rows.len()];
        let mut kinds = vec![Kind::Regular; rows.len()];
        let residuals = run(k, &rows, &mut out, &mut kinds);
        (out, kinds, residuals)
    };
    type Answer = (Vec<[[f64; 3]; 2]>, Vec<Kind>, Vec<f64>);
    let bits = |(out, kinds, residuals): &Answer| {
        let angles: Vec<u64> = out
            .iter()
            .flatten()
            .flatten()
            .map(|x| x.to_bits())
            .collect();
        let res: Vec<u64> = residuals.iter().map(|x| x.to_bits()).collect();
        (angles, kinds.clone(), res)
    };
    let baseline = answer(&Kernels::new(Isa::Baseline).unwrap());
    for isa in Isa::ALL {
        if let Some(k) = Kernels::new(isa) {
            assert!(
                bits(&answer(&k)) == bits(&baseline),
                "{what}: the {} kernel differs from the baseline on {row:?}",
                isa.name()
            );
        }
    }
    let (_, kinds, _) = &baseline;
    for at in [0, 5, 66] {
        assert!(
            kinds[at] == expected,
            "{what}: kernel kind {} at {at}, single-item kind {}",
            kinds[at],
            expected
        );
    }
}

/// Generalized Euler angles: raw or structured axes (parallel and equal axes included) and
/// rotations, both frames.
pub fn davenport(data: &[u8]) {
    let mut r = Reader::new(data);
    let mode = r.byte();
    let mut axes = [r.vector(1.0), r.vector(1.0), r.vector(1.0)];
    if mode.is_multiple_of(3) {
        axes[2] = axes[0]; // proper Euler axes
    }
    if mode.is_multiple_of(7) {
        axes[1] = axes[0] * r.unit() + Vector3::new(r.unit(), r.unit(), r.unit()) * 1e-9;
    }
    let m = if r.byte().is_multiple_of(8) {
        Matrix3::from_fn(|_, _| r.raw())
    } else {
        r.rotation()
    };
    let extrinsic = mode & 1 == 1;
    let solver = if extrinsic {
        DavenportSolver::extrinsic(axes)
    } else {
        DavenportSolver::new(axes)
    };
    let Ok(solver) = solver else { return };
    let expected = solver
        .decompose_matrix(&m)
        .map_or(Kind::Invalid, |d| d.kind());
    same_in_every_kernel("davenport", &m, expected, |k, rows, out, kinds| {
        let mut residuals = vec![0.0; rows.len()];
        k.davenport_each(&solver, rows, out, kinds, &mut residuals)
            .unwrap();
        residuals
    });
    let Ok(d) = solver.decompose_matrix(&m) else {
        return;
    };
    match d {
        Davenport::Unreachable {
            nearest,
            residual: res,
        } => {
            assert!(res.is_finite() && res > 0.0, "unreachable residual {res}");
            let actual = residual(solver.compose(nearest).matrix(), &m);
            // Reported against the rotation decomposed (the input's nearest when it is not
            // orthonormal to rounding), so it may differ from the input's by about dev.
            let slack = rotation_bound(&m) + 1e-12;
            assert!(
                (actual - res).abs() <= slack,
                "reported {res:e}, actual {actual:e}"
            );
        }
        d => check_rotation_sets(
            &format!("davenport {:?} {:?} {d:?}", solver.axes(), solver.frame()),
            d.sets(),
            |s| solver.compose(s),
            &m,
            // Regular sets meet the closed form's accuracy (ACCURACY.md); degenerate answers
            // (a lock, a double root) are accepted by the exactness predicate, whose bound is
            // recomputed here independently: 4096 eps / min |n_a x n_b|.
            if matches!(d, Davenport::Regular { .. }) {
                axes_term(&axes)
            } else {
                exactness_bound(&axes, 1.0)
            },
        ),
    }
}

/// Lengths (translations, points, link lengths) up to which the residual bounds are promised.
pub const DOMAIN: f64 = 1e12;

fn motion_bound(m: &Matrix3<f64>, scale: f64) -> f64 {
    rotation_bound(m) * scale + 1e-7 * scale
}

/// Dual ZXZ angles and generalized dual Euler angles about three lines.
pub fn screw(data: &[u8]) {
    let mut r = Reader::new(data);
    let scale = r.scale();
    let mode = r.byte();
    let rot = r.rotation();
    let t = r.vector(scale);
    let mut h = Matrix4::identity();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
    h.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    if mode.is_multiple_of(16) {
        let k = usize::from(r.byte() % 16);
        h[(k / 4, k % 4)] = r.raw();
    }
    let tol = Tolerances::default();
    let Ok(motion) = check_rigid(&h, &tol) else {
        return;
    };
    // The translation as accepted (a raw entry may have replaced part of it).
    let t = motion.translation.vector;
    let rot = h.fixed_view::<3, 3>(0, 0).into_owned();
    let size = 1.0 + t.norm();
    let dz = dual_zxz(&motion);
    let sets: Vec<[Screw<f64>; 3]> = match dz {
        DualZxz::Regular { sets } => sets.to_vec(),
        DualZxz::GimbalLock(f) => vec![f.representative],
    };
    for s in sets.into_iter().filter(|_| size <= DOMAIN) {
        let res = motion_residual(&compose_dual_zxz(s), &motion);
        assert!(
            res <= motion_bound(&rot, size),
            "dual zxz: residual {res:e} at size {size:e}: {s:?} of {motion:?} ({dz:?})"
        );
    }
    // Three lines: raw directions, points at the same scale; parallel and intersecting lines.
    let mut dirs = [r.vector(1.0), r.vector(1.0), r.vector(1.0)];
    let mut points = [r.vector(scale), r.vector(scale), r.vector(scale)];
    if mode.is_multiple_of(5) {
        dirs[2] = dirs[0];
    }
    if mode.is_multiple_of(3) {
        points = [points[0]; 3];
    }
    if mode.is_multiple_of(11) {
        dirs[1] = dirs[0] + Vector3::new(r.unit(), r.unit(), r.unit()) * 1e-9;
    }
    let mut lines = [Line::z_axis(); 3];
    for i in 0..3 {
        let Ok(l) = Line::new(dirs[i], points[i]) else {
            return;
        };
        lines[i] = l;
    }
    let Ok(solver) = GeneralizedDualSolver::new(lines) else {
        return;
    };
    let size = 1.0 + t.norm() + points.iter().map(|p| p.norm()).sum::<f64>();
    let out = solver.decompose(&motion);
    check_dual(
        &out,
        |s| solver.compose(s),
        &motion,
        &rot,
        size,
        exactness_bound(&dirs, size),
        &format!("generalized dual {lines:?} {motion:?}"),
    );
    reachable_by_construction(&mut r, &solver, scale);
}

fn check_dual(
    out: &GeneralizedDual<f64>,
    compose: impl Fn([Screw<f64>; 3]) -> Isometry3<f64>,
    target: &Isometry3<f64>,
    rot: &Matrix3<f64>,
    size: f64,
    extra: f64,
    what: &str,
) {
    // The residual bounds hold for lengths up to DOMAIN; beyond, only totality is checked (no
    // panic, no NaN in an exact answer).
    let bounded = size <= DOMAIN;
    if let GeneralizedDual::Unreachable {
        nearest,
        residual: res,
    } = out
    {
        if !bounded {
            return;
        }
        assert!(
            res.is_finite() && *res > 0.0,
            "{what}: unreachable residual {res}"
        );
        let actual = motion_residual(&compose(*nearest), target);
        let slack = rotation_bound(rot) * size + 1e-9 * size;
        assert!(
            (actual - res).abs() <= slack,
            "{what}: reported {res:e}, actual {actual:e}"
        );
        return;
    }
    for s in out.sets() {
        assert!(
            s.iter().all(|x| x.angle.is_finite() && x.slide.is_finite()),
            "{what}: non-finite {s:?} in {out:?}"
        );
        if !bounded {
            continue;
        }
        let res = motion_residual(&compose(*s), target);
        // The exactness bound of the problem (`extra`), plus what an input that is rigid only
        // to the tolerance costs: not the answer's own slides.
        let bound = rotation_bound(rot) * size + extra;
        assert!(
            res <= bound,
            "{what}: residual {res:e} > {bound:e} for {s:?} ({out:?})"
        );
    }
}

/// Poses composed from known screws (angles and slides from the input, the middle angle at or
/// next to a gimbal lock when the lines allow one) are never answered unreachable outside the
/// band around the reachability boundary, where the joint axes are coplanar to within
/// `BOUNDARY_BAND` (`|det[n1, R1 n2, R1 R2 n3]|` at the generating configuration), nor by a kind
/// whose solutions miss the bound.
fn reachable_by_construction(r: &mut Reader, solver: &GeneralizedDualSolver<f64>, scale: f64) {
    let mut known = [0; 3].map(|_| Screw::new(r.unit() * std::f64::consts::PI, r.unit() * scale));
    if r.byte().is_multiple_of(2) {
        // Next to a lock: exactly at it or 1e-12..1e-4 from it, when lines 1 and 3 admit one
        // (n3 = R_n2(phi) (s n1)).
        let l = solver.lines();
        let (n1, n2, n3) = (l[0].direction(), l[1].direction(), l[2].direction());
        let s = if n1.dot(&n2) * n2.dot(&n3) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let (a, b) = (n1.into_inner() * s, n3.into_inner());
        let pa = a - n2.into_inner() * n2.dot(&a);
        let pb = b - n2.into_inner() * n2.dot(&b);
        if (n2.dot(&a) - n2.dot(&b)).abs() < 1e-12 && pa.norm() > 1e-3 {
            // R_n2(lock) n3 = s n1: the angle from pb to pa about n2.
            let lock = n2.dot(&pb.cross(&pa)).atan2(pb.dot(&pa));
            let e = f64::from(r.byte() % 10);
            let delta = if e == 0.0 {
                0.0
            } else {
                10f64.powf(-12.0 + 8.0 * (e - 1.0) / 8.0)
            };
            known[1].angle = lock + delta * r.unit().signum();
        }
    }
    // Only finite screws compose to a pose: `unit` yields a raw value (NaN, an infinity) one
    // time in eight, and a non-finite isometry is no pose (the checked entry points refuse it).
    if !known
        .iter()
        .all(|s| s.angle.is_finite() && s.slide.is_finite())
    {
        return;
    }
    let pose = solver.compose(known);
    let out = solver.decompose(&pose);
    let [l1, l2, l3] = solver.lines();
    let r1 = Rotation3::from_axis_angle(&l1.direction(), known[0].angle);
    let r12 = r1 * Rotation3::from_axis_angle(&l2.direction(), known[1].angle);
    let det = Matrix3::from_columns(&[
        l1.direction().into_inner(),
        r1 * l2.direction().into_inner(),
        r12 * l3.direction().into_inner(),
    ])
    .determinant();
    // The construction's lengths: the pose's translation, the slides and the lines' points
    // (each may be a raw value). Beyond DOMAIN only totality is promised, as in `check_dual`;
    // the checked entry points refuse translations beyond `MAX_LENGTH` (1e100) altogether.
    let size = 1.0
        + pose.translation.vector.norm()
        + known.iter().map(|s| s.slide.abs()).sum::<f64>()
        + [l1, l2, l3].iter().map(|l| l.point().norm()).sum::<f64>();
    if det.abs() > BOUNDARY_BAND && size <= DOMAIN {
        assert!(
            out.is_reachable(),
            "reachable by construction from {known:?} (det {det:e}) answered {out:?}"
        );
    }
}

/// Half-width of the band around the reachability boundary (in `det[n1, R1 n2, R1 R2 n3]`)
/// where an input reachable by construction may be answered unreachable: the fold can't be
/// decided in f64 there (ACCURACY.md).
const BOUNDARY_BAND: f64 = 1e-6;

/// 3C inverse and forward kinematics of a random robot.
pub fn three_c(data: &[u8]) {
    let mut r = Reader::new(data);
    let scale = r.scale();
    let links: [Link<f64>; 3] = [0; 3].map(|_| {
        let alpha = r.unit() * std::f64::consts::PI;
        Link::new(alpha, r.unit() * scale)
    });
    let Ok(robot) = ThreeC::new(links) else {
        return;
    };
    let rot = r.rotation();
    let t = r.vector(scale);
    let mut h = Matrix4::identity();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
    h.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    // Through the checked entry point: non-finite or non-rigid poses are refused there.
    let Ok(ik) = robot.inverse_matrix(&h) else {
        return;
    };
    let Ok(pose) = check_rigid(&h, &Tolerances::default()) else {
        return;
    };
    let rot = pose.rotation.to_rotation_matrix().into_inner();
    let size = 1.0 + pose.translation.vector.norm() + links.iter().map(|l| l.a.abs()).sum::<f64>();
    let fk = |s: [Screw<f64>; 3]| {
        robot.forward(&Joints {
            angles: s.map(|x| x.angle),
            slides: s.map(|x| x.slide),
        })
    };
    let dirs = robot.joint_lines().map(|l| l.direction().into_inner());
    let extra = exactness_bound(&dirs, size);
    check_dual(&ik.outcome, fk, &pose, &rot, size, extra, "3C");
    let joints = Joints {
        angles: [r.raw(), r.unit(), r.unit()],
        slides: [r.unit() * scale, r.raw(), r.unit()],
    };
    // Forward kinematics is total: non-finite joints give a non-finite pose, never a panic.
    let _ = robot.forward(&joints);
}

/// The batch protocol: any bytes as one line; the answer is an object with an id and a status.
pub fn protocol(data: &[u8]) {
    let Ok(line) = std::str::from_utf8(data) else {
        return;
    };
    let answer = dual_euler_cli::protocol::answer_line(line);
    let status = answer["status"].as_str().unwrap_or("");
    assert!(
        matches!(status, "ok" | "unreachable" | "error"),
        "bad status in {answer}"
    );
    assert!(answer.get("id").is_some(), "no id in {answer}");
    // An answer is always serializable (no NaN slipped into JSON).
    assert!(serde_json::to_string(&answer).is_ok());
    // The same bytes as several lines: answered in a block (shared solvers, the slice entry
    // points) exactly as line by line.
    let lines: Vec<&str> = line.split('\n').collect();
    let block = dual_euler_cli::protocol::answer_lines(&lines);
    assert_eq!(block.len(), lines.len());
    for (l, a) in lines.iter().zip(&block) {
        assert_eq!(
            a,
            &dual_euler_cli::protocol::answer_line(l),
            "block answer for {l:?}"
        );
    }
}
