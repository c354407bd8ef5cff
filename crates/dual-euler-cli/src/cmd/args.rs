//! What several subcommands read the same way: comma-separated numbers, the rotation options,
//! the output options, axes, lines and robot files.

use clap::Args;
use serde_json::{Value, json};

/// The rotation of `euler` and `davenport`: one of three forms.
#[derive(Args)]
#[group(required = true, multiple = false)]
pub struct RotationInput {
    /// Rotation matrix, 9 numbers row-major, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    pub matrix: Option<String>,
    /// Unit quaternion "x,y,z,w" (SciPy's order; "w,x,y,z" with --scalar-first).
    #[arg(long, allow_hyphen_values = true)]
    pub quaternion: Option<String>,
    /// Axis and angle "x,y,z,angle".
    #[arg(long = "axis-angle", allow_hyphen_values = true)]
    pub axis_angle: Option<String>,
}

/// How the rotation is read.
#[derive(Args)]
pub struct RotationOptions {
    /// The quaternion is "w,x,y,z" (SciPy's `from_quat(q, scalar_first=True)`).
    #[arg(long)]
    pub scalar_first: bool,
    /// Accept a quaternion that is not unit (normalized) or a matrix that is not a rotation
    /// (projected onto the nearest rotation, the SVD polar factor), and report how far it was.
    #[arg(long)]
    pub normalize: bool,
}

/// How a one-shot answer is printed.
#[derive(Args)]
pub struct Output {
    /// Angles in degrees, in and out. A robot's angles are in its file's unit (`degrees = true`
    /// or radians) with or without this flag; with a robot in radians it is refused.
    #[arg(long)]
    pub degrees: bool,
    /// Print the protocol's JSON answer instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// What a one-shot asks of its answer's uncertainty: the batch protocol's `covariance`,
/// `perturbation` and `jacobian` fields (`dual_euler::jacobian`).
#[derive(Args)]
pub struct UncertaintyArgs {
    /// The input's covariance in the tangent space, radians, row-major: 9 numbers (3x3, a
    /// rotation) or 36 (6x6 [omega, v], a rigid motion). Each solution then prints its
    /// Jacobian, the propagated covariance J S J^T (angles in the answer's unit), the
    /// conditioning (the joint axes' smallest singular value) and whether first order is
    /// adequate.
    #[arg(long, allow_hyphen_values = true)]
    pub covariance: Option<String>,
    /// The side of the input's perturbation: "right" (R Exp(d), body frame; the default) or
    /// "left" (Exp(d) R, space frame).
    #[arg(long, value_parser = ["right", "left"])]
    pub perturbation: Option<String>,
    /// Print each solution's Jacobian and conditioning, without a covariance.
    #[arg(long)]
    pub jacobian: bool,
}

/// Adds the uncertainty fields a one-shot was given to its request.
pub fn uncertainty_fields(req: &mut Value, u: &UncertaintyArgs) -> Result<(), String> {
    if let Some(c) = &u.covariance {
        let n = if c.split(',').count() == 36 { 6 } else { 3 };
        req["covariance"] = rows(&numbers(c, n * n, "--covariance")?, n);
    }
    if let Some(p) = &u.perturbation {
        req["perturbation"] = json!(p);
    }
    if u.jacobian {
        req["jacobian"] = json!(true);
    }
    Ok(())
}

/// `n` comma-separated finite numbers.
pub fn numbers(s: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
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
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("{what}: {x} is not a finite number in {s:?}"));
    }
    Ok(v)
}

/// Row-major numbers as nested rows of `n`.
pub fn rows(v: &[f64], n: usize) -> Value {
    json!(v.chunks(n).map(|r| r.to_vec()).collect::<Vec<_>>())
}

fn matrix_rows(m: &nalgebra::Rotation3<f64>) -> Value {
    json!(
        (0..3)
            .map(|i| [0, 1, 2].map(|j| m[(i, j)]))
            .collect::<Vec<_>>()
    )
}

/// Angles as typed, in radians (the one input conversion, [`dual_euler_cli::units`]).
pub fn angles_in(v: &mut [f64], degrees: bool) {
    v.iter_mut()
        .for_each(|x| *x = dual_euler_cli::units::angle_in(*x, degrees));
}

/// Adds the rotation's request fields: the matrix or the quaternion as given (the protocol
/// checks them, in the order `scalar_first` says, normalized when asked), or the axis-angle's
/// matrix.
pub fn rotation_fields(
    req: &mut Value,
    r: &RotationInput,
    o: &RotationOptions,
    degrees: bool,
) -> Result<(), String> {
    if o.scalar_first && r.quaternion.is_none() {
        return Err("--scalar-first goes with --quaternion".into());
    }
    if o.normalize {
        req["normalize"] = json!(true);
    }
    if let Some(m) = &r.matrix {
        req["rotation"] = rows(&numbers(m, 9, "--matrix")?, 3);
    } else if let Some(q) = &r.quaternion {
        req["quaternion"] = json!(numbers(q, 4, "--quaternion")?);
        if o.scalar_first {
            req["scalar_first"] = json!(true);
        }
    } else {
        let mut aa = numbers(r.axis_angle.as_deref().unwrap_or(""), 4, "--axis-angle")?;
        angles_in(&mut aa[3..], degrees);
        let axis = dual_euler::rotation::unit_axis(&nalgebra::Vector3::new(aa[0], aa[1], aa[2]), 0)
            .map_err(|e| format!("--axis-angle: {e}"))?;
        req["rotation"] = matrix_rows(&nalgebra::Rotation3::from_axis_angle(&axis, aa[3]));
    }
    Ok(())
}

/// The unit of a robot file's angles, checked against `--degrees`
/// ([`dual_euler_cli::units::robot_degrees`]).
pub fn robot_degrees(
    path: &std::path::Path,
    file_degrees: bool,
    flag: bool,
) -> Result<bool, String> {
    dual_euler_cli::units::robot_degrees(file_degrees, flag, &format!("--robot {}", path.display()))
}

/// A robot file's `degrees` (false when absent; its type is checked when it is built).
pub fn file_degrees(robot: &Value) -> bool {
    robot
        .get("degrees")
        .and_then(Value::as_bool)
        .unwrap_or(false)
}

/// A robot file (TOML, or JSON by extension) as the protocol's JSON.
pub fn read_robot(path: &std::path::Path) -> Result<Value, String> {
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

/// A robot file's description.
pub fn robot_description(
    path: &std::path::Path,
) -> Result<dual_euler::three_c::RobotDescription, String> {
    let v = read_robot(path)?;
    serde_json::from_value(v).map_err(|e| format!("--robot {}: {e}", path.display()))
}

/// A robot file, built.
pub fn build_robot(path: &std::path::Path) -> Result<dual_euler::ThreeC<f64>, String> {
    robot_description(path)?
        .build()
        .map_err(|e| format!("--robot {}: {e}", path.display()))
}

/// `--axes "x,y,z;x,y,z;x,y,z"` as three vectors.
pub fn axes_parts(a: &str) -> Result<Vec<[f64; 3]>, String> {
    let parts: Vec<&str> = a.split(';').collect();
    if parts.len() != 3 {
        return Err(format!(
            "--axes: expected three axes separated by ';', got {}",
            parts.len()
        ));
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let v = numbers(p, 3, &format!("--axes, axis {}", i + 1))?;
            Ok([v[0], v[1], v[2]])
        })
        .collect()
}

/// A line's direction and point.
pub type LineParts = ([f64; 3], [f64; 3]);

/// Three `--line "dx,dy,dz;px,py,pz"` as (direction, point) pairs.
pub fn line_parts(lines: &[String]) -> Result<Vec<LineParts>, String> {
    if lines.len() != 3 {
        return Err(format!(
            "--line: give exactly three lines, got {}",
            lines.len()
        ));
    }
    let three = |s: &str, what: String| -> Result<[f64; 3], String> {
        let v = numbers(s, 3, &what)?;
        Ok([v[0], v[1], v[2]])
    };
    lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let Some((d, p)) = l.split_once(';') else {
                return Err(format!("--line {}: expected \"dx,dy,dz;px,py,pz\"", i + 1));
            };
            Ok((
                three(d, format!("--line {} direction", i + 1))?,
                three(p, format!("--line {} point", i + 1))?,
            ))
        })
        .collect()
}

/// Answers a one-shot request through the protocol and prints it: the JSON answer, or the
/// table; angles in degrees when asked (a robot's answer is in its unit already). An error
/// answer is the command's error; a refused typed rotation names `--normalize`.
pub fn print_answer(request: Value, out: &Output) -> Result<(), String> {
    let text = request.to_string();
    let mut answer = dual_euler_cli::protocol::answer(&text);
    if let dual_euler_cli::protocol::Body::Error { error } = &answer.body {
        return Err(error.clone());
    }
    if out.degrees {
        answer = answer.in_degrees();
    }
    if out.json {
        println!("{}", answer.to_json());
    } else {
        print!("{}", answer.table());
    }
    Ok(())
}
