//! `dual-euler decompose`: any problem of the registry, described as data, for one input: the
//! one-shot every problem has without a subcommand of its own.

use super::args::{
    Output, RotationInput, RotationOptions, UncertaintyArgs, numbers, print_answer,
    rotation_fields, rows, uncertainty_fields,
};
use serde_json::{Value, json};

/// Decomposes one input with any problem of the library's registry, described as the batch
/// protocol describes it (docs/batch-protocol.md): `--problem '{"problem": "kappa", "alpha":
/// 0.8727}'`, or a JSON or TOML file holding that object. Its values are the protocol's
/// (radians); `--degrees` converts the input's and the answer's angles only.
#[derive(clap::Args)]
pub struct Args {
    /// The problem: a JSON object `{"problem": NAME, ...its fields}`, or a .json or .toml file
    /// holding one.
    #[arg(long)]
    problem: String,
    /// The input, row-major: 9 numbers (a rotation matrix) or, for a problem of rigid motions,
    /// 16 (the 4x4 matrix).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "quaternion")]
    matrix: Option<String>,
    /// A unit quaternion "x,y,z,w" (SciPy's order; "w,x,y,z" with --scalar-first).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "axis_angle")]
    quaternion: Option<String>,
    /// A rotation's axis and angle "x,y,z,angle" (degrees with --degrees).
    #[arg(
        long = "axis-angle",
        allow_hyphen_values = true,
        conflicts_with = "matrix"
    )]
    axis_angle: Option<String>,
    /// The quaternion is "w,x,y,z".
    #[arg(long, requires = "quaternion")]
    scalar_first: bool,
    /// Accept a rotation (or a rigid motion's rotation block) that is not quite one, projected
    /// onto the nearest rotation, and report how far it was.
    #[arg(long)]
    normalize: bool,
    #[command(flatten)]
    uncertainty: UncertaintyArgs,
    #[command(flatten)]
    out: Output,
}

/// The problem's JSON object, from the argument or its file.
fn problem(arg: &str) -> Result<serde_json::Map<String, Value>, String> {
    let text;
    let (source, what): (&str, &str) = if arg.trim_start().starts_with('{') {
        (arg, "--problem")
    } else {
        text = std::fs::read_to_string(arg).map_err(|e| format!("--problem {arg}: {e}"))?;
        (&text, arg)
    };
    let value: Value = if what.ends_with(".toml") {
        toml::from_str(source).map_err(|e| format!("{what}: {e}"))?
    } else {
        serde_json::from_str(source).map_err(|e| format!("{what}: {e}"))?
    };
    match value {
        Value::Object(o) => Ok(o),
        _ => Err(format!(
            "{what}: a problem is an object {{\"problem\": NAME, ...}}"
        )),
    }
}

pub fn run(a: &Args) -> Result<(), String> {
    let mut fields = problem(&a.problem)?;
    let name = match fields.remove("problem") {
        Some(Value::String(s)) => s,
        Some(_) => return Err("--problem: `problem` must be a name".into()),
        None => return Err("--problem: missing field `problem` (the problem's name)".into()),
    };
    // The op of the problem's name, and its input field: `rotation`, or a rigid motion's
    // (`transform`, a robot's `pose`).
    let op = dual_euler_cli::protocol::Op::ALL
        .iter()
        .find(|o| o.name() == name && o.action() == dual_euler_cli::protocol::Action::Decompose)
        .ok_or_else(|| format!("--problem: unknown problem {name:?}"))?;
    let field = op.inputs()[0].0;
    let mut req = json!({"op": name});
    for (k, v) in fields {
        req[k] = v;
    }
    if field == "rotation" {
        let input = RotationInput {
            matrix: a.matrix.clone(),
            quaternion: a.quaternion.clone(),
            axis_angle: a.axis_angle.clone(),
        };
        if input.matrix.is_none() && input.quaternion.is_none() && input.axis_angle.is_none() {
            return Err("give --matrix, --quaternion or --axis-angle".into());
        }
        let options = RotationOptions {
            scalar_first: a.scalar_first,
            normalize: a.normalize,
        };
        rotation_fields(&mut req, &input, &options, a.out.degrees)?;
    } else {
        let Some(m) = &a.matrix else {
            return Err(format!(
                "{name} decomposes a rigid motion: give --matrix with the 16 numbers of its 4x4 \
                 matrix"
            ));
        };
        req[field] = rows(&numbers(m, 16, "--matrix")?, 4);
        if a.normalize {
            req["normalize"] = json!(true);
        }
    }
    uncertainty_fields(&mut req, &a.uncertainty)?;
    print_answer(req, &a.out)
}
