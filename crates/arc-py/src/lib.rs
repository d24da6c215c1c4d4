//! arcbiped native bindings, built by maturin into `arcbiped._native`.
//!
//! Layout: [`errors`] holds the Python exception tree, the one mapping of the core's errors
//! and the one panic guard, [`conv`] the numpy adapters, [`tree`] the schema-free dict ↔
//! value-tree converter that setups travel through, [`interrupt`] the
//! Ctrl-C-aware release of the GIL around long native work. Each binding only converts (via [`conv`]), calls the core and
//! maps the error (via [`errors`]); no math lives here.

pub mod biped;
pub mod certificate;
pub mod conv;
pub mod errors;
pub mod gait;
pub mod interrupt;
pub mod metrics;
pub mod rapier;
pub mod robot;
pub mod serialize;
pub mod setup;
pub mod simulation;
pub mod tracking;
pub mod tree;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// Validates a length-``n`` real vector and returns it as a float64 array.
///
/// The input itself is returned when it already is a C-contiguous float64 array of shape
/// ``(n,)`` (no copy, like ``numpy.asarray``); otherwise a converted copy is returned.
///
/// :param name: the argument name used in error messages, e.g. ``"q"``.
/// :param array: any array-like of real numbers.
/// :param n: the required length.
/// :raises ShapeError: if the shape is not ``(n,)``.
/// :raises NonFiniteError: if an entry is NaN or infinite.
/// :raises TypeError: if the data are not real numbers.
#[pyfunction]
#[pyo3(signature = (name, array, n))]
fn check_vector<'py>(
    name: &str,
    array: &Bound<'py, PyAny>,
    n: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let py = array.py();
    let vector = conv::read_vector(name, array, n)?;
    conv::ensure_finite(py, name, vector.as_slice())?;
    Ok(match vector.source() {
        Some(source) => source.clone(),
        None => conv::vector_out(py, vector.as_slice()),
    })
}

/// Validates an ``(N, n)`` batch of real vectors (one per row) and returns it as float64.
///
/// The input itself is returned when it already is a C-contiguous float64 array of shape
/// ``(N, n)``; otherwise a converted C-order copy is returned.
///
/// :param name: the argument name used in error messages, e.g. ``"qs"``.
/// :param array: any 2-D array-like of real numbers.
/// :param n: the required number of columns.
/// :raises ShapeError: if the array is not 2-D with ``n`` columns.
/// :raises NonFiniteError: if an entry is NaN or infinite.
/// :raises TypeError: if the data are not real numbers.
#[pyfunction]
#[pyo3(signature = (name, array, n))]
fn check_batch<'py>(
    name: &str,
    array: &Bound<'py, PyAny>,
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let py = array.py();
    let batch = conv::read_batch(name, array, n)?;
    conv::ensure_finite_rows(py, name, batch.as_slice(), n)?;
    match batch {
        conv::Batch::Borrowed(view) => Ok((*view).clone()),
        conv::Batch::Owned { values, rows } => conv::batch_vectors_out(py, rows, n, values),
    }
}

/// The native core of arcbiped (Rust, PyO3).
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(check_vector, m)?)?;
    m.add_function(wrap_pyfunction!(check_batch, m)?)?;
    m.add_class::<biped::PyBiped>()?;
    m.add_function(wrap_pyfunction!(biped::mirror, m)?)?;
    m.add_class::<gait::PyGait>()?;
    m.add_class::<robot::PyRobot>()?;
    m.add_function(wrap_pyfunction!(tracking::track, m)?)?;
    m.add_function(wrap_pyfunction!(tracking::track_batch, m)?)?;
    m.add_function(wrap_pyfunction!(tracking::tracking_setup, m)?)?;
    m.add_function(wrap_pyfunction!(setup::paper_setup, m)?)?;
    m.add_function(wrap_pyfunction!(setup::normalize_setup, m)?)?;
    m.add_function(wrap_pyfunction!(setup::setup_schema, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::certificate_schema, m)?)?;
    m.add_function(wrap_pyfunction!(setup::controller_cases, m)?)?;
    m.add_function(wrap_pyfunction!(setup::outcome_kinds, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::run_summaries, m)?)?;
    m.add_function(wrap_pyfunction!(rapier::simulate_rapier, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::certify, m)?)?;
    m.add_function(wrap_pyfunction!(certificate::scan_gains, m)?)?;
    Ok(())
}
