//! Validation helpers shared by the gain, compensator and robust-term constructors. Every check
//! returns a [`ControlError::InvalidGain`] naming the gain and quoting the offending value.

use nalgebra::{DMatrix, DVector};

use crate::control::ControlError;
use crate::error::check_len;

/// Relative tolerance of the symmetry check of K_ξ, K_s, Γ (a few ulps of the largest entry:
/// a gain typed as a symmetric matrix is symmetric to round-off, anything else is a mistake).
pub(crate) const SYMMETRY_RTOL: f64 = 1e-12;

/// Smallest admissible σ_min/σ_max of C_c: below it the reset of eq. (13) (solve
/// C_c x_c = −ė − D_c e) amplifies round-off by more than 1e12 and ξ(T_k⁺) = 0 is no longer
/// met to working accuracy; C_c is then treated as singular.
pub(crate) const MIN_RCOND: f64 = 1e-12;

/// Checks that `m` is `rows × cols`.
pub(crate) fn check_shape(
    what: &'static str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ControlError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(ControlError::gain(
            what,
            format!(
                "expected a {rows}x{cols} matrix, got {}x{}",
                m.nrows(),
                m.ncols()
            ),
        ))
    }
}

/// Checks that every entry of `m` is finite.
pub(crate) fn check_finite_matrix(
    what: &'static str,
    m: &DMatrix<f64>,
) -> Result<(), ControlError> {
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            let v = m[(r, c)];
            if !v.is_finite() {
                return Err(ControlError::gain(
                    what,
                    format!("entry ({r}, {c}) is not finite ({v})"),
                ));
            }
        }
    }
    Ok(())
}

/// Checks that `v` has length `len` and finite entries.
pub(crate) fn check_gain_vector(
    what: &'static str,
    v: &DVector<f64>,
    len: usize,
) -> Result<(), ControlError> {
    if v.len() != len {
        return Err(ControlError::gain(
            what,
            format!("expected length {len}, got {}", v.len()),
        ));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(ControlError::gain(
            what,
            format!("entry {i} is not finite ({})", v[i]),
        ));
    }
    Ok(())
}

/// Checks that a scalar gain is finite and strictly positive.
pub(crate) fn check_positive(what: &'static str, v: f64) -> Result<(), ControlError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ControlError::gain(
            what,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

/// Checks that a scalar gain is finite and non-negative.
pub(crate) fn check_non_negative(what: &'static str, v: f64) -> Result<(), ControlError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ControlError::gain(
            what,
            format!("must be finite and >= 0, got {v}"),
        ))
    }
}

/// Checks that `m` is a finite, symmetric positive definite `dim × dim` matrix (symmetry to
/// [`SYMMETRY_RTOL`], positive definiteness by a Cholesky factorisation).
pub(crate) fn check_spd(
    what: &'static str,
    m: &DMatrix<f64>,
    dim: usize,
) -> Result<(), ControlError> {
    check_shape(what, m, dim, dim)?;
    check_finite_matrix(what, m)?;
    let scale = m.amax().max(f64::MIN_POSITIVE);
    for c in 0..dim {
        for r in (c + 1)..dim {
            let d = (m[(r, c)] - m[(c, r)]).abs();
            if d > SYMMETRY_RTOL * scale {
                return Err(ControlError::gain(
                    what,
                    format!(
                        "not symmetric: entry ({r}, {c}) = {} but ({c}, {r}) = {}",
                        m[(r, c)],
                        m[(c, r)]
                    ),
                ));
            }
        }
    }
    if m.clone().cholesky().is_none() {
        let smallest = match crate::stability::symmetric_eigen_range(what, m) {
            Ok((lmin, _)) => format!("smallest eigenvalue {lmin:e}"),
            Err(e) => format!("smallest eigenvalue not computed: {e}"),
        };
        return Err(ControlError::gain(
            what,
            format!("not positive definite (Cholesky failed; {smallest})"),
        ));
    }
    Ok(())
}

/// Length check of a runtime input slice, as a [`ControlError::Dynamics`]. Inlined: the law
/// checks every input of every evaluation, and the passing check is one comparison.
#[inline]
pub(crate) fn check_slice(what: &'static str, v: &[f64], len: usize) -> Result<(), ControlError> {
    if v.len() == len {
        return Ok(());
    }
    check_len(what, v, len).map_err(ControlError::from)
}

/// Length and finiteness check of a runtime input slice, as a [`ControlError::Dynamics`].
/// Inlined: the passing check is a comparison and one pass over the entries; the error is
/// built out of line.
#[inline]
pub(crate) fn check_input(what: &'static str, v: &[f64], len: usize) -> Result<(), ControlError> {
    if v.len() == len && v.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    crate::error::check_vector(what, v, len).map_err(ControlError::from)
}
