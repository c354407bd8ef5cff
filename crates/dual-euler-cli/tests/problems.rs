//! The registry's problems on the command line: the kappa goniometer (its op, its one-shot)
//! and `decompose`, the one-shot of any problem described as data; answers composed back
//! through the library.
use assert_cmd::Command;
use dual_euler::kappa::KappaGoniometer;
use nalgebra::{Matrix3, Rotation3};
use serde_json::{Value, json};

fn bin() -> Command {
    Command::cargo_bin("dual-euler").unwrap()
}

fn json_of(args: &[&str]) -> Value {
    let out = bin()
        .args(args)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    serde_json::from_slice(&out).unwrap()
}

/// The standard error of a command that must fail.
fn fails(args: &[&str]) -> String {
    let err = bin().args(args).assert().failure();
    String::from_utf8(err.get_output().stderr.clone()).unwrap()
}

fn matrix_arg(r: &Rotation3<f64>) -> String {
    let m = r.matrix();
    (0..9)
        .map(|k| format!("{:.17e}", m[(k / 3, k % 3)]))
        .collect::<Vec<_>>()
        .join(",")
}

fn sets(answer: &Value) -> Vec<[f64; 3]> {
    answer["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let a = s["angles"].as_array().unwrap();
            [0, 1, 2].map(|i| a[i].as_f64().unwrap())
        })
        .collect()
}

#[test]
fn kappa_settings_compose_back_from_every_surface() {
    let alpha = 50f64.to_radians();
    let g = KappaGoniometer::new(alpha).unwrap();
    let known = [[0.3, 1.2, -0.4], [-2.0, -0.7, 2.5], [1.0, 2.9, 0.1]];
    for s in known {
        let r = g.compose(s);
        let m = matrix_arg(&r);
        // The kappa one-shot in degrees, the generic one in radians, the batch op.
        let one = json_of(&[
            "kappa",
            "--alpha",
            "50",
            "--degrees",
            "--matrix",
            &m,
            "--json",
        ]);
        let problem = format!(r#"{{"problem": "kappa", "alpha": {alpha:e}}}"#);
        let generic = json_of(&["decompose", "--problem", &problem, "--matrix", &m, "--json"]);
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|i| (0..3).map(|j| r.matrix()[(i, j)]).collect())
            .collect();
        let line = json!({"op": "kappa", "alpha": alpha, "rotation": rows}).to_string();
        let out = bin().arg("batch").write_stdin(line).assert().success();
        let batch: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
        for (answer, degrees) in [(&one, true), (&generic, false), (&batch, false)] {
            assert_eq!(answer["kind"], "regular", "{answer}");
            let found = sets(answer);
            assert_eq!(found.len(), 2);
            for set in found {
                let set = if degrees {
                    set.map(f64::to_radians)
                } else {
                    set
                };
                let back = g.compose(set);
                assert!((back.matrix() - r.matrix()).abs().max() < 1e-9, "{answer}");
            }
        }
        // The generic one-shot and the op are the same answer.
        assert_eq!(generic, batch);
    }
}

#[test]
fn kappa_lock_reach_and_refusals() {
    let lock = json_of(&[
        "kappa",
        "--alpha",
        "50",
        "--degrees",
        "--axis-angle",
        "0,0,1,30",
        "--json",
    ]);
    assert_eq!(lock["kind"], "gimbal_lock");
    assert!((lock["degenerate"]["value"].as_f64().unwrap() - 30.0).abs() < 1e-9);
    let far = json_of(&[
        "kappa",
        "--alpha",
        "50",
        "--degrees",
        "--axis-angle",
        "1,0,0,120",
        "--json",
    ]);
    assert_eq!(far["kind"], "unreachable");
    assert!(far["residual"].as_f64().unwrap() > 0.1);
    let text = fails(&["kappa", "--alpha", "0", "--axis-angle", "1,0,0,1"]);
    assert!(text.contains("kappa alpha = 0 is outside"), "{text}");
    let line = r#"{"op": "kappa", "alpha": 0.8, "rotation": [[1,0,0],[0,1,0],[0,0,1]], "beta": 1}"#;
    let out = bin().arg("batch").write_stdin(line).assert().success();
    let answer: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(answer["status"], "error");
    assert!(
        answer["error"]
            .as_str()
            .unwrap()
            .contains("unknown field `beta`"),
        "{answer}"
    );
}

#[test]
fn decompose_reads_a_problem_file_and_refuses_an_unknown_one() {
    let dir = std::env::temp_dir().join(format!("dual-euler-problems-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("zxz.toml");
    std::fs::write(&file, "problem = \"euler\"\nconvention = \"ZXZ\"\n").unwrap();
    let r = dual_euler::Convention::parse("ZXZ")
        .unwrap()
        .compose([0.1, 0.2, 0.3]);
    let m: Matrix3<f64> = *r.matrix();
    let arg = (0..9)
        .map(|k| format!("{:.17e}", m[(k / 3, k % 3)]))
        .collect::<Vec<_>>()
        .join(",");
    let a = json_of(&[
        "decompose",
        "--problem",
        file.to_str().unwrap(),
        "--matrix",
        &arg,
        "--json",
    ]);
    assert_eq!(a["kind"], "regular");
    assert!((sets(&a)[0][1] - 0.2).abs() < 1e-12, "{a}");
    let err = bin()
        .args([
            "decompose",
            "--problem",
            r#"{"problem": "kepler"}"#,
            "--matrix",
            &arg,
        ])
        .assert()
        .failure();
    let text = String::from_utf8(err.get_output().stderr.clone()).unwrap();
    assert!(text.contains("unknown problem \"kepler\""), "{text}");
    // A rigid-motion problem wants 16 numbers.
    let err = bin()
        .args([
            "decompose",
            "--problem",
            r#"{"problem": "dual_zxz"}"#,
            "--matrix",
            &arg,
        ])
        .assert()
        .failure();
    let text = String::from_utf8(err.get_output().stderr.clone()).unwrap();
    assert!(text.contains("--matrix"), "{text}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_batch_protocol_answers_jacobians_and_covariances() {
    use dual_euler::rates::{AngleRates, angle_rates};
    use nalgebra::{Unit, Vector3};
    let conv = dual_euler::Convention::parse("ZYX").unwrap();
    let r = conv.compose([0.4, -0.3, 1.1]);
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| r.matrix()[(i, j)]).collect())
        .collect();
    let s = [[4e-6, 1e-6, 0.0], [1e-6, 2e-6, 0.0], [0.0, 0.0, 1e-6]];
    let line = json!({"op": "euler", "convention": "ZYX", "rotation": rows, "covariance": s});
    let out = bin()
        .arg("batch")
        .write_stdin(line.to_string())
        .assert()
        .success();
    let a: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(a["kind"], "regular", "{a}");
    let axes = [Vector3::z_axis(), Vector3::y_axis(), Vector3::x_axis()];
    for sol in a["solutions"].as_array().unwrap() {
        let angles: [f64; 3] = [0, 1, 2].map(|i| sol["angles"][i].as_f64().unwrap());
        let j: Vec<Vec<f64>> = serde_json::from_value(sol["jacobian"].clone()).unwrap();
        // The right Jacobian applied to a body angular velocity is the angle rates (the
        // library's rates, solved independently by least squares).
        for w in [Vector3::x(), Vector3::new(0.3, -1.0, 0.5)] {
            let AngleRates::Regular(want) = angle_rates(
                &axes.map(|a: Unit<Vector3<f64>>| a),
                dual_euler::Frame::Intrinsic,
                angles,
                &w,
                true,
                1e-8,
            ) else {
                panic!("regular")
            };
            for i in 0..3 {
                let got: f64 = (0..3).map(|c| j[i][c] * w[c]).sum();
                assert!((got - want[i]).abs() < 1e-12, "{got} vs {want:?}");
            }
        }
        // The covariance is J S J^T.
        let c: Vec<Vec<f64>> = serde_json::from_value(sol["covariance"].clone()).unwrap();
        for p in 0..3 {
            for q in 0..3 {
                let want: f64 = (0..3)
                    .flat_map(|u| (0..3).map(move |v| (u, v)))
                    .map(|(u, v)| j[p][u] * s[u][v] * j[q][v])
                    .sum();
                assert!((c[p][q] - want).abs() < 1e-18, "{p}{q}");
            }
        }
        assert_eq!(sol["adequate"], true);
        // W = [z, R_z y, R_z R_y x]: z and R_z y orthonormal, the third at angle b from the
        // plane they span, so its smallest singular value is sqrt(1 - |sin b|).
        let want = (1.0 - angles[1].sin().abs()).sqrt();
        assert!(
            (sol["conditioning"].as_f64().unwrap() - want).abs() < 1e-9,
            "{sol}"
        );
    }
    // A wrong size is refused in-band.
    let bad = json!({"op": "euler", "convention": "ZYX", "rotation": rows, "covariance": [[1.0]]});
    let out = bin()
        .arg("batch")
        .write_stdin(bad.to_string())
        .assert()
        .success();
    let a: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(a["status"], "error");
    assert!(
        a["error"]
            .as_str()
            .unwrap()
            .contains("covariance must have 3 rows"),
        "{a}"
    );
}

#[test]
fn one_shots_take_the_uncertainty_flags_as_the_batch_fields() {
    let args = [
        "euler",
        "--convention",
        "ZYX",
        "--axis-angle",
        "0.3,0.2,1,0.7",
        "--covariance",
        "4e-6,1e-6,0,1e-6,2e-6,0,0,0,1e-6",
        "--perturbation",
        "left",
        "--json",
    ];
    let one = json_of(&args);
    let sol = &one["solutions"][0];
    assert_eq!(sol["adequate"], true, "{one}");
    // The same request through the batch protocol.
    let m = matrix_arg(&Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(nalgebra::Vector3::new(0.3, 0.2, 1.0)),
        0.7,
    ));
    let v: Vec<f64> = m.split(',').map(|x| x.parse().unwrap()).collect();
    let rows: Vec<Vec<f64>> = (0..3).map(|i| v[3 * i..3 * i + 3].to_vec()).collect();
    let line = json!({"op": "euler", "convention": "ZYX", "rotation": rows, "perturbation": "left",
        "covariance": [[4e-6, 1e-6, 0.0], [1e-6, 2e-6, 0.0], [0.0, 0.0, 1e-6]]});
    let out = bin()
        .arg("batch")
        .write_stdin(line.to_string())
        .assert()
        .success();
    let batch: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let c1: Vec<Vec<f64>> = serde_json::from_value(sol["covariance"].clone()).unwrap();
    let c2: Vec<Vec<f64>> =
        serde_json::from_value(batch["solutions"][0]["covariance"].clone()).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            assert!((c1[i][j] - c2[i][j]).abs() < 1e-15, "{one} {batch}");
        }
    }
    // A 6x6 for a rigid motion; a count that is neither is refused by name.
    let text = fails(&[
        "euler",
        "--convention",
        "ZYX",
        "--axis-angle",
        "0,0,1,1",
        "--covariance",
        "1,2",
    ]);
    assert!(text.contains("--covariance"), "{text}");
}
