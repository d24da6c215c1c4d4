//! The error of one key of a setup tree, named by its dotted path (e.g.
//! `controller.gains.phi: expected a positive number, got -1`).

use thiserror::Error;

/// What is wrong with the key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyProblem {
    /// The key is not part of the schema.
    Unknown,
    /// The value has the wrong type (a string for a number, a number for a flag, …).
    Type,
    /// A list or matrix of the wrong length or shape.
    Shape,
    /// A value outside its admissible range (or a missing required key).
    Invalid,
}

/// One key of a setup and what is wrong with it.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("{path}: {message}")]
pub struct KeyError {
    /// Dotted key path, list indices in brackets (`simulation.initial.position_error[3]`).
    pub path: String,
    /// The kind of problem.
    pub problem: KeyProblem,
    /// What was expected and what was found.
    pub message: String,
}

impl KeyError {
    /// A key error of any kind.
    #[must_use]
    pub fn new(path: impl Into<String>, problem: KeyProblem, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            problem,
            message: message.into(),
        }
    }

    /// `path: expected <requirement>, got <value>` for a value out of range.
    #[must_use]
    pub fn range(path: impl Into<String>, requirement: &str, value: f64) -> Self {
        Self::new(
            path,
            KeyProblem::Invalid,
            format!("expected {requirement}, got {}", compact(value)),
        )
    }
}

/// `value` as written in a message: plain for ordinary magnitudes, in exponent form beyond
/// (1e300 is "1e300", not 301 digits).
fn compact(value: f64) -> String {
    let a = value.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// `Err(KeyError::range(..))` unless `ok` and `value` is finite.
///
/// # Errors
/// The range error.
pub fn check_range(path: &str, value: f64, ok: bool, requirement: &str) -> Result<(), KeyError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(KeyError::range(path, requirement, value))
    }
}
