//! Threads and the per-item loop every vectorized function shares: each item is answered on
//! its own, a failing item gives NaN and the status `invalid` (the others are untouched), and
//! the first failure is reported to the Python half (which raises with `errors="raise"`).

use crate::{Real, nan};
use dual_euler::Error;
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray2,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The status code of an item that could not be answered: the library's `Kind::Invalid`.
pub fn invalid() -> u8 {
    dual_euler::Kind::Invalid as u8
}

/// Items per parallel task.
const CHUNK: usize = 4096;

/// The largest number of threads a call uses: the cores available to the process.
pub fn max_workers() -> usize {
    // Asked once: `available_parallelism` reads the cgroup files on every call (about 15 us of
    // system calls, more than a whole single-rotation call costs).
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Threads for a `workers` argument, capped at [`max_workers`]. The Python half resolves
/// SciPy's convention (`0`, negative counts, Python ints beyond `i64`) in `_workers`, one
/// place for every function; here only a thread count arrives.
pub fn threads(workers: i64) -> PyResult<usize> {
    match workers {
        n if n >= 1 => Ok((n as u64).min(max_workers() as u64) as usize),
        n => Err(PyValueError::new_err(format!(
            "internal: workers: expected a thread count >= 1, got {n}"
        ))),
    }
}

type Pools = Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>;

/// The pool of `n` threads, built once per count and kept for later calls.
fn pool(n: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: OnceLock<Pools> = OnceLock::new();
    let mut pools = POOLS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(p) = pools.get(&n) {
        return Ok(p.clone());
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| PyValueError::new_err(format!("workers: {e}")))?,
    );
    pools.insert(n, p.clone());
    Ok(p)
}

/// The first failure of a call: the flat index of the item and the library's message.
pub type Failure = Option<(usize, String)>;

/// What every vectorized native function returns: the items' records `(N, K)` (float64 or
/// float32, the call's type), their status codes `(N,)` and the first failure.
pub type Out<'py> = (Bound<'py, PyAny>, Bound<'py, PyArray1<u8>>, Failure);

fn sequential<T: Real, F>(start: usize, k: usize, out: &mut [T], codes: &mut [u8], f: &F) -> Failure
where
    F: Fn(usize, &mut [T]) -> Result<u8, Error>,
{
    let mut first = None;
    let invalid = invalid();
    for (j, (rec, code)) in out.chunks_exact_mut(k).zip(codes.iter_mut()).enumerate() {
        match f(start + j, rec) {
            Ok(c) => *code = c,
            Err(e) => {
                rec.fill(nan());
                *code = invalid;
                if first.is_none() {
                    first = Some((start + j, e.to_string()));
                }
            }
        }
    }
    first
}

/// Answers `n` items with `f(index, record)` into a fresh `(n, k)` array, with the GIL
/// released, on `threads` threads (a cached pool).
pub fn compute<'py, T: Real, F>(
    py: Python<'py>,
    threads: usize,
    n: usize,
    k: usize,
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn(usize, &mut [T]) -> Result<u8, Error> + Sync,
{
    compute_ranges(py, threads, n, k, |start, out, codes| {
        sequential(start, k, out, codes, &f)
    })
}

/// Answers `n` items a range at a time: `f(start, records, codes)` answers the items
/// `start..start + codes.len()` into their records and codes and returns the range's first
/// failure ([`compute`] answers item by item through it; the library's per-item batch kernels
/// answer a whole range in one call).
pub fn compute_ranges<'py, T: Real, F>(
    py: Python<'py>,
    threads: usize,
    n: usize,
    k: usize,
    f: F,
) -> PyResult<Out<'py>>
where
    F: Fn(usize, &mut [T], &mut [u8]) -> Failure + Sync,
{
    let out = PyArray2::<T>::zeros(py, [n, k], false);
    let codes = PyArray1::<u8>::zeros(py, n, false);
    if k == 0 {
        return Err(PyValueError::new_err("internal: empty record"));
    }
    let failure = {
        let mut o = out.readwrite();
        let mut c = codes.readwrite();
        let os = o.as_slice_mut().map_err(not_contiguous)?;
        let cs = c.as_slice_mut().map_err(not_contiguous)?;
        let ranges = os.chunks_mut(CHUNK * k).zip(cs.chunks_mut(CHUNK));
        // Every range is answered; the first failure is kept.
        in_ranges(
            py,
            threads,
            ranges,
            |start, (o, c)| f(start, o, c),
            Option::or,
        )?
    };
    Ok((out.into_any(), codes, failure))
}

fn not_contiguous<E>(_: E) -> PyErr {
    PyValueError::new_err("internal: output array is not contiguous")
}

/// Runs `f(start, outputs)` on each range's outputs (the items `start..start + CHUNK`), with the
/// GIL released, on `threads` threads (a cached pool) when there is more than one range, and
/// joins the ranges' results in order.
fn in_ranges<O, R, F, J>(
    py: Python<'_>,
    threads: usize,
    ranges: impl Iterator<Item = O>,
    f: F,
    join: J,
) -> PyResult<R>
where
    O: Send,
    R: Send + Default,
    F: Fn(usize, O) -> R + Sync,
    J: Fn(R, R) -> R + Sync + Send,
{
    let ranges: Vec<O> = ranges.collect();
    let pool = if threads > 1 && ranges.len() > 1 {
        Some(pool(threads)?)
    } else {
        None
    };
    let run = |(ci, o): (usize, O)| f(ci * CHUNK, o);
    Ok(py.detach(|| match pool {
        None => ranges
            .into_iter()
            .enumerate()
            .map(run)
            .fold(R::default(), &join),
        Some(p) => p.install(|| {
            ranges
                .into_par_iter()
                .enumerate()
                .map(run)
                .reduce(R::default, &join)
        }),
    }))
}

/// The gimbal locks of a range: item index, combination code (1 sum, 2 difference, as the
/// records hold it), value.
pub type Locks<T> = Vec<(usize, T, T)>;

/// What [`compute_sets`] returns: both angle sets `(N, 6)`, the status codes, the first
/// failure, the residuals `(N,)`, every item's lock value `(N,)` (NaN but for the locks), and
/// the gimbal locks' indices `(M,)` and combination codes `(M,)`.
pub type SetsOut<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, PyArray1<u8>>,
    Failure,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyAny>,
);

/// Answers `n` items a range at a time, as [`compute_ranges`], into arrays the library's
/// kernels write in place: `f(start, sets, residuals, codes)` fills both angle sets, the
/// residuals and codes of the items `start..start + codes.len()` and returns the range's first
/// failure and its gimbal locks (the few items whose combination the kernels do not return);
/// the same task writes the range's lock values. With records (`compute_ranges`, 9 values per
/// item) `davenport_angles` wrote every item twice, 72 bytes the second time: 19 of its 99 ns
/// per rotation; with the lock values filled by numpy after the call, 1.1 ns per rotation ran
/// on one thread whatever `workers` said.
pub fn compute_sets<'py, T: Real, F>(
    py: Python<'py>,
    threads: usize,
    n: usize,
    f: F,
) -> PyResult<SetsOut<'py>>
where
    F: Fn(usize, &mut [[[T; 3]; 2]], &mut [T], &mut [u8]) -> (Failure, Locks<T>) + Sync,
{
    let sets = PyArray2::<T>::zeros(py, [n, 6], false);
    let residuals = PyArray1::<T>::zeros(py, n, false);
    let codes = PyArray1::<u8>::zeros(py, n, false);
    let values = PyArray1::<T>::zeros(py, n, false);
    let (failure, locks) = {
        let mut o = sets.readwrite();
        let mut r = residuals.readwrite();
        let mut c = codes.readwrite();
        let mut v = values.readwrite();
        let (os, _) = o
            .as_slice_mut()
            .map_err(not_contiguous)?
            .as_chunks_mut::<3>();
        let (os, _) = os.as_chunks_mut::<2>();
        let rs = r.as_slice_mut().map_err(not_contiguous)?;
        let cs = c.as_slice_mut().map_err(not_contiguous)?;
        let vs = v.as_slice_mut().map_err(not_contiguous)?;
        let ranges = os
            .chunks_mut(CHUNK)
            .zip(rs.chunks_mut(CHUNK))
            .zip(cs.chunks_mut(CHUNK))
            .zip(vs.chunks_mut(CHUNK));
        let range = |start, (((o, r), c), v): (_, &mut [T])| {
            let (failure, locks) = f(start, o, r, c);
            v.fill(nan());
            for &(i, _, value) in &locks {
                v[i - start] = value;
            }
            (failure, locks)
        };
        // Every range is answered; the first failure is kept, the locks in order.
        let join = |(fa, mut la): (Failure, Locks<T>), (fb, lb): (Failure, Locks<T>)| {
            la.extend(lb);
            (fa.or(fb), la)
        };
        in_ranges(py, threads, ranges, range, join)?
    };
    let index: Vec<i64> = locks.iter().map(|l| l.0 as i64).collect();
    let combinations: Vec<T> = locks.iter().map(|l| l.1).collect();
    Ok((
        sets.into_any(),
        codes,
        failure,
        residuals.into_any(),
        values.into_any(),
        PyArray1::from_vec(py, index),
        PyArray1::from_vec(py, combinations).into_any(),
    ))
}

/// `out[i] = table[codes[i]]`, rows of `u32`, in `workers` threads: the status strings of a
/// result (`'<U14'` viewed as 14 `u32` per item, filled in place). numpy's `take` of the names
/// runs on one thread after the parallel call, about 14 ns per rotation of 1e6, which bounded the
/// speed-up of `workers=-1`.
#[pyfunction]
pub fn fill_names(
    py: Python<'_>,
    codes: PyReadonlyArray1<'_, u8>,
    table: PyReadonlyArray2<'_, u32>,
    mut out: PyReadwriteArray2<'_, u32>,
    workers: i64,
) -> PyResult<()> {
    let internal = |what: &str| PyValueError::new_err(format!("internal: names ({what})"));
    let width = table.shape()[1];
    let codes = codes.as_slice().map_err(|_| internal("codes"))?;
    let table = table.as_slice().map_err(|_| internal("table"))?;
    let out = out.as_slice_mut().map_err(|_| internal("output"))?;
    if out.len() != codes.len() * width || width == 0 {
        return Err(internal("shapes"));
    }
    if codes
        .iter()
        .any(|&c| (c as usize + 1) * width > table.len())
    {
        return Err(internal("code"));
    }
    let ranges = codes.chunks(CHUNK).zip(out.chunks_mut(CHUNK * width));
    let fill = |_, (c, o)| fill_range(width, c, table, o);
    in_ranges(py, threads(workers)?, ranges, fill, |(), ()| ())
}

/// `out`'s rows of `width` values copied from `table`'s rows by `codes` (checked by the caller).
fn fill_range(width: usize, codes: &[u8], table: &[u32], out: &mut [u32]) {
    match width {
        // The status names' width: rows copied as arrays of constant length (a copy of unknown
        // length is a `memcpy` call per item).
        14 => fill_rows::<14>(codes, table, out),
        8 => fill_rows::<8>(codes, table, out),
        w => {
            for (c, o) in codes.iter().zip(out.chunks_exact_mut(w)) {
                o.copy_from_slice(&table[*c as usize * w..(*c as usize + 1) * w]);
            }
        }
    }
}

fn fill_rows<const W: usize>(codes: &[u8], table: &[u32], out: &mut [u32]) {
    let (table, _) = table.as_chunks::<W>();
    let (out, _) = out.as_chunks_mut::<W>();
    for (c, o) in codes.iter().zip(out.iter_mut()) {
        *o = table[*c as usize];
    }
}
