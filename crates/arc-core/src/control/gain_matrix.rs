//! A constant gain matrix G of a control law (K_ξ, K_s, Γ, the compensator's A_c, B_c, C_c,
//! D_c) with its product y = α G x + β y formed at the cost its structure allows: a diagonal gain
//! (every off-diagonal entry exactly 0, like the paper's K_ξ = 40 I, B_c = 100 I, A_c = 0;
//! docs/model.md §4.2) by one product per row, any other by the dense product.
//!
//! Both give nalgebra's `gemv` on the full matrix bit for bit: `gemv` forms
//! y_i = Σ_j (α G_ij) x_j + β y_i column by column, and the off-diagonal terms of a diagonal gain
//! are exact zeros, so only (α G_ii) x_i + β y_i remains (up to the sign of a zero result).

use nalgebra::{DMatrix, DVectorView, DVectorViewMut};

/// A square gain matrix and, when it is diagonal, its diagonal.
#[derive(Clone, Debug)]
pub(crate) struct GainMatrix {
    /// G (n × n).
    matrix: DMatrix<f64>,
    /// diag(G) (n) when every off-diagonal entry is exactly 0, else `None`.
    diagonal: Option<Vec<f64>>,
}

impl GainMatrix {
    /// The gain G (square, checked by the caller), its structure detected once.
    pub(crate) fn new(matrix: DMatrix<f64>) -> Self {
        let n = matrix.nrows();
        let is_diagonal =
            matrix.is_square() && (0..n).all(|c| (0..n).all(|r| r == c || matrix[(r, c)] == 0.0));
        let diagonal = is_diagonal.then(|| (0..n).map(|i| matrix[(i, i)]).collect());
        Self { matrix, diagonal }
    }

    /// G (n × n).
    pub(crate) fn matrix(&self) -> &DMatrix<f64> {
        &self.matrix
    }

    /// y = α G x + β y for `x`, `y` of length n (checked by the caller); with β = 0, `y` is
    /// overwritten without being read. Allocation-free.
    #[inline]
    pub(crate) fn gemv(&self, y: &mut [f64], alpha: f64, x: &[f64], beta: f64) {
        match &self.diagonal {
            Some(d) if beta == 0.0 => {
                for ((yi, di), xi) in y.iter_mut().zip(d).zip(x) {
                    *yi = alpha * di * xi;
                }
            }
            Some(d) => {
                for ((yi, di), xi) in y.iter_mut().zip(d).zip(x) {
                    *yi = alpha * di * xi + beta * *yi;
                }
            }
            None => {
                let n = y.len();
                DVectorViewMut::from_slice(y, n).gemv(
                    alpha,
                    &self.matrix,
                    &DVectorView::from_slice(x, x.len()),
                    beta,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The structured product equals nalgebra's dense `gemv` bit for bit, for diagonal gains
    /// (including a zero matrix) and for a dense one, at every α, β used by the laws.
    #[test]
    fn product_is_the_dense_gemv_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 9;
        let diag =
            DMatrix::from_diagonal(&DVector::from_fn(n, |_, _| rng.random_range(-50.0..50.0)));
        let dense = DMatrix::from_fn(n, n, |_, _| rng.random_range(-2.0..2.0));
        for (m, diagonal) in [
            (DMatrix::zeros(n, n), true),
            (DMatrix::identity(n, n) * 40.0, true),
            (diag, true),
            (dense, false),
        ] {
            let g = GainMatrix::new(m.clone());
            assert_eq!(g.diagonal.is_some(), diagonal);
            for (alpha, beta) in [
                (1.0, 0.0),
                (1.0, 1.0),
                (-1.0, 1.0),
                (-0.37, 0.0),
                (2.5, -1.0),
            ] {
                let x = DVector::from_fn(n, |_, _| rng.random_range(-3.0..3.0));
                let y0 = DVector::from_fn(n, |_, _| rng.random_range(-3.0..3.0));
                let mut want = y0.clone();
                want.gemv(alpha, &m, &x, beta);
                let mut got = y0.clone();
                g.gemv(got.as_mut_slice(), alpha, x.as_slice(), beta);
                for i in 0..n {
                    // equal as numbers (a zero may differ in sign only)
                    assert!(
                        got[i] == want[i],
                        "{alpha} {beta} {i}: {} vs {}",
                        got[i],
                        want[i]
                    );
                }
            }
        }
        // β = 0 ignores a non-finite y
        let g = GainMatrix::new(DMatrix::identity(2, 2));
        let mut y = [f64::NAN, f64::INFINITY];
        g.gemv(&mut y, 2.0, &[1.0, -1.0], 0.0);
        assert_eq!(y, [2.0, -2.0]);
    }
}
