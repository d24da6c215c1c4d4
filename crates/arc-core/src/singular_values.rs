//! Singular values with an iteration limit. nalgebra's `singular_values` iterates without
//! limit and never returns on a matrix with a NaN entry; these callers get `None` instead.

use nalgebra::{DMatrix, SVD};

/// Iteration limit of the bidiagonal SVD iteration, per row or column (the larger count).
pub const SVD_ITERATIONS_PER_DIMENSION: usize = 100;

/// (σ_min, σ_max) of `m`; `None` when `m` is empty, has a non-finite entry, or the iteration
/// does not converge within [`SVD_ITERATIONS_PER_DIMENSION`] × max(rows, cols) iterations.
#[must_use]
pub fn singular_value_range(m: &DMatrix<f64>) -> Option<(f64, f64)> {
    if m.is_empty() || m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let limit = SVD_ITERATIONS_PER_DIMENSION * m.nrows().max(m.ncols());
    let svd = SVD::try_new(m.clone(), false, false, f64::EPSILON, limit)?;
    Some((svd.singular_values.min(), svd.singular_values.max()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_of_a_known_matrix_and_none_for_bad_input() {
        // diag(3, 1) rotated: singular values 3 and 1.
        let (c, s) = (0.6_f64, 0.8_f64);
        let rot = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
        let m = &rot * DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, 1.0]);
        let (lo, hi) = singular_value_range(&m).unwrap();
        assert!(
            (lo - 1.0).abs() < 1e-14 && (hi - 3.0).abs() < 1e-14,
            "{lo} {hi}"
        );
        // The input on which nalgebra's unlimited iteration never returns.
        let mut nan = DMatrix::<f64>::from_fn(4, 3, |i, j| (i + 2 * j) as f64);
        nan[(1, 1)] = f64::NAN;
        assert!(singular_value_range(&nan).is_none());
        assert!(singular_value_range(&DMatrix::zeros(0, 3)).is_none());
    }
}
