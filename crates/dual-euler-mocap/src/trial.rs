//! One trial: every requested joint and side over all frames, as one table.
//!
//! Columns: `frame`, `time` (seconds), then for each joint (in the order asked) and side (in
//! the order asked) `{side}_{joint}_{angle}` for its three angles (degrees, the description's
//! names), `{side}_{joint}_e1`, `_e2`, `_e3` (the translations, in the capture's length unit)
//! and `{side}_{joint}_status` ([`dual_euler::Kind::name`]).

use crate::capture::Capture;
use crate::error::MocapError;
use crate::markers::MarkerMap;
use dual_euler::jcs::{
    Descriptions, ISB_TOML, Joint, JointAngles, MomentComponents, Side, moment_components,
};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::io::Write;

/// The shipped ISB descriptions ([`dual_euler::jcs::ISB_TOML`]), parsed.
pub fn isb() -> Descriptions {
    toml::from_str(ISB_TOML).expect("the shipped descriptions parse")
}

/// One joint on one side over the trial.
#[derive(Clone, Debug)]
pub struct JointSeries {
    /// The joint's name.
    pub joint: String,
    /// The side.
    pub side: Side,
    /// Its three angles' clinical names.
    pub angle_names: [String; 3],
    /// One entry per frame (angles in radians).
    pub frames: Vec<JointAngles>,
}

impl JointSeries {
    /// The column names of this series (`{side}_{joint}_...`): three angles, three
    /// translations, the status.
    pub fn columns(&self) -> [String; 7] {
        let p = format!("{}_{}", self.side.name(), self.joint);
        let [a, b, c] = &self.angle_names;
        [
            format!("{p}_{a}"),
            format!("{p}_{b}"),
            format!("{p}_{c}"),
            format!("{p}_e1"),
            format!("{p}_e2"),
            format!("{p}_e3"),
            format!("{p}_status"),
        ]
    }

    /// A net joint moment per frame (lab frame) in this joint's axes, both ways (see
    /// [`dual_euler::jcs::moment_components`]); NaN for invalid frames.
    pub fn moments(&self, moments: &[Vector3<f64>]) -> Vec<MomentComponents> {
        self.frames
            .iter()
            .zip(moments)
            .map(|(f, m)| moment_components(&f.axes, m))
            .collect()
    }
}

/// A decomposed trial.
#[derive(Clone, Debug)]
pub struct Trial {
    /// The number of frames.
    pub frames: usize,
    /// The frame rate (Hz).
    pub rate: f64,
    /// The time of the first frame (seconds).
    pub start: f64,
    /// The translations' length unit.
    pub unit: String,
    /// One series per joint and side, joints outer, sides inner, in the order asked.
    pub series: Vec<JointSeries>,
}

/// The shipped ISB descriptions extended (entries added or replaced) by each of `files` in
/// order (TOML, the format of [`dual_euler::jcs::ISB_TOML`]).
pub fn descriptions(files: &[impl AsRef<std::path::Path>]) -> Result<Descriptions, MocapError> {
    let mut d = isb();
    for f in files {
        let path = f.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| MocapError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let more: Descriptions =
            toml::from_str(&text).map_err(|e| MocapError::DescriptionFile {
                path: path.to_path_buf(),
                why: e.to_string(),
            })?;
        d.extend(more);
    }
    Ok(d)
}

/// A side from its name: `right` or `left` (any case).
pub fn parse_side(s: &str) -> Result<Side, MocapError> {
    match s.trim().to_ascii_lowercase().as_str() {
        "right" => Ok(Side::Right),
        "left" => Ok(Side::Left),
        _ => Err(MocapError::Argument {
            what: "side".into(),
            why: format!("{s:?} is not right or left"),
        }),
    }
}

/// The joints `names` of `descriptions`, checked.
pub fn joints(names: &[&str], descriptions: &Descriptions) -> Result<Vec<Joint>, MocapError> {
    names
        .iter()
        .map(|n| Joint::new(n, descriptions).map_err(MocapError::from))
        .collect()
}

impl Trial {
    /// Decomposes `capture` for `joints` on `sides` with `map`: the map is checked first
    /// (every landmark, every label), then each joint and side follows its frames.
    pub fn run(
        capture: &Capture,
        map: &MarkerMap,
        joints: &[&str],
        sides: &[Side],
        descriptions: &Descriptions,
    ) -> Result<Self, MocapError> {
        let built = self::joints(joints, descriptions)?;
        let landmarks = map.check(&built, sides, capture)?;
        let frames = capture.frames();
        // Each (joint, side) series is followed on its own, so the series run in parallel on
        // rayon's pool; collected in order, the table is the same whatever the threads.
        let pairs: Vec<(&Joint, Side)> = built
            .iter()
            .flat_map(|j| sides.iter().map(move |&s| (j, s)))
            .collect();
        let series = pairs
            .par_iter()
            .map(|&(j, side)| JointSeries {
                joint: j.name().to_string(),
                side,
                angle_names: j.description().angles.clone().map(|a| a.name),
                frames: j.trajectory(side, frames, |f, n| landmarks.landmark(f, side, n)),
            })
            .collect();
        Ok(Trial {
            frames,
            rate: capture.rate,
            start: capture.start,
            unit: capture.unit.clone(),
            series,
        })
    }

    /// The time of a frame (seconds).
    pub fn time(&self, frame: usize) -> f64 {
        self.start + frame as f64 / self.rate
    }

    /// The table's column names.
    pub fn columns(&self) -> Vec<String> {
        let mut out = vec!["frame".to_string(), "time".to_string()];
        for s in &self.series {
            out.extend(s.columns());
        }
        out
    }

    /// The numeric values of one series' columns in a frame: three angles (degrees), three
    /// translations.
    pub fn values(&self, series: usize, frame: usize) -> [f64; 6] {
        let f = &self.series[series].frames[frame];
        let a = f.angles.map(f64::to_degrees);
        let t = f.translations;
        [a[0], a[1], a[2], t[0], t[1], t[2]]
    }

    /// One row of the table as text.
    pub fn record(&self, frame: usize) -> Vec<String> {
        let mut out = vec![frame.to_string(), self.time(frame).to_string()];
        for (k, s) in self.series.iter().enumerate() {
            out.extend(self.values(k, frame).iter().map(f64::to_string));
            out.push(s.frames[frame].kind.name().to_string());
        }
        out
    }

    /// Writes the table as CSV (a header row, then one row per frame; NaN as `NaN`).
    pub fn write_csv(&self, out: impl Write) -> Result<(), MocapError> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.columns())?;
        for f in 0..self.frames {
            w.write_record(self.record(f))?;
        }
        w.flush().map_err(csv::Error::from)?;
        Ok(())
    }
}
