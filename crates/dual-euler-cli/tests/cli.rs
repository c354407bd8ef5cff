//! The command-line tool: every subcommand, the batch protocol and the bad-input cases, each
//! answer checked by composing it back through the library.
use assert_cmd::Command;
use dual_euler::{Convention, DavenportSolver};
use nalgebra::{Matrix3, Vector3};
use serde_json::{Value, json};

const ROBOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../dual-euler/examples/paper_3c.toml"
);
const E: &str = "0,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1";

fn bin() -> Command {
    Command::cargo_bin("dual-euler").unwrap()
}

fn run_json(args: &[&str]) -> Value {
    let out = bin()
        .args(args)
        .arg("--json")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).unwrap()
}

fn batch(input: &str) -> Vec<Value> {
    let out = bin()
        .arg("batch")
        .write_stdin(input)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn angles(v: &Value) -> [f64; 3] {
    let a = v["angles"].as_array().unwrap();
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

#[test]
fn paper_reproduces_both_examples() {
    let out = bin()
        .arg("paper")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    for expected in [
        "48.6355",
        "-139.7892",
        "43.1602",
        "136.8398",
        "89.5378",
        "40.4622",
    ] {
        assert!(text.contains(expected), "{expected} missing from\n{text}");
    }
}

#[test]
fn euler_one_shot_composes_back() {
    let r = Convention::parse("zyx")
        .unwrap()
        .compose([0.3f64, -0.2, 1.1]);
    let m: Vec<String> = (0..9).map(|k| r[(k / 3, k % 3)].to_string()).collect();
    let ans = run_json(&["euler", "--convention", "zyx", "--matrix", &m.join(",")]);
    assert_eq!(ans["status"], "ok");
    for s in ans["solutions"].as_array().unwrap() {
        let back = Convention::parse("zyx").unwrap().compose(angles(s));
        assert!((back.matrix() - r.matrix()).abs().max() < 1e-14);
    }
    // Degrees in and out, and the table names the kind.
    let out = bin()
        .args([
            "euler",
            "--convention",
            "ZXZ",
            "--axis-angle",
            "0,0,1,30",
            "--degrees",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains("kind: gimbal lock"), "{text}");
    assert!(text.contains("30.000000"), "{text}");
    let ans = run_json(&["euler", "--convention", "xyz", "--quaternion", "1,0,0,0"]);
    assert_eq!(ans["status"], "ok");
}

#[test]
fn davenport_one_shot_composes_back() {
    let axes = [
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 1.0),
    ];
    let solver = DavenportSolver::new(axes).unwrap();
    let r = solver.compose([0.4, -0.7, 1.2]);
    let m: Vec<String> = (0..9).map(|k| r[(k / 3, k % 3)].to_string()).collect();
    let ans = run_json(&[
        "davenport",
        "--axes",
        "0,0,1;1,0,0;0,1,1",
        "--matrix",
        &m.join(","),
    ]);
    assert_eq!(ans["solutions"].as_array().unwrap().len(), 2);
    for s in ans["solutions"].as_array().unwrap() {
        assert!(
            (solver.compose(angles(s)).matrix() - r.matrix())
                .abs()
                .max()
                < 1e-14
        );
    }
    let ans = run_json(&[
        "davenport",
        "--axes",
        "0,0,1;1,0,0;0,1,1",
        "--axis-angle",
        "1,0,0,3.0",
    ]);
    assert!(ans["status"] == "ok" || ans["status"] == "unreachable");
}

#[test]
fn ik3c_fk3c_and_screw_one_shots() {
    let ans = run_json(&["ik3c", "--robot", ROBOT, "--pose", E]);
    let sols = ans["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 2);
    for s in sols {
        let a = angles(s).map(|x| x.to_string()).join(",");
        let d: Vec<String> = s["slides"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.to_string())
            .collect();
        let fk = run_json(&[
            "fk3c",
            "--robot",
            ROBOT,
            "--angles",
            &a,
            "--slides",
            &d.join(","),
        ]);
        let pose = fk["pose"].as_array().unwrap();
        let e: Vec<f64> = E.split(',').map(|x| x.parse().unwrap()).collect();
        for r in 0..4 {
            for c in 0..4 {
                let v = pose[r][c].as_f64().unwrap();
                assert!((v - e[4 * r + c]).abs() < 1e-10, "{v} vs {}", e[4 * r + c]);
            }
        }
    }
    let ans = run_json(&[
        "screw",
        "--line",
        "0,0,1;0,0,0",
        "--line",
        "1,0,0;0,1,0",
        "--line",
        "0,1,1;1,0,0",
        "--transform",
        "1,0,0,1,0,1,0,2,0,0,1,3,0,0,0,1",
    ]);
    assert_eq!(ans["status"], "ok");
    assert_eq!(ans["solutions"].as_array().unwrap().len(), 2);
}

fn fails_with(args: &[&str], code: i32, text: &str) {
    let out = bin()
        .args(args)
        .assert()
        .code(code)
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8_lossy(&out);
    assert!(err.contains(text), "{err:?} lacks {text:?}");
}

#[test]
fn one_shot_errors_exit_1_and_usage_errors_exit_2() {
    let eye = "1,0,0,0,1,0,0,0,1";
    fails_with(
        &["euler", "--convention", "ZZX", "--matrix", eye],
        1,
        "not one of the 24",
    );
    fails_with(
        &[
            "euler",
            "--convention",
            "ZXZ",
            "--matrix",
            "2,0,0,0,1,0,0,0,1",
        ],
        1,
        "not orthonormal",
    );
    fails_with(
        &["euler", "--convention", "ZXZ", "--matrix", "1,0,0"],
        1,
        "expected 9",
    );
    fails_with(
        &["davenport", "--axes", "0,0,1;0,0,2;1,0,0", "--matrix", eye],
        1,
        "parallel",
    );
    fails_with(
        &["ik3c", "--robot", "/nonexistent.toml", "--pose", E],
        1,
        "nonexistent",
    );
    fails_with(
        &["screw", "--line", "0,0,1;0,0,0", "--transform", "1"],
        1,
        "three lines",
    );
    fails_with(&["euler", "--convention", "ZXZ"], 2, "required");
    fails_with(&["frobnicate"], 2, "unrecognized");
}

#[test]
fn batch_answers_every_line_in_order() {
    let robot: Value = serde_json::from_str(
        r#"{"links": [{"alpha": -0.5235987755982988, "a": 35}, {"alpha": 1.2217304763960306, "a": 0}, {"alpha": 0, "a": 30}],
            "tool": [[1,0,0,0],[0,1,0,0],[0,0,1,50],[0,0,0,1]]}"#,
    )
    .unwrap();
    let e = json!([[0, 0, -1, -115], [0, 1, 0, 25], [1, 0, 0, 85], [0, 0, 0, 1]]);
    let eye = json!([[1, 0, 0], [0, 1, 0], [0, 0, 1]]);
    let requests = [
        json!({"id": 1, "op": "euler", "convention": "ZXZ", "rotation": [[1,0,0],[0,0,-1],[0,1,0]]}),
        json!({"id": "q", "op": "euler", "convention": "zxz", "quaternion": [1, 0, 0, 0]}),
        json!({"id": 3, "op": "davenport", "axes": [[0,0,1],[1,0,0],[0,1,1]], "rotation": eye}),
        json!({"id": 4, "op": "davenport", "axes": [[0,0,1],[1,0,0],[0,1,1]], "rotation": eye, "extrinsic": true}),
        json!({"id": 5, "op": "screw", "lines": [{"direction": [0,0,1], "point": [0,0,0]}, {"direction": [1,0,0], "point": [0,1,0]}, {"direction": [0,1,1], "point": [1,0,0]}],
               "transform": [[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]]}),
        json!({"id": 6, "op": "ik3c", "robot": robot, "pose": e}),
        json!({"id": [7], "op": "fk3c", "robot": robot, "joints": {"angles": [0,0,0], "slides": [0,0,0]}}),
        json!({"id": 8, "op": "davenport", "axes": [[0,0,1],[1,0,0],[0,0,1]], "rotation": [[1,0,0],[0,-1,0],[0,0,-1]]}),
    ];
    let mut input: String = requests.iter().map(|r| format!("{r}\n")).collect();
    // Bad lines, answered in-band; the last line has no newline.
    let bad = [
        ("not json", "not JSON"),
        ("[1, 2]", "JSON object"),
        (r#"{"id": 10}"#, "missing field `op`"),
        (r#"{"id": 11, "op": "rotate"}"#, "unknown op"),
        (
            r#"{"id": 12, "op": "euler", "convention": "ZXZ"}"#,
            "missing field `rotation`",
        ),
        (
            r#"{"id": 13, "op": "euler", "convention": "ZXZ", "rotation": [[1,0],[0,1]]}"#,
            "rotation must have 3 rows",
        ),
        (
            r#"{"id": 14, "op": "euler", "convention": "ZYZY", "rotation": [[1,0,0],[0,1,0],[0,0,1]]}"#,
            "not one of the 24",
        ),
        (
            r#"{"id": 15, "op": "euler", "convention": "ZXZ", "rotation": [[1,0,0],[0,1,0],[0,0,"x"]]}"#,
            "rotation[2][2] must be a finite number",
        ),
        (
            r#"{"id": 16, "op": "euler", "convention": "ZXZ", "rotation": [[1,0,0],[0,1,0],[0,0,1e999]]}"#,
            "not JSON",
        ),
        (
            r#"{"id": 17, "op": "davenport", "axes": [[0,0,0],[1,0,0],[0,1,0]], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}"#,
            "zero",
        ),
        (
            r#"{"id": 18, "op": "davenport", "axes": [[0,0,1],[0,0,3],[0,1,0]], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}"#,
            "parallel",
        ),
        (
            r#"{"id": 19, "op": "davenport", "axes": [[0,0,1],[1,0,0],[0,1,0]], "rotation": [[1,0,0],[0,1,0],[0,0,-1]]}"#,
            "not a rotation",
        ),
        (
            r#"{"id": 20, "op": "screw", "lines": [{"direction": [0,0,1], "point": [0,0,0]}], "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
            "three objects",
        ),
        (
            r#"{"id": 21, "op": "screw", "lines": [{"direction": [0,0,1], "point": [0,0,0]}, {"direction": [1,0,0], "point": [0,1,0]}, {"direction": [0,1,1], "point": [1,0,0]}], "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]}"#,
            "not a homogeneous",
        ),
        (
            r#"{"id": 22, "op": "ik3c", "robot": {"links": [{"alpha": 1, "a": 0}, {"alpha": 1, "a": 0}]}, "pose": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
            "length 2",
        ),
        (
            r#"{"id": 23, "op": "fk3c", "robot": {"links": [{"alpha": 1, "a": 0}, {"alpha": 1, "a": 0}, {"alpha": 1, "a": 0}]}, "joints": {"angles": [0, 0]}}"#,
            "joints.angles must have 3 entries",
        ),
    ];
    for (line, _) in &bad {
        input.push_str(line);
        input.push('\n');
    }
    input.pop();
    let answers = batch(&input);
    assert_eq!(answers.len(), requests.len() + bad.len());
    for (req, ans) in requests.iter().zip(&answers) {
        assert_eq!(ans["id"], req["id"]);
        assert_eq!(ans["status"], "ok", "{ans}");
    }
    // ZXZ of R_x(90): regular, both sets compose back.
    let conv = Convention::parse("ZXZ").unwrap();
    let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    for s in answers[0]["solutions"].as_array().unwrap() {
        assert!((conv.compose(angles(s)).matrix() - r).abs().max() < 1e-15);
    }
    assert_eq!(answers[1]["degenerate"]["kind"], "gimbal_lock");
    assert_eq!(answers[5]["solutions"].as_array().unwrap().len(), 2);
    assert!(answers[6]["pose"].is_array());
    assert_eq!(answers[7]["degenerate"]["kind"], "gimbal_lock");
    for ((_, expected), ans) in bad.iter().zip(&answers[requests.len()..]) {
        assert_eq!(ans["status"], "error");
        let msg = ans["error"].as_str().unwrap();
        assert!(msg.contains(expected), "{msg:?} lacks {expected:?}");
    }
    assert_eq!(answers[requests.len() + 2]["id"], 10);
}

#[test]
fn batch_reports_unreachable_and_takes_empty_input() {
    let req = json!({"id": 1, "op": "davenport", "axes": [[0,0,1],[1,0,0],[0,0,1]],
                     "rotation": [[1,0,0],[0,1,0],[0,0,1]]});
    let ans = batch(&format!("{req}\n"));
    assert_eq!(ans[0]["status"], "ok");
    // Axes z, x, x: R_x(90) R_z(90)... an orientation with n1 . R n3 out of range.
    let req = json!({"id": 2, "op": "davenport", "axes": [[0,0,1],[0.6,0,0.8],[0,0,1]],
                     "rotation": [[1,0,0],[0,-1,0],[0,0,-1]]});
    let ans = batch(&format!("{req}\n"));
    assert_eq!(ans[0]["status"], "unreachable", "{}", ans[0]);
    assert!(ans[0]["residual"].as_f64().unwrap() > 0.1);
    assert!(batch("").is_empty());
}

#[test]
fn batch_streams_many_lines_with_bad_ones_in_order() {
    let good = r#"{"op": "davenport", "axes": [[0,0,1],[1,0,0],[0,1,1]], "rotation": [[0,-1,0],[1,0,0],[0,0,1]], "id": "#;
    let mut input = String::new();
    let n = 100_000;
    for i in 0..n {
        if i % 7 == 3 {
            input.push_str(&format!("{{\"id\": {i}, \"op\": 5}}\n"));
        } else {
            input.push_str(&format!("{good}{i}}}\n"));
        }
    }
    let answers = batch(&input);
    assert_eq!(answers.len(), n);
    for (i, a) in answers.iter().enumerate() {
        assert_eq!(a["id"], i, "answers out of order");
        let expected = if i % 7 == 3 { "error" } else { "ok" };
        assert_eq!(a["status"], expected);
    }
}

#[test]
fn batch_into_a_closed_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader, Write};
    use std::process::{Command as Std, Stdio};
    let mut child = Std::new(assert_cmd::cargo::cargo_bin("dual-euler"))
        .arg("batch")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let line =
        r#"{"id": 1, "op": "euler", "convention": "ZXZ", "quaternion": [0.5, 0.5, 0.5, 0.5]}"#;
    let writer = std::thread::spawn(move || {
        for _ in 0..200_000 {
            if writeln!(stdin, "{line}").is_err() {
                break;
            }
        }
    });
    // Read one answer, then close the pipe, as `| head -1` does.
    let mut first = String::new();
    BufReader::new(stdout).read_line(&mut first).unwrap();
    assert!(first.contains("\"ok\""));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{:?} {err}", out.status);
}

/// An interactive client writes one request and waits for its answer before the next: the
/// tool answers what has arrived without waiting for a full block.
#[test]
fn batch_answers_an_interactive_client_line_by_line() {
    use std::io::{BufRead, BufReader, Write};
    use std::process::{Command as Std, Stdio};
    let mut child = Std::new(assert_cmd::cargo::cargo_bin("dual-euler"))
        .arg("batch")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let (tx, rx) = std::sync::mpsc::channel();
    // Reads answers on a thread so that a hang fails the test instead of blocking it.
    std::thread::spawn(move || {
        let mut line = String::new();
        while stdout.read_line(&mut line).unwrap_or(0) > 0 {
            let _ = tx.send(std::mem::take(&mut line));
        }
    });
    for id in 0..3 {
        let req = json!({"id": id, "op": "euler", "convention": "ZXZ",
                         "rotation": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]});
        writeln!(stdin, "{req}").unwrap();
        stdin.flush().unwrap();
        let answer = rx
            .recv_timeout(std::time::Duration::from_secs(20))
            .expect("an answer before the next request");
        let v: Value = serde_json::from_str(&answer).unwrap();
        assert_eq!(v["id"], id);
        assert_eq!(v["status"], "ok");
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
}
