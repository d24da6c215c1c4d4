//! Input guards shared by the public algorithms.

use nalgebra::DMatrix;

use crate::DynamicsError;
use crate::error::check_vector;

/// Checks every named vector for length n and finiteness.
pub(crate) fn vectors(n: usize, items: &[(&'static str, &[f64])]) -> Result<(), DynamicsError> {
    for (what, v) in items {
        check_vector(what, v, n)?;
    }
    Ok(())
}

/// Checks an output length.
pub(crate) fn output_len(
    what: &'static str,
    got: usize,
    expected: usize,
) -> Result<(), DynamicsError> {
    if got == expected {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            what,
            expected: expected.to_string(),
            got: got.to_string(),
        })
    }
}

/// Checks an output matrix shape.
pub(crate) fn output_shape(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), DynamicsError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            what,
            expected: format!("{rows}x{cols}"),
            got: format!("{}x{}", m.nrows(), m.ncols()),
        })
    }
}

/// Checks that a workspace was built for a model with `n` bodies.
pub(crate) fn workspace(ws_bodies: usize, n: usize) -> Result<(), DynamicsError> {
    output_len("workspace bodies", ws_bodies, n)
}
