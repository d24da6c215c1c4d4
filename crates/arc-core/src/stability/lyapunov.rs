//! The continuous Lyapunov equation AᵀP + PA = −Q (paper eq. (21)).
//!
//! Solved in the Kronecker form (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) = −vec(Q) by LU, followed by one step
//! of iterative refinement and symmetrisation; fine for the sizes of this problem (n ≤ ~30,
//! n² unknowns). A must be Hurwitz (then the solution is unique, and P is positive definite for
//! every Q > 0); Q must be symmetric positive definite. The relative residual
//! ‖AᵀP + PA + Q‖_F / ‖Q‖_F is returned and must be ≤ [`RESIDUAL_TOLERANCE`].

use nalgebra::DMatrix;

use super::StabilityError;
use super::hurwitz::{spectral_abscissa, symmetric_eigen_range};

/// Accepted relative residual ‖AᵀP + PA + Q‖_F / ‖Q‖_F (f64 round-off of an n² × n² LU with
/// cond ≲ 1e4, with margin).
pub const RESIDUAL_TOLERANCE: f64 = 1e-10;

/// Symmetry tolerance on Q (relative to its largest entry).
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// P with its checks.
#[derive(Clone, Debug, PartialEq)]
pub struct LyapunovSolution {
    /// P (symmetric positive definite).
    pub p: DMatrix<f64>,
    /// ‖AᵀP + PA + Q‖_F / ‖Q‖_F.
    pub residual: f64,
    /// λmin(P) (k1 of eq. (23)).
    pub eig_min: f64,
    /// λmax(P) (k2 of eq. (23)).
    pub eig_max: f64,
    /// λmin(Q).
    pub q_eig_min: f64,
}

fn check_square(what: &'static str, x: &DMatrix<f64>, n: usize) -> Result<(), StabilityError> {
    if x.nrows() != n || x.ncols() != n {
        return Err(StabilityError::Dimension {
            what,
            expected: format!("{n}x{n}"),
            got: format!("{}x{}", x.nrows(), x.ncols()),
        });
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(StabilityError::NonFinite { what });
    }
    Ok(())
}

fn lyapunov_operator(a: &DMatrix<f64>, p: &DMatrix<f64>) -> DMatrix<f64> {
    a.transpose() * p + p * a
}

/// Solves AᵀP + PA = −Q.
///
/// # Errors
/// Shape or finiteness errors; [`StabilityError::NotHurwitz`] when A is not Hurwitz;
/// [`StabilityError::NotSymmetric`] / [`StabilityError::NotPositiveDefinite`] for Q;
/// [`StabilityError::Solve`] when the Kronecker system is singular or the residual exceeds
/// [`RESIDUAL_TOLERANCE`]; [`StabilityError::NotPositiveDefinite`] for P (cannot happen for a
/// Hurwitz A and Q > 0 except by round-off).
pub fn solve_lyapunov(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<LyapunovSolution, StabilityError> {
    let n = a.nrows();
    if n == 0 {
        return Err(StabilityError::Dimension {
            what: "A",
            expected: "at least 1x1".into(),
            got: "0x0".into(),
        });
    }
    check_square("A", a, n)?;
    check_square("Q", q, n)?;
    let scale = q.amax().max(f64::MIN_POSITIVE);
    let asymmetry = (q - q.transpose()).amax() / scale;
    if asymmetry > SYMMETRY_TOLERANCE {
        return Err(StabilityError::NotSymmetric {
            what: "Q",
            asymmetry,
        });
    }
    let (q_min, _) = symmetric_eigen_range("Q", q)?;
    if q_min <= 0.0 {
        return Err(StabilityError::NotPositiveDefinite {
            what: "Q",
            min_eigenvalue: q_min,
        });
    }
    // `None`: the Schur iteration hit its limit; then the solve below is the Lyapunov
    // criterion itself (A Hurwitz ⇔ P > 0), decided after it.
    let abscissa = spectral_abscissa(a);
    if let Some(abscissa) = abscissa.filter(|x| *x >= 0.0) {
        return Err(StabilityError::NotHurwitz { abscissa });
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let at = a.transpose();
    let k = eye.kronecker(&at) + at.kronecker(&eye);
    let lu = k.lu();
    let rhs = -DMatrix::from_column_slice(n * n, 1, q.as_slice());
    let mut x = lu.solve(&rhs).ok_or_else(|| StabilityError::Solve {
        reason: "singular Kronecker system".into(),
    })?;
    // one step of iterative refinement
    let p0 = DMatrix::from_column_slice(n, n, x.as_slice());
    let r = lyapunov_operator(a, &p0) + q;
    let r_vec = -DMatrix::from_column_slice(n * n, 1, r.as_slice());
    if let Some(dx) = lu.solve(&r_vec) {
        x += dx;
    }
    let p = DMatrix::from_column_slice(n, n, x.as_slice());
    let p = (&p + p.transpose()) * 0.5;
    let residual = (lyapunov_operator(a, &p) + q).norm() / q.norm();
    if residual.is_nan() || residual > RESIDUAL_TOLERANCE {
        return Err(StabilityError::Solve {
            reason: format!("relative residual {residual:e} > {RESIDUAL_TOLERANCE:e}"),
        });
    }
    let (eig_min, eig_max) = symmetric_eigen_range("P", &p)?;
    if eig_min <= 0.0 && abscissa.is_none() {
        return Err(StabilityError::NotHurwitz { abscissa: f64::NAN });
    }
    if eig_min <= 0.0 {
        return Err(StabilityError::NotPositiveDefinite {
            what: "P",
            min_eigenvalue: eig_min,
        });
    }
    Ok(LyapunovSolution {
        p,
        residual,
        eig_min,
        eig_max,
        q_eig_min: q_min,
    })
}
