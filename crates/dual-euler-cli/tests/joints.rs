//! `dual-euler joints` end to end: a synthetic lower-limb capture from known joint angles
//! (`dual_euler_mocap::synthetic`), labelled by the example map, written to a real .c3d file,
//! decomposed by the binary; the CSV's columns, units (degrees, millimetres) and statuses
//! against the known values; a missing marker; the map's errors; the plot against time and
//! against the gait cycle.

use assert_cmd::Command;
use dual_euler::jcs::{Joint, Side};
use dual_euler_mocap::synthetic::{self, Known};
use dual_euler_mocap::{EXAMPLE_MAP_TOML, Event, MarkerMap, isb};
use std::path::PathBuf;

fn bin() -> Command {
    Command::cargo_bin("dual-euler").unwrap()
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("dual-euler-joints-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const MAP: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../dual-euler-mocap/maps/example.toml"
);

/// A 60-frame lower-limb trial at 100 Hz (right knee's marker RKNE missing in frame 5) and
/// its known values.
fn trial(name: &str) -> (PathBuf, Vec<Known>) {
    let isb = isb();
    let map = MarkerMap::from_toml(EXAMPLE_MAP_TOML, "example").unwrap();
    let joints: Vec<Joint> = ["hip", "knee", "ankle"]
        .iter()
        .map(|n| Joint::new(n, &isb).unwrap())
        .collect();
    let (mut c, known) = synthetic::capture(&joints, &map, 60, 100.0).unwrap();
    let (m, n) = (c.marker("RKNE").unwrap(), c.labels.len());
    c.points[5 * n + m] = [f64::NAN; 3];
    c.events = [0.05, 0.3, 0.55]
        .iter()
        .map(|&t| Event {
            label: "Foot Strike".into(),
            context: "Right".into(),
            time: t,
        })
        .collect();
    let path = dir().join(name);
    c.write_c3d(&path).unwrap();
    (path, known)
}

fn csv(out: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let text = String::from_utf8(out.to_vec()).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn joints_writes_the_issues_columns_in_degrees_and_millimetres() {
    let (path, known) = trial("lower.c3d");
    let out = bin()
        .args(["joints", path.to_str().unwrap(), "--markers", MAP])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let (header, rows) = csv(&out);
    let mut want = vec!["frame".to_string(), "time".to_string()];
    let names = [
        ("hip", ["flexion", "adduction", "internal_rotation"]),
        ("knee", ["flexion", "adduction", "internal_rotation"]),
        ("ankle", ["dorsiflexion", "inversion", "internal_rotation"]),
    ];
    for (j, a) in names {
        for side in ["right", "left"] {
            for x in a.iter().chain(&["e1", "e2", "e3", "status"]) {
                want.push(format!("{side}_{j}_{x}"));
            }
        }
    }
    assert_eq!(header, want);
    assert_eq!(rows.len(), 60);
    let mut worst = (0.0f64, 0.0f64);
    for (f, row) in rows.iter().enumerate() {
        assert_eq!(row[0], f.to_string());
        let t: f64 = row[1].parse().unwrap();
        assert!((t - f as f64 / 100.0).abs() < 1e-12, "{t}");
        for (k, (j, _)) in names.iter().enumerate() {
            for (s, side) in [Side::Right, Side::Left].into_iter().enumerate() {
                let base = 2 + (2 * k + s) * 7;
                let kn = known
                    .iter()
                    .find(|e| e.joint == *j && e.side == side)
                    .unwrap();
                let status = &row[base + 6];
                // The right knee's lateral epicondyle is missing in frame 5: the right hip
                // (the femur reads it) and knee are invalid there, nothing else.
                let gone = f == 5 && side == Side::Right && (*j == "hip" || *j == "knee");
                if gone {
                    assert_eq!(status, "invalid", "{j} {side:?} {f}");
                    assert_eq!(row[base], "NaN");
                    continue;
                }
                assert_eq!(status, "regular", "{j} {side:?} {f}");
                for i in 0..3 {
                    let a: f64 = row[base + i].parse().unwrap();
                    let d: f64 = row[base + 3 + i].parse().unwrap();
                    worst.0 = worst.0.max((a - kn.angles[f][i].to_degrees()).abs());
                    worst.1 = worst.1.max((d - kn.translations[f][i]).abs());
                }
            }
        }
    }
    // Degrees and millimetres, to what the C3D file's f32 coordinates allow.
    assert!(worst.0 < 1e-3 && worst.1 < 1e-3, "{worst:?}");
}

#[test]
fn joints_takes_joints_sides_out_and_plots() {
    let (path, _) = trial("options.c3d");
    let d = dir();
    let out = d.join("angles.csv");
    let svg = d.join("angles.svg");
    bin()
        .args(["joints", path.to_str().unwrap(), "--markers", MAP])
        .args(["--joints", "knee", "--sides", "left", "--out"])
        .arg(&out)
        .arg("--plot")
        .arg(&svg)
        .assert()
        .success()
        .stdout("");
    let (header, rows) = csv(&std::fs::read(&out).unwrap());
    assert_eq!(header.len(), 2 + 7);
    assert_eq!(header[2], "left_knee_flexion");
    assert_eq!(rows.len(), 60);
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    // The trial's right foot strikes do not cover the left side: against time.
    assert!(text.contains("time (s)"), "time axis");
    // The right side: against the gait cycle (the events 0.05, 0.3, 0.55 s).
    bin()
        .args(["joints", path.to_str().unwrap(), "--markers", MAP])
        .args(["--sides", "right", "--plot"])
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("gait cycle (%)"), "gait-cycle axis");
    assert!(text.contains("right ankle") && text.contains("dorsiflexion"));
    // --events: one time per line, for every side.
    let ev = d.join("strikes.txt");
    std::fs::write(&ev, "# strikes\n0.1\n0.4\n").unwrap();
    bin()
        .args([
            "joints",
            path.to_str().unwrap(),
            "--markers",
            MAP,
            "--sides",
            "left",
        ])
        .arg("--events")
        .arg(&ev)
        .arg("--plot")
        .arg(&svg)
        .assert()
        .success();
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("gait cycle (%)")
    );
}

#[test]
fn joints_names_what_is_missing() {
    let (path, _) = trial("errors.c3d");
    let d = dir();
    let lacking = d.join("lacking.toml");
    std::fs::write(&lacking, EXAMPLE_MAP_TOML.replace("MM = \"LMMA\"\n", "")).unwrap();
    let err = bin()
        .args(["joints", path.to_str().unwrap(), "--markers"])
        .arg(&lacking)
        .assert()
        .failure()
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8(err).unwrap();
    assert!(
        err.contains("landmark MM") && err.contains("joint knee") && err.contains("left"),
        "{err}"
    );
    let wrong = d.join("wrong.toml");
    std::fs::write(&wrong, EXAMPLE_MAP_TOML.replace("\"RKNE\"", "\"RKNEE\"")).unwrap();
    bin()
        .args(["joints", path.to_str().unwrap(), "--markers"])
        .arg(&wrong)
        .assert()
        .failure()
        .stderr(predicates::str::contains("\"RKNEE\""));
    bin()
        .args(["joints", "/nonexistent.c3d", "--markers", MAP])
        .assert()
        .failure()
        .stderr(predicates::str::contains("/nonexistent.c3d"));
    bin()
        .args([
            "joints",
            path.to_str().unwrap(),
            "--markers",
            MAP,
            "--sides",
            "middle",
        ])
        .assert()
        .failure()
        .stderr(predicates::str::contains("middle"));
    bin()
        .args([
            "joints",
            path.to_str().unwrap(),
            "--markers",
            MAP,
            "--joints",
            "wrist",
        ])
        .assert()
        .failure()
        .stderr(predicates::str::contains("wrist"));
}

#[test]
fn a_description_file_adds_a_joint() {
    let (path, _) = trial("description.c3d");
    let d = dir();
    // The knee again under another name with the flexion's sign reversed.
    let file = d.join("lab.toml");
    std::fs::write(
        &file,
        r#"
[joint.knee_lab]
source = "test: the knee with extension positive"
proximal = "femur"
distal = "tibia"
sequence = "ZXY"
proximal_point = ["LE", "ME"]
distal_point = ["MC", "LC"]
angles = [
  { name = "extension", sign = 1 },
  { name = "adduction", sign = 1 },
  { name = "internal_rotation", sign = 1 },
]
"#,
    )
    .unwrap();
    let out = bin()
        .args(["joints", path.to_str().unwrap(), "--markers", MAP])
        .args([
            "--joints",
            "knee,knee_lab",
            "--sides",
            "right",
            "--description",
        ])
        .arg(&file)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let (header, rows) = csv(&out);
    assert_eq!(header[9], "right_knee_lab_extension");
    let r = &rows[10];
    let (a, b): (f64, f64) = (r[2].parse().unwrap(), r[9].parse().unwrap());
    assert!((a + b).abs() < 1e-12, "{a} {b}");
}
