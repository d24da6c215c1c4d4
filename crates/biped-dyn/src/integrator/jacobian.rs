//! The Jacobian J = ∂f/∂x of an ODE system ẋ = f(t, x) by forward differences.
//!
//! Column j is (f(t, x + δⱼ eⱼ) − f(t, x)) / δⱼ with δⱼ = √(ε · max(10⁻⁵, |xⱼ|)) (ε the unit
//! round-off), the increment of Hairer's `radau5.f` (Hairer & Wanner, *Solving Ordinary
//! Differential Equations II*, 2nd ed., Springer 1996, §IV.8), which balances truncation
//! (O(δ)) and cancellation (O(ε/δ)) errors. The increment actually used is the representable
//! difference (x + δ) − x, so the quotient is not spoiled by the rounding of x + δ.
//!
//! Cost: n evaluations of f, f(t, x) itself being passed in (the stiff integrators have it from
//! the step start). Accuracy: ≈ √ε relative to the size of the second derivatives — enough for
//! the simplified Newton iteration of Radau IIA (an approximate Jacobian only slows the
//! iteration's convergence; it does not change the converged solution).
//!
//! The routine is generic over [`OdeSystem`], so the closed loop (plant + controller state +
//! parameter estimate, docs/model.md §4) is differentiated through its public right-hand side
//! only, without depending on its internals.

use std::ops::Range;

use nalgebra::DMatrix;

use super::ode::{OdeSystem, eval_rhs};
use super::{Failure, Stats};

/// Workspace of the forward-difference Jacobian for dimension n (two vectors of length n).
#[derive(Debug, Clone)]
pub struct FdJacobian {
    x_pert: Vec<f64>,
    f_pert: Vec<f64>,
}

impl FdJacobian {
    /// A workspace for dimension `n`.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            x_pert: vec![0.0; n],
            f_pert: vec![0.0; n],
        }
    }

    /// The dimension n.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.x_pert.len()
    }

    /// Fill `jac` (n × n, row i = component i of f, column j = derivative by xⱼ) at (t, x),
    /// given `f0` = f(t, x). Counts n rhs evaluations and one Jacobian evaluation in `stats`.
    ///
    /// # Errors
    /// [`Failure::DimensionMismatch`] if `x`, `f0`, `jac` or the system do not have
    /// dimension n; a failing or non-finite rhs at a perturbed state.
    pub fn compute<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &[f64],
        f0: &[f64],
        jac: &mut DMatrix<f64>,
        stats: &mut Stats,
    ) -> Result<(), Failure<S::Error>> {
        let n = self.dim();
        self.compute_columns(sys, t, x, f0, 0..n, jac, stats)
    }

    /// Overwrite only the columns `columns` of `jac` (n × n) with their forward differences
    /// at (t, x), given `f0` = f(t, x); the other columns are left as they are. Counts one
    /// rhs evaluation per column and one Jacobian evaluation in `stats`.
    ///
    /// # Errors
    /// As [`FdJacobian::compute`]; a column range beyond n is a
    /// [`Failure::DimensionMismatch`] (got = its end).
    #[allow(clippy::too_many_arguments)]
    pub fn compute_columns<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        x: &[f64],
        f0: &[f64],
        columns: Range<usize>,
        jac: &mut DMatrix<f64>,
        stats: &mut Stats,
    ) -> Result<(), Failure<S::Error>> {
        let n = self.dim();
        if columns.end > n {
            return Err(Failure::DimensionMismatch {
                expected: n,
                got: columns.end,
            });
        }
        let mismatch = [sys.dim(), x.len(), f0.len(), jac.nrows(), jac.ncols()]
            .into_iter()
            .find(|&m| m != n);
        if let Some(got) = mismatch {
            return Err(Failure::DimensionMismatch { expected: n, got });
        }
        stats.jac_evals += 1;
        self.x_pert.copy_from_slice(x);
        for j in columns {
            let xj = x[j];
            let delta = (f64::EPSILON * xj.abs().max(1e-5)).sqrt();
            self.x_pert[j] = xj + delta;
            let delta = self.x_pert[j] - xj;
            eval_rhs(sys, t, &self.x_pert, &mut self.f_pert, stats)?;
            self.x_pert[j] = xj;
            for (i, (fp, f)) in self.f_pert.iter().zip(f0).enumerate() {
                jac[(i, j)] = (fp - f) / delta;
            }
        }
        Ok(())
    }
}

/// The Jacobian of `sys` at (t, x) as a new n × n matrix (one extra evaluation for f(t, x)):
/// a convenience for tests and diagnostics; integrators keep an [`FdJacobian`] workspace.
///
/// # Errors
/// `x` of the wrong length ([`Failure::DimensionMismatch`]), a failing or non-finite rhs.
pub fn fd_jacobian<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    x: &[f64],
) -> Result<DMatrix<f64>, Failure<S::Error>> {
    let n = sys.dim();
    if x.len() != n {
        return Err(Failure::DimensionMismatch {
            expected: n,
            got: x.len(),
        });
    }
    let mut stats = Stats::default();
    let mut f0 = vec![0.0; n];
    eval_rhs(sys, t, x, &mut f0, &mut stats)?;
    let mut jac = DMatrix::zeros(n, n);
    FdJacobian::new(n).compute(sys, t, x, &f0, &mut jac, &mut stats)?;
    Ok(jac)
}
