//! Synthetic captures from known joint angles and translations (`dual_euler_mocap::synthetic`),
//! labelled by the example map, written to a real `.c3d` by c3dio, read back and decomposed:
//! every shipped joint recovers the known values on both sides; missing markers; the map's
//! errors; the Harrington hip centre.

use dual_euler::Kind;
use dual_euler::jcs::{Joint, Side};
use dual_euler_mocap::markers::harrington;
use dual_euler_mocap::synthetic::{self, Known};
use dual_euler_mocap::{Capture, EXAMPLE_MAP_TOML, MarkerMap, MocapError, Trial, isb};
use nalgebra::Vector3;
use std::path::PathBuf;

const JOINTS: [&str; 6] = ["hip", "knee", "ankle", "elbow", "shoulder", "shoulder_xzy"];

fn example() -> MarkerMap {
    MarkerMap::from_toml(EXAMPLE_MAP_TOML, "example").unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dual-euler-mocap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The worst angle (degrees) and translation (mm) errors of a trial against the known values;
/// every frame's kind must be `want`.
fn errors(trial: &Trial, known: &[Known]) -> (f64, f64) {
    let (mut angle, mut slide) = (0.0f64, 0.0f64);
    for s in &trial.series {
        let k = known
            .iter()
            .find(|k| k.joint == s.joint && k.side == s.side)
            .unwrap();
        for (f, got) in s.frames.iter().enumerate() {
            assert_eq!(
                got.kind,
                Kind::Regular,
                "{} {:?} frame {f}",
                s.joint,
                s.side
            );
            for i in 0..3 {
                angle = angle.max((got.angles[i] - k.angles[f][i]).to_degrees().abs());
                slide = slide.max((got.translations[i] - k.translations[f][i]).abs());
            }
        }
    }
    (angle, slide)
}

/// The bound of an f32 round trip: each coordinate (|x| < 2048 mm here) moves by at most
/// half an ulp, 2^-13 mm = 1.2e-4 mm; an angle read from two points `L` apart (the shortest
/// lever of the tables: the radial styloid 50 mm from the ulnar one) moves by at most about
/// `2 * 1.2e-4 / 50` rad, 2.8e-4 deg, the middle angle's errors entering the others (times a
/// few near the tables' largest middle angles); a translation by the coordinates' rounding
/// and the axes' turn times the reference points' distance. Measured: at most 1.0e-4 deg and
/// 8.8e-5 mm over the shipped joints. Bounds: 1e-3 deg, 1e-3 mm.
const F32_ANGLE_DEG: f64 = 1e-3;
const F32_SLIDE_MM: f64 = 1e-3;

#[test]
fn every_shipped_joint_recovers_known_values_through_a_c3d_file() {
    let isb = isb();
    assert_eq!(
        isb.joint.len(),
        JOINTS.len(),
        "a shipped joint this test does not run"
    );
    let map = example();
    for name in JOINTS {
        let joint = Joint::new(name, &isb).unwrap();
        let (capture, known) = synthetic::capture(&[joint], &map, 120, 100.0).unwrap();
        // In memory (f64): exact to rounding.
        let trial = Trial::run(&capture, &map, &[name], &Side::ALL, &isb).unwrap();
        let (a, t) = errors(&trial, &known);
        assert!(
            a < 1e-9 && t < 1e-9,
            "{name} in memory: {a:e} deg, {t:e} mm"
        );
        // Through a C3D file (f32 coordinates).
        let path = tmp(&format!("{name}.c3d"));
        capture.write_c3d(&path).unwrap();
        let back = Capture::read_c3d(&path).unwrap();
        assert_eq!(back.labels, capture.labels);
        assert_eq!(back.unit, "mm");
        assert_eq!(back.rate, 100.0);
        assert_eq!(back.frames(), 120);
        let trial = Trial::run(&back, &map, &[name], &Side::ALL, &isb).unwrap();
        let (a, t) = errors(&trial, &known);
        println!("{name}: worst after C3D (f32) {a:.3e} deg, {t:.3e} mm");
        assert!(a < F32_ANGLE_DEG, "{name} via C3D: angle error {a:e} deg");
        assert!(
            t < F32_SLIDE_MM,
            "{name} via C3D: translation error {t:e} mm"
        );
    }
}

#[test]
fn a_lower_limb_chain_recovers_hip_knee_and_ankle_together() {
    let isb = isb();
    let map = example();
    let names = ["hip", "knee", "ankle"];
    let joints: Vec<Joint> = names.iter().map(|n| Joint::new(n, &isb).unwrap()).collect();
    let (capture, known) = synthetic::capture(&joints, &map, 100, 200.0).unwrap();
    let path = tmp("chain.c3d");
    capture.write_c3d(&path).unwrap();
    let back = Capture::read_c3d(&path).unwrap();
    let trial = Trial::run(&back, &map, &names, &Side::ALL, &isb).unwrap();
    let (a, t) = errors(&trial, &known);
    assert!(a < F32_ANGLE_DEG && t < F32_SLIDE_MM, "{a:e} deg, {t:e} mm");
    // The same with the Harrington hip centre instead of the virtual markers.
    let mut h = map.clone();
    for s in [&mut h.right, &mut h.left] {
        s.insert(
            "HJC".into(),
            dual_euler_mocap::markers::Source::One("harrington".into()),
        );
    }
    let trial = Trial::run(&back, &h, &names, &Side::ALL, &isb).unwrap();
    let (a, t) = errors(&trial, &known);
    assert!(
        a < F32_ANGLE_DEG && t < F32_SLIDE_MM,
        "harrington: {a:e} deg, {t:e} mm"
    );
}

#[test]
fn a_missing_marker_invalidates_its_frame_only() {
    let isb = isb();
    let map = example();
    let knee = Joint::new("knee", &isb).unwrap();
    let (mut capture, known) = synthetic::capture(&[knee], &map, 40, 100.0).unwrap();
    // The right lateral epicondyle (RKNE) missing in frame 7: residual -1 in the file.
    let m = capture.marker("RKNE").unwrap();
    let n = capture.labels.len();
    capture.points[7 * n + m] = [f64::NAN; 3];
    let path = tmp("missing.c3d");
    capture.write_c3d(&path).unwrap();
    let back = Capture::read_c3d(&path).unwrap();
    assert!(
        back.point(7, m).is_none(),
        "the residual -1 reads as missing"
    );
    assert!(back.point(6, m).is_some());
    let trial = Trial::run(&back, &map, &["knee"], &Side::ALL, &isb).unwrap();
    for s in &trial.series {
        let k = known.iter().find(|k| k.side == s.side).unwrap();
        for (f, g) in s.frames.iter().enumerate() {
            if f == 7 && s.side == Side::Right {
                assert_eq!(g.kind, Kind::Invalid);
                assert!(g.angles.iter().chain(&g.translations).all(|x| x.is_nan()));
            } else {
                assert_eq!(g.kind, Kind::Regular, "{:?} {f}", s.side);
                for i in 0..3 {
                    assert!((g.angles[i] - k.angles[f][i]).to_degrees().abs() < F32_ANGLE_DEG);
                }
            }
        }
    }
    let mut csv = Vec::new();
    trial.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let row: Vec<&str> = text.lines().nth(8).unwrap().split(',').collect();
    assert_eq!(row[0], "7");
    assert_eq!(row[2], "NaN");
    assert_eq!(row[8], "invalid");
    assert_eq!(row[15], "regular", "the left knee is not affected");
}

#[test]
fn the_map_names_what_it_lacks_and_what_the_capture_lacks() {
    let isb = isb();
    let map = example();
    let joints = [
        Joint::new("hip", &isb).unwrap(),
        Joint::new("knee", &isb).unwrap(),
    ];
    let (capture, _) = synthetic::capture(&joints, &map, 3, 100.0).unwrap();
    // A landmark the knee needs, absent from the map.
    let mut lacking = map.clone();
    lacking.left.remove("MC");
    let e = Trial::run(&capture, &lacking, &["knee"], &Side::ALL, &isb).unwrap_err();
    assert!(matches!(e, MocapError::MissingLandmark { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("landmark MC") && text.contains("joint knee") && text.contains("left"),
        "{text}"
    );
    // A label not in the capture.
    let mut wrong = map.clone();
    wrong.right.insert(
        "LE".into(),
        dual_euler_mocap::markers::Source::One("RKNEE".into()),
    );
    let e = Trial::run(&capture, &wrong, &["knee"], &Side::ALL, &isb).unwrap_err();
    assert!(matches!(e, MocapError::UnknownLabel { .. }), "{e}");
    assert!(e.to_string().contains("\"RKNEE\""), "{e}");
    // The Harrington hip centre needs the pelvis markers (which the pelvis needs anyway).
    let mut h = map.clone();
    h.body.remove("PSIS_left");
    h.right.insert(
        "HJC".into(),
        dual_euler_mocap::markers::Source::One("harrington".into()),
    );
    let e = Trial::run(&capture, &h, &["hip"], &[Side::Right], &isb).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("PSIS_left") && text.contains("joint hip"),
        "{text}"
    );
    // Malformed maps.
    let e = MarkerMap::from_toml("[right]\nLE = \"harrington\"\n", "m.toml").unwrap_err();
    assert!(e.to_string().contains("HJC"), "{e}");
    let e = MarkerMap::from_toml("[middle]\nLE = \"X\"\n", "m.toml").unwrap_err();
    assert!(e.to_string().contains("m.toml"), "{e}");
    // An unknown joint.
    let e = Trial::run(&capture, &map, &["wrist"], &Side::ALL, &isb).unwrap_err();
    assert!(e.to_string().contains("wrist"), "{e}");
}

#[test]
fn harrington_places_the_hip_centre_by_the_regression() {
    // The pelvis frame the lab frame, mm: PW = 240, PD = 150.
    let pelvis = [
        Vector3::new(0.0, 0.0, 120.0),
        Vector3::new(0.0, 0.0, -120.0),
        Vector3::new(-150.0, 0.0, 50.0),
        Vector3::new(-150.0, 0.0, -50.0),
    ];
    let want = Vector3::new(
        -0.24 * 150.0 - 9.9,
        -0.30 * 240.0 - 10.9,
        0.33 * 240.0 + 7.3,
    );
    let r = harrington(Side::Right, pelvis, 1.0).unwrap();
    assert!((r - want).norm() < 1e-12, "{r}");
    let l = harrington(Side::Left, pelvis, 1.0).unwrap();
    assert!(
        (l - Vector3::new(want.x, want.y, -want.z)).norm() < 1e-12,
        "{l}"
    );
    // In metres the constants are converted.
    let m = harrington(Side::Right, pelvis.map(|p| p / 1000.0), 1000.0).unwrap();
    assert!((m - want / 1000.0).norm() < 1e-15, "{m}");
    // Degenerate pelvis markers: no centre.
    assert!(harrington(Side::Right, [pelvis[0]; 4], 1.0).is_none());
}

#[test]
fn captures_refuse_bad_arrays_and_files() {
    let e = Capture::from_arrays(vec!["A".into(), "B".into()], 100.0, "mm", vec![[0.0; 3]; 3])
        .unwrap_err();
    assert!(e.to_string().contains("whole number of frames"), "{e}");
    let e = Capture::from_arrays(vec!["A".into(), "A".into()], 100.0, "mm", vec![]).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    let e = Capture::from_arrays(vec!["A".into()], 0.0, "mm", vec![]).unwrap_err();
    assert!(e.to_string().contains("rate"), "{e}");
    let e = Capture::from_arrays(vec!["A".into()], 100.0, "in", vec![]).unwrap_err();
    assert!(e.to_string().contains("unit"), "{e}");
    let e = Capture::read_c3d("/nonexistent/trial.c3d").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/trial.c3d"), "{e}");
    let path = tmp("garbage.c3d");
    std::fs::write(&path, b"not a c3d file").unwrap();
    let e = Capture::read_c3d(&path).unwrap_err();
    assert!(
        e.to_string().contains("garbage.c3d") && e.to_string().contains("C3D"),
        "{e}"
    );
}

#[test]
fn events_survive_the_file() {
    let isb = isb();
    let map = example();
    let knee = Joint::new("knee", &isb).unwrap();
    let (mut capture, _) = synthetic::capture(&[knee], &map, 50, 100.0).unwrap();
    capture.events = vec![
        dual_euler_mocap::Event {
            label: "Foot Strike".into(),
            context: "Right".into(),
            time: 0.1,
        },
        dual_euler_mocap::Event {
            label: "Foot Strike".into(),
            context: "Right".into(),
            time: 0.4,
        },
    ];
    let path = tmp("events.c3d");
    capture.write_c3d(&path).unwrap();
    let back = Capture::read_c3d(&path).unwrap();
    assert_eq!(back.events.len(), 2, "{:?}", back.events);
    assert_eq!(back.events[1].label, "Foot Strike");
    assert_eq!(back.events[1].context, "Right");
    assert!((back.events[1].time - 0.4).abs() < 1e-6);
}

#[test]
fn flat_arrays_and_moments_in_both_bases() {
    let isb = isb();
    let map = example();
    let knee = Joint::new("knee", &isb).unwrap();
    let (capture, _) = synthetic::capture(&[knee], &map, 20, 100.0).unwrap();
    let flat: Vec<f64> = capture.points.iter().flatten().copied().collect();
    let again = Capture::from_flat(capture.labels.clone(), 100.0, "mm", &flat).unwrap();
    assert_eq!(again, capture);
    assert!(Capture::from_flat(capture.labels.clone(), 100.0, "mm", &flat[1..]).is_err());
    // A moment per frame in the lab: both projections reconstruct it and meet the power
    // identity M . omega = sum (M . e_i) rate_i.
    let trial = Trial::run(&capture, &map, &["knee"], &Side::ALL, &isb).unwrap();
    for s in &trial.series {
        let moments: Vec<Vector3<f64>> = (0..20)
            .map(|f| Vector3::new(10.0 + f as f64, -20.0, 5.0 * f as f64))
            .collect();
        let c = s.moments(&moments);
        assert_eq!(c.len(), 20);
        for (f, (m, g)) in moments.iter().zip(&c).enumerate() {
            let axes = s.frames[f].axes;
            let back: Vector3<f64> = (0..3).map(|i| axes[i] * g.nonorthogonal[i]).sum();
            assert!((back - m).norm() < 1e-9 * m.norm(), "{back} {m}");
            let rates = [0.3, -1.1, 2.0];
            let omega: Vector3<f64> = (0..3).map(|i| axes[i] * rates[i]).sum();
            let power: f64 = (0..3).map(|i| g.orthogonal[i] * rates[i]).sum();
            assert!((m.dot(&omega) - power).abs() < 1e-9 * m.norm() * omega.norm());
        }
    }
}

#[test]
fn a_trial_longer_than_the_headers_16_bit_frame_numbers_reads_back_whole() {
    let labels = vec!["A".to_string(), "B".to_string()];
    let frames = 70_000;
    let points: Vec<[f64; 3]> = (0..frames * 2)
        .map(|i| [i as f64 * 1e-3, 1.0, -1.0])
        .collect();
    let c = Capture::from_arrays(labels, 200.0, "mm", points).unwrap();
    let path = tmp("long.c3d");
    c.write_c3d(&path).unwrap();
    let back = Capture::read_c3d(&path).unwrap();
    assert_eq!(back.frames(), frames);
    assert_eq!(
        back.points[2 * frames - 1][0],
        ((2 * frames - 1) as f64 * 1e-3) as f32 as f64
    );
}
