//! `dual-euler`: one-shot decompositions from the shell and a JSON Lines batch protocol over the
//! dual-euler library. No mathematics lives here: every subcommand builds a protocol request
//! (see `docs/batch-protocol.md`) and prints the library's answer.

use dual_euler_cli::protocol;

use clap::{Args, Parser, Subcommand};
use serde_json::{Value, json};
use std::io::{BufRead, BufWriter, IsTerminal, Write};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "dual-euler",
    version,
    about = "Euler, Davenport and screw decompositions, and 3C robot kinematics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's two worked examples (Sections 2 and 4).
    Paper,
    /// Euler angles in one of the 24 conventions ("ZXZ" intrinsic, "zxz" extrinsic).
    Euler {
        /// Convention, SciPy style.
        #[arg(long)]
        convention: String,
        #[command(flatten)]
        rotation: RotationInput,
        #[command(flatten)]
        out: Output,
    },
    /// Generalized (Davenport) Euler angles about three axes.
    Davenport {
        /// Three axes "x,y,z;x,y,z;x,y,z" (normalized by the tool).
        #[arg(long)]
        axes: String,
        /// Rotations about fixed axes (R = R_n3 R_n2 R_n1) instead of moving axes.
        #[arg(long)]
        extrinsic: bool,
        #[command(flatten)]
        rotation: RotationInput,
        #[command(flatten)]
        out: Output,
    },
    /// Generalized dual Euler angles: three screws about three lines.
    Screw {
        /// A line "dx,dy,dz;px,py,pz" (direction; point); give it three times.
        #[arg(long = "line", num_args = 1, required = true)]
        lines: Vec<String>,
        /// The rigid motion, 16 numbers of the 4x4 matrix, row-major, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        transform: String,
        #[command(flatten)]
        out: Output,
    },
    /// Inverse kinematics of a 3C robot: every solution.
    Ik3c {
        /// Robot file, TOML or JSON (by extension).
        #[arg(long)]
        robot: std::path::PathBuf,
        /// The pose, 16 numbers of the 4x4 matrix, row-major, comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        pose: String,
        #[command(flatten)]
        out: Output,
    },
    /// Forward kinematics of a 3C robot.
    Fk3c {
        /// Robot file, TOML or JSON (by extension).
        #[arg(long)]
        robot: std::path::PathBuf,
        /// Joint angles "t1,t2,t3".
        #[arg(long, allow_hyphen_values = true)]
        angles: String,
        /// Joint slides "d1,d2,d3".
        #[arg(long, allow_hyphen_values = true)]
        slides: String,
        #[command(flatten)]
        out: Output,
    },
    /// Answer JSON Lines requests from standard input, one answer line per request line.
    Batch,
}

#[derive(Args)]
#[group(required = true, multiple = false)]
struct RotationInput {
    /// Rotation matrix, 9 numbers row-major, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    matrix: Option<String>,
    /// Unit quaternion "w,x,y,z".
    #[arg(long, allow_hyphen_values = true)]
    quaternion: Option<String>,
    /// Axis and angle "x,y,z,angle".
    #[arg(long = "axis-angle", allow_hyphen_values = true)]
    axis_angle: Option<String>,
}

#[derive(Args)]
struct Output {
    /// Angles in degrees, in and out (robot files say their own unit).
    #[arg(long)]
    degrees: bool,
    /// Print the protocol's JSON answer instead of a table.
    #[arg(long)]
    json: bool,
}

fn numbers(s: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{what}: {e} in {s:?}"))?;
    if v.len() != n {
        return Err(format!(
            "{what}: expected {n} comma-separated numbers, got {}",
            v.len()
        ));
    }
    Ok(v)
}

fn rows(v: &[f64], n: usize) -> Value {
    json!(v.chunks(n).map(|r| r.to_vec()).collect::<Vec<_>>())
}

/// Adds the rotation to a request: the matrix as given, or converted (checked) by nalgebra.
fn rotation_fields(
    r: &RotationInput,
    degrees: bool,
    quaternion_ok: bool,
) -> Result<Vec<(&'static str, Value)>, String> {
    if let Some(m) = &r.matrix {
        return Ok(vec![("rotation", rows(&numbers(m, 9, "--matrix")?, 3))]);
    }
    if let Some(q) = &r.quaternion {
        let q = numbers(q, 4, "--quaternion")?;
        if quaternion_ok {
            return Ok(vec![("quaternion", json!(q))]);
        }
        let q = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
        let u = dual_euler::rotation::check_unit_quaternion(&q, &Default::default())
            .map_err(|e| format!("--quaternion: {e}"))?;
        let m = u.to_rotation_matrix();
        return Ok(vec![(
            "rotation",
            json!(
                (0..3)
                    .map(|i| [0, 1, 2].map(|j| m[(i, j)]))
                    .collect::<Vec<_>>()
            ),
        )]);
    }
    let aa = numbers(r.axis_angle.as_deref().unwrap_or(""), 4, "--axis-angle")?;
    let axis = dual_euler::rotation::unit_axis(&nalgebra::Vector3::new(aa[0], aa[1], aa[2]), 0)
        .map_err(|e| format!("--axis-angle: {e}"))?;
    let angle = if degrees { aa[3].to_radians() } else { aa[3] };
    let m = nalgebra::Rotation3::from_axis_angle(&axis, angle);
    Ok(vec![(
        "rotation",
        json!(
            (0..3)
                .map(|i| [0, 1, 2].map(|j| m[(i, j)]))
                .collect::<Vec<_>>()
        ),
    )])
}

fn read_robot(path: &std::path::Path) -> Result<Value, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--robot {}: {e}", path.display()))?;
    if path.extension().is_some_and(|e| e == "json") {
        serde_json::from_str(&text).map_err(|e| format!("--robot {}: {e}", path.display()))
    } else {
        let t: toml::Value =
            toml::from_str(&text).map_err(|e| format!("--robot {}: {e}", path.display()))?;
        serde_json::to_value(t).map_err(|e| format!("--robot {}: {e}", path.display()))
    }
}

fn request(command: &Command) -> Result<(Value, bool, bool), String> {
    let mut req = serde_json::Map::new();
    let (degrees, json_out) = match command {
        Command::Euler {
            convention,
            rotation,
            out,
        } => {
            req.insert("op".into(), json!("euler"));
            req.insert("convention".into(), json!(convention));
            for (k, v) in rotation_fields(rotation, out.degrees, true)? {
                req.insert(k.into(), v);
            }
            (out.degrees, out.json)
        }
        Command::Davenport {
            axes,
            extrinsic,
            rotation,
            out,
        } => {
            let parts: Vec<&str> = axes.split(';').collect();
            if parts.len() != 3 {
                return Err(format!(
                    "--axes: expected three axes separated by ';', got {}",
                    parts.len()
                ));
            }
            let ax: Vec<Vec<f64>> = parts
                .iter()
                .enumerate()
                .map(|(i, p)| numbers(p, 3, &format!("--axes, axis {}", i + 1)))
                .collect::<Result<_, _>>()?;
            req.insert("op".into(), json!("davenport"));
            req.insert("axes".into(), json!(ax));
            req.insert("extrinsic".into(), json!(extrinsic));
            for (k, v) in rotation_fields(rotation, out.degrees, false)? {
                req.insert(k.into(), v);
            }
            (out.degrees, out.json)
        }
        Command::Screw {
            lines,
            transform,
            out,
        } => {
            if lines.len() != 3 {
                return Err(format!(
                    "--line: give exactly three lines, got {}",
                    lines.len()
                ));
            }
            let mut ls = vec![];
            for (i, l) in lines.iter().enumerate() {
                let Some((d, p)) = l.split_once(';') else {
                    return Err(format!("--line {}: expected \"dx,dy,dz;px,py,pz\"", i + 1));
                };
                ls.push(json!({
                    "direction": numbers(d, 3, &format!("--line {} direction", i + 1))?,
                    "point": numbers(p, 3, &format!("--line {} point", i + 1))?,
                }));
            }
            req.insert("op".into(), json!("screw"));
            req.insert("lines".into(), json!(ls));
            req.insert(
                "transform".into(),
                rows(&numbers(transform, 16, "--transform")?, 4),
            );
            (out.degrees, out.json)
        }
        Command::Ik3c { robot, pose, out } => {
            req.insert("op".into(), json!("ik3c"));
            req.insert("robot".into(), read_robot(robot)?);
            req.insert("pose".into(), rows(&numbers(pose, 16, "--pose")?, 4));
            (out.degrees, out.json)
        }
        Command::Fk3c {
            robot,
            angles,
            slides,
            out,
        } => {
            let mut a = numbers(angles, 3, "--angles")?;
            if out.degrees {
                a.iter_mut().for_each(|x| *x = x.to_radians());
            }
            req.insert("op".into(), json!("fk3c"));
            req.insert("robot".into(), read_robot(robot)?);
            req.insert(
                "joints".into(),
                json!({"angles": a, "slides": numbers(slides, 3, "--slides")?}),
            );
            (out.degrees, out.json)
        }
        Command::Paper | Command::Batch => unreachable!("handled in main"),
    };
    Ok((Value::Object(req), degrees, json_out))
}

fn to_degrees(v: &mut Value) {
    match v {
        Value::Object(o) => {
            for (k, x) in o.iter_mut() {
                if k == "angles" {
                    if let Value::Array(a) = x {
                        for e in a.iter_mut() {
                            if let Some(f) = e.as_f64() {
                                *e = json!(f.to_degrees());
                            }
                        }
                    }
                } else if k == "value" {
                    if let Some(f) = x.as_f64() {
                        *x = json!(f.to_degrees());
                    }
                } else {
                    to_degrees(x);
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(to_degrees),
        _ => {}
    }
}

fn fmt_row(v: &Value, key: &str) -> String {
    v[key]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| format!("{:>12.6}", x.as_f64().unwrap_or(f64::NAN)))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .unwrap_or_default()
}

fn print_table(ans: &Value, unit: &str) {
    if let Some(pose) = ans.get("pose") {
        println!("pose (4x4, row-major):");
        for r in pose.as_array().into_iter().flatten() {
            println!(
                "  {}",
                r.as_array()
                    .into_iter()
                    .flatten()
                    .map(|x| format!("{:>14.9}", x.as_f64().unwrap_or(f64::NAN)))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
        return;
    }
    let kind = match (ans["status"].as_str(), ans.get("degenerate")) {
        (Some("ok"), None) => "regular".to_string(),
        (Some("ok"), Some(d)) => d["kind"].as_str().unwrap_or("degenerate").replace('_', " "),
        (Some(s), _) => s.to_string(),
        _ => "?".into(),
    };
    println!("kind: {kind}");
    let has_slides = |v: &Value| v.get("slides").is_some();
    let print = |label: &str, v: &Value| {
        if has_slides(v) {
            println!(
                "{label:<10} angles ({unit}) {}   slides {}",
                fmt_row(v, "angles"),
                fmt_row(v, "slides")
            );
        } else {
            println!("{label:<10} angles ({unit}) {}", fmt_row(v, "angles"));
        }
    };
    for (i, s) in ans["solutions"]
        .as_array()
        .into_iter()
        .flatten()
        .enumerate()
    {
        print(&format!("solution {}", i + 1), s);
    }
    if let Some(n) = ans.get("nearest") {
        print("nearest", n);
        println!(
            "residual   {:e}",
            ans["residual"].as_f64().unwrap_or(f64::NAN)
        );
    }
    if let Some(d) = ans.get("degenerate") {
        for (k, v) in d.as_object().into_iter().flatten() {
            if k != "kind" {
                println!("  {k}: {v}");
            }
        }
    }
    for d in ans
        .get("dropped")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        print("dropped", d);
        println!("  reason: {}", d["reason"].as_str().unwrap_or(""));
    }
}

fn one_shot(command: &Command) -> Result<(), String> {
    let (req, degrees, json_out) = request(command)?;
    let mut ans = protocol::answer(&req);
    if ans["status"] == "error" {
        return Err(ans["error"].as_str().unwrap_or("error").to_string());
    }
    if degrees {
        to_degrees(&mut ans);
    }
    if json_out {
        println!("{ans}");
    } else {
        print_table(&ans, if degrees { "deg" } else { "rad" });
    }
    Ok(())
}

fn batch() -> std::io::Result<()> {
    let stdin = std::io::stdin().lock();
    let mut out = BufWriter::new(std::io::stdout().lock());
    let progress = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new_spinner()
    } else {
        indicatif::ProgressBar::hidden()
    };
    let mut reader = std::io::BufReader::new(stdin);
    let mut buf = Vec::new();
    let mut n: u64 = 0;
    loop {
        buf.clear();
        if reader.read_until(b'\n', &mut buf)? == 0 {
            break;
        }
        let answer = match std::str::from_utf8(&buf) {
            Ok(line) if line.trim().is_empty() => continue,
            Ok(line) => protocol::answer_line(line),
            Err(e) => json!({"id": null, "status": "error", "error": format!("not UTF-8: {e}")}),
        };
        serde_json::to_writer(&mut out, &answer)?;
        out.write_all(b"\n")?;
        n += 1;
        if n % 4096 == 0 {
            progress.set_message(format!("{n} lines"));
            progress.tick();
        }
    }
    out.flush()?;
    progress.finish_and_clear();
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Paper => paper::run().map_err(|e| e.to_string()),
        Command::Batch => match batch() {
            Ok(()) => Ok(()),
            // A closed pipe (`| head`) ends the stream quietly.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            Err(e) => Err(format!("batch: {e}")),
        },
        other => one_shot(other),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}

mod paper;
