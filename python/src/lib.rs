//! The native half of the Python package `dual_euler`: flat, contiguous float64 or float32
//! arrays in (the library's `f64` or `f32` instantiation), numpy
//! arrays out, through the core library's entry points with the GIL released. Shapes, dtypes,
//! SciPy objects and the result objects are handled by the Python half (`dual_euler/_args.py`,
//! `_records.py`, `_results.py`); the records' layouts are defined here, once, and exported.
//!
//! Every vectorized function returns `(records (N, K), codes (N,), failure)` (see the `run` module):
//! each item answered on its own, a failing item as NaN with the code `invalid`.

use dual_euler::euler::Combination;
use dual_euler::screw::Line;
use dual_euler::{Error, Kind, Tolerances};
use nalgebra::{Matrix3, Matrix4, Quaternion, RealField, Rotation3, Unit, Vector3};
use numpy::{PyArrayDescrMethods, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod joints;
mod motions;
mod problems;
mod robot;
mod rotations;
mod run;

/// The scalar types the package computes in: `f64`, and `f32` through the library's `f32`
/// instantiation (float32 in, float32 out).
pub trait Real: RealField + Copy + numpy::Element + bytemuck::Pod + Send + Sync {
    /// The value in float64 (exact).
    fn f64(self) -> f64;
}
impl Real for f32 {
    fn f64(self) -> f64 {
        f64::from(self)
    }
}
impl Real for f64 {
    fn f64(self) -> f64 {
        self
    }
}

/// `x` (a parameter given in float64: an axis, a line, a start, a tolerance) in `T`.
fn cv<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Whether a per-item array is float32 (the Python half passes float32 or float64 only).
fn is_f32(a: &Bound<'_, PyAny>) -> PyResult<bool> {
    let arr = a
        .cast::<PyUntypedArray>()
        .map_err(|_| PyValueError::new_err("internal: expected a numpy array"))?;
    Ok(arr.dtype().is_equiv_to(&numpy::dtype::<f32>(a.py())))
}

/// Calls `$f::<f32>` or `$f::<f64>` after the dtype of the per-item array `$a`.
macro_rules! by_dtype {
    ($a:expr, $f:ident ( $($x:expr),* $(,)? )) => {
        if crate::is_f32(&$a)? { $f::<f32>($($x),*) } else { $f::<f64>($($x),*) }
    };
}
pub(crate) use by_dtype;

/// A per-item array in the scalar type of the call.
fn typed<'py, T: Real>(a: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray2<'py, T>> {
    a.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "internal: {what}: expected a 2-d array of the call's float type"
        ))
    })
}

fn value_error(what: &str, e: Error) -> PyErr {
    PyValueError::new_err(format!("{what}: {e}"))
}

/// A contiguous (N, K) array as N items of K values.
fn rows<'a, T: Real, const K: usize>(
    a: &'a PyReadonlyArray2<'_, T>,
    what: &str,
) -> PyResult<&'a [[T; K]]> {
    if a.shape()[1] != K {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {K} values per item"
        )));
    }
    let flat = a
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{what}: array is not contiguous")))?;
    Ok(bytemuck::cast_slice(flat))
}

/// Two per-item arrays of equal length.
fn same_len(a: usize, b: usize, what: &str) -> PyResult<()> {
    if a == b {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{what}: {a} and {b} items differ"
        )))
    }
}

fn three_vectors<T: Real>(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<[Vector3<T>; 3]> {
    let r = rows::<f64, 3>(a, what)?;
    if r.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected 3 vectors, got {}",
            r.len()
        )));
    }
    Ok([0, 1, 2].map(|i| Vector3::from(r[i].map(cv::<T>))))
}

/// Three lines from their directions and points.
fn lines<T: Real>(
    directions: &PyReadonlyArray2<'_, f64>,
    points: &PyReadonlyArray2<'_, f64>,
) -> PyResult<[Line<T>; 3]> {
    let d = three_vectors::<T>(directions, "lines")?;
    let p = three_vectors::<T>(points, "lines")?;
    let mut lines = [Line::z_axis(); 3];
    for i in 0..3 {
        lines[i] = Line::new(d[i], p[i]).map_err(|e| value_error(&format!("lines[{i}]"), e))?;
    }
    Ok(lines)
}

/// A record's layout: each field's name and its columns, in order, contiguous from column 0.
/// The writers index records through the fields' ranges and the Python half reads them by name
/// (the module exports each layout as a dict `name -> (start, stop)`).
pub type Layout = [(&'static str, core::ops::Range<usize>)];

/// The values per item of a record of layout `fields`: the last field's end. Checks (at compile
/// time, where it is used in a `const`) that the fields are contiguous from column 0.
pub const fn width(fields: &Layout) -> usize {
    let mut end = 0;
    let mut i = 0;
    while i < fields.len() {
        assert!(fields[i].1.start == end, "record fields must be contiguous");
        assert!(
            fields[i].1.end > fields[i].1.start,
            "record fields must not be empty"
        );
        end = fields[i].1.end;
        i += 1;
    }
    end
}

/// Exports a record layout to Python as `{name: (start, stop)}`.
fn add_layout(m: &Bound<'_, PyModule>, name: &str, fields: &Layout) -> PyResult<()> {
    let d = pyo3::types::PyDict::new(m.py());
    for (k, r) in fields {
        d.set_item(*k, (r.start, r.end))?;
    }
    m.add(name, d)
}

/// The tolerance fields, in the order the Python half passes them.
pub const TOLERANCE_FIELDS: [&str; 9] = Tolerances::<f64>::FIELDS;

/// The library's `Tolerances<T>`: its defaults for `T`, with the fields given (in
/// [`TOLERANCE_FIELDS`] order, `None` for the default) replaced, validated by the library.
fn tolerances<T: Real>(given: &Option<Vec<Option<f64>>>) -> PyResult<Tolerances<T>> {
    let mut t = Tolerances::<T>::default();
    let Some(g) = given else { return Ok(t) };
    if g.len() != TOLERANCE_FIELDS.len() {
        return Err(PyValueError::new_err("internal: tolerance fields"));
    }
    for (name, v) in TOLERANCE_FIELDS.iter().zip(g) {
        if let (Some(v), Some(f)) = (v, t.field_mut(name)) {
            *f = cv(*v);
        }
    }
    t.validate().map_err(|e| value_error("tolerances", e))
}

fn tolerance_values<T: Real>(t: &Tolerances<T>) -> Vec<f64> {
    t.fields().iter().map(|x| x.f64()).collect()
}

/// The tolerances in effect for `given` (defaults of `dtype` "float32" or "float64" for the
/// fields not given), after the library's validation; raises `ValueError` when invalid.
#[pyfunction]
#[pyo3(signature = (given, dtype = "float64"))]
fn resolve_tolerances(given: Option<Vec<Option<f64>>>, dtype: &str) -> PyResult<Vec<f64>> {
    match dtype {
        "float64" => Ok(tolerance_values(&tolerances::<f64>(&given)?)),
        "float32" => Ok(tolerance_values(&tolerances::<f32>(&given)?)),
        d => Err(PyValueError::new_err(format!(
            "dtype: expected 'float32' or 'float64', got {d:?}"
        ))),
    }
}

/// `Tolerances::scipy()` (SciPy's gimbal-lock threshold), in float64.
#[pyfunction]
fn scipy_tolerances() -> Vec<f64> {
    tolerance_values(&Tolerances::<f64>::scipy())
}

/// Angles in and out: radians, or degrees with `degrees = true`.
#[derive(Clone, Copy)]
struct Units {
    degrees: bool,
}

impl Units {
    fn out<T: Real>(self, x: T) -> T {
        if self.degrees {
            x * cv::<T>(180.0 / core::f64::consts::PI)
        } else {
            x
        }
    }
    fn inp<T: Real>(self, x: T) -> T {
        if self.degrees {
            x * cv::<T>(core::f64::consts::PI / 180.0)
        } else {
            x
        }
    }
    fn inp3<T: Real>(self, a: &[T; 3]) -> [T; 3] {
        a.map(|x| self.inp(x))
    }
}

/// `Error::NonFinite` for the first non-finite value.
fn finite<T: Real>(values: &[T], what: &'static str) -> Result<(), Error> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Error::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Rotations given as row-major matrices `(N, 9)` or quaternions `(N, 4)` (SciPy's `[x, y, z,
/// w]`, or `[w, x, y, z]` with `scalar_first`).
#[derive(Clone, Copy)]
enum Rotations<'a, T> {
    Matrices(&'a [[T; 9]]),
    Quaternions(&'a [[T; 4]], bool),
}

impl<'a, T: Real> Rotations<'a, T> {
    fn new(a: &'a PyReadonlyArray2<'_, T>, scalar_first: bool) -> PyResult<Self> {
        match a.shape()[1] {
            9 => Ok(Rotations::Matrices(rows::<T, 9>(a, "rotations")?)),
            4 => Ok(Rotations::Quaternions(
                rows::<T, 4>(a, "rotations")?,
                scalar_first,
            )),
            k => Err(PyValueError::new_err(format!(
                "rotations: expected 9 (matrix) or 4 (quaternion) values per item, got {k}"
            ))),
        }
    }

    fn len(&self) -> usize {
        match self {
            Rotations::Matrices(m) => m.len(),
            Rotations::Quaternions(q, _) => q.len(),
        }
    }

    fn matrix(m: &[T; 9]) -> Matrix3<T> {
        Matrix3::from_row_slice(m)
    }

    fn quaternion(q: &[T; 4], scalar_first: bool) -> Quaternion<T> {
        if scalar_first {
            Quaternion::new(q[0], q[1], q[2], q[3])
        } else {
            Quaternion::new(q[3], q[0], q[1], q[2])
        }
    }

    /// Item `i` checked (matrix: a rotation within the tolerances; quaternion: of unit norm).
    /// Whether the items are quaternions.
    fn is_quaternions(&self) -> bool {
        matches!(self, Rotations::Quaternions(..))
    }

    /// Item `i` as a unit quaternion (normalized), when the items are quaternions.
    fn unit_quaternion(&self, i: usize) -> Option<nalgebra::UnitQuaternion<T>> {
        match self {
            Rotations::Quaternions(q, sf) => {
                nalgebra::UnitQuaternion::try_new(Self::quaternion(&q[i], *sf), T::zero())
            }
            Rotations::Matrices(_) => None,
        }
    }

    fn rotation(&self, i: usize, tol: &Tolerances<T>) -> Result<Rotation3<T>, Error> {
        match self {
            Rotations::Matrices(m) => {
                dual_euler::rotation::check_rotation(&Self::matrix(&m[i]), tol)
            }
            Rotations::Quaternions(q, sf) => {
                dual_euler::rotation::check_unit_quaternion(&Self::quaternion(&q[i], *sf), tol)
                    .map(|u| u.to_rotation_matrix())
            }
        }
    }
}

fn matrix4<T: Real>(m: &[T; 16]) -> Matrix4<T> {
    Matrix4::from_row_slice(m)
}

fn store_matrix4<T: Real>(h: &Matrix4<T>, rec: &mut [T]) {
    for (k, v) in rec.iter_mut().enumerate().take(16) {
        *v = h[(k / 4, k % 4)];
    }
}

/// The lock's combination as a record value: `0` none, `1` sum, `2` difference.
fn combination_code<T: Real>(c: Option<Combination>) -> T {
    match c {
        None => T::zero(),
        Some(Combination::Sum) => T::one(),
        Some(Combination::Difference) => cv(2.0),
    }
}

/// A flag as a record value.
fn flag<T: Real>(b: bool) -> T {
    if b { T::one() } else { T::zero() }
}

fn nan<T: Real>() -> T {
    T::zero() / T::zero()
}

/// Unit vectors of three axes (any non-zero length).
fn unit_axes<T: Real>(axes: &[Vector3<T>; 3]) -> PyResult<[Unit<Vector3<T>>; 3]> {
    let mut out = [Vector3::x_axis(); 3];
    for (i, a) in axes.iter().enumerate() {
        out[i] = dual_euler::rotation::unit_axis(a, i).map_err(|e| value_error("axes", e))?;
    }
    Ok(out)
}

/// The kinds, indexed by the kind codes the functions return (the library's order; failed
/// items have `Kind::Invalid`'s code).
fn kind_names() -> Vec<&'static str> {
    Kind::ALL.iter().map(|k| k.name()).collect()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    rotations::register(m)?;
    motions::register(m)?;
    problems::register(m)?;
    joints::register(m)?;
    m.add_class::<robot::NativeThreeC>()?;
    m.add_function(wrap_pyfunction!(resolve_tolerances, m)?)?;
    m.add_function(wrap_pyfunction!(scipy_tolerances, m)?)?;
    m.add_function(wrap_pyfunction!(run::fill_names, m)?)?;
    m.add("TOLERANCE_FIELDS", TOLERANCE_FIELDS.to_vec())?;
    m.add("KIND_NAMES", kind_names())?;
    m.add("INVALID", run::invalid())?;
    m.add("RATE_NAMES", rotations::rate_names())?;
    m.add("MAX_WORKERS", run::max_workers())?;
    for (name, fields) in [
        ("ANGLE_RECORD", rotations::ANGLE_RECORD),
        ("RATE_RECORD", rotations::RATE_RECORD),
        ("DUAL_ZXZ_RECORD", motions::DUAL_ZXZ_RECORD),
        ("SCREW_RECORD", motions::SCREW_RECORD),
        ("FIT_RECORD", motions::FIT_RECORD),
        ("TWIST_RECORD", motions::TWIST_RECORD),
        ("JOINT_RATE_RECORD", motions::JOINT_RATE_RECORD),
        ("FOLLOW_SCREW_RECORD", motions::FOLLOW_SCREW_RECORD),
        ("INVERSE_RECORD", robot::INVERSE_RECORD),
        ("FOLLOW_ROBOT_RECORD", robot::FOLLOW_ROBOT_RECORD),
    ] {
        add_layout(m, name, fields)?;
    }
    Ok(())
}
