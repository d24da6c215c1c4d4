//! Typed errors of the dynamics layer. Every public entry point validates sizes and finiteness
//! and returns one of these instead of panicking.

use thiserror::Error;

/// What went wrong in a dynamics computation or in building a model.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicsError {
    /// An array had the wrong length or shape.
    #[error("{what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// The expected size, e.g. "9" or "9x3".
        expected: String,
        /// The size that came.
        got: String,
    },
    /// An input held NaN or an infinite value.
    #[error("{what}: entry {index} is not finite ({value})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// The first offending index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A physical parameter was out of its admissible range (e.g. a non-positive mass).
    #[error("{what} must be {requirement}, got {value}")]
    InvalidParameter {
        /// Which parameter.
        what: String,
        /// The requirement, e.g. "positive".
        requirement: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A body's parent index does not precede it (the tree must be topologically ordered).
    #[error("body {body}: parent {parent} must be a previous body or the base")]
    InvalidTree {
        /// The body index.
        body: usize,
        /// Its parent index.
        parent: usize,
    },
    /// A matrix expected to be symmetric positive definite was not (e.g. M at a singular
    /// configuration of a tree with massless end bodies).
    #[error("{what} is not positive definite (pivot {pivot} = {value:e})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// The failing pivot index.
        pivot: usize,
        /// The failing pivot value.
        value: f64,
    },
}

/// Checks that `values` has length `expected`.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] naming `what`.
pub fn check_len(what: &'static str, values: &[f64], expected: usize) -> Result<(), DynamicsError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            what,
            expected: expected.to_string(),
            got: values.len().to_string(),
        })
    }
}

/// Checks that every entry of `values` is finite.
///
/// # Errors
/// [`DynamicsError::NonFinite`] with the first offending index.
pub fn check_finite(what: &'static str, values: &[f64]) -> Result<(), DynamicsError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(DynamicsError::NonFinite {
            what,
            index,
            value: values[index],
        }),
    }
}

/// Checks length and finiteness together, the usual guard at a public entry point.
///
/// # Errors
/// As [`check_len`] and [`check_finite`].
pub fn check_vector(
    what: &'static str,
    values: &[f64],
    expected: usize,
) -> Result<(), DynamicsError> {
    check_len(what, values, expected)?;
    check_finite(what, values)
}
