//! A trial's marker trajectories: labels, rate, length unit, points (frames x markers, NaN
//! where a marker is missing) and events, from a C3D file or from arrays.

use crate::error::MocapError;
use nalgebra::Vector3;
use std::path::Path;

/// An event of the trial (a C3D `EVENT` entry): `Foot Strike` in context `Right` at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Its label (`"Foot Strike"`).
    pub label: String,
    /// Its context (`"Right"`, `"Left"`, `"General"`).
    pub context: String,
    /// Its time (seconds, the file's clock: see [`Capture::start`]).
    pub time: f64,
}

/// Marker trajectories: `points[frame * labels.len() + marker]`, NaN where a marker is missing
/// (a C3D residual below zero).
#[derive(Clone, Debug, PartialEq)]
pub struct Capture {
    /// The marker labels, in the points' order.
    pub labels: Vec<String>,
    /// The frame rate (Hz).
    pub rate: f64,
    /// The length unit of the points (`POINT:UNITS`: `"mm"`, `"cm"` or `"m"`).
    pub unit: String,
    /// The time of the first frame (seconds): `(first_frame - 1) / rate` for a C3D file (its
    /// events are on that clock), 0 for arrays.
    pub start: f64,
    /// The points, frames x markers, row-major.
    pub points: Vec<[f64; 3]>,
    /// The events.
    pub events: Vec<Event>,
}

/// Millimetres per unit of a length unit name.
pub fn millimetres_per(unit: &str) -> Option<f64> {
    match unit {
        "mm" => Some(1.0),
        "cm" => Some(10.0),
        "dm" => Some(100.0),
        "m" => Some(1000.0),
        _ => None,
    }
}

impl Capture {
    /// A capture from arrays: `points` frames x markers (row-major, as a `(frames, markers, 3)`
    /// array flattened, the layout `ezc3d` gives transposed), NaN where missing. Checked: the
    /// length is a whole number of frames, the rate is positive, the unit is known, the labels
    /// are distinct.
    pub fn from_arrays(
        labels: Vec<String>,
        rate: f64,
        unit: &str,
        points: Vec<[f64; 3]>,
    ) -> Result<Self, MocapError> {
        let capture = Capture {
            labels,
            rate,
            unit: unit.to_string(),
            start: 0.0,
            points,
            events: Vec::new(),
        };
        capture.check("arrays")?;
        Ok(capture)
    }

    /// [`Capture::from_arrays`] from a flat `(frames, markers, 3)` array (C order): what a
    /// binding passes from NumPy.
    pub fn from_flat(
        labels: Vec<String>,
        rate: f64,
        unit: &str,
        flat: &[f64],
    ) -> Result<Self, MocapError> {
        if !flat.len().is_multiple_of(3) {
            return Err(MocapError::Capture {
                what: "arrays".into(),
                why: format!("{} values are not (frames, markers, 3)", flat.len()),
            });
        }
        let points = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        Self::from_arrays(labels, rate, unit, points)
    }

    fn check(&self, what: &str) -> Result<(), MocapError> {
        let bad = |why: String| MocapError::Capture {
            what: what.to_string(),
            why,
        };
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return Err(bad(format!(
                "the frame rate {} Hz is not positive",
                self.rate
            )));
        }
        if millimetres_per(&self.unit).is_none() {
            return Err(bad(format!(
                "the length unit {:?} is not mm, cm, dm or m",
                self.unit
            )));
        }
        let n = self.labels.len();
        if n == 0 && !self.points.is_empty() {
            return Err(bad("points without labels".into()));
        }
        if n > 0 && !self.points.len().is_multiple_of(n) {
            return Err(bad(format!(
                "{} points are not a whole number of frames of {n} markers",
                self.points.len()
            )));
        }
        for (i, l) in self.labels.iter().enumerate() {
            if self.labels[..i].contains(l) {
                return Err(bad(format!("the label {l:?} appears twice")));
            }
        }
        Ok(())
    }

    /// Reads a C3D file through `c3dio`: labels (trimmed), `POINT:RATE`, `POINT:UNITS`, the
    /// points (a residual below zero marks a missing point: NaN), the events.
    ///
    /// The residual is c3dio's: the low byte of the fourth word as a signed byte, times the
    /// scale's magnitude. A missing point written as `-1` (what Vicon, Qualisys, ezc3d and
    /// c3dio write) reads as missing; a file with `POINT:SCALE` 0 (which the standard does not
    /// allow) would read every residual as 0, and so every point as present.
    pub fn read_c3d(path: impl AsRef<Path>) -> Result<Self, MocapError> {
        let path = path.as_ref();
        let c3d_err = |why: String| MocapError::C3d {
            path: path.to_path_buf(),
            why,
        };
        if let Err(source) = std::fs::metadata(path) {
            return Err(MocapError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        let c3d =
            c3dio::C3d::load_path(path.to_path_buf()).map_err(|e| c3d_err(format!("{e:?}")))?;
        let p = &c3d.points;
        let labels: Vec<String> = p
            .labels
            .iter()
            .take(p.cols())
            .map(|l| l.trim().to_string())
            .collect();
        if labels.len() != p.cols() {
            return Err(c3d_err(format!(
                "{} point labels for {} points",
                labels.len(),
                p.cols()
            )));
        }
        let unit: String = p
            .units
            .iter()
            .filter(|c| !c.is_whitespace() && **c != '\0')
            .collect();
        let rate = f64::from(p.frame_rate);
        let mut points = Vec::with_capacity(p.rows() * p.cols());
        for f in 0..p.rows() {
            for m in 0..p.cols() {
                let mp = p.points[(f, m)];
                points.push(if mp.residual < 0.0 {
                    [f64::NAN; 3]
                } else {
                    mp.point.map(f64::from)
                });
            }
        }
        let events = c3d
            .events
            .iter()
            .map(|e| Event {
                label: e.label.trim().to_string(),
                context: e.context.trim().to_string(),
                time: f64::from(e.time),
            })
            .collect();
        let start = if rate > 0.0 {
            f64::from(p.first_frame.max(1) - 1) / rate
        } else {
            0.0
        };
        let capture = Capture {
            labels,
            rate,
            unit,
            start,
            points,
            events,
        };
        capture.check(&path.display().to_string())?;
        Ok(capture)
    }

    /// Writes the capture as a C3D file (float format, Intel) through `c3dio`: a missing (NaN)
    /// point is written with residual -1, the others with residual 0; the events with their
    /// labels, contexts and times.
    pub fn write_c3d(&self, path: impl AsRef<Path>) -> Result<(), MocapError> {
        let path = path.as_ref();
        let c3d_err = |why: String| MocapError::C3d {
            path: path.to_path_buf(),
            why,
        };
        let frames = self.frames();
        let n = self.labels.len();
        if self.events.len() > 18 {
            return Err(c3d_err(format!(
                "{} events: the C3D header holds at most 18",
                self.events.len()
            )));
        }
        let mut c3d = c3dio::C3d::new();
        for g in [
            "POINT",
            "ANALOG",
            "FORCE_PLATFORM",
            "EVENT",
            "MANUFACTURER",
            "SEG",
        ] {
            c3d.parameters.insert_group(g, String::new());
        }
        let mut grid = grid::Grid::new(frames, n);
        for f in 0..frames {
            for m in 0..n {
                let p = self.points[f * n + m];
                let mut mp = c3dio::MarkerPoint::default();
                if p.iter().all(|x| x.is_finite()) {
                    mp.point = p.map(|x| x as f32);
                } else {
                    mp.residual = -1.0;
                }
                grid[(f, m)] = mp;
            }
        }
        // The header's frame numbers are 16-bit (a longer trial's count is POINT:FRAMES).
        let first = ((self.start * self.rate).round().clamp(0.0, 65534.0) as u16) + 1;
        let pts = &mut c3d.points;
        pts.points = grid;
        pts.labels = self.labels.clone();
        pts.descriptions = self.labels.iter().map(|_| String::new()).collect();
        let mut units = [' '; 4];
        for (u, c) in units.iter_mut().zip(self.unit.chars()) {
            *u = c;
        }
        pts.units = units;
        pts.frame_rate = self.rate as f32;
        pts.scale_factor = 1.0;
        pts.first_frame = first;
        pts.last_frame = first.saturating_add(frames.saturating_sub(1).min(65535) as u16);
        // Labels are read only from a file whose header says it supports them.
        c3d.events.supports_events_labels = !self.events.is_empty();
        for e in &self.events {
            let mut ev = c3dio::Event::new();
            ev.label = e.label.clone();
            ev.context = e.context.clone();
            ev.time = e.time as f32;
            c3d.events.push(ev);
        }
        c3d.write_path(path.to_path_buf())
            .map_err(|e| c3d_err(format!("{e:?}")))?;
        Ok(())
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.points
            .len()
            .checked_div(self.labels.len())
            .unwrap_or(0)
    }

    /// The index of a label.
    pub fn marker(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// A marker's position in a frame; `None` when it is missing (non-finite).
    pub fn point(&self, frame: usize, marker: usize) -> Option<Vector3<f64>> {
        let p = self.points[frame * self.labels.len() + marker];
        p.iter().all(|x| x.is_finite()).then(|| Vector3::from(p))
    }

    /// The time of a frame (seconds, the events' clock).
    pub fn time(&self, frame: usize) -> f64 {
        self.start + frame as f64 / self.rate
    }

    /// Millimetres per unit of the capture's length unit.
    pub fn millimetres_per_unit(&self) -> f64 {
        millimetres_per(&self.unit).unwrap_or(1.0)
    }
}
