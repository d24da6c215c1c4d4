//! Hurwitz tests and eigenvalue ranges that always terminate, for matrices built from user
//! input (gains, masses).
//!
//! nalgebra's `complex_eigenvalues` and `symmetric_eigenvalues` iterate without limit: on some
//! matrices with repeated eigenvalues (e.g. the compensator matrix A_z for B_c = 0.5 I or 25 I
//! with the other paper gains) the real Schur iteration never deflates and never returns.
//! Here every decomposition runs with an iteration limit ([`ITERATIONS_PER_ROW`] per row), and
//! the Hurwitz test falls back, when the Schur iteration hits that limit, to the Lyapunov
//! criterion (Lyapunov's theorem with the inertia theorem of Ostrowski and Schneider):
//!
//! A is Hurwitz ⇔ AᵀP + PA = −I has a solution P and P is positive definite,
//!
//! solved in the Kronecker form (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) = −vec(I) by LU, which is a finite
//! computation. A singular Kronecker operator means λ_i + λ_j = 0 for two eigenvalues of A, so
//! A is not Hurwitz.

use nalgebra::{DMatrix, Schur, SymmetricEigen};

use super::StabilityError;

/// Iteration limit of the Schur and symmetric QR iterations, per matrix row. LAPACK allows 30
/// per eigenvalue; converging iterations on the matrices of this project take fewer than 10.
pub const ITERATIONS_PER_ROW: usize = 100;

/// Relative residual ‖AᵀP + PA + I‖_F / ‖I‖_F above which the fallback's solution is not
/// trusted (the Kronecker operator is then numerically singular: A is at or near the stability
/// boundary).
const FALLBACK_RESIDUAL: f64 = 1e-8;

/// max Re λ(A) from a real Schur form computed with an iteration limit; `None` when A is not
/// square, is empty, has a non-finite entry, or the iteration did not converge within
/// [`ITERATIONS_PER_ROW`] × rows iterations.
#[must_use]
pub fn spectral_abscissa(a: &DMatrix<f64>) -> Option<f64> {
    if !a.is_square() || a.is_empty() || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let schur = Schur::try_new(a.clone(), f64::EPSILON, ITERATIONS_PER_ROW * a.nrows())?;
    Some(
        schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max),
    )
}

/// The Lyapunov criterion alone (the fallback of [`is_hurwitz`]): A is Hurwitz iff
/// AᵀP + PA = −I is solvable (relative residual ≤ 1e-8) with P positive definite (Cholesky).
/// False for a non-square, empty or non-finite A. Finite work: one LU of an n² × n² matrix.
#[must_use]
pub fn lyapunov_criterion(a: &DMatrix<f64>) -> bool {
    if !a.is_square() || a.is_empty() || a.iter().any(|v| !v.is_finite()) {
        return false;
    }
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let at = a.transpose();
    let k = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = -DMatrix::from_column_slice(n * n, 1, eye.as_slice());
    let Some(x) = k.lu().solve(&rhs) else {
        return false;
    };
    let p = DMatrix::from_column_slice(n, n, x.as_slice());
    let p = (&p + p.transpose()) * 0.5;
    let residual = (a.transpose() * &p + &p * a + &eye).norm() / eye.norm();
    residual <= FALLBACK_RESIDUAL && p.cholesky().is_some()
}

/// Whether A is square, non-empty, finite and Hurwitz (every eigenvalue strictly in the left
/// half plane): the Schur form with an iteration limit, or the [`lyapunov_criterion`] when that
/// iteration does not converge. Always terminates.
#[must_use]
pub fn is_hurwitz(a: &DMatrix<f64>) -> bool {
    if !a.is_square() || a.is_empty() || a.iter().any(|v| !v.is_finite()) {
        return false;
    }
    match spectral_abscissa(a) {
        Some(abscissa) => abscissa < 0.0,
        None => lyapunov_criterion(a),
    }
}

/// (λmin, λmax) of a symmetric matrix (its symmetric part is used), by the symmetric QR
/// iteration with an iteration limit.
///
/// # Errors
/// [`StabilityError::NonFinite`] for a non-finite entry, [`StabilityError::Dimension`] for a
/// non-square or empty matrix, [`StabilityError::Solve`] when the iteration does not converge
/// within [`ITERATIONS_PER_ROW`] × rows iterations.
pub fn symmetric_eigen_range(
    what: &'static str,
    x: &DMatrix<f64>,
) -> Result<(f64, f64), StabilityError> {
    if !x.is_square() || x.is_empty() {
        return Err(StabilityError::Dimension {
            what,
            expected: "square, at least 1x1".into(),
            got: format!("{}x{}", x.nrows(), x.ncols()),
        });
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(StabilityError::NonFinite { what });
    }
    let s = (x + x.transpose()) * 0.5;
    let limit = ITERATIONS_PER_ROW * s.nrows();
    let eigen =
        SymmetricEigen::try_new(s, f64::EPSILON, limit).ok_or_else(|| StabilityError::Solve {
            reason: format!(
                "{what}: symmetric eigenvalue iteration did not converge in {limit} iterations"
            ),
        })?;
    Ok((eigen.eigenvalues.min(), eigen.eigenvalues.max()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Coefficients c_0..c_n (c_n = 1) of det(sI − A) by the Faddeev–LeVerrier recursion.
    fn characteristic_polynomial(a: &DMatrix<f64>) -> Vec<f64> {
        let n = a.nrows();
        let mut c = vec![0.0; n + 1];
        c[n] = 1.0;
        let mut m = DMatrix::<f64>::zeros(n, n);
        let eye = DMatrix::<f64>::identity(n, n);
        for k in 1..=n {
            m = a * &m + &eye * c[n - k + 1];
            c[n - k] = -(a * &m).trace() / k as f64;
        }
        c
    }

    /// The Routh–Hurwitz criterion on a monic polynomial c_0 + c_1 s + … + s^n: every entry of
    /// the first column of the Routh array is positive (a zero entry counts as not Hurwitz).
    fn routh_hurwitz(c: &[f64]) -> bool {
        let n = c.len() - 1;
        // Rows of the Routh array, highest power first.
        let high: Vec<f64> = (0..=n).rev().map(|k| c[k]).collect();
        let mut r0: Vec<f64> = high.iter().step_by(2).copied().collect();
        let mut r1: Vec<f64> = high.iter().skip(1).step_by(2).copied().collect();
        if r0[0] <= 0.0 {
            return false;
        }
        for _ in 0..n {
            if r1.is_empty() || r1[0] <= 0.0 {
                return false;
            }
            let next: Vec<f64> = (0..r0.len().saturating_sub(1))
                .map(|j| {
                    let b = r1.get(j + 1).copied().unwrap_or(0.0);
                    (r1[0] * r0[j + 1] - r0[0] * b) / r1[0]
                })
                .collect();
            r0 = r1;
            r1 = next;
            if r0.len() == 1 && r1.is_empty() {
                return true;
            }
        }
        true
    }

    #[test]
    fn routh_reference_on_known_polynomials() {
        // (s + 1)(s + 2)(s + 3) = s³ + 6s² + 11s + 6: Hurwitz.
        assert!(routh_hurwitz(&[6.0, 11.0, 6.0, 1.0]));
        // (s − 1)(s + 2) = s² + s − 2: not.
        assert!(!routh_hurwitz(&[-2.0, 1.0, 1.0]));
        // s² + 1 (roots ±i): not.
        assert!(!routh_hurwitz(&[1.0, 0.0, 1.0]));
        // s + 4: Hurwitz.
        assert!(routh_hurwitz(&[4.0, 1.0]));
    }

    #[test]
    fn agrees_with_routh_hurwitz_on_random_matrices() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut stable, mut unstable) = (0, 0);
        for n in 1..=6 {
            for _ in 0..100 {
                let mut a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
                let shift = rng.random_range(-1.0..1.5);
                for i in 0..n {
                    a[(i, i)] -= shift;
                }
                let abscissa = spectral_abscissa(&a).expect("converges on random matrices");
                // Stay away from the boundary, where round-off decides.
                if abscissa.abs() < 1e-3 {
                    continue;
                }
                let reference = routh_hurwitz(&characteristic_polynomial(&a));
                assert_eq!(is_hurwitz(&a), reference, "n = {n}, abscissa {abscissa}");
                assert_eq!(lyapunov_criterion(&a), reference, "n = {n}, {a}");
                if reference {
                    stable += 1;
                } else {
                    unstable += 1;
                }
            }
        }
        assert!(stable > 100 && unstable > 100, "{stable} / {unstable}");
    }

    #[test]
    fn rejects_boundary_non_square_and_non_finite() {
        // ±i: the Kronecker operator is singular.
        let rotation = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert!(!is_hurwitz(&rotation) && !lyapunov_criterion(&rotation));
        assert!(!is_hurwitz(&DMatrix::zeros(2, 3)));
        assert!(!is_hurwitz(&DMatrix::zeros(0, 0)));
        let mut nan = -DMatrix::<f64>::identity(3, 3);
        nan[(1, 2)] = f64::NAN;
        assert!(!is_hurwitz(&nan) && !lyapunov_criterion(&nan));
        assert!(spectral_abscissa(&nan).is_none());
    }

    #[test]
    fn symmetric_range_checks_its_input() {
        let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        let (lo, hi) = symmetric_eigen_range("M", &m).unwrap();
        assert!((lo - 1.0).abs() < 1e-14 && (hi - 3.0).abs() < 1e-14);
        let mut nan = m.clone();
        nan[(0, 1)] = f64::NAN;
        assert!(matches!(
            symmetric_eigen_range("M", &nan),
            Err(StabilityError::NonFinite { what: "M" })
        ));
        assert!(matches!(
            symmetric_eigen_range("M", &DMatrix::zeros(2, 3)),
            Err(StabilityError::Dimension { what: "M", .. })
        ));
    }
}
