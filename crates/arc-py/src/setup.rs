//! The setup functions of `_native`: the paper's setup, the normalizer (the one reader,
//! `biped_dyn::simulation::read_setup`), the schema, and the names of the controller cases and
//! outcome kinds, each from its Rust definition.

use biped_dyn::simulation::{ControllerCase, FailureKind, Setup, setup_schema as schema};
use pyo3::prelude::*;

use crate::errors::{ErrorKind, new_err};
use crate::tree::{expand_setup_py, read_setup_py, setup_py, to_py};

/// The paper's Section V setup for a controller case, as the full explicit dict
/// (`Setup::paper` in Rust).
///
/// :param case: one of ``controller_cases()``.
/// :raises InvalidParameterError: for an unknown case.
#[pyfunction]
#[pyo3(signature = (case = "arc"))]
pub fn paper_setup<'py>(py: Python<'py>, case: &str) -> PyResult<Bound<'py, PyAny>> {
    let case = ControllerCase::from_name(case).ok_or_else(|| {
        let names: Vec<&str> = ControllerCase::ALL.iter().map(|c| c.name()).collect();
        new_err(
            py,
            ErrorKind::InvalidParameter,
            format!(
                "case: unknown controller case {case:?} (expected one of: {})",
                names.join(", ")
            ),
        )
    })?;
    setup_py(py, &Setup::paper(case))
}

/// Reads a setup dict strictly (missing keys take the paper's values for its
/// ``controller.case``), validates it and returns the full explicit dict. Plans no gait.
///
/// :param setup: a (possibly partial) setup dict.
/// :param validate: ``False`` checks keys, types and shapes only (not the ranges), for a typed
///     copy that is validated when it runs.
/// :raises InvalidParameterError: unknown key, wrong type, value out of range (the message
///     starts with the key path).
/// :raises ShapeError: a list or matrix of the wrong length.
/// :raises TypeMismatchError: a value of no setup type (e.g. a set).
#[pyfunction]
#[pyo3(signature = (setup, validate = true))]
pub fn normalize_setup<'py>(
    setup: &Bound<'py, PyAny>,
    validate: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let s = if validate {
        read_setup_py(setup)?
    } else {
        expand_setup_py(setup)?
    };
    setup_py(setup.py(), &s)
}

/// The JSON schema of a setup dict, generated from the Rust types (descriptions are their
/// doc comments).
#[pyfunction]
pub fn setup_schema(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &schema())
}

/// The controller case names, in the paper's order.
#[pyfunction]
pub fn controller_cases() -> Vec<&'static str> {
    ControllerCase::ALL.iter().map(|c| c.name()).collect()
}

/// The outcome kinds of a run: ``"completed"`` and every failure kind.
#[pyfunction]
pub fn outcome_kinds() -> Vec<&'static str> {
    std::iter::once("completed")
        .chain(FailureKind::ALL.iter().map(|k| k.name()))
        .collect()
}
