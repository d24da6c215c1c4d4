//! Allocation-free dense Cholesky factorisation and solve for symmetric positive-definite
//! systems (Golub & Van Loan §4.2), used by forward dynamics and the impact map.

use nalgebra::{DMatrix, DVector};

use crate::DynamicsError;

/// Overwrites the lower triangle of `a` (n × n, symmetric positive definite) with L, a = L Lᵀ.
///
/// # Errors
/// [`DynamicsError::NotPositiveDefinite`] with the failing pivot, naming `what`.
pub fn cholesky_in_place(what: &'static str, a: &mut DMatrix<f64>) -> Result<(), DynamicsError> {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(DynamicsError::NotPositiveDefinite {
                what,
                pivot: j,
                value: d,
            });
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    Ok(())
}

/// Solves L Lᵀ x = b in place (`b` becomes x), with L from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solves L Lᵀ X = B in place column by column (`b` becomes X).
pub fn cholesky_solve_matrix_in_place(l: &DMatrix<f64>, b: &mut DMatrix<f64>) {
    let n = l.nrows();
    for c in 0..b.ncols() {
        for i in 0..n {
            let mut s = b[(i, c)];
            for k in 0..i {
                s -= l[(i, k)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = b[(i, c)];
            for k in (i + 1)..n {
                s -= l[(k, i)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
    }
}
