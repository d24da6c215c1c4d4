//! The Python exception tree of arcbiped and the mapping from the core's typed errors.
//!
//! ```text
//! ArcError(Exception)
//! ├── ShapeError(ArcError, ValueError)                 wrong length or shape of an array
//! ├── NonFiniteError(ArcError, ValueError)             NaN or ±inf in an input
//! ├── InvalidParameterError(ArcError, ValueError)      non-positive mass or length, bad gain, bad tree
//! ├── NotPositiveDefiniteError(ArcError, ValueError)   a matrix that must be SPD is not
//! ├── TypeMismatchError(ArcError, TypeError)           a string, set, … where a number is expected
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
//! core's errors with [`dynamics_err`] / [`control_err`] / [`setup_err`] or the [`OrRaise`]
//! extension (`result.or_raise(py)?`). There is no `impl From<DynamicsError> for PyErr`: the
//! orphan rule forbids it here, and the Python type lookup needs the `py` token anyway. This
//! file is the one map from a core error to its class.
//!
//! [`catch_panic`] is the one panic guard: every binding that calls into the core runs the
//! call through it, so a panic never unwinds into Python (it is raised as `ArcError`).

use std::panic::{AssertUnwindSafe, catch_unwind};

use arc_core::DynamicsError;
use arc_core::control::ControlError;
use arc_core::urdf::UrdfError;
use biped_dyn::gait::GaitError;
use biped_dyn::simulation::{KeyProblem, SetupError};
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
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
    /// `TypeMismatchError(ArcError, TypeError)`: a value of the wrong Python type.
    TypeMismatch,
    /// `SimulationError(ArcError)`: a simulation failed (raised outside batch calls).
    Simulation,
    /// `UrdfError(ArcError, ValueError)`: a URDF that cannot be loaded.
    Urdf,
}

impl ErrorKind {
    /// Every class, base first (the order the classes are built in).
    pub const ALL: [Self; 8] = [
        Self::Arc,
        Self::Shape,
        Self::NonFinite,
        Self::InvalidParameter,
        Self::NotPositiveDefinite,
        Self::TypeMismatch,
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
            Self::TypeMismatch => "TypeMismatchError",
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
            Self::TypeMismatch => {
                "A value has the wrong Python type (e.g. a string where an array or a number \
                 is expected)."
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

static TYPES: PyOnceLock<[Py<PyType>; 8]> = PyOnceLock::new();

/// Builds the seven classes with `type(name, bases, namespace)`, base first.
fn build_types(py: Python<'_>) -> PyResult<[Py<PyType>; 8]> {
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
        } else if kind == ErrorKind::TypeMismatch {
            PyTuple::new(py, [base.bind(py).clone(), py.get_type::<PyTypeError>()])?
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
        child(ErrorKind::TypeMismatch)?,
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

/// The exception class of a gait error.
#[must_use]
pub fn gait_kind(err: &GaitError) -> ErrorKind {
    match err {
        GaitError::Dimension { .. } => ErrorKind::Shape,
        GaitError::NonFiniteInput { .. } => ErrorKind::NonFinite,
        GaitError::Dynamics(inner) => dynamics_kind(inner),
        // an unrealisable gait (IK, plan checks, reset map) is a bad parameter choice too
        _ => ErrorKind::InvalidParameter,
    }
}

fn control_kind(err: &ControlError) -> ErrorKind {
    match err {
        ControlError::Dynamics(inner) => dynamics_kind(inner),
        ControlError::InvalidGain { .. } | ControlError::InvalidSetting { .. } => {
            ErrorKind::InvalidParameter
        }
        _ => ErrorKind::Arc,
    }
}

/// The exception class of a setup error: a key of the wrong shape is a `ShapeError`, every
/// other bad key (unknown, wrong type in the tree, out of range) an `InvalidParameterError`.
#[must_use]
pub fn setup_kind(err: &SetupError) -> ErrorKind {
    match err {
        SetupError::Key(e) => match e.problem {
            KeyProblem::Shape => ErrorKind::Shape,
            KeyProblem::Unknown | KeyProblem::Type | KeyProblem::Invalid => {
                ErrorKind::InvalidParameter
            }
        },
        SetupError::Robot(e) => dynamics_kind(e),
        SetupError::Gait(e) => gait_kind(e),
        SetupError::Control(e) => control_kind(e),
        SetupError::Simulation(_) => ErrorKind::InvalidParameter,
    }
}

/// Maps a setup error to its Python exception; `prefix` names the setup (e.g. `"setups[2]: "`).
#[must_use]
pub fn setup_err(py: Python<'_>, err: &SetupError, prefix: &str) -> PyErr {
    new_err(py, setup_kind(err), format!("{prefix}{err}"))
}

/// A panic caught at the binding boundary, with its message.
#[derive(Debug)]
pub struct Panic(String);

impl Panic {
    /// The `ArcError` it is raised as: `"{prefix}internal error (panic in {core}): {msg}"`.
    #[must_use]
    pub fn to_err(&self, py: Python<'_>, prefix: &str, core: &str) -> PyErr {
        new_err(
            py,
            ErrorKind::Arc,
            format!("{prefix}internal error (panic in {core}): {}", self.0),
        )
    }
}

/// Runs `f`, catching a panic (the one panic guard of the bindings; callable without the GIL,
/// e.g. inside `py.detach` or a rayon worker).
///
/// # Errors
/// [`Panic`] with the panic's message.
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, Panic> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        Panic(
            payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_owned()),
        )
    })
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
