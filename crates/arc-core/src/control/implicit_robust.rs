//! The implicit (backward-Euler) sliding-mode feedback of a sampled ARC law, after Acary &
//! Brogliato (Systems & Control Letters 59, 2010): the high-gain part
//! u_s(ξ) = −K_ξ ξ + u_r(ξ) (eq. (18) without the model term, u_r of eq. (12)) is evaluated at
//! the sliding variable ξ̃ the controller's own model predicts for the END of the sample
//! period h, not at the measured ξ_k. With the closed loop M ξ̇ + C ξ = u_s + Y β̃_π − f̃
//! (docs/model.md §4.1) and the unknown Y β̃_π − f̃ taken as zero for the prediction, one
//! backward-Euler step over h is
//!
//!   M̂ (ξ̃ − ξ_k)/h + Ĉ ξ̃ = −K_ξ ξ̃ + u_r(ξ̃)
//!   ⇔  A ξ̃ − u_r(ξ̃) = b,   A = M̂/h + Ĉ + K_ξ,   b = (M̂/h) ξ_k,
//!
//! with M̂, Ĉ the model's inertia and Christoffel Coriolis matrices at the sample's (q, q̇)
//! for the prediction estimate. The torque held over the period is then
//! u_k = f0 + Y β̂_π − K_ξ ξ̃ + u_r(ξ̃) (implicit_sample.rs).
//!
//! −u_r is monotone (the gradient of a convex radial function for K_s = k I when
//! h_s ≥ k (1 + ε2) φ_h, which h_s ≥ h_f = 30 ensures for the paper's gains), so when the
//! symmetric part of A is positive definite the equation has exactly one solution. It is found
//! by Newton's method with the Jacobian A − ∂u_r/∂ξ (`RobustTerm::jacobian`) and a
//! backtracking line search on ‖A ξ − u_r(ξ) − b‖, from the measured ξ_k. As h → 0, A ≈ M̂/h
//! dominates and ξ̃ → ξ_k: the law tends to the continuous one. ‖u_r(ξ̃)‖ ≤ max(h_s,
//! ‖K_s‖ φ_h) as for eq. (12) itself.

use nalgebra::{DMatrix, DVector};

use crate::control::{ControlError, RobustEvaluation, RobustTerm};

/// Newton iterations before the solve is declared failed.
const MAX_ITERATIONS: usize = 60;

/// Halvings of the Newton step in the line search.
const MAX_HALVINGS: usize = 40;

/// The solve stops when ‖F‖ ≤ `RELATIVE_TOLERANCE` · (‖A ξ‖ + ‖u_r‖ + ‖b‖), a few ulps of the
/// terms that are summed.
const RELATIVE_TOLERANCE: f64 = 1e-14;

/// The result of one implicit solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImplicitSolveStats {
    /// Newton iterations used.
    pub iterations: usize,
    /// ‖A ξ̃ − u_r(ξ̃) − b‖ / (‖A ξ̃‖ + ‖u_r(ξ̃)‖ + ‖b‖) at the returned ξ̃ (0 when all vanish).
    pub relative_residual: f64,
    /// The evaluation of eq. (12) at ξ̃.
    pub robust: RobustEvaluation,
}

/// Solver of A ξ − u_r(ξ) = b (module doc), with preallocated buffers for n joints.
#[derive(Clone, Debug)]
pub struct ImplicitRobustSolver {
    /// n.
    n: usize,
    /// Newton matrix A − ∂u_r/∂ξ (n × n).
    newton: DMatrix<f64>,
    /// ∂u_r/∂ξ (n × n).
    robust_jac: DMatrix<f64>,
    /// Residual F (n).
    residual: DVector<f64>,
    /// Newton step (n).
    step: DVector<f64>,
    /// Trial point of the line search (n).
    trial: DVector<f64>,
    /// u_r at the trial point (n).
    trial_u_r: DVector<f64>,
    /// F at the trial point (n).
    trial_residual: DVector<f64>,
}

impl ImplicitRobustSolver {
    /// Buffers for n joints.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            newton: DMatrix::zeros(n, n),
            robust_jac: DMatrix::zeros(n, n),
            residual: DVector::zeros(n),
            step: DVector::zeros(n),
            trial: DVector::zeros(n),
            trial_u_r: DVector::zeros(n),
            trial_residual: DVector::zeros(n),
        }
    }

    /// F(ξ) = A ξ − u_r(ξ) − b into `residual`, u_r(ξ) into `u_r`; returns ‖F‖, the scale
    /// ‖A ξ‖ + ‖u_r‖ + ‖b‖ and the evaluation of eq. (12).
    fn residual_at(
        robust: &RobustTerm,
        h_s: f64,
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        xi: &DVector<f64>,
        u_r: &mut DVector<f64>,
        residual: &mut DVector<f64>,
    ) -> Result<(f64, f64, RobustEvaluation), ControlError> {
        let ev = robust.eval(xi.as_slice(), h_s, u_r.as_mut_slice())?;
        residual.gemv(1.0, a, xi, 0.0);
        let a_xi = residual.norm();
        *residual -= &*u_r;
        *residual -= b;
        Ok((residual.norm(), a_xi + u_r.norm() + b.norm(), ev))
    }

    /// Solves A ξ − u_r(ξ) = b for ξ (n, holding the initial guess on entry and the solution
    /// on exit) with the robust gain `h_s`; u_r(ξ) (n) is written into `u_r`. `a` is
    /// A = M̂/h + Ĉ + K_ξ (n × n) and `b` = (M̂/h) ξ_k (n).
    ///
    /// # Errors
    /// [`ControlError::SolveFailed`] when the Newton matrix is singular or the iteration does
    /// not reach the tolerance in `MAX_ITERATIONS`; a dimension or non-finite error from
    /// eq. (12).
    pub fn solve(
        &mut self,
        robust: &RobustTerm,
        h_s: f64,
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        xi: &mut DVector<f64>,
        u_r: &mut DVector<f64>,
    ) -> Result<ImplicitSolveStats, ControlError> {
        let n = self.n;
        if a.shape() != (n, n) || b.len() != n || xi.len() != n || u_r.len() != n {
            return Err(ControlError::Dynamics(
                crate::DynamicsError::DimensionMismatch {
                    what: "implicit robust solve (A, b, xi, u_r)",
                    expected: format!("{n}x{n}, {n}, {n}, {n}"),
                    got: format!("{:?}, {}, {}, {}", a.shape(), b.len(), xi.len(), u_r.len()),
                },
            ));
        }
        let (mut norm, mut scale, mut ev) =
            Self::residual_at(robust, h_s, a, b, xi, u_r, &mut self.residual)?;
        let mut iterations = 0;
        for iteration in 0..=MAX_ITERATIONS {
            iterations = iteration;
            if norm <= RELATIVE_TOLERANCE * scale {
                return Ok(ImplicitSolveStats {
                    iterations: iteration,
                    relative_residual: if scale > 0.0 { norm / scale } else { 0.0 },
                    robust: ev,
                });
            }
            if iteration == MAX_ITERATIONS {
                break;
            }
            robust.jacobian(xi.as_slice(), h_s, &mut self.robust_jac)?;
            self.newton.copy_from(a);
            self.newton -= &self.robust_jac;
            self.step.copy_from(&self.residual);
            if !self.newton.clone().lu().solve_mut(&mut self.step) {
                return Err(ControlError::solve(
                    "implicit robust term",
                    format!("singular Newton matrix at iteration {iteration}"),
                ));
            }
            // backtracking: the full step, then halvings until ‖F‖ decreases
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..MAX_HALVINGS {
                self.trial.copy_from(xi);
                self.trial.axpy(-t, &self.step, 1.0);
                let (trial_norm, trial_scale, trial_ev) = Self::residual_at(
                    robust,
                    h_s,
                    a,
                    b,
                    &self.trial,
                    &mut self.trial_u_r,
                    &mut self.trial_residual,
                )?;
                if trial_norm < norm {
                    xi.copy_from(&self.trial);
                    u_r.copy_from(&self.trial_u_r);
                    self.residual.copy_from(&self.trial_residual);
                    (norm, scale, ev) = (trial_norm, trial_scale, trial_ev);
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
            if !accepted {
                // no decrease along the Newton direction: ξ is as good as double precision
                // allows (or the problem is not monotone); judge by the tolerance below
                break;
            }
        }
        let relative = if scale > 0.0 { norm / scale } else { 0.0 };
        if relative <= 1e3 * RELATIVE_TOLERANCE {
            return Ok(ImplicitSolveStats {
                iterations,
                relative_residual: relative,
                robust: ev,
            });
        }
        Err(ControlError::solve(
            "implicit robust term",
            format!(
                "Newton did not converge: relative residual {relative:e} after \
                 {iterations} iterations"
            ),
        ))
    }
}
