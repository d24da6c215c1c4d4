//! Input guards shared by the public algorithms.

use nalgebra::DMatrix;

use crate::DynamicsError;
use crate::error::check_vector;

/// Checks every named vector for length n and finiteness: one pass without early exits over
/// all entries, and the vector-by-vector checks naming the culprit only when it fails.
#[inline]
pub(crate) fn vectors(n: usize, items: &[(&'static str, &[f64])]) -> Result<(), DynamicsError> {
    let fine = items.iter().fold(true, |fine, (_, v)| {
        fine & (v.len() == n) & v.iter().fold(true, |ok, x| ok & x.is_finite())
    });
    if fine {
        Ok(())
    } else {
        first_bad_vector(n, items)
    }
}

/// The error of the first vector of `items` that is not of length n or not finite.
#[cold]
#[inline(never)]
fn first_bad_vector(n: usize, items: &[(&'static str, &[f64])]) -> Result<(), DynamicsError> {
    for (what, v) in items {
        check_vector(what, v, n)?;
    }
    Ok(())
}

/// Checks an output length.
#[inline]
pub(crate) fn output_len(
    what: &'static str,
    got: usize,
    expected: usize,
) -> Result<(), DynamicsError> {
    if got == expected {
        Ok(())
    } else {
        Err(length_mismatch(what, got, expected))
    }
}

#[cold]
#[inline(never)]
fn length_mismatch(what: &'static str, got: usize, expected: usize) -> DynamicsError {
    DynamicsError::DimensionMismatch {
        what,
        expected: expected.to_string(),
        got: got.to_string(),
    }
}

/// Checks an output matrix shape.
#[inline]
pub(crate) fn output_shape(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), DynamicsError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(shape_mismatch(what, m, rows, cols))
    }
}

#[cold]
#[inline(never)]
fn shape_mismatch(what: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> DynamicsError {
    DynamicsError::DimensionMismatch {
        what,
        expected: format!("{rows}x{cols}"),
        got: format!("{}x{}", m.nrows(), m.ncols()),
    }
}

/// Checks that a workspace was built for a model with `n` bodies.
#[inline]
pub(crate) fn workspace(ws_bodies: usize, n: usize) -> Result<(), DynamicsError> {
    output_len("workspace bodies", ws_bodies, n)
}
