//! `dual-euler series` and `dual-euler render`: CSV round trips in every input layout (each row
//! checked against the generating values and by composing back), trajectories through gimbal
//! lock without jumps, and the SVG files parsed.
use assert_cmd::Command;
use dual_euler::screw::{Line, Screw};
use dual_euler::{Convention, GeneralizedDualSolver, ThreeC};
use nalgebra::{Isometry3, Matrix3, Matrix4, UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};

const ROBOT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../dual-euler/examples/paper_3c.toml"
);

fn bin() -> Command {
    Command::cargo_bin("dual-euler").unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dual-euler-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The output CSV as (header, rows of fields).
fn run_series(args: &[&str], csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let input = tmp(&format!("in-{}.csv", args.join("_").len() + csv.len()));
    std::fs::write(&input, csv).unwrap();
    let out = bin()
        .arg("series")
        .args(args)
        .arg("--input")
        .arg(&input)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

fn csv_row(t: f64, values: &[f64]) -> String {
    std::iter::once(t)
        .chain(values.iter().copied())
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// A pose in one of the four layouts (`columns` = 5, 8, 10 or 13).
fn layout(m: &Matrix4<f64>, columns: usize) -> Vec<f64> {
    let r = m.fixed_view::<3, 3>(0, 0).into_owned();
    let q = UnitQuaternion::from_matrix(&r);
    let t = [m[(0, 3)], m[(1, 3)], m[(2, 3)]];
    match columns {
        5 => vec![q.i, q.j, q.k, q.w],
        8 => vec![q.i, q.j, q.k, q.w, t[0], t[1], t[2]],
        10 => (0..9).map(|k| r[(k / 3, k % 3)]).collect(),
        13 => (0..12).map(|k| m[(k / 4, k % 4)]).collect(),
        _ => unreachable!(),
    }
}

fn homogeneous(r: &Matrix3<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    m
}

#[test]
fn euler_series_round_trips_in_every_layout() {
    let zxz = Convention::parse("ZXZ").unwrap();
    // Angles that run past pi (a1, a3) and through zero (a2): unwrapped output must follow.
    let truth = |t: f64| [0.3 + 4.0 * t, 0.4 - t, 1.0 - 5.0 * t];
    for columns in [5, 8, 10, 13] {
        // A header names a quaternion's columns (issue 27); a matrix's names are free.
        let names = match columns {
            5 => "qx,qy,qz,qw",
            8 => "qx,qy,qz,qw,x,y,z",
            _ => "c1,c2,c3,c4,c5,c6,c7,c8,c9,c10,c11,c12",
        };
        let mut csv = format!("# a comment line\ntime,{names}\n");
        for k in 0..200 {
            let t = f64::from(k) / 199.0;
            let m = homogeneous(zxz.compose(truth(t)).matrix());
            csv += &csv_row(t, &layout(&m, columns));
            csv.push('\n');
        }
        let (header, rows) = run_series(&["--convention", "ZXZ", "--start", "0.3,0.4,1"], &csv);
        assert_eq!(header, ["t", "a1", "a2", "a3", "kind", "residual"]);
        assert_eq!(rows.len(), 200, "{columns} columns");
        for (k, row) in rows.iter().enumerate() {
            let t = f64::from(k as u32) / 199.0;
            assert_eq!(num(&row[0]), t);
            let a = [num(&row[1]), num(&row[2]), num(&row[3])];
            let want = truth(t);
            for i in 0..3 {
                assert!(
                    (a[i] - want[i]).abs() < 1e-9,
                    "{columns} cols, row {k}: {a:?} vs {want:?}"
                );
            }
            let back = zxz.compose(a);
            let target = zxz.compose(want);
            assert!((back.matrix() - target.matrix()).amax() < 1e-12);
            assert_eq!(
                row[4],
                if (0.4 - t).abs() < 1e-15 {
                    "gimbal_lock"
                } else {
                    "regular"
                }
            );
            assert_eq!(row[5], "");
        }
    }
}

#[test]
fn euler_series_in_degrees_and_from_standard_input() {
    let zxz = Convention::parse("zxz").unwrap();
    let mut csv = String::new();
    for k in 0..10 {
        let t = f64::from(k) / 10.0;
        let m = homogeneous(zxz.compose([t, 0.5, -t]).matrix());
        csv += &csv_row(t, &layout(&m, 10));
        csv.push('\n');
    }
    let out = bin()
        .args([
            "series",
            "--convention",
            "zxz",
            "--degrees",
            "--start",
            "0,28,0",
        ])
        .write_stdin(csv)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(4).map(num).collect())
        .collect();
    assert_eq!(rows.len(), 10);
    for r in rows {
        assert!(
            (r[1] - r[0].to_degrees()).abs() < 1e-9 && (r[2] - 0.5f64.to_degrees()).abs() < 1e-9
        );
    }
}

/// Lines where joint axes 1 and 3 are parallel when `a2 = 0`: the trajectory crosses it.
fn lock_lines() -> [Line<f64>; 3] {
    [
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::x(), Vector3::new(0.0, 0.0, 1.0)).unwrap(),
        Line::new(Vector3::z(), Vector3::new(1.0, 0.5, 0.0)).unwrap(),
    ]
}

fn line_args(lines: &[Line<f64>; 3]) -> Vec<String> {
    lines
        .iter()
        .flat_map(|l| {
            let d = l.direction();
            let p = l.point();
            [
                "--line".to_string(),
                format!("{},{},{};{},{},{}", d.x, d.y, d.z, p.x, p.y, p.z),
            ]
        })
        .collect()
}

#[test]
fn screw_series_round_trips_and_passes_through_gimbal_lock_without_jumps() {
    let lines = lock_lines();
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let truth = |t: f64| {
        [
            Screw::new(0.2 + 2.0 * t, 0.5 - t),
            Screw::new(t - 0.5, 0.3 + 0.2 * t),
            Screw::new(3.0 - 2.0 * t, 0.2 * t),
        ]
    };
    let mut csv = String::from("t,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23\n");
    let n = 101;
    let poses: Vec<Isometry3<f64>> = (0..n)
        .map(|k| solver.compose(truth(f64::from(k) / 100.0)))
        .collect();
    for (k, p) in poses.iter().enumerate() {
        csv += &csv_row(k as f64 / 100.0, &layout(&p.to_homogeneous(), 13));
        csv.push('\n');
    }
    let mut args = line_args(&lines);
    args.extend(["--start".into(), "0.2,-0.5,3,0.5,0.3,0".into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (header, rows) = run_series(&args, &csv);
    assert_eq!(
        header,
        ["t", "a1", "a2", "a3", "d1", "d2", "d3", "kind", "residual"]
    );
    assert_eq!(rows.len(), n as usize);
    let mut prev: Option<Vec<f64>> = None;
    let mut locks = 0;
    for (k, row) in rows.iter().enumerate() {
        let v: Vec<f64> = row[1..7].iter().map(|s| num(s)).collect();
        let set: [Screw<f64>; 3] = core::array::from_fn(|i| Screw::new(v[i], v[i + 3]));
        // Every row composes back to its pose.
        let back = solver.compose(set);
        assert!(
            dual_euler::screw::motion_residual(&back, &poses[k]) < 1e-11,
            "row {k}: {row:?}"
        );
        if row[7] == "gimbal_lock" {
            locks += 1;
            assert_eq!(k, 50);
        } else {
            assert_eq!(row[7], "regular", "row {k}");
            // Away from the lock, the generating trajectory itself.
            let want = truth(k as f64 / 100.0);
            for i in 0..3 {
                assert!(
                    (set[i].angle - want[i].angle).abs() < 1e-9,
                    "row {k}: {set:?}"
                );
                assert!(
                    (set[i].slide - want[i].slide).abs() < 1e-9,
                    "row {k}: {set:?}"
                );
            }
        }
        // No jumps: consecutive frames move by about one step (0.02 rad, 0.01 in slides).
        if let Some(p) = &prev {
            let jump = (0..6).fold(0.0f64, |m, i| m.max((v[i] - p[i]).abs()));
            assert!(jump < 0.05, "row {k}: jump {jump} from {p:?} to {v:?}");
        }
        prev = Some(v);
    }
    assert_eq!(locks, 1);
}

#[test]
fn robot_series_follows_the_joints() {
    let robot: dual_euler::three_c::RobotDescription =
        toml::from_str(&std::fs::read_to_string(ROBOT).unwrap()).unwrap();
    let robot: ThreeC<f64> = robot.build().unwrap();
    let truth = |t: f64| dual_euler::three_c::Joints {
        angles: [0.5 + 2.0 * t, -1.0 + 3.0 * t, 2.5 + 2.0 * t],
        slides: [10.0 + 20.0 * t, 5.0 * (3.0 * t).sin(), 40.0 - 10.0 * t],
    };
    let mut csv = String::new();
    for k in 0..=100 {
        let t = f64::from(k) / 100.0;
        let m = robot.forward(&truth(t)).to_homogeneous();
        csv += &csv_row(t, &layout(&m, 8));
        csv.push('\n');
    }
    // The paper's robot says `degrees = true`: --start and the angles are in degrees.
    let start = format!(
        "{},{},{},10,0,40",
        0.5f64.to_degrees(),
        (-1f64).to_degrees(),
        2.5f64.to_degrees()
    );
    let (_, rows) = run_series(&["--robot", ROBOT, "--start", &start], &csv);
    assert_eq!(rows.len(), 101);
    for (k, row) in rows.iter().enumerate() {
        let want = truth(f64::from(k as u32) / 100.0);
        for i in 0..3 {
            assert!(
                (num(&row[1 + i]).to_radians() - want.angles[i]).abs() < 1e-9,
                "row {k}: {row:?}"
            );
            assert!(
                (num(&row[4 + i]) - want.slides[i]).abs() < 1e-9,
                "row {k}: {row:?}"
            );
        }
    }
}

fn svg_texts(path: &Path) -> (usize, Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let lines = doc
        .descendants()
        .filter(|n| matches!(n.tag_name().name(), "polyline" | "line" | "path"))
        .count();
    let texts = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text().map(|s| s.trim().to_string()))
        .collect();
    (lines, texts)
}

#[test]
fn series_plot_is_an_svg_with_both_panels() {
    let lines = lock_lines();
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let mut csv = String::new();
    for k in 0..50 {
        let t = f64::from(k) / 49.0;
        let p = solver.compose([
            Screw::new(t, 0.1),
            Screw::new(0.5 - t, t),
            Screw::new(1.0, -t),
        ]);
        csv += &csv_row(t, &layout(&p.to_homogeneous(), 13));
        csv.push('\n');
    }
    let input = tmp("plot-in.csv");
    std::fs::write(&input, csv).unwrap();
    let plot = tmp("plot.svg");
    bin()
        .arg("series")
        .args(line_args(&lines))
        .arg("--input")
        .arg(&input)
        .arg("--plot")
        .arg(&plot)
        .arg("--output")
        .arg(tmp("plot-out.csv"))
        .assert()
        .success();
    let (drawn, texts) = svg_texts(&plot);
    assert!(drawn >= 6, "{drawn} lines drawn");
    for label in ["angles", "slides", "a1", "a2", "a3", "d1", "d2", "d3", "t"] {
        assert!(
            texts.iter().any(|t| t == label),
            "no {label:?} in {texts:?}"
        );
    }
    let out = std::fs::read_to_string(tmp("plot-out.csv")).unwrap();
    assert_eq!(out.lines().count(), 51);
}

#[test]
fn render_draws_every_configuration() {
    let svg = tmp("robot.svg");
    bin()
        .args(["render", "--robot", ROBOT, "--degrees", "--output"])
        .arg(&svg)
        .args(["--pose", "0,0,-1,-115,0,1,0,25,1,0,0,85,0,0,0,1"])
        .assert()
        .success();
    let (drawn, texts) = svg_texts(&svg);
    assert!(drawn > 20, "{drawn} lines drawn");
    for label in ["solution 1", "solution 2", "base", "tool", "J1", "J2", "J3"] {
        assert!(
            texts.iter().any(|t| t == label),
            "no {label:?} in {texts:?}"
        );
    }
    // The paper's first joint angles, 43.16 and 136.84 degrees, written under the pictures.
    let thetas: Vec<&String> = texts.iter().filter(|t| t.starts_with("theta")).collect();
    assert_eq!(thetas.len(), 2);
    assert!(
        thetas.iter().any(|t| t.contains("43.16°")) && thetas.iter().any(|t| t.contains("136.84°"))
    );

    let one = tmp("one.svg");
    bin()
        .args([
            "render",
            "--robot",
            ROBOT,
            "--joints",
            "10,20,30;1,2,3",
            "--degrees",
            "--output",
        ])
        .arg(&one)
        .assert()
        .success();
    let (_, texts) = svg_texts(&one);
    assert!(texts.iter().any(|t| t == "configuration"));
    assert!(
        texts.iter().any(|t| t == "theta = 10.00°, 20.00°, 30.00°"),
        "{texts:?}"
    );
}

#[test]
fn series_answers_bad_rows_in_band_and_render_refuses_bad_input() {
    let input = tmp("bad.csv");
    // A bad row gets its own row (kind `invalid`), its message goes to standard error with the
    // line, and the run goes on with exit status 0.
    let answered = |csv: &str| {
        std::fs::write(&input, csv).unwrap();
        let out = bin()
            .args(["series", "--convention", "ZXZ", "--input"])
            .arg(&input)
            .assert()
            .code(0)
            .get_output()
            .clone();
        (
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (out, err) = answered("t,qw,qx,qy,qz\n0,1,0,0,0\n0.1,1,0,0\n0.2,1,0,0,0\n");
    assert!(err.contains("line 3") && err.contains("4 columns"), "{err}");
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 4, "{out}");
    assert_eq!(rows[2], "0.1,,,,invalid,", "{out}");
    assert!(rows[3].starts_with("0.2,") && rows[3].contains(",gimbal_lock,"));
    // Not a unit quaternion.
    let (out, err) = answered("0,2,0,0,0\n");
    assert!(err.contains("line 1"), "{err}");
    assert!(out.lines().nth(1).unwrap().ends_with("invalid,"), "{out}");
    bin()
        .args(["series", "--input"])
        .arg(&input)
        .assert()
        .code(1);
    bin()
        .args([
            "render",
            "--robot",
            ROBOT,
            "--output",
            "/nonexistent/x.svg",
            "--joints",
            "1,2",
        ])
        .assert()
        .code(1);
}
