//! `dual-euler series --plot`: angles and slides against time, as SVG (plotters).
//!
//! A picture shows at most one value range per pixel column: each curve is thinned to the first,
//! smallest, largest and last point of each of [`COLUMNS`] columns of the time span (in the
//! order of the rows), so the SVG's size does not grow with the series. Time is drawn on a
//! normalized axis (`(t - t0) / (t1 - t0)`, computed without overflow) labelled with `t`, so any
//! finite span works, `-1e308` to `1e308` included.

use crate::series::Row;
use plotters::prelude::*;
use std::path::Path;

/// Columns of the time axis a curve is thinned to.
pub const COLUMNS: usize = 1024;

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    // Halves: the span of any two finite numbers is finite.
    let (l, h) = (lo * 0.5, hi * 0.5);
    // A flat curve still gets a visible band; a small margin keeps curves off the frame.
    let pad = ((h - l) * 0.1).max(1e-9 * (1.0 + l.abs().max(h.abs())));
    (
        (l - pad).max(f64::MIN / 2.0) * 2.0,
        (h + pad).min(f64::MAX / 2.0) * 2.0,
    )
}

/// The time axis: `t` to `[0, 1]` and back, without overflow for any finite `t0 <= t1`.
#[derive(Clone, Copy)]
struct TimeAxis {
    q0: f64,
    span: f64,
}

/// A quarter: the span of two finite quarters is finite.
const Q: f64 = 0.25;

impl TimeAxis {
    fn new(rows: &[Row]) -> Self {
        let (t0, t1) = rows
            .iter()
            .map(|r| r.t)
            .filter(|t| t.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if !t0.is_finite() {
            return Self { q0: 0.0, span: 1.0 };
        }
        let span = t1 * Q - t0 * Q;
        Self {
            q0: t0 * Q,
            span: if span > 0.0 { span } else { 0.0 },
        }
    }

    fn x(&self, t: f64) -> f64 {
        if self.span > 0.0 {
            (t * Q - self.q0) / self.span
        } else {
            0.5
        }
    }

    fn t(&self, x: f64) -> f64 {
        (self.q0 + x * self.span) / Q
    }
}

fn label(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.to_string() }
    }
}

/// The points of one curve kept for drawing: per column the first, smallest, largest and last
/// (in row order); rows without values are skipped.
fn thin(axis: &TimeAxis, rows: &[Row], value: &impl Fn(&Row) -> f64) -> Vec<(f64, f64)> {
    let mut keep: Vec<usize> = Vec::new();
    let mut column: Option<(usize, [usize; 4])> = None;
    let flush = |c: Option<(usize, [usize; 4])>, keep: &mut Vec<usize>| {
        if let Some((_, mut idx)) = c {
            idx.sort_unstable();
            for (n, i) in idx.iter().enumerate() {
                if n == 0 || idx[n - 1] != *i {
                    keep.push(*i);
                }
            }
        }
    };
    for (i, r) in rows.iter().enumerate() {
        let v = value(r);
        if !r.kind.has_values() || !v.is_finite() {
            continue;
        }
        let x = axis.x(r.t);
        let col = ((x * COLUMNS as f64) as usize).min(COLUMNS - 1);
        match &mut column {
            Some((c, idx)) if *c == col => {
                if v < value(&rows[idx[1]]) {
                    idx[1] = i;
                }
                if v > value(&rows[idx[2]]) {
                    idx[2] = i;
                }
                idx[3] = i;
            }
            _ => {
                flush(column.take(), &mut keep);
                column = Some((col, [i; 4]));
            }
        }
    }
    flush(column, &mut keep);
    keep.into_iter()
        .map(|i| (axis.x(rows[i].t), value(&rows[i])))
        .collect()
}

const COLORS: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
];

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    title: &str,
    unit: &str,
    names: [&str; 3],
    value: impl Fn(&Row, usize) -> f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot: {e:?}");
    let axis = TimeAxis::new(rows);
    let curves: Vec<Vec<(f64, f64)>> = (0..3)
        .map(|k| thin(&axis, rows, &|r| value(r, k)))
        .collect();
    let (lo, hi) = range(curves.iter().flatten().map(|p| p.1));
    let formatter = |x: &f64| label(axis.t(*x));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(72)
        .build_cartesian_2d(-0.02f64..1.02f64, lo..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("t")
        .y_desc(unit)
        .x_label_formatter(&formatter)
        .y_label_formatter(&|y: &f64| label(*y))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for (k, color) in COLORS.iter().enumerate() {
        chart
            .draw_series(LineSeries::new(
                curves[k].iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(names[k])
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    // Frames that are not regular (locks, double roots, unreachable) are marked on every curve,
    // one mark per column.
    let regular = crate::series::RowKind::Outcome(dual_euler::Kind::Regular);
    let marked: Vec<Row> = rows
        .iter()
        .filter(|r| r.kind != regular && r.kind.has_values())
        .cloned()
        .collect();
    let mut last_col = usize::MAX;
    let marks: Vec<&Row> = marked
        .iter()
        .filter(|r| {
            let col = ((axis.x(r.t) * COLUMNS as f64) as usize).min(COLUMNS - 1);
            std::mem::replace(&mut last_col, col) != col
        })
        .collect();
    if !marks.is_empty() {
        chart
            .draw_series(marks.iter().flat_map(|r| {
                let v = [0, 1, 2].map(|k| value(r, k));
                let x = axis.x(r.t);
                v.map(|y| Circle::new((x, y), 3, BLACK.filled()))
            }))
            .map_err(err)?
            .label("not regular")
            .legend(|(x, y)| Circle::new((x + 9, y), 3, BLACK.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Draws the angles (and the slides, when the rows have them) against time into an SVG file.
pub fn series_svg(rows: &[Row], path: &Path, degrees: bool) -> Result<(), String> {
    let slides = rows.first().is_some_and(|r| r.slides.is_some());
    let size = (960, if slides { 720 } else { 400 });
    let root = SVGBackend::new(path, size).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let unit = if degrees {
        "angle (deg)"
    } else {
        "angle (rad)"
    };
    let angle = |r: &Row, k: usize| crate::units::angle_out(r.angles[k], degrees);
    if slides {
        let areas = root.split_evenly((2, 1));
        panel(&areas[0], rows, "angles", unit, ["a1", "a2", "a3"], angle)?;
        panel(
            &areas[1],
            rows,
            "slides",
            "slide",
            ["d1", "d2", "d3"],
            |r, k| r.slides.map_or(f64::NAN, |d| d[k]),
        )?;
    } else {
        panel(&root, rows, "angles", unit, ["a1", "a2", "a3"], angle)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// A curve of a [`Panel`]: its name and its pieces (each drawn as one line; a gap between
/// pieces is a missing frame or a new gait cycle).
pub struct Curve {
    /// The legend's name.
    pub name: String,
    /// The pieces, each `(x, y)` points in order.
    pub pieces: Vec<Vec<(f64, f64)>>,
}

/// One panel of [`panels_svg`]: a title, the y unit and up to three curves.
pub struct Panel {
    /// The caption.
    pub title: String,
    /// The y axis's description.
    pub unit: String,
    /// The curves.
    pub curves: Vec<Curve>,
}

/// A piece thinned as [`series_svg`]'s curves are: per column of `[x0, x1]` the first,
/// smallest, largest and last point.
fn thin_piece(piece: &[(f64, f64)], x0: f64, x1: f64) -> Vec<(f64, f64)> {
    let span = x1 - x0;
    let col = |x: f64| {
        if span > 0.0 {
            (((x - x0) / span * COLUMNS as f64) as usize).min(COLUMNS - 1)
        } else {
            0
        }
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut start = 0;
    while start < piece.len() {
        let c = col(piece[start].0);
        let mut end = start;
        while end < piece.len() && col(piece[end].0) == c {
            end += 1;
        }
        let run = &piece[start..end];
        let lo = (0..run.len()).min_by(|&a, &b| run[a].1.total_cmp(&run[b].1));
        let hi = (0..run.len()).max_by(|&a, &b| run[a].1.total_cmp(&run[b].1));
        let mut idx = vec![0, lo.unwrap_or(0), hi.unwrap_or(0), run.len() - 1];
        idx.sort_unstable();
        idx.dedup();
        out.extend(idx.into_iter().map(|i| run[i]));
        start = end;
    }
    out
}

/// Draws panels (a grid of `rows` x `cols`, filled row by row) of curves against a common x
/// axis `x_desc` spanning `x_range`, into an SVG file: `dual-euler joints --plot`.
pub fn panels_svg(
    path: &Path,
    panels: &[Panel],
    cols: usize,
    x_desc: &str,
    x_range: (f64, f64),
) -> Result<(), String> {
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (480 * cols as u32, 320 * rows as u32);
    let root = SVGBackend::new(path, size).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let (x0, x1) = if x_range.1 > x_range.0 {
        x_range
    } else {
        (x_range.0 - 0.5, x_range.0 + 0.5)
    };
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(&areas) {
        let perr = |e: DrawingAreaErrorKind<_>| format!("plot {}: {e:?}", path.display());
        let curves: Vec<Vec<Vec<(f64, f64)>>> = panel
            .curves
            .iter()
            .map(|c| c.pieces.iter().map(|p| thin_piece(p, x0, x1)).collect())
            .collect();
        let (lo, hi) = range(curves.iter().flatten().flatten().map(|p| p.1));
        let pad = (x1 - x0) * 0.02;
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d((x0 - pad)..(x1 + pad), lo..hi)
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(panel.unit.as_str())
            .x_label_formatter(&|x: &f64| label(*x))
            .y_label_formatter(&|y: &f64| label(*y))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(perr)?;
        for (k, (curve, pieces)) in panel.curves.iter().zip(&curves).enumerate() {
            let color = COLORS[k % COLORS.len()];
            for (n, piece) in pieces.iter().enumerate() {
                let s = chart
                    .draw_series(LineSeries::new(
                        piece.iter().copied(),
                        color.stroke_width(2),
                    ))
                    .map_err(perr)?;
                if n == 0 {
                    s.label(curve.name.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(perr)?;
    }
    root.present().map_err(err)?;
    Ok(())
}
