//! Gait cycles from foot-strike events: the percentage of the cycle of each frame.

use crate::capture::{Capture, Event};
use crate::error::MocapError;
use dual_euler::jcs::Side;
use std::path::Path;

/// Whether an event is a foot strike (`"Foot Strike"`, any case, as Vicon and Qualisys label
/// them; `"Heel Strike"` too).
pub fn is_foot_strike(e: &Event) -> bool {
    let l = e.label.to_ascii_lowercase();
    l.contains("strike") || l.contains("contact")
}

/// The foot-strike times of `side` among the capture's events, sorted: those whose context
/// names the side (`"Right"`, `"Left"`), and those with another context (both sides).
pub fn foot_strikes(capture: &Capture, side: Side) -> Vec<f64> {
    let other = match side {
        Side::Right => "left",
        Side::Left => "right",
    };
    let mut t: Vec<f64> = capture
        .events
        .iter()
        .filter(|e| is_foot_strike(e) && !e.context.eq_ignore_ascii_case(other))
        .map(|e| e.time)
        .filter(|t| t.is_finite())
        .collect();
    t.sort_by(f64::total_cmp);
    t
}

/// Foot-strike times from a text file: one time (seconds) per line; blank lines and lines
/// starting with `#` are skipped. Sorted.
pub fn read_strikes(path: impl AsRef<Path>) -> Result<Vec<f64>, MocapError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| MocapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let s = line.trim();
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let t: f64 = s
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| MocapError::Argument {
                what: path.display().to_string(),
                why: format!("line {}: {s:?} is not a time in seconds", i + 1),
            })?;
        out.push(t);
    }
    out.sort_by(f64::total_cmp);
    Ok(out)
}

/// The cycle and the percentage of it (0 at a strike, 100 at the next) of time `t`; `None`
/// before the first strike and from the last one on.
pub fn cycle_percent(t: f64, strikes: &[f64]) -> Option<(usize, f64)> {
    let i = strikes.partition_point(|s| *s <= t);
    if i == 0 || i >= strikes.len() {
        return None;
    }
    let (a, b) = (strikes[i - 1], strikes[i]);
    (b > a).then(|| (i - 1, 100.0 * (t - a) / (b - a)))
}
