//! Joint coordinate systems from known answers: for every shipped joint and both sides, segment
//! poses made from known joint angles and translations, landmarks placed on the segments, then
//! decomposed; the knee also against the classic Grood-Suntay formulas; mirrored captures
//! giving the same clinical values; missing landmarks; the shoulder through its lock at rest;
//! moments in both bases and the power identity.
#![cfg(feature = "serde")]

use dual_euler::Kind;
use dual_euler::jcs::{Descriptions, ISB_TOML, Joint, Side, moment_components};
use dual_euler::screw::Screw;
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng, rngs::StdRng};
use std::collections::HashMap;

type V = Vector3<f64>;

fn isb() -> Descriptions {
    toml::from_str(ISB_TOML).expect("the shipped descriptions parse")
}

/// Landmarks in each segment's own frame (right side), placed so that the ISB construction of
/// the segment gives its frame exactly: metres, adult proportions.
fn local(segment: &str) -> Vec<(&'static str, [f64; 3])> {
    match segment {
        "pelvis" => vec![
            ("ASIS_right", [0.0, 0.0, 0.12]),
            ("ASIS_left", [0.0, 0.0, -0.12]),
            ("PSIS_right", [-0.15, 0.0, 0.05]),
            ("PSIS_left", [-0.15, 0.0, -0.05]),
            ("HJC", [-0.03, -0.08, 0.08]),
        ],
        "femur" => vec![
            ("HJC", [0.0, 0.0, 0.0]),
            ("LE", [0.0, -0.42, 0.045]),
            ("ME", [0.0, -0.42, -0.045]),
        ],
        "tibia" => vec![
            ("MM", [0.0, 0.0, -0.035]),
            ("LM", [0.0, 0.0, 0.035]),
            ("MC", [0.0, 0.38, -0.04]),
            ("LC", [0.0, 0.38, 0.04]),
        ],
        "foot" => vec![
            ("CA", [0.0, 0.0, 0.0]),
            ("FM1", [0.18, 0.0, -0.04]),
            ("FM5", [0.18, 0.0, 0.04]),
        ],
        "thorax" => vec![
            ("IJ", [0.0, 0.0, 0.0]),
            ("C7", [-0.12, 0.03, 0.0]),
            ("PX", [0.0, -0.185, 0.0]),
            ("T8", [-0.12, -0.185, 0.0]),
        ],
        "humerus" => vec![
            ("GH", [0.0, 0.0, 0.0]),
            ("EL", [0.0, -0.3, 0.04]),
            ("EM", [0.0, -0.3, -0.04]),
        ],
        // The forearm's construction reads the humeral epicondyles: its point between them.
        "forearm" => vec![("US", [0.0, 0.0, 0.0]), ("RS", [0.0, 0.0, 0.05])],
        _ => panic!("{segment}"),
    }
}

/// The forearm's point at the epicondyles' midpoint.
const ELBOW_IN_FOREARM: [f64; 3] = [0.0, 0.25, 0.0];

fn unpaired(segment: &str) -> bool {
    matches!(segment, "pelvis" | "thorax")
}

/// A segment's landmarks for `side`: the left side is the right one mirrored (`z -> -z`).
fn table(segment: &str, side: Side) -> HashMap<&'static str, V> {
    local(segment)
        .into_iter()
        .map(|(n, p)| {
            let mut v = V::from(p);
            if side == Side::Left && (!unpaired(segment) || n == "HJC") {
                v.z = -v.z;
            }
            (n, v)
        })
        .collect()
}

fn point(t: &HashMap<&str, V>, names: &[&str]) -> V {
    names.iter().map(|n| t[n]).sum::<V>() / names.len() as f64
}

/// The reference points' landmarks of the shipped joints.
fn references(joint: &str) -> (&'static [&'static str], &'static [&'static str]) {
    match joint {
        "hip" => (&["HJC"], &["HJC"]),
        "knee" => (&["LE", "ME"], &["MC", "LC"]),
        "ankle" => (&["MM", "LM"], &["CA"]),
        "elbow" => (&["EL", "EM"], &["US"]),
        "shoulder" | "shoulder_xzy" => (&["IJ"], &["GH"]),
        _ => panic!("{joint}"),
    }
}

/// The lab landmarks of a joint whose proximal segment has pose `p` and whose relative motion
/// is the known screws `raw` (they must meet the joint's constraint: see `known`).
fn capture(j: &Joint, side: Side, p: &Isometry3<f64>, raw: &[Screw<f64>; 3]) -> HashMap<String, V> {
    let d = j.description();
    let (prox, dist) = (table(&d.proximal, side), table(&d.distal, side));
    let (pr, dr) = references(j.name());
    let pp = p * nalgebra::Point3::from(point(&prox, pr));
    let m = j.solver().compose(*raw);
    let d_rot = p.rotation * m.rotation;
    let dp = pp.coords + p.rotation * m.translation.vector;
    let dp_local = if j.name() == "hip" {
        dist["HJC"]
    } else {
        point(&dist, dr)
    };
    let dpose = Isometry3::from_parts(Translation3::from(dp - d_rot * dp_local), d_rot);
    let mut all: HashMap<String, V> = dist
        .iter()
        .map(|(n, v)| (n.to_string(), (dpose * nalgebra::Point3::from(*v)).coords))
        .collect();
    for (n, v) in &prox {
        // A landmark of both tables (the hip centre) is the proximal one: the known motion keeps
        // them together.
        all.insert(n.to_string(), (p * nalgebra::Point3::from(*v)).coords);
    }
    all
}

/// Known screws for joint `j`: random angles with the middle in the first frame's range, and
/// slides meeting the joint's constraint (the hip turns about its centre; the elbow about the
/// epicondyles' midpoint, which the forearm's construction reads).
fn known(j: &Joint, side: Side, rng: &mut StdRng) -> [Screw<f64>; 3] {
    let yxy = j.description().sequence == "YXY";
    // The clinical elevation is negative (the description's first_middle) on both sides: the
    // left side's decomposition angle about X is its negative.
    let b = if yxy {
        rng.random_range(-2.8..-0.2) * side.mirror(dual_euler::euler::Axis::X, true)
    } else {
        rng.random_range(-1.3..1.3)
    };
    let angles = [rng.random_range(-2.5..2.5), b, rng.random_range(-2.5..2.5)];
    let slides: [f64; 3] = match j.name() {
        "hip" => [0.0; 3],
        "elbow" => {
            // The forearm's epicondyle point stays at the humerus's: t = E^-1 (-R m_f).
            let m = j.solver().compose(angles.map(|a| Screw::new(a, 0.0)));
            let mut mf = V::from(ELBOW_IN_FOREARM);
            if side == Side::Left {
                mf.z = -mf.z;
            }
            let h = -(m.rotation * mf);
            let axes = joint_axes(j, &angles);
            let e = nalgebra::Matrix3::from_columns(&axes);
            (e.try_inverse().unwrap() * h).into()
        }
        _ => [
            rng.random_range(-0.02..0.02),
            rng.random_range(-0.02..0.02),
            rng.random_range(-0.02..0.02),
        ],
    };
    core::array::from_fn(|i| Screw::new(angles[i], slides[i]))
}

/// `e1`, `e2`, `e3` in the proximal frame for raw angles `[a, b, c]`.
fn joint_axes(j: &Joint, a: &[f64; 3]) -> [V; 3] {
    let unit = |k: usize| {
        let mut v = V::zeros();
        v[j.sequence()[k].index()] = 1.0;
        v
    };
    let r1 = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(unit(0)), a[0]);
    let r2 = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(unit(1)), a[1]);
    [unit(0), r1 * unit(1), r1 * r2 * unit(2)]
}

fn clinical(j: &Joint, side: Side, raw: &[Screw<f64>; 3]) -> ([f64; 3], [f64; 3]) {
    let d = j.description();
    (
        core::array::from_fn(|k| {
            d.angles[k].sign * side.mirror(j.sequence()[k], true) * raw[k].angle
        }),
        core::array::from_fn(|k| side.mirror(j.sequence()[k], false) * raw[k].slide),
    )
}

fn random_pose(rng: &mut StdRng) -> Isometry3<f64> {
    let axis = nalgebra::Unit::new_normalize(V::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    ));
    Isometry3::from_parts(
        Translation3::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(0.0..1.5),
            rng.random_range(-2.0..2.0),
        ),
        UnitQuaternion::from_axis_angle(&axis, rng.random_range(-3.0..3.0)),
    )
}

const JOINTS: [&str; 6] = ["hip", "knee", "ankle", "elbow", "shoulder", "shoulder_xzy"];

#[test]
fn every_shipped_joint_recovers_known_angles_and_translations() {
    let isb = isb();
    assert_eq!(
        isb.joint.len(),
        JOINTS.len(),
        "a shipped joint this test does not run"
    );
    let mut rng = StdRng::seed_from_u64(28);
    for name in JOINTS {
        let j = Joint::new(name, &isb).unwrap();
        for side in Side::ALL {
            let (mut worst_angle, mut worst_slide) = (0.0f64, 0.0f64);
            for _ in 0..500 {
                let raw = known(&j, side, &mut rng);
                let lab = capture(&j, side, &random_pose(&mut rng), &raw);
                let got = j.trajectory(side, 1, |_, n| lab.get(n).copied());
                assert_eq!(got[0].kind, Kind::Regular, "{name} {side:?} {raw:?}");
                let (angles, slides) = clinical(&j, side, &raw);
                for k in 0..3 {
                    worst_angle = worst_angle.max((got[0].angles[k] - angles[k]).abs());
                    worst_slide = worst_slide.max((got[0].translations[k] - slides[k]).abs());
                }
            }
            assert!(
                worst_angle < 1e-10,
                "{name} {side:?}: angle error {worst_angle:e}"
            );
            assert!(
                worst_slide < 1e-11,
                "{name} {side:?}: translation error {worst_slide:e}"
            );
        }
    }
}

/// The classic formulas (Grood and Suntay 1983, eqs. (5)-(8) in the notation of Wu 2002) from
/// the segment axes alone: `e2 = e3 x e1 / |e3 x e1|`, flexion from `e2` against the femur's
/// X and Y, adduction `asin(e1 . e3)`, tibial rotation from `e2` against the tibia's X and Z.
#[test]
fn the_knee_meets_the_grood_suntay_formulas() {
    let isb = isb();
    let knee = Joint::new("knee", &isb).unwrap();
    let mut rng = StdRng::seed_from_u64(1983);
    for _ in 0..500 {
        let raw = known(&knee, Side::Right, &mut rng);
        let p = random_pose(&mut rng);
        let lab = capture(&knee, Side::Right, &p, &raw);
        let at = |n: &str| lab.get(n).copied();
        let fem = isb
            .segment("femur")
            .unwrap()
            .pose(Side::Right, &at)
            .unwrap();
        let tib = isb
            .segment("tibia")
            .unwrap()
            .pose(Side::Right, &at)
            .unwrap();
        let col = |m: &Isometry3<f64>, k: usize| m.rotation * V::ith(k, 1.0);
        let e1 = col(&fem, 2);
        let e3 = col(&tib, 1);
        let e2 = e3.cross(&e1).normalize();
        let flexion = -e2.dot(&col(&fem, 1)).atan2(e2.dot(&col(&fem, 0)));
        let adduction = e1.dot(&e3).asin();
        let rotation = e2.dot(&col(&tib, 2)).atan2(e2.dot(&col(&tib, 0)));
        // Translations: H = t1 e1 + t2 e2 + t3 e3 solved by Cramer's rule.
        let h = point(&lab_table(&lab), &["MC", "LC"]) - point(&lab_table(&lab), &["LE", "ME"]);
        let det = e1.dot(&e2.cross(&e3));
        let t = [
            h.dot(&e2.cross(&e3)) / det,
            e1.dot(&h.cross(&e3)) / det,
            e1.dot(&e2.cross(&h)) / det,
        ];
        let got = knee.trajectory(Side::Right, 1, |_, n| at(n))[0];
        let want = [flexion, adduction, rotation];
        for k in 0..3 {
            assert!(
                (got.angles[k] - want[k]).abs() < 1e-10,
                "{k}: {got:?} vs {want:?}"
            );
            assert!(
                (got.translations[k] - t[k]).abs() < 1e-11,
                "{k}: {got:?} vs {t:?}"
            );
        }
    }
}

fn lab_table(lab: &HashMap<String, V>) -> HashMap<&str, V> {
    lab.iter().map(|(k, v)| (k.as_str(), *v)).collect()
}

#[test]
fn a_mirrored_capture_gives_the_same_clinical_values() {
    let isb = isb();
    let mut rng = StdRng::seed_from_u64(2);
    for name in JOINTS {
        let j = Joint::new(name, &isb).unwrap();
        for _ in 0..200 {
            let raw = known(&j, Side::Right, &mut rng);
            let lab = capture(&j, Side::Right, &random_pose(&mut rng), &raw);
            // The lab mirrored in its sagittal plane (z -> -z), the pelvis's labels swapped.
            let swap = |n: &str| {
                if let Some(s) = n.strip_suffix("_right") {
                    format!("{s}_left")
                } else if let Some(s) = n.strip_suffix("_left") {
                    format!("{s}_right")
                } else {
                    n.to_string()
                }
            };
            let mirrored: HashMap<String, V> = lab
                .iter()
                .map(|(n, v)| (swap(n), V::new(v.x, v.y, -v.z)))
                .collect();
            let right = j.trajectory(Side::Right, 1, |_, n| lab.get(n).copied())[0];
            let left = j.trajectory(Side::Left, 1, |_, n| mirrored.get(n).copied())[0];
            assert_eq!(left.kind, right.kind);
            for k in 0..3 {
                assert!(
                    (left.angles[k] - right.angles[k]).abs() < 1e-10,
                    "{name}: {left:?} {right:?}"
                );
                assert!((left.translations[k] - right.translations[k]).abs() < 1e-11);
            }
        }
    }
}

#[test]
fn a_missing_landmark_invalidates_its_frame_only() {
    let isb = isb();
    let knee = Joint::new("knee", &isb).unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    let raw: Vec<_> = (0..20)
        .map(|k| {
            let t = f64::from(k) * 0.05;
            [
                Screw::new(-0.2 - t, 0.001),
                Screw::new(0.05, 0.002),
                Screw::new(0.1 * t, -0.003),
            ]
        })
        .collect();
    let p = random_pose(&mut rng);
    let labs: Vec<_> = raw
        .iter()
        .map(|r| capture(&knee, Side::Right, &p, r))
        .collect();
    let got = knee.trajectory(Side::Right, 20, |f, n| {
        if (f == 7 && n == "LE") || (f == 8 && n == "MC") {
            Some(V::new(f64::NAN, 0.0, 0.0))
        } else if f == 9 && n == "LM" {
            None
        } else {
            labs[f].get(n).copied()
        }
    });
    for (f, g) in got.iter().enumerate() {
        if (7..=9).contains(&f) {
            assert_eq!(g.kind, Kind::Invalid, "{f}");
            assert!(g.angles.iter().chain(&g.translations).all(|x| x.is_nan()));
        } else {
            assert_eq!(g.kind, Kind::Regular, "{f}");
            let (a, _) = clinical(&knee, Side::Right, &raw[f]);
            assert!((g.angles[0] - a[0]).abs() < 1e-10, "{f}: {g:?}");
        }
    }
}

#[test]
fn the_shoulder_passes_its_lock_at_rest_without_a_jump() {
    let isb = isb();
    let j = Joint::new("shoulder", &isb).unwrap();
    let mut rng = StdRng::seed_from_u64(4);
    let p = random_pose(&mut rng);
    // Elevation from -0.5 through the rest posture (0, a lock) to +0.5: 101 frames, the
    // middle one exactly at rest; the plane of elevation and axial rotation move on.
    let raw: Vec<[Screw<f64>; 3]> = (0..=100)
        .map(|k| {
            let t = f64::from(k) / 100.0;
            let b = if k == 50 { 0.0 } else { -0.5 + t };
            [
                Screw::new(0.3 + 0.4 * t, 0.01),
                Screw::new(b, 0.0),
                Screw::new(-0.2 + 0.6 * t, 0.02),
            ]
        })
        .collect();
    let labs: Vec<_> = raw
        .iter()
        .map(|r| capture(&j, Side::Right, &p, r))
        .collect();
    let got = j.trajectory(Side::Right, labs.len(), |f, n| labs[f].get(n).copied());
    let mut locks = 0;
    for (f, g) in got.iter().enumerate() {
        let (want, _) = clinical(&j, Side::Right, &raw[f]);
        if g.kind == Kind::GimbalLock {
            locks += 1;
            let (c, v) = g.lock.expect("a lock reports its combination");
            assert_eq!(c, dual_euler::Combination::Sum);
            assert!(
                (v - (want[0] + want[2])).abs() < 1e-10,
                "{f}: {v} vs {want:?}"
            );
            // The member nearest the previous frame: within a frame's step of the path.
            assert!((g.angles[0] - want[0]).abs() < 0.01, "{f}: {g:?}");
        } else {
            assert_eq!(g.kind, Kind::Regular, "{f}");
            for k in 0..3 {
                assert!(
                    (g.angles[k] - want[k]).abs() < 1e-8,
                    "{f} {k}: {g:?} vs {want:?}"
                );
            }
        }
    }
    assert_eq!(locks, 1, "the rest posture is the one lock");
}

#[test]
fn moments_in_both_bases_and_the_power_identity() {
    let isb = isb();
    let j = Joint::new("knee", &isb).unwrap();
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..500 {
        let raw = known(&j, Side::Right, &mut rng);
        let lab = capture(&j, Side::Right, &random_pose(&mut rng), &raw);
        let g = j.trajectory(Side::Right, 1, |_, n| lab.get(n).copied())[0];
        let m = V::new(
            rng.random_range(-50.0..50.0),
            rng.random_range(-50.0..50.0),
            rng.random_range(-50.0..50.0),
        );
        let c = moment_components(&g.axes, &m);
        let back: V = (0..3).map(|i| g.axes[i] * c.nonorthogonal[i]).sum();
        assert!((back - m).norm() < 1e-10 * m.norm(), "{back} vs {m}");
        for i in 0..3 {
            assert!((c.orthogonal[i] - g.axes[i].dot(&m)).abs() < 1e-12);
        }
        // omega = sum rate_i e_i for any rates: M . omega = sum (M . e_i) rate_i.
        let rates = [
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
        ];
        let omega: V = (0..3).map(|i| g.axes[i] * rates[i]).sum();
        let power: f64 = (0..3).map(|i| c.orthogonal[i] * rates[i]).sum();
        assert!((m.dot(&omega) - power).abs() < 1e-9 * m.norm() * omega.norm().max(1.0));
    }
}

#[test]
fn descriptions_refuse_what_they_lack() {
    let isb = isb();
    let e = Joint::new("wrist", &isb).unwrap_err();
    assert!(e.to_string().contains("no joint named \"wrist\""), "{e}");
    let bad: Descriptions = toml::from_str(
        r#"
        [segment.a]
        source = "test"
        origin = "O"
        primary = { axis = "Y", from = "O", to = "P" }
        secondary = { axis = "Y", from = "O", to = "Q" }
        [joint.j]
        source = "test"
        proximal = "a"
        distal = "a"
        sequence = "ZXY"
        proximal_point = "O"
        distal_point = "O"
        angles = [{ name = "a", sign = 1 }, { name = "b", sign = 1 }, { name = "c", sign = 1 }]
        "#,
    )
    .unwrap();
    let e = Joint::new("j", &bad).unwrap_err();
    assert!(
        e.to_string().contains("the same axis as the primary"),
        "{e}"
    );
    let e = toml::from_str::<Descriptions>("[joint.j]\nsource = 1\n").unwrap_err();
    assert!(e.to_string().contains("source"), "{e}");
}

/// The shoulder's path passing 1e-12..1e-4 from its rest lock (and exactly at it): every frame
/// exact, the sum of plane of elevation and axial rotation right at every frame, the split
/// within a frame's step of the path, and the frames after it on the path again.
#[test]
fn the_shoulder_passes_near_its_lock_without_a_jump() {
    let isb = isb();
    let j = Joint::new("shoulder", &isb).unwrap();
    let mut rng = StdRng::seed_from_u64(40);
    let p = random_pose(&mut rng);
    for e in [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4] {
        for sign in [1.0, -1.0] {
            let raw: Vec<[Screw<f64>; 3]> = (0..=20)
                .map(|k| {
                    let t = f64::from(k) / 20.0;
                    let b = if k == 10 { sign * e } else { -0.1 + 0.2 * t };
                    [
                        Screw::new(0.3 + 0.4 * t, 0.01),
                        Screw::new(b, 0.0),
                        Screw::new(-0.2 + 0.6 * t, 0.02),
                    ]
                })
                .collect();
            let labs: Vec<_> = raw
                .iter()
                .map(|r| capture(&j, Side::Right, &p, r))
                .collect();
            let got = j.trajectory(Side::Right, labs.len(), |f, n| labs[f].get(n).copied());
            for (f, g) in got.iter().enumerate() {
                let (want, _) = clinical(&j, Side::Right, &raw[f]);
                assert!(g.kind.is_exact(), "{e} {f}: {:?}", g.kind);
                let sum = g.angles[0] + g.angles[2];
                assert!(
                    (sum - (want[0] + want[2])).abs() < 1e-9,
                    "{e} {f}: {g:?} vs {want:?}"
                );
                assert!((g.angles[1] - want[1]).abs() < 1e-9, "{e} {f}: {g:?}");
                let tol = if f == 10 { 0.05 } else { 1e-8 };
                assert!(
                    (g.angles[0] - want[0]).abs() < tol,
                    "{e} {f}: {g:?} vs {want:?}"
                );
            }
        }
    }
}
