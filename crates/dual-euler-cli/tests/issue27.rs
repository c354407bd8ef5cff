//! Issue 27, item 6: one contract for every surface. SciPy's quaternion order (`x,y,z,w`, and
//! `w,x,y,z` with `--scalar-first` / `"scalar_first"`, a CSV header's names), a robot file's unit
//! on every surface, `--normalize` for typed input, `compose`, the ops in `batch --help` and
//! the man page, and `kind` in every answer. `DUAL_EULER_BIN` runs these tests against another
//! build of the binary (they fail on the one before the issue).
use assert_cmd::Command;
use dual_euler::{Convention, DavenportSolver};
use nalgebra::{Matrix3, Vector3};
use serde_json::{Value, json};
use std::path::PathBuf;

const ROBOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../dual-euler/examples/paper_3c.toml"
);
const E: &str = "0,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1";
/// The paper's first solution for `E` (degrees; slides).
const THETA: [f64; 3] = [43.1602, -129.0807, 67.1619];
const SLIDES: &str = "52.4864,2.9025,89.5378";
/// `1 / sqrt(2)` typed to four decimals, as a user types it.
#[allow(clippy::approx_constant)]
const TYPED: f64 = 0.7071;

fn bin() -> Command {
    match std::env::var_os("DUAL_EULER_BIN") {
        Some(p) => Command::new(p),
        None => Command::cargo_bin("dual-euler").unwrap(),
    }
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dual-euler-issue27-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn stdout(cmd: &mut Command) -> String {
    String::from_utf8(cmd.assert().success().get_output().stdout.clone()).unwrap()
}

fn json_out(args: &[&str]) -> Value {
    let text = stdout(bin().args(args).arg("--json"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The command fails with exit status 1 and a message containing every one of `texts`.
fn refused(cmd: &mut Command, texts: &[&str]) -> String {
    let out = cmd.assert().code(1).get_output().clone();
    let err = String::from_utf8(out.stderr).unwrap();
    for t in texts {
        assert!(err.contains(t), "{t:?} missing from {err}");
    }
    err
}

fn batch(input: &str) -> Vec<Value> {
    stdout(bin().arg("batch").write_stdin(input))
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn request(v: Value) -> Value {
    batch(&format!("{v}\n")).remove(0)
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn first_angles(ans: &Value) -> Vec<f64> {
    floats(&ans["solutions"][0]["angles"])
}

fn close(got: &[f64], want: &[f64], tol: f64) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(a, b)| (a - b).abs() <= tol)
}

/// The paper's robot in radians (no `degrees`), as a JSON file.
fn radian_robot() -> (PathBuf, Value) {
    let robot = json!({
        "links": [
            {"alpha": (-30f64).to_radians(), "a": 35},
            {"alpha": 70f64.to_radians(), "a": 0},
            {"alpha": 0, "a": 30}],
        "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]],
    });
    let path = tmp("radians.json");
    std::fs::write(&path, robot.to_string()).unwrap();
    (path, robot)
}

fn paper_robot_json() -> Value {
    json!({
        "degrees": true,
        "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}],
        "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]],
    })
}

fn e_rows() -> Value {
    let v: Vec<f64> = E.split(',').map(|x| x.parse().unwrap()).collect();
    json!(v.chunks(4).map(|r| r.to_vec()).collect::<Vec<_>>())
}

fn pose_is_e(pose: &Value, tol: f64) -> bool {
    let want: Vec<f64> = E.split(',').map(|x| x.parse().unwrap()).collect();
    let got: Vec<f64> = pose.as_array().unwrap().iter().flat_map(floats).collect();
    close(&got, &want, tol)
}

// -------------------------------------------------------------------------------------------
// 1. Quaternion order

/// The issue's example: 45 degrees about z, typed as SciPy types it.
#[test]
fn one_shot_quaternions_are_scipy_order_and_scalar_first_on_request() {
    let s = (22.5f64).to_radians().sin();
    let c = (22.5f64).to_radians().cos();
    let xyzw = format!("0,0,{s},{c}");
    let wxyz = format!("{c},0,0,{s}");
    for (q, extra) in [(&xyzw, None), (&wxyz, Some("--scalar-first"))] {
        let mut args = vec![
            "euler",
            "--convention",
            "xyz",
            "--quaternion",
            q,
            "--degrees",
        ];
        args.extend(extra);
        let ans = json_out(&args);
        assert!(
            close(&first_angles(&ans), &[0.0, 0.0, 45.0], 1e-9),
            "{args:?}: {ans}"
        );
        // Davenport takes the quaternion too, in the same order.
        let mut args = vec![
            "davenport",
            "--axes",
            "1,0,0;0,1,0;0,0,1",
            "--quaternion",
            q,
            "--degrees",
        ];
        args.extend(extra);
        let ans = json_out(&args);
        assert!(
            close(&first_angles(&ans), &[0.0, 0.0, 45.0], 1e-9),
            "{args:?}: {ans}"
        );
    }
    // --scalar-first goes with --quaternion only.
    refused(
        bin()
            .args([
                "euler",
                "--convention",
                "xyz",
                "--matrix",
                "1,0,0,0,1,0,0,0,1",
            ])
            .arg("--scalar-first"),
        &["--scalar-first goes with --quaternion"],
    );
}

#[test]
fn batch_quaternions_are_scipy_order_and_scalar_first_is_a_field() {
    let (s, c) = (0.5f64.sin(), 0.5f64.cos());
    let scipy = request(json!({"op": "euler", "convention": "xyz", "quaternion": [0, 0, s, c]}));
    assert!(
        close(&first_angles(&scipy), &[0.0, 0.0, 1.0], 1e-12),
        "{scipy}"
    );
    let first = request(
        json!({"op": "euler", "convention": "xyz", "quaternion": [c, 0, 0, s],
        "scalar_first": true}),
    );
    assert_eq!(first["solutions"], scipy["solutions"]);
    let dav = request(
        json!({"op": "davenport", "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        "quaternion": [0, 0, s, c]}),
    );
    assert!(close(&first_angles(&dav), &[0.0, 0.0, 1.0], 1e-12), "{dav}");
    let bad = request(json!({"op": "euler", "convention": "xyz",
        "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "scalar_first": true}));
    assert_eq!(bad["status"], "error");
    assert!(
        bad["error"].as_str().unwrap().contains("scalar_first"),
        "{bad}"
    );
    let bad = request(
        json!({"op": "euler", "convention": "xyz", "quaternion": [0, 0, s, c],
        "scalar_first": 1}),
    );
    assert!(bad["error"].as_str().unwrap().contains("boolean"), "{bad}");
}

fn series_rows(args: &[&str], csv: &str) -> Vec<Vec<String>> {
    let path = tmp(&format!("q{}.csv", csv.len() + args.len()));
    std::fs::write(&path, csv).unwrap();
    stdout(bin().arg("series").args(args).arg("--input").arg(&path))
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

fn series_angles(rows: &[Vec<String>]) -> Vec<Vec<f64>> {
    rows.iter()
        .map(|r| r[1..4].iter().map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn series_reads_the_quaternion_by_the_header_names() {
    let xyz = Convention::parse("xyz").unwrap();
    let truth = [[0.1, 0.2, 0.3], [0.2, -0.4, 1.3], [-1.0, 0.5, 2.0]];
    let q: Vec<_> = truth.iter().map(|a| xyz.compose_quaternion(*a)).collect();
    let csv = |header: &str, order: fn(&nalgebra::UnitQuaternion<f64>) -> [f64; 4]| {
        let mut s = String::from(header);
        for (k, q) in q.iter().enumerate() {
            let v = order(q).map(|x| format!("{x:?}")).join(",");
            s += &format!("{k},{v},1,2,3\n");
        }
        s
    };
    let xyzw = |q: &nalgebra::UnitQuaternion<f64>| [q.i, q.j, q.k, q.w];
    let wxyz = |q: &nalgebra::UnitQuaternion<f64>| [q.w, q.i, q.j, q.k];
    let args = ["--convention", "xyz", "--start", "0,0,0"];
    for (header, order) in [
        ("t,qx,qy,qz,qw,x,y,z\n", xyzw as fn(&_) -> _),
        ("t,qw,qx,qy,qz,x,y,z\n", wxyz),
        ("T,QW,QX,QY,QZ,tx,ty,tz\n", wxyz),
        ("", xyzw),
    ] {
        let rows = series_rows(&args, &csv(header, order));
        let got = series_angles(&rows);
        for (g, w) in got.iter().zip(&truth) {
            assert!(close(g, w, 1e-12), "{header:?}: {g:?} vs {w:?}");
        }
    }
    // Without a header, --scalar-first reads w first.
    let rows = series_rows(
        &["--convention", "xyz", "--start", "0,0,0", "--scalar-first"],
        &csv("", wxyz),
    );
    for (g, w) in series_angles(&rows).iter().zip(&truth) {
        assert!(close(g, w, 1e-12), "{g:?} vs {w:?}");
    }
    // The translation is the other three columns, wherever the quaternion is.
    let robot_csv =
        "t,x,y,z,qw,qx,qy,qz\n0,-115,25,85,0.7071067811865476,0,-0.7071067811865476,0\n";
    let rows = series_rows(&["--robot", ROBOT], robot_csv);
    assert!(rows[0][7] != "invalid", "{rows:?}");
    // A header that does not name the quaternion's columns, or names them twice, is refused
    // with what it expected; so is --scalar-first against a header naming qw last.
    for (header, extra) in [
        ("t,a,b,c,d\n", None),
        ("t,qw,qx,qy,z\n", None),
        ("t,qx,qx,qy,qz\n", None),
        ("t,qx,qy,qz,qw\n", Some("--scalar-first")),
    ] {
        let path = tmp("bad-header.csv");
        std::fs::write(&path, format!("{header}0,0,0,0,1\n")).unwrap();
        let mut cmd = bin();
        cmd.args(["series", "--convention", "xyz", "--input"])
            .arg(&path)
            .args(extra);
        let err = refused(&mut cmd, &["line 1", "qx,qy,qz,qw"]);
        assert!(
            extra.is_none() || err.contains("--scalar-first"),
            "{header}: {err}"
        );
    }
    // A matrix header names no quaternion: matrix rows are read, quaternion rows are bad rows.
    let out = bin()
        .args(["series", "--convention", "xyz"])
        .write_stdin("t,m00,m01,m02,m10,m11,m12,m20,m21,m22\n0,1,0,0,0,1,0,0,0,1\n1,0,0,0,1\n")
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(text.lines().nth(1).unwrap().contains(",regular,"), "{text}");
    assert!(
        text.lines().nth(2).unwrap().ends_with(",invalid,"),
        "{text}"
    );
    assert!(
        err.contains("line 3") && err.contains("qx,qy,qz,qw"),
        "{err}"
    );
}

// -------------------------------------------------------------------------------------------
// 2. A robot file's unit governs its angles on every surface

#[test]
fn fk3c_and_ik3c_read_and_write_a_robot_in_its_files_unit() {
    let theta = THETA.map(|x| x.to_string()).join(",");
    // The paper's angles, in degrees as its file says, with or without --degrees.
    for extra in [None, Some("--degrees")] {
        let mut args = vec![
            "fk3c", "--robot", ROBOT, "--angles", &theta, "--slides", SLIDES,
        ];
        args.extend(extra);
        let ans = json_out(&args);
        assert!(pose_is_e(&ans["pose"], 1e-3), "{args:?}: {ans}");
        let mut args = vec!["ik3c", "--robot", ROBOT, "--pose", E];
        args.extend(extra);
        let ans = json_out(&args);
        let mut t1: Vec<f64> = ans["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| floats(&s["angles"])[0])
            .collect();
        t1.sort_by(f64::total_cmp);
        assert!(close(&t1, &[43.1602, 136.8398], 1e-3), "{t1:?}");
    }
    let table = stdout(bin().args(["ik3c", "--robot", ROBOT, "--pose", E]));
    assert!(table.contains("angles (deg)"), "{table}");
    // A robot in radians, asked for degrees: refused, on every robot surface.
    let (rad, _) = radian_robot();
    let rad = rad.to_str().unwrap();
    refused(
        bin()
            .args([
                "fk3c", "--robot", rad, "--angles", "1,2,3", "--slides", "0,0,0",
            ])
            .arg("--degrees"),
        &["radians", "--degrees", "degrees = true"],
    );
    refused(
        bin().args(["ik3c", "--robot", rad, "--pose", E, "--degrees"]),
        &["radians"],
    );
    refused(
        bin()
            .args(["series", "--robot", rad, "--degrees"])
            .write_stdin(""),
        &["radians"],
    );
    refused(
        bin()
            .args([
                "render",
                "--robot",
                rad,
                "--degrees",
                "--joints",
                "1,2,3;0,0,0",
            ])
            .arg("--output")
            .arg(tmp("r.svg")),
        &["radians"],
    );
    // In radians without the flag.
    let rad_theta = THETA.map(|x| x.to_radians().to_string()).join(",");
    let ans = json_out(&[
        "fk3c", "--robot", rad, "--angles", &rad_theta, "--slides", SLIDES,
    ]);
    assert!(pose_is_e(&ans["pose"], 1e-3), "{ans}");
}

#[test]
fn batch_reads_and_writes_a_robot_in_its_unit() {
    let robot = paper_robot_json();
    let fk = request(json!({"op": "fk3c", "robot": robot,
        "joints": {"angles": THETA, "slides": [52.4864, 2.9025, 89.5378]}}));
    assert!(pose_is_e(&fk["pose"], 1e-3), "{fk}");
    let ik = request(json!({"op": "ik3c", "robot": robot, "pose": e_rows()}));
    let t1: Vec<f64> = ik["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| floats(&s["angles"])[0])
        .collect();
    assert!(t1.iter().any(|t| (t - 43.1602).abs() < 1e-3), "{ik}");
    // The same robot in radians answers in radians.
    let (_, rad) = radian_robot();
    let ik = request(json!({"op": "ik3c", "robot": rad, "pose": e_rows()}));
    let t1: Vec<f64> = ik["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| floats(&s["angles"])[0])
        .collect();
    assert!(
        t1.iter()
            .any(|t| (t - 43.1602f64.to_radians()).abs() < 1e-5),
        "{ik}"
    );
}

#[test]
fn series_and_render_use_a_robot_files_unit() {
    let robot: dual_euler::three_c::RobotDescription =
        toml::from_str(&std::fs::read_to_string(ROBOT).unwrap()).unwrap();
    let robot = robot.build().unwrap();
    let j = dual_euler::three_c::Joints {
        angles: THETA.map(f64::to_radians),
        slides: [52.4864, 2.9025, 89.5378],
    };
    let m = robot.forward(&j).to_homogeneous();
    let cells: Vec<String> = (0..12)
        .map(|k| format!("{:?}", m[(k / 4, k % 4)]))
        .collect();
    let csv = format!("0,{}\n", cells.join(","));
    for extra in [None, Some("--degrees")] {
        let mut args = vec!["--robot", ROBOT, "--start", "43,-129,67,52,3,89"];
        args.extend(extra);
        let rows = series_rows(&args, &csv);
        let a = series_angles(&rows);
        assert!(close(&a[0], &THETA, 1e-3), "{extra:?}: {rows:?}");
    }
    let svg = tmp("paper.svg");
    bin()
        .args([
            "render",
            "--robot",
            ROBOT,
            "--joints",
            "43.16,-129.08,67.16;52.49,2.90,89.54",
        ])
        .arg("--output")
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("43.16°"), "the label is in degrees");
}

// -------------------------------------------------------------------------------------------
// 3. --normalize

#[test]
fn typed_quaternions_are_refused_naming_normalize_and_normalized_on_request() {
    let q = "0.7071,0,0,0.7071";
    refused(
        bin().args(["euler", "--convention", "xyz", "--quaternion", q]),
        &["--normalize"],
    );
    let ans = json_out(&[
        "euler",
        "--convention",
        "xyz",
        "--quaternion",
        q,
        "--normalize",
        "--degrees",
    ]);
    assert!(close(&first_angles(&ans), &[90.0, 0.0, 0.0], 1e-9), "{ans}");
    let norm = (2.0 * TYPED * TYPED).sqrt();
    assert_eq!(ans["normalized"]["input"], "quaternion");
    let d = ans["normalized"]["distance"].as_f64().unwrap();
    assert!((d - (1.0 - norm)).abs() < 1e-15, "{ans}");
    let table = stdout(bin().args([
        "euler",
        "--convention",
        "xyz",
        "--quaternion",
        q,
        "--normalize",
    ]));
    assert!(
        table.contains("normalized") && table.contains("quaternion"),
        "{table}"
    );
    // In a batch request.
    let ans = request(json!({"op": "euler", "convention": "xyz",
        "quaternion": [TYPED, 0, 0, TYPED], "normalize": true}));
    assert_eq!(ans["status"], "ok", "{ans}");
    assert!(ans["normalized"]["distance"].as_f64().unwrap() > 1e-6);
    let ans = request(json!({"op": "euler", "convention": "xyz",
        "quaternion": [TYPED, 0, 0, TYPED]}));
    assert!(
        ans["error"].as_str().unwrap().contains("normalize"),
        "{ans}"
    );
    let ans = request(
        json!({"op": "euler", "convention": "xyz", "quaternion": [0, 0, 0, 0],
        "normalize": true}),
    );
    assert_eq!(ans["status"], "error", "{ans}");
}

#[test]
fn typed_matrices_are_refused_naming_normalize_and_projected_on_request() {
    let r = Convention::parse("ZXZ")
        .unwrap()
        .compose([0.3f64, 0.4, 0.5]);
    let typed: Matrix3<f64> = r.matrix().map(|x| (x * 1e4).round() / 1e4);
    let m: Vec<String> = (0..9).map(|k| typed[(k / 3, k % 3)].to_string()).collect();
    let m = m.join(",");
    for op in [
        vec!["euler", "--convention", "ZXZ"],
        vec!["davenport", "--axes", "0,0,1;1,0,0;0,0,1"],
    ] {
        let mut args = op.clone();
        args.extend(["--matrix", &m]);
        refused(bin().args(&args), &["--normalize"]);
        args.push("--normalize");
        let ans = json_out(&args);
        let want = dual_euler::rotation::nearest_rotation(&typed).unwrap();
        let back = Convention::parse("ZXZ").unwrap().compose({
            let a = first_angles(&ans);
            [a[0], a[1], a[2]]
        });
        assert!((back.matrix() - want.matrix()).amax() < 1e-12, "{ans}");
        assert!(close(&first_angles(&ans), &[0.3, 0.4, 0.5], 1e-4), "{ans}");
        assert_eq!(ans["normalized"]["input"], "rotation");
        let d = ans["normalized"]["distance"].as_f64().unwrap();
        let want_d = dual_euler::rotation::residual(&typed, want.matrix());
        assert_eq!(d, want_d);
        assert!(d > 0.0 && d < 1e-4, "{ans}");
    }
}

/// A pose typed to four decimals: the rotation block projected for ik3c and screw.
#[test]
fn typed_poses_are_refused_naming_normalize_and_projected_on_request() {
    let pose = "0.0001,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1";
    for args in [
        vec!["ik3c", "--robot", ROBOT, "--pose", pose],
        vec![
            "screw",
            "--line",
            "0,0,1;0,0,0",
            "--line",
            "1,0,0;0,1,0",
            "--line",
            "0,1,1;1,0,0",
            "--transform",
            pose,
        ],
    ] {
        refused(bin().args(&args), &["--normalize"]);
        let mut args = args.clone();
        args.push("--normalize");
        let ans = json_out(&args);
        assert_eq!(ans["normalized"]["input"], "rotation", "{ans}");
        let d = ans["normalized"]["distance"].as_f64().unwrap();
        assert!((d - 5e-5).abs() < 1e-9, "{ans}");
    }
    let ans = json_out(&["ik3c", "--robot", ROBOT, "--pose", pose, "--normalize"]);
    let mut t1: Vec<f64> = ans["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| floats(&s["angles"])[0])
        .collect();
    t1.sort_by(f64::total_cmp);
    assert!(close(&t1, &[43.16, 136.84], 0.01), "{ans}");
}

// -------------------------------------------------------------------------------------------
// 4. compose

#[test]
fn compose_gives_the_matrix_and_quaternion_of_angles() {
    let zxz = Convention::parse("ZXZ").unwrap();
    let a = [10f64, 20.0, 30.0].map(f64::to_radians);
    let r = zxz.compose(a);
    let q = zxz.compose_quaternion(a);
    let ans = json_out(&[
        "compose",
        "--convention",
        "ZXZ",
        "--angles",
        "10,20,30",
        "--degrees",
    ]);
    assert_eq!(ans["kind"], "regular");
    let got: Vec<f64> = ans["matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    let want: Vec<f64> = (0..9).map(|k| r[(k / 3, k % 3)]).collect();
    assert!(close(&got, &want, 1e-15), "{ans}");
    assert!(
        close(&floats(&ans["quaternion"]), &[q.i, q.j, q.k, q.w], 1e-15),
        "{ans}"
    );
    let ans = json_out(&[
        "compose",
        "--convention",
        "ZXZ",
        "--angles",
        "10,20,30",
        "--degrees",
        "--scalar-first",
    ]);
    assert!(
        close(&floats(&ans["quaternion"]), &[q.w, q.i, q.j, q.k], 1e-15),
        "{ans}"
    );
    // What compose writes, euler reads back (SciPy's round trip).
    let quat = floats(&ans["quaternion"])
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>();
    let back = json_out(&[
        "euler",
        "--convention",
        "ZXZ",
        "--quaternion",
        &quat.join(","),
        "--scalar-first",
        "--degrees",
    ]);
    assert!(
        close(&first_angles(&back), &[10.0, 20.0, 30.0], 1e-9),
        "{back}"
    );
    // Davenport axes.
    let axes = [Vector3::z(), Vector3::new(1.0, 0.0, 1.0), Vector3::x()];
    for (extra, solver) in [
        (None, DavenportSolver::new(axes).unwrap()),
        (
            Some("--extrinsic"),
            DavenportSolver::extrinsic(axes).unwrap(),
        ),
    ] {
        let mut args = vec![
            "compose",
            "--axes",
            "0,0,1;1,0,1;1,0,0",
            "--angles",
            "0.1,0.2,0.3",
        ];
        args.extend(extra);
        let ans = json_out(&args);
        let r = solver.compose([0.1, 0.2, 0.3]);
        let got: Vec<f64> = ans["matrix"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(floats)
            .collect();
        let want: Vec<f64> = (0..9).map(|k| r[(k / 3, k % 3)]).collect();
        assert!(close(&got, &want, 1e-15), "{args:?}: {ans}");
    }
    let table = stdout(bin().args(["compose", "--convention", "xyz", "--angles", "0,0,0"]));
    assert!(
        table.contains("matrix") && table.contains("quaternion"),
        "{table}"
    );
    // In a batch request, and what it refuses.
    let ans = request(json!({"op": "compose", "convention": "ZXZ", "angles": a}));
    assert!(
        close(&floats(&ans["quaternion"]), &[q.i, q.j, q.k, q.w], 1e-15),
        "{ans}"
    );
    for bad in [
        json!({"op": "compose", "angles": a}),
        json!({"op": "compose", "convention": "ZXZ", "axes": [[0,0,1],[1,0,0],[0,0,1]], "angles": a}),
        json!({"op": "compose", "convention": "ZXZ", "extrinsic": true, "angles": a}),
        json!({"op": "compose", "convention": "ZXZ"}),
    ] {
        assert_eq!(request(bad.clone())["status"], "error", "{bad}");
    }
    // In a block (the solver cached), every answer is the one the line gets alone: a compose
    // refused for giving both a convention and axes does not answer the next one.
    let lines = [
        json!({"op": "compose", "convention": "ZXZ", "axes": [[0,0,1],[1,0,0],[0,0,1]], "angles": a})
            .to_string(),
        json!({"op": "compose", "convention": "ZXZ", "angles": a}).to_string(),
        json!({"op": "compose", "convention": "ZXZ", "extrinsic": false, "angles": a}).to_string(),
        json!({"op": "compose", "convention": "ZXZ", "angles": a}).to_string(),
    ];
    let lines: Vec<&str> = lines.iter().map(String::as_str).collect();
    let block = dual_euler_cli::protocol::answer_lines(&lines);
    for (l, b) in lines.iter().zip(&block) {
        assert_eq!(b, &dual_euler_cli::protocol::answer_line(l), "{l}");
    }
    assert_eq!(block[1]["status"], "ok");
    bin()
        .args(["compose", "--angles", "1,2,3"])
        .assert()
        .code(2);
    refused(
        bin().args([
            "compose",
            "--convention",
            "ZXZ",
            "--angles",
            "1,2,3",
            "--extrinsic",
        ]),
        &["--extrinsic goes with --axes"],
    );
}

// -------------------------------------------------------------------------------------------
// 5. The ops in the help and man page, `kind` in every answer

#[test]
fn batch_help_and_the_man_page_list_every_op_and_field() {
    let help = stdout(bin().args(["batch", "--help"]));
    let man = stdout(bin().arg("man"));
    for op in dual_euler_cli::protocol::Op::ALL {
        for text in [&help, &man] {
            assert!(
                text.contains(&format!("\"{}\"", op.name())),
                "{}",
                op.name()
            );
        }
        for (field, _) in op.fields() {
            assert!(help.contains(&format!("{field}: ")), "{field} in\n{help}");
        }
    }
    assert!(man.contains("scalar_first") && man.contains("normalize"));
    let dir = tmp("man");
    bin().args(["man", "--dir"]).arg(&dir).assert().success();
    let page = std::fs::read_to_string(dir.join("dual-euler-batch.1")).unwrap();
    assert!(page.contains("compose") && page.contains("joints"));
}

#[test]
fn every_json_answer_has_a_kind() {
    let theta = THETA.map(|x| x.to_string()).join(",");
    for (args, kind) in [
        (
            vec![
                "euler",
                "--convention",
                "ZXZ",
                "--matrix",
                "1,0,0,0,0,-1,0,1,0",
            ],
            "regular",
        ),
        (
            vec![
                "euler",
                "--convention",
                "ZXZ",
                "--matrix",
                "1,0,0,0,1,0,0,0,1",
            ],
            "gimbal_lock",
        ),
        (
            vec![
                "davenport",
                "--axes",
                "0,0,1;1,0,0;0,1,1",
                "--matrix",
                "0,-1,0,1,0,0,0,0,1",
            ],
            "regular",
        ),
        (vec!["ik3c", "--robot", ROBOT, "--pose", E], "regular"),
        (
            vec![
                "fk3c", "--robot", ROBOT, "--angles", &theta, "--slides", SLIDES,
            ],
            "regular",
        ),
        (
            vec!["compose", "--convention", "ZXZ", "--angles", "1,2,3"],
            "regular",
        ),
    ] {
        let ans = json_out(&args);
        assert_eq!(ans["kind"], kind, "{args:?}: {ans}");
    }
    let answers = batch(concat!(
        r#"{"id": 1, "op": "euler", "convention": "ZXZ", "rotation": [[1,0,0],[0,0,-1],[0,1,0]]}"#,
        "\n",
        r#"{"id": 2, "op": "euler", "convention": "ZXZ"}"#,
        "\n",
        "not json\n",
    ));
    let kinds: Vec<&str> = answers
        .iter()
        .map(|a| a["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["regular", "invalid", "invalid"]);
    // A robot whose limits drop every solution: outside_limits, the library's kind.
    let mut robot = paper_robot_json();
    robot["limits"] = json!([{"angle": [-10, 10]}, {}, {}]);
    let ans = request(json!({"op": "ik3c", "robot": robot, "pose": e_rows()}));
    assert_eq!(ans["kind"], "outside_limits", "{ans}");
}
