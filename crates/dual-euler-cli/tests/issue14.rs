//! Issue 14: each finding of the command-line tool, as a user meets it. `DUAL_EULER_BIN` runs
//! these tests against another build of the binary (they fail on the one before the issue).
use assert_cmd::Command;
use serde_json::{Value, json};
use std::path::PathBuf;

const E: &str = "0,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1";

fn bin() -> Command {
    match std::env::var_os("DUAL_EULER_BIN") {
        Some(p) => Command::new(p),
        None => Command::cargo_bin("dual-euler").unwrap(),
    }
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dual-euler-issue14-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The paper's robot (degrees) with these joint limits, as a JSON file.
fn paper_robot(name: &str, limits: Value) -> (PathBuf, Value) {
    let robot = json!({
        "degrees": true,
        "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}],
        "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]],
        "limits": limits,
    });
    let path = tmp(name);
    std::fs::write(&path, robot.to_string()).unwrap();
    (path, robot)
}

fn theta1_limit(lo: f64, hi: f64) -> Value {
    json!([{"angle": [lo, hi]}, {}, {}])
}

fn stdout(cmd: &mut Command) -> String {
    String::from_utf8(cmd.assert().success().get_output().stdout.clone()).unwrap()
}

fn json_out(args: &[&str]) -> Value {
    serde_json::from_str(&stdout(bin().args(args))).unwrap()
}

fn batch_text(input: &str) -> String {
    stdout(bin().arg("batch").write_stdin(input))
}

fn batch(input: &str) -> Vec<Value> {
    batch_text(input)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn pose_rows(flat: &str) -> Value {
    let v: Vec<f64> = flat.split(',').map(|x| x.parse().unwrap()).collect();
    json!(v.chunks(4).map(|r| r.to_vec()).collect::<Vec<_>>())
}

fn theta1s(answer: &Value) -> Vec<f64> {
    let mut t: Vec<f64> = answer["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["angles"][0].as_f64().unwrap())
        .collect();
    t.sort_by(f64::total_cmp);
    t
}

fn close(got: &[f64], want: &[f64], tol: f64) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(g, w)| (g - w).abs() < tol)
}

/// An accepted angle is reported where the limit put it, by `ik3c` and `batch` (in degrees, the
/// robot's unit since issue 27): the tool no longer wraps angles after the library's check.
#[test]
fn accepted_angles_are_reported_inside_their_limits() {
    for (lo, hi, want) in [
        (130.0, 410.0, vec![136.8398, 403.1602]),
        (-400.0, -300.0, vec![-316.8398]),
        (400.0, 500.0, vec![403.1602, 496.8398]),
    ] {
        let (path, robot) = paper_robot(&format!("limits{lo}.json"), theta1_limit(lo, hi));
        let ans = json_out(&[
            "ik3c",
            "--robot",
            path.to_str().unwrap(),
            "--pose",
            E,
            "--degrees",
            "--json",
        ]);
        let got = theta1s(&ans);
        assert!(close(&got, &want, 1e-3), "[{lo}, {hi}]: {got:?} {ans}");
        let req = json!({"id": 1, "op": "ik3c", "robot": robot, "pose": pose_rows(E)});
        let ans = &batch(&format!("{req}\n{req}\n"))[1];
        let got = theta1s(ans);
        assert!(close(&got, &want, 1e-3), "batch [{lo}, {hi}]: {got:?}");
        // The table too.
        let table = stdout(bin().args([
            "ik3c",
            "--robot",
            path.to_str().unwrap(),
            "--pose",
            E,
            "--degrees",
        ]));
        let mut got: Vec<f64> = table
            .lines()
            .filter(|l| l.starts_with("solution"))
            .map(|l| l.split_whitespace().nth(4).unwrap().parse().unwrap())
            .collect();
        got.sort_by(f64::total_cmp);
        assert!(close(&got, &want, 1e-3), "table [{lo}, {hi}]: {table}");
    }
}

/// `series --robot` follows within the joint limits; with no solution allowed it says so.
#[test]
fn robot_series_honours_the_joint_limits() {
    let mut csv = String::new();
    for k in 0..5 {
        csv += &format!("{k},0,0,-1,-115,0,1,0,25,1,0,0,85\n");
    }
    let input = tmp("robot-series.csv");
    std::fs::write(&input, &csv).unwrap();
    let run = |lo: f64, hi: f64| {
        let (path, _) = paper_robot(&format!("series{lo}.json"), theta1_limit(lo, hi));
        stdout(
            bin()
                .args(["series", "--degrees", "--robot"])
                .arg(path)
                .arg("--input")
                .arg(&input),
        )
    };
    let out = run(0.0, 100.0);
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 5);
    for r in &rows {
        let theta1: f64 = r.split(',').nth(1).unwrap().parse().unwrap();
        assert!((theta1 - 43.1602).abs() < 1e-3, "{r}");
    }
    let out = run(300.0, 310.0);
    for r in out.lines().skip(1) {
        assert!(!r.contains("regular"), "{out}");
        assert!(r.ends_with(",outside_limits,"), "{out}");
    }
}

/// A lock family is intersected with a slide limit it can satisfy (the library's rule, seen
/// through `ik3c` and `batch`).
#[test]
fn a_lock_family_is_kept_by_a_slide_limit_it_can_meet() {
    let robot = json!({
        "degrees": true,
        "links": [{"alpha": 20, "a": 0}, {"alpha": 20, "a": 20}, {"alpha": 60, "a": 0}],
        "limits": [{"slide": [0, 1]}, {}, {}],
    });
    let fk = json!({"id": 0, "op": "fk3c", "robot": robot,
                    "joints": {"angles": [120f64.to_radians(), 180f64.to_radians(), 140f64.to_radians()],
                               "slides": [0, -10, -20]}});
    let pose = batch(&format!("{fk}\n"))[0]["pose"].clone();
    let ik = json!({"id": 1, "op": "ik3c", "robot": robot, "pose": pose});
    let ans = &batch(&format!("{ik}\n"))[0];
    assert_eq!(ans["status"], "ok", "{ans}");
    let sols = ans["solutions"].as_array().unwrap();
    assert!(!sols.is_empty(), "{ans}");
    for s in sols {
        let d1 = s["slides"][0].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&d1), "{ans}");
    }
}

/// Drop reasons are in the robot's units: degrees for a `degrees = true` robot, radians otherwise.
#[test]
fn drop_reasons_are_in_the_robots_units_and_in_degrees_under_degrees() {
    let (path, robot) = paper_robot("reason.json", theta1_limit(0.0, 100.0));
    let req = json!({"id": 1, "op": "ik3c", "robot": robot, "pose": pose_rows(E)});
    let ans = &batch(&format!("{req}\n"))[0];
    let reason = ans["dropped"][0]["reason"].as_str().unwrap();
    assert!(
        reason.contains("136.8") && reason.contains("100"),
        "{reason}"
    );
    // A robot in radians (answered in radians; asking it for degrees is refused since issue 27).
    let mut radians = robot.clone();
    radians["degrees"] = json!(false);
    radians["links"] = json!([
        {"alpha": (-30f64).to_radians(), "a": 35}, {"alpha": 70f64.to_radians(), "a": 0},
        {"alpha": 0, "a": 30}]);
    radians["limits"] = theta1_limit(0.0, 100f64.to_radians());
    let rad_path = tmp("reason-rad.json");
    std::fs::write(&rad_path, radians.to_string()).unwrap();
    let ans = json_out(&[
        "ik3c",
        "--robot",
        rad_path.to_str().unwrap(),
        "--pose",
        E,
        "--json",
    ]);
    let reason = ans["dropped"][0]["reason"].as_str().unwrap();
    assert!(
        reason.contains("2.388") && !reason.contains("deg"),
        "{reason}"
    );
    let table = stdout(bin().args([
        "ik3c",
        "--robot",
        path.to_str().unwrap(),
        "--pose",
        E,
        "--degrees",
    ]));
    assert!(table.contains("reason: theta1 = 136.8"), "{table}");
}

/// Values starting with a minus sign are values, not options.
#[test]
fn axes_and_lines_may_start_with_a_minus_sign() {
    let ans = json_out(&[
        "davenport",
        "--axes",
        "-1,0,0;0,1,0;-1,0,0",
        "--axis-angle",
        "0,1,0,0.5",
        "--json",
    ]);
    assert_eq!(ans["status"], "ok", "{ans}");
    let ans = json_out(&[
        "screw",
        "--line",
        "-1,0,0;0,0,0",
        "--line",
        "0,1,0;0,0,1",
        "--line",
        "-1,0,1;0,0,0",
        "--transform",
        "1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1",
        "--json",
    ]);
    assert!(
        ans["status"] == "ok" || ans["status"] == "unreachable",
        "{ans}"
    );
    let csv = tmp("minus.csv");
    std::fs::write(&csv, "0,1,0,0,0\n").unwrap();
    stdout(
        bin()
            .args(["series", "--axes", "-1,0,0;0,1,0;-1,0,0", "--input"])
            .arg(&csv),
    );
}

/// `series --plot` finishes on any finite time span and thins what a picture cannot show.
#[test]
fn series_plot_handles_any_span_and_thins_long_series() {
    let input = tmp("span.csv");
    std::fs::write(&input, "-1e308,1,0,0,0\n0,0.6,0.8,0,0\n1e308,0,1,0,0\n").unwrap();
    let plot = tmp("span.svg");
    bin()
        .args(["series", "--convention", "ZXZ", "--input"])
        .arg(&input)
        .arg("--plot")
        .arg(&plot)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .success();
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    let mut csv = String::with_capacity(200_000 * 40);
    for k in 0..200_000 {
        let a = f64::from(k) * 1e-3;
        csv += &format!(
            "{k},{},{},0,{}\n",
            (a / 2.0).cos(),
            (a / 2.0).sin() * 0.6,
            (a / 2.0).sin() * 0.8
        );
    }
    let input = tmp("long.csv");
    std::fs::write(&input, csv).unwrap();
    let plot = tmp("long.svg");
    bin()
        .args(["series", "--convention", "ZXZ", "--output"])
        .arg(tmp("long-out.csv"))
        .arg("--input")
        .arg(&input)
        .arg("--plot")
        .arg(&plot)
        .assert()
        .success();
    let size = std::fs::metadata(&plot).unwrap().len();
    assert!(size < 1_000_000, "{size} bytes of SVG for 200000 rows");
}

/// `series`: `--start` validated, a bad row answered in-band, header by names, messages
/// without the CSV library's debug output.
#[test]
fn series_rows_are_answered_like_batch_lines() {
    bin()
        .args(["series", "--convention", "ZXZ", "--start", "nan,0,0"])
        .write_stdin("0,1,0,0,0\n")
        .assert()
        .code(1);
    // A typo in the first data row is a bad row, not a header.
    let out = bin()
        .args(["series", "--convention", "ZXZ"])
        .write_stdin("0,1,0,0,O\n1,1,0,0,0\n2,x\n3,1,0,0,0\n")
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 5, "{text}");
    assert!(
        rows[1].starts_with("0,") && rows[1].ends_with(",invalid,"),
        "{text}"
    );
    assert!(rows[2].contains(",gimbal_lock,"), "{text}");
    assert!(rows[3].ends_with(",invalid,"), "{text}");
    assert!(rows[4].starts_with("3,"), "{text}");
    assert!(err.contains("line 1") && err.contains("line 3"), "{err}");
    assert!(!err.contains("StringRecord"), "{err}");
    // A header is named.
    let text = stdout(
        bin()
            .args(["series", "--convention", "ZXZ"])
            .write_stdin("t,qw,qx,qy,qz\n0,1,0,0,0\n"),
    );
    assert_eq!(text.lines().count(), 2, "{text}");
}

/// Ids come back byte for byte; unknown fields are refused by name (with the id).
#[test]
fn ids_are_echoed_and_unknown_fields_refused() {
    let rot = "[[1,0,0],[0,1,0],[0,0,1]]";
    let ids = [
        "123456789012345678901234567890",
        "1e2",
        "1e999",
        "-0.10",
        "\"a\\u0062\"",
        "{\"k\": [1, 2]}",
    ];
    let mut input = String::new();
    for id in ids {
        input += &format!(
            "{{\"id\": {id}, \"op\": \"euler\", \"convention\": \"ZXZ\", \"rotation\": {rot}}}\n"
        );
    }
    let text = batch_text(&input);
    assert_eq!(text.lines().count(), ids.len());
    for (line, id) in text.lines().zip(ids) {
        assert!(line.contains(&format!("\"id\":{id}")), "{line} lacks {id}");
    }
    // The same answer as a JSON value (the library half's `answer_line`), for any id.
    let v = dual_euler_cli::protocol::answer_line(input.lines().nth(2).unwrap());
    assert_eq!(v["status"], "ok");
    assert_eq!(v["id"], "1e999");
    let typo = r#"{"id": 7, "op": "euler", "convention": "ZXZ", "quaternion": [1, 0, 0, 0], "rotaton": [[1,0,0],[0,1,0],[0,0,1]]}"#;
    let wrong_op =
        r#"{"id": 8, "op": "euler", "convention": "ZXZ", "quaternion": [1, 0, 0, 0], "pose": 1}"#;
    let ans = batch(&format!("{typo}\n{wrong_op}\n"));
    assert_eq!(ans[0]["status"], "error");
    assert_eq!(ans[0]["id"], 7);
    assert!(
        ans[0]["error"].as_str().unwrap().contains("`rotaton`"),
        "{}",
        ans[0]
    );
    assert_eq!(ans[1]["status"], "error");
    assert!(
        ans[1]["error"].as_str().unwrap().contains("`pose`"),
        "{}",
        ans[1]
    );
}

/// The lock answers of every op have the same fields (the davenport one had no
/// `"determined"`).
#[test]
fn lock_answers_have_the_same_fields_in_every_op() {
    let id = "[[1,0,0],[0,1,0],[0,0,1]]";
    let euler = format!(r#"{{"op": "euler", "convention": "ZXZ", "rotation": {id}}}"#);
    let dav =
        format!(r#"{{"op": "davenport", "axes": [[0,0,1],[1,0,0],[0,0,1]], "rotation": {id}}}"#);
    let ans = batch(&format!("{euler}\n{dav}\n"));
    let keys = |a: &Value| {
        let mut k: Vec<String> = a["degenerate"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        k.sort();
        k
    };
    assert_eq!(ans[0]["degenerate"]["kind"], "gimbal_lock");
    assert_eq!(ans[1]["degenerate"]["kind"], "gimbal_lock");
    assert_eq!(keys(&ans[0]), keys(&ans[1]));
    assert!(keys(&ans[1]).contains(&"determined".to_string()));
    // The screw lock: the same fields, and the slide direction.
    let screw = r#"{"op": "screw", "lines": [{"direction": [0,0,1], "point": [0,0,0]}, {"direction": [1,0,0], "point": [0,0,0]}, {"direction": [0,0,1], "point": [1,0,0]}], "transform": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#;
    let s = &batch(&format!("{screw}\n"))[0];
    assert_eq!(s["degenerate"]["kind"], "gimbal_lock", "{s}");
    let mut want = keys(&ans[0]);
    want.push("free_slides".into());
    want.sort();
    assert_eq!(keys(s), want);
}

/// The docs state the tolerance on the last row of a 4x4, and the tool applies it.
#[test]
fn the_last_row_tolerance_is_documented_and_applied() {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/batch-protocol.md"
    ))
    .unwrap();
    assert!(
        doc.contains("last row `0 0 0 1` to `1e-6`"),
        "docs/batch-protocol.md"
    );
    let line = |w: f64| {
        json!({"op": "screw", "lines": [{"direction": [0,0,1], "point": [0,0,0]}, {"direction": [1,0,0], "point": [0,1,0]}, {"direction": [0,1,1], "point": [1,0,0]}],
               "transform": [[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,w,1]]})
    };
    let ans = batch(&format!("{}\n{}\n", line(1e-7), line(1e-5)));
    assert_ne!(ans[0]["status"], "error", "{}", ans[0]);
    assert_eq!(ans[1]["status"], "error", "{}", ans[1]);
}
