//! `dual-euler joints`: joint angles from a C3D trial (`dual_euler_mocap`): the table of
//! angles, translations and statuses as CSV, and optionally a plot. No mathematics here.

use dual_euler::jcs::Side;
use dual_euler_cli::plot::{Curve, Panel, panels_svg};
use dual_euler_mocap::{Capture, MarkerMap, Trial, gait};
use std::io::Write;
use std::path::PathBuf;

/// Joint angles from a C3D trial through the ISB joint coordinate systems.
///
/// CSV columns: `frame`, `time` (seconds), then for each joint and side
/// `{side}_{joint}_{angle}` (degrees) for its three angles, `{side}_{joint}_e1`, `_e2`, `_e3`
/// (the translations, in the capture's length unit) and `{side}_{joint}_status` (`regular`,
/// `gimbal_lock`, `invalid` for a frame missing a marker, ...).
#[derive(clap::Args)]
pub struct Args {
    /// The trial (.c3d).
    trial: PathBuf,
    /// The marker map (TOML: [body], [right], [left]; a landmark is a label or a list of labels
    /// for their midpoint; `HJC = "harrington"` for the regression).
    #[arg(long)]
    markers: PathBuf,
    /// The joints, comma-separated (the shipped ones: hip, knee, ankle, elbow, shoulder,
    /// shoulder_xzy).
    #[arg(long, value_delimiter = ',', default_value = "hip,knee,ankle")]
    joints: Vec<String>,
    /// The sides, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "right,left")]
    sides: Vec<String>,
    /// A description file (TOML) adding or replacing segments and joints of the shipped ISB
    /// set; give it more than once for several, later ones over earlier ones.
    #[arg(long = "description")]
    descriptions: Vec<PathBuf>,
    /// Where to write the CSV (standard output when absent).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also draw the angles into this SVG file: against time, or against the percentage of
    /// the gait cycle when foot strikes are known (the trial's events or --events).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Foot-strike times (seconds, one per line) for --plot, for every side; without it the
    /// trial's foot-strike events are used (each side its own).
    #[arg(long)]
    events: Option<PathBuf>,
}

pub fn run(a: &Args) -> Result<(), String> {
    let e = |e: dual_euler_mocap::MocapError| e.to_string();
    let descriptions = dual_euler_mocap::descriptions(&a.descriptions).map_err(e)?;
    let sides: Vec<Side> = a
        .sides
        .iter()
        .map(|s| dual_euler_mocap::parse_side(s))
        .collect::<Result<_, _>>()
        .map_err(|err| format!("--sides: {err}"))?;
    let joints: Vec<&str> = a.joints.iter().map(|s| s.trim()).collect();
    let map = MarkerMap::from_file(&a.markers).map_err(e)?;
    let strikes = a
        .events
        .as_ref()
        .map(gait::read_strikes)
        .transpose()
        .map_err(e)?;
    let capture = Capture::read_c3d(&a.trial).map_err(e)?;
    let trial = Trial::run(&capture, &map, &joints, &sides, &descriptions).map_err(e)?;
    match &a.out {
        Some(path) => {
            let f =
                std::fs::File::create(path).map_err(|err| format!("{}: {err}", path.display()))?;
            trial.write_csv(std::io::BufWriter::new(f)).map_err(e)?;
        }
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            match trial.write_csv(&mut lock) {
                // A closed pipe (`| head`) ends the output quietly.
                Err(dual_euler_mocap::MocapError::Csv(c)) if matches!(c.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe) =>
                    {}
                r => r.map_err(e)?,
            }
            let _ = lock.flush();
        }
    }
    if let Some(path) = &a.plot {
        plot(&trial, &capture, strikes.as_deref(), path)?;
    }
    Ok(())
}

/// One panel per joint and side (joints down, sides across), the three angles against time or
/// the gait cycle.
fn plot(
    trial: &Trial,
    capture: &Capture,
    strikes: Option<&[f64]>,
    path: &std::path::Path,
) -> Result<(), String> {
    let per_side = |side: Side| -> Vec<f64> {
        strikes.map_or_else(|| gait::foot_strikes(capture, side), <[f64]>::to_vec)
    };
    let cycles = trial.series.iter().all(|s| per_side(s.side).len() >= 2);
    let mut panels = Vec::with_capacity(trial.series.len());
    let sides: Vec<Side> = {
        let mut v: Vec<Side> = Vec::new();
        for s in &trial.series {
            if !v.contains(&s.side) {
                v.push(s.side);
            }
        }
        v
    };
    for (k, s) in trial.series.iter().enumerate() {
        let st = per_side(s.side);
        // Each frame's x and the piece it belongs to (a gait cycle, or the whole trial).
        let x = |f: usize| -> Option<(usize, f64)> {
            let t = trial.time(f);
            if cycles {
                gait::cycle_percent(t, &st)
            } else {
                Some((0, t))
            }
        };
        let curves = (0..3)
            .map(|i| {
                let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
                let mut last: Option<usize> = None;
                for f in 0..trial.frames {
                    let y = trial.values(k, f)[i];
                    match x(f) {
                        Some((piece, xv)) if y.is_finite() => {
                            if last != Some(piece) {
                                pieces.push(Vec::new());
                                last = Some(piece);
                            }
                            pieces.last_mut().expect("pushed").push((xv, y));
                        }
                        _ => last = None,
                    }
                }
                Curve {
                    name: s.angle_names[i].clone(),
                    pieces,
                }
            })
            .collect();
        panels.push(Panel {
            title: format!("{} {}", s.side.name(), s.joint),
            unit: "angle (deg)".into(),
            curves,
        });
    }
    let (desc, range) = if cycles {
        ("gait cycle (%)", (0.0, 100.0))
    } else {
        let t1 = trial.time(trial.frames.saturating_sub(1));
        ("time (s)", (trial.start, t1))
    };
    panels_svg(path, &panels, sides.len(), desc, range)
}
