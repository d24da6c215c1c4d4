//! The Python exception tree of arcbiped and the mapping from the core's typed errors.
//!
//! ```text
//! ArcError(Exception)
//! ├── ShapeError(ArcError, ValueError)                 wrong length or shape of an array
//! ├── NonFiniteError(ArcError, ValueError)             NaN or ±inf in an input
//! ├── InvalidParameterError(ArcError, ValueError)      non-positive mass or length, bad gain, bad tree
//! ├── NotPositiveDefiniteError(ArcError, ValueError)   a matrix that must be SPD is not
//! ├── SimulationError(ArcError)                        a simulation failure raised outside batches
//! └── UrdfError(ArcError, ValueError)                  a URDF that is not XML, invalid or unsupported
//! ```
//!
//! PyO3's `create_exception!` and `#[pyclass(extends = …)]` give a class one base only, so the
//! classes are made the way a Python `class` statement makes them, by calling
//! `type(name, bases, namespace)`: the value problems then really are `ValueError`s
//! (`except ValueError` catches them) and every arcbiped error is an `ArcError`. The classes are
//! built once per interpreter, cached in a [`PyOnceLock`], registered on `_native` by
//! [`register`] and re-exported by `arcbiped/__init__.py`. Their `__module__` is `"arcbiped"`, so
//! tracebacks read `arcbiped.ShapeError: …` and instances pickle by reference to the package.
//!
//! Rust raises them with [`new_err`] (`new_err(py, ErrorKind::Shape, msg)`), and maps the
//! core's errors with [`dynamics_err`] / [`control_err`] or the [`OrRaise`] extension
//! (`result.or_raise(py)?`). There is no `impl From<DynamicsError> for PyErr`: the orphan rule
//! forbids it here, and the Python type lookup needs the `py` token anyway.

use arc_core::DynamicsError;
use arc_core::control::ControlError;
use arc_core::urdf::UrdfError;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// The Python module name the exception classes report (`cls.__module__`).
const EXCEPTION_MODULE: &str = "arcbiped";

/// One class of the arcbiped exception tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// `ArcError(Exception)`: the base of every arcbiped error.
    Arc,
    /// `ShapeError(ArcError, ValueError)`: an array of the wrong length or shape.
    Shape,
    /// `NonFiniteError(ArcError, ValueError)`: NaN or ±inf in an input.
    NonFinite,
    /// `InvalidParameterError(ArcError, ValueError)`: a physical parameter or gain out of range.
    InvalidParameter,
    /// `NotPositiveDefiniteError(ArcError, ValueError)`: a matrix that must be SPD is not.
    NotPositiveDefinite,
    /// `SimulationError(ArcError)`: a simulation failed (raised outside batch calls).
    Simulation,
    /// `UrdfError(ArcError, ValueError)`: a URDF that cannot be loaded.
    Urdf,
}

impl ErrorKind {
    /// Every class, base first (the order the classes are built in).
    pub const ALL: [Self; 7] = [
        Self::Arc,
        Self::Shape,
        Self::NonFinite,
        Self::InvalidParameter,
        Self::NotPositiveDefinite,
        Self::Simulation,
        Self::Urdf,
    ];

    /// The Python class name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Arc => "ArcError",
            Self::Shape => "ShapeError",
            Self::NonFinite => "NonFiniteError",
            Self::InvalidParameter => "InvalidParameterError",
            Self::NotPositiveDefinite => "NotPositiveDefiniteError",
            Self::Simulation => "SimulationError",
            Self::Urdf => "UrdfError",
        }
    }

    /// The class docstring.
    const fn doc(self) -> &'static str {
        match self {
            Self::Arc => "Base class of every error raised by arcbiped.",
            Self::Shape => "An array argument has the wrong length or shape.",
            Self::NonFinite => "An input holds NaN or an infinite value.",
            Self::InvalidParameter => {
                "A physical parameter or gain is out of its admissible range \
                 (e.g. a non-positive mass or length)."
            }
            Self::NotPositiveDefinite => {
                "A matrix that must be symmetric positive definite is not \
                 (e.g. the mass matrix at a singular configuration)."
            }
            Self::Simulation => "A simulation failed (raised by single, non-batched runs).",
            Self::Urdf => {
                "A URDF cannot be loaded: not XML, invalid, or using what arcbiped does not \
                 support (the message names the link or joint and its line and column)."
            }
        }
    }

    /// Whether the class also derives from `ValueError` (a problem with an argument's value).
    const fn is_value_error(self) -> bool {
        matches!(
            self,
            Self::Shape
                | Self::NonFinite
                | Self::InvalidParameter
                | Self::NotPositiveDefinite
                | Self::Urdf
        )
    }

    const fn index(self) -> usize {
        self as usize
    }
}

static TYPES: PyOnceLock<[Py<PyType>; 7]> = PyOnceLock::new();

/// Builds the seven classes with `type(name, bases, namespace)`, base first.
fn build_types(py: Python<'_>) -> PyResult<[Py<PyType>; 7]> {
    let make = |kind: ErrorKind, bases: Bound<'_, PyTuple>| -> PyResult<Py<PyType>> {
        let namespace = PyDict::new(py);
        namespace.set_item("__module__", EXCEPTION_MODULE)?;
        namespace.set_item("__doc__", kind.doc())?;
        let class = py
            .get_type::<PyType>()
            .call1((kind.name(), bases, namespace))?;
        Ok(class.cast_into::<PyType>()?.unbind())
    };
    let base = make(
        ErrorKind::Arc,
        PyTuple::new(py, [py.get_type::<PyException>()])?,
    )?;
    let child = |kind: ErrorKind| -> PyResult<Py<PyType>> {
        let bases = if kind.is_value_error() {
            PyTuple::new(py, [base.bind(py).clone(), py.get_type::<PyValueError>()])?
        } else {
            PyTuple::new(py, [base.bind(py).clone()])?
        };
        make(kind, bases)
    };
    Ok([
        base.clone_ref(py),
        child(ErrorKind::Shape)?,
        child(ErrorKind::NonFinite)?,
        child(ErrorKind::InvalidParameter)?,
        child(ErrorKind::NotPositiveDefinite)?,
        child(ErrorKind::Simulation)?,
        child(ErrorKind::Urdf)?,
    ])
}

/// The Python class of `kind` (built on first use).
///
/// # Errors
/// Only if the interpreter fails to create the classes (out of memory).
pub fn exception_type(py: Python<'_>, kind: ErrorKind) -> PyResult<&Bound<'_, PyType>> {
    let types = TYPES.get_or_try_init(py, || build_types(py))?;
    Ok(types[kind.index()].bind(py))
}

/// A Python exception of class `kind` with message `msg`.
#[must_use]
pub fn new_err(py: Python<'_>, kind: ErrorKind, msg: impl Into<String>) -> PyErr {
    let msg = msg.into();
    match exception_type(py, kind) {
        Ok(ty) => PyErr::from_type(ty.clone(), msg),
        Err(err) => err,
    }
}

/// Adds every class of the tree to `module` under its Python name.
///
/// # Errors
/// If the classes cannot be built or added.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    for kind in ErrorKind::ALL {
        module.add(kind.name(), exception_type(py, kind)?)?;
    }
    Ok(())
}

/// The exception class a core dynamics error is raised as.
#[must_use]
pub fn dynamics_kind(err: &DynamicsError) -> ErrorKind {
    match err {
        DynamicsError::DimensionMismatch { .. } => ErrorKind::Shape,
        DynamicsError::NonFinite { .. } => ErrorKind::NonFinite,
        DynamicsError::InvalidParameter { .. } | DynamicsError::InvalidTree { .. } => {
            ErrorKind::InvalidParameter
        }
        DynamicsError::NotPositiveDefinite { .. } => ErrorKind::NotPositiveDefinite,
        // `DynamicsError` is non-exhaustive: a variant added later is still an ArcError.
        _ => ErrorKind::Arc,
    }
}

/// Maps a core dynamics error to its Python exception, keeping the core's message.
#[must_use]
pub fn dynamics_err(py: Python<'_>, err: &DynamicsError) -> PyErr {
    new_err(py, dynamics_kind(err), err.to_string())
}

/// Maps a control-layer error: a wrapped dynamics error as [`dynamics_err`], an invalid gain
/// to `InvalidParameterError`.
#[must_use]
pub fn control_err(py: Python<'_>, err: &ControlError) -> PyErr {
    match err {
        ControlError::Dynamics(inner) => dynamics_err(py, inner),
        ControlError::InvalidGain { .. } => {
            new_err(py, ErrorKind::InvalidParameter, err.to_string())
        }
        _ => new_err(py, ErrorKind::Arc, err.to_string()),
    }
}

/// Maps a URDF error: a bad file to `UrdfError`, an unknown name or a parameter choice that
/// cannot be made to `InvalidParameterError`, a wrapped dynamics error as [`dynamics_err`].
#[must_use]
pub fn urdf_err(py: Python<'_>, err: &UrdfError) -> PyErr {
    match err {
        UrdfError::Dynamics(inner) => dynamics_err(py, inner),
        UrdfError::UnknownName { .. }
        | UrdfError::UnknownBase(..)
        | UrdfError::BadParameterChoice { .. } => {
            new_err(py, ErrorKind::InvalidParameter, err.to_string())
        }
        _ => new_err(py, ErrorKind::Urdf, err.to_string()),
    }
}

/// `result.or_raise(py)?` turns a core `Result` into a `PyResult` with the mapped exception.
pub trait OrRaise<T> {
    /// Maps the error to its arcbiped Python exception.
    ///
    /// # Errors
    /// The mapped exception when `self` is `Err`.
    fn or_raise(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> OrRaise<T> for Result<T, DynamicsError> {
    fn or_raise(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|err| dynamics_err(py, &err))
    }
}

impl<T> OrRaise<T> for Result<T, UrdfError> {
    fn or_raise(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|err| urdf_err(py, &err))
    }
}

impl<T> OrRaise<T> for Result<T, ControlError> {
    fn or_raise(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|err| control_err(py, &err))
    }
}
