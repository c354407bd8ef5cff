//! Joint angles from motion capture (issue 28): `dual_euler.joints` through the mocap crate
//! (`dual_euler_mocap`), the same reader, marker map check and trial as `dual-euler joints`.
//! No mathematics here: the crate's `Trial::run` and `JointSeries::moments`, their answers as
//! numpy arrays.

use dual_euler::Kind;
use dual_euler::jcs::Side;
use dual_euler_mocap::{Capture, MarkerMap, MocapError, Trial, synthetic};
use nalgebra::Vector3;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn err(e: MocapError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A capture: read from a C3D file, or from `(labels, rate, unit, points)` with `points` the
/// flat C-order `(frames, markers, 3)` values.
fn capture(
    path: Option<PathBuf>,
    arrays: Option<(Vec<String>, f64, String, PyReadonlyArray1<'_, f64>)>,
) -> PyResult<Capture> {
    match (path, arrays) {
        (Some(p), None) => Capture::read_c3d(p).map_err(err),
        (None, Some((labels, rate, unit, points))) => {
            let flat = points
                .as_slice()
                .map_err(|_| PyValueError::new_err("internal: points are not contiguous"))?;
            Capture::from_flat(labels, rate, &unit, flat).map_err(err)
        }
        _ => Err(PyValueError::new_err(
            "internal: a capture is a path or arrays",
        )),
    }
}

fn sides(names: &[String]) -> PyResult<Vec<Side>> {
    names
        .iter()
        .map(|s| dual_euler_mocap::parse_side(s).map_err(err))
        .collect()
}

fn kind_code(k: Kind) -> u8 {
    k as u8
}

/// An `(n, 3)` array of `rows`.
fn array3<'py>(py: Python<'py>, rows: impl Iterator<Item = [f64; 3]>) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.flatten().collect();
    let n = flat.len() / 3;
    flat.into_pyarray(py)
        .reshape([n, 3])
        .expect("a whole number of rows")
}

/// Decomposes a trial: `dual_euler_mocap::Trial::run` on the capture (a C3D `path`, or
/// `arrays`), the marker map (TOML `map_text`, named `map_what` in errors), the joints and
/// sides and the shipped descriptions extended by the `descriptions` files. `moments` has one
/// entry per series (joints outer, sides inner): `None` or `(frames, 3)` net moments (lab
/// frame), answered both ways. Returns a dict of the trial's arrays: `angles_degrees` (the
/// table's values) and, with `radians`, `angles` in radians.
#[pyfunction]
#[pyo3(signature = (path, arrays, map_text, map_what, joints, sides, descriptions, moments, radians = false))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn joints_trial<'py>(
    py: Python<'py>,
    path: Option<PathBuf>,
    arrays: Option<(Vec<String>, f64, String, PyReadonlyArray1<'py, f64>)>,
    map_text: &str,
    map_what: &str,
    joints: Vec<String>,
    sides: Vec<String>,
    descriptions: Vec<PathBuf>,
    moments: Option<Vec<Option<PyReadonlyArray2<'py, f64>>>>,
    radians: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let descriptions = dual_euler_mocap::descriptions(&descriptions).map_err(err)?;
    let sides = self::sides(&sides)?;
    let map = MarkerMap::from_toml(map_text, map_what).map_err(err)?;
    let capture = capture(path, arrays)?;
    let names: Vec<&str> = joints.iter().map(|s| s.trim()).collect();
    let trial = py
        .detach(|| Trial::run(&capture, &map, &names, &sides, &descriptions))
        .map_err(err)?;
    let n = trial.frames;
    let out = PyDict::new(py);
    out.set_item("frames", n)?;
    out.set_item("rate", trial.rate)?;
    out.set_item("start", trial.start)?;
    out.set_item("unit", trial.unit.clone())?;
    out.set_item("columns", trial.columns())?;
    let time: Vec<f64> = (0..n).map(|f| trial.time(f)).collect();
    out.set_item("time", time.into_pyarray(py))?;
    if let Some(m) = &moments
        && m.len() != trial.series.len()
    {
        return Err(PyValueError::new_err(
            "internal: one moment entry per series",
        ));
    }
    let mut series = Vec::with_capacity(trial.series.len());
    for (k, s) in trial.series.iter().enumerate() {
        let d = PyDict::new(py);
        d.set_item("joint", s.joint.clone())?;
        d.set_item("side", s.side.name())?;
        d.set_item("angle_names", s.angle_names.to_vec())?;
        d.set_item("columns", s.columns().to_vec())?;
        // Degrees as the CLI's table has them (`Trial::values`), radians on request.
        let deg = (0..n).map(|f| {
            let v = trial.values(k, f);
            [v[0], v[1], v[2]]
        });
        d.set_item("angles_degrees", array3(py, deg))?;
        if radians {
            d.set_item("angles", array3(py, s.frames.iter().map(|f| f.angles)))?;
        }
        d.set_item(
            "translations",
            array3(py, s.frames.iter().map(|f| f.translations)),
        )?;
        let codes: Vec<u8> = s.frames.iter().map(|f| kind_code(f.kind)).collect();
        d.set_item("status", codes.into_pyarray(py))?;
        if let Some(Some(m)) = moments.as_ref().map(|m| &m[k]) {
            let rows = m
                .as_slice()
                .map_err(|_| PyValueError::new_err("internal: moments are not contiguous"))?;
            if m.shape() != [n, 3] {
                return Err(PyValueError::new_err(format!(
                    "moments[{:?}]: expected ({n}, 3), got {:?}",
                    (s.side.name(), &s.joint),
                    m.shape()
                )));
            }
            let v: Vec<Vector3<f64>> = rows
                .chunks_exact(3)
                .map(|c| Vector3::new(c[0], c[1], c[2]))
                .collect();
            let c = py.detach(|| s.moments(&v));
            d.set_item(
                "moments_nonorthogonal",
                array3(py, c.iter().map(|c| c.nonorthogonal)),
            )?;
            d.set_item(
                "moments_orthogonal",
                array3(py, c.iter().map(|c| c.orthogonal)),
            )?;
        }
        series.push(d);
    }
    out.set_item("series", series)?;
    Ok(out)
}

/// Writes a capture as C3D through the mocap crate's writer (`Capture::write_c3d`): float
/// format, NaN points with residual -1.
#[pyfunction]
pub fn write_c3d(
    path: PathBuf,
    labels: Vec<String>,
    rate: f64,
    unit: String,
    points: PyReadonlyArray1<'_, f64>,
) -> PyResult<()> {
    let c = capture(None, Some((labels, rate, unit, points)))?;
    c.write_c3d(path).map_err(err)
}

/// A synthetic capture from known joint angles (`dual_euler_mocap::synthetic::capture`), for
/// tests and benchmarks: `(points (frames, markers, 3), labels, rate, unit, known)` with
/// `known[(side, joint)] = (angles (frames, 3) radians, translations (frames, 3) mm)`.
#[pyfunction]
#[pyo3(signature = (joints, map_text, frames, rate))]
#[allow(clippy::type_complexity)]
pub fn synthetic_capture<'py>(
    py: Python<'py>,
    joints: Vec<String>,
    map_text: &str,
    frames: usize,
    rate: f64,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Vec<String>,
    f64,
    String,
    Bound<'py, PyDict>,
)> {
    let d = dual_euler_mocap::isb();
    let built: Vec<dual_euler::jcs::Joint> = joints
        .iter()
        .map(|j| dual_euler::jcs::Joint::new(j, &d).map_err(|e| err(e.into())))
        .collect::<PyResult<_>>()?;
    let map = MarkerMap::from_toml(map_text, "text").map_err(err)?;
    let (c, known) = py
        .detach(|| synthetic::capture(&built, &map, frames, rate))
        .map_err(err)?;
    let flat: Vec<f64> = c.points.iter().flatten().copied().collect();
    let k = PyDict::new(py);
    for e in known {
        k.set_item(
            (e.side.name(), e.joint.clone()),
            (
                array3(py, e.angles.into_iter()),
                array3(py, e.translations.into_iter()),
            ),
        )?;
    }
    Ok((flat.into_pyarray(py), c.labels, c.rate, c.unit, k))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(joints_trial, m)?)?;
    m.add_function(wrap_pyfunction!(write_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(synthetic_capture, m)?)?;
    m.add(
        "EXAMPLE_MAP_TOML",
        dual_euler_mocap::EXAMPLE_MAP_TOML.to_string(),
    )?;
    Ok(())
}
