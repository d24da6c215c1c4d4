//! The implicit discretization of the shared law (ARC, AC, RC; sampling.rs,
//! docs/model.md §4.6), evaluated once per sample period h with the torque held:
//!
//! 1. ξ_k, q̇_r, q̈_r from the compensator at the sample (eq. (9)), Y and f0 at
//!    (q, q̇, q̇_r, q̈_r), β̂_π = π(β̂_k) (the projection applied at the sample);
//! 2. the controller's own model at the sample, for the prediction estimate
//!    β̂_p = κ · max(β̂_π, 0) (κ the `prediction_scale` of the sample, 1 for the controller's
//!    own estimate; the floor at 0 keeps M̂ a sum of positive semi-definite group inertias
//!    when the estimate of a mass is negative): by the regressor identity eq. (3),
//!    Y(q, q̇, v, a) β + f0 = M a + C(q, q̇) v + G is affine in (v, a), so column j of M̂ is
//!    its change for a = e_j and column j of Ĉ its change for v = e_j (2n + 1 regressor
//!    evaluations);
//! 3. the model mismatch of the last period of this step, seen through the same model:
//!    δ̂_k = M̂ (ξ_k − ξ_{k−1})/h + Ĉ ξ_k − u_s,k−1 (0 at the first sample of a step), a
//!    one-sample-delayed estimate of Y β̃_π − f̃ and of the inertia error;
//! 4. the backward-Euler sliding feedback (implicit_robust.rs): solve
//!    (M̂/h + Ĉ + K_ξ) ξ̃ − u_r(ξ̃) = (M̂/h) ξ_k + δ̂_k (u_r ≡ 0 for AC: a linear solve);
//! 5. eq. (18) with ξ̃ in the feedback: u_k = f0 + Y β̂_π − K_ξ ξ̃ + u_r(ξ̃), held;
//! 6. the state over the period: x_c exactly (compensator_step.rs, e held), β̂ by one step of
//!    eq. (14)–(15) with the measured ξ_k, β̂_{k+1} = β̂_k − h Γ Yᵀ ξ_k.
//!
//! Why δ̂ and κ (docs/model.md §4.6): without δ̂ the fixed point of the scheme is offset from
//! the continuous law's by h M̂⁻¹ (Y β̃_π − f̃), large where M is light. Along a direction of
//! true inertia m and predicted inertia m̂, the high-gain limit of the scheme with δ̂ is a
//! linear map with characteristic polynomial
//! λ² − 2(1 − r)λ + (1 − r), r = m̂/m, stable only for 0 < r < 4/3: the prediction must not be
//! heavier than the plant by more than a third. The paper's β̂(0) is 2.25–6.75 times the true
//! masses, so κ = 1 fails at every rate where the sliding gain per sample is large.
//!
//! The returned state rate is (x_ctrl,k+1 − x_ctrl,k)/h, so that holding it over the period
//! lands exactly on x_ctrl,k+1.

use nalgebra::{DMatrix, DVector};

use super::SharedLaw;
use crate::LinearInParameters;
use crate::control::adaptive_robust::{adaptation_rate, arc_torque};
use crate::control::{
    CompensatorStep, ControlError, ImplicitRobustSolver, ImplicitSolveStats, ReferenceSample,
    SampleSpec,
};

/// Buffers of the implicit sample (n joints, p parameters).
#[derive(Clone, Debug)]
pub(super) struct ImplicitSampler {
    /// The exact compensator step of the last period used.
    step: Option<CompensatorStep>,
    solver: ImplicitRobustSolver,
    /// M̂ (n × n).
    m_hat: DMatrix<f64>,
    /// Ĉ(q, q̇) (n × n).
    c_hat: DMatrix<f64>,
    /// A = M̂/h + Ĉ + K_ξ (n × n).
    a: DMatrix<f64>,
    /// b = (M̂/h) ξ_k (n).
    b: DVector<f64>,
    /// ξ̃ (n).
    xi_next: DVector<f64>,
    /// Y of a model evaluation (n × p).
    y_tmp: DMatrix<f64>,
    /// f0 of a model evaluation (n).
    f0_tmp: DVector<f64>,
    /// Ĝ = Y(q, q̇, 0, 0) β̂_p + f0 (n).
    g_hat: DVector<f64>,
    /// A unit vector e_j (n).
    unit: DVector<f64>,
    /// Zeros (n).
    zeros: DVector<f64>,
    /// β̂_p (p).
    beta_pred: DVector<f64>,
    /// x_c at the sample and after the period (n each).
    x_c: DVector<f64>,
    x_c_next: DVector<f64>,
    /// The last solve (None before the first one, or for a law without u_r).
    pub(super) last_solve: Option<ImplicitSolveStats>,
    /// ξ and u_s = −K_ξ ξ̃ + u_r(ξ̃) of the previous sample of this step (n each), for the
    /// estimate of the model mismatch; None at a step start.
    pub(super) previous: Option<(DVector<f64>, DVector<f64>)>,
    /// The mismatch estimate δ̂ (n).
    delta: DVector<f64>,
}

impl ImplicitSampler {
    fn new(n: usize, p: usize) -> Self {
        Self {
            step: None,
            solver: ImplicitRobustSolver::new(n),
            m_hat: DMatrix::zeros(n, n),
            c_hat: DMatrix::zeros(n, n),
            a: DMatrix::zeros(n, n),
            b: DVector::zeros(n),
            xi_next: DVector::zeros(n),
            y_tmp: DMatrix::zeros(n, p),
            f0_tmp: DVector::zeros(n),
            g_hat: DVector::zeros(n),
            unit: DVector::zeros(n),
            zeros: DVector::zeros(n),
            beta_pred: DVector::zeros(p),
            x_c: DVector::zeros(n),
            x_c_next: DVector::zeros(n),
            last_solve: None,
            previous: None,
            delta: DVector::zeros(n),
        }
    }

    /// Y(q, q̇, v, a) β̂_p + f0 into `out` (n).
    fn model_torque<M: LinearInParameters>(
        &mut self,
        model: &mut M,
        q: &[f64],
        qd: &[f64],
        velocity_slot: bool,
        out_column: Option<usize>,
    ) -> Result<(), ControlError> {
        let (v, a) = if velocity_slot {
            (&self.unit, &self.zeros)
        } else {
            (&self.zeros, &self.unit)
        };
        model.regressor_into(
            q,
            qd,
            v.as_slice(),
            a.as_slice(),
            &mut self.y_tmp,
            &mut self.f0_tmp,
        )?;
        self.f0_tmp.gemv(1.0, &self.y_tmp, &self.beta_pred, 1.0);
        match out_column {
            Some(j) => {
                let target = if velocity_slot {
                    &mut self.c_hat
                } else {
                    &mut self.m_hat
                };
                let mut col = target.column_mut(j);
                col.copy_from(&self.f0_tmp);
                col -= &self.g_hat;
            }
            None => self.g_hat.copy_from(&self.f0_tmp),
        }
        Ok(())
    }

    /// M̂ and Ĉ(q, q̇) for β̂_p (module doc, step 2).
    fn predict_matrices<M: LinearInParameters>(
        &mut self,
        model: &mut M,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), ControlError> {
        let n = self.unit.len();
        self.unit.fill(0.0);
        self.model_torque(model, q, qd, false, None)?;
        for j in 0..n {
            self.unit.fill(0.0);
            self.unit[j] = 1.0;
            self.model_torque(model, q, qd, false, Some(j))?;
            self.model_torque(model, q, qd, true, Some(j))?;
        }
        Ok(())
    }
}

impl<M: LinearInParameters + Send> SharedLaw<M> {
    /// The last implicit solve of eq. (12)'s backward-Euler form (None before the first
    /// implicit sample, or for a law without a robust term).
    pub(crate) fn last_implicit_solve(&self) -> Option<ImplicitSolveStats> {
        self.implicit.as_ref().and_then(|s| s.last_solve)
    }

    /// One implicit sample (module doc): the held torque into `u` (n) and the state's mean
    /// rate over the period into `state_rate` (`state_len()`).
    #[allow(
        clippy::too_many_arguments,
        reason = "the controller's full sampled input, named"
    )]
    pub(super) fn sample_implicit(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        sample: SampleSpec,
        state: &[f64],
        u: &mut [f64],
        state_rate: &mut [f64],
    ) -> Result<(), ControlError> {
        let (n, p) = (self.n, self.p);
        let SampleSpec {
            period,
            prediction_scale,
            ..
        } = sample;
        if !(prediction_scale.is_finite() && prediction_scale > 0.0) {
            return Err(ControlError::setting(
                "prediction_scale",
                format!("expected a positive number, got {prediction_scale}"),
            ));
        }
        self.load_sample(q, qd, reference, state, u, state_rate)?;
        let sampler = self
            .implicit
            .get_or_insert_with(|| Box::new(ImplicitSampler::new(n, p)));
        if sampler.step.as_ref().map(CompensatorStep::period) != Some(period) {
            sampler.step = Some(CompensatorStep::new(&self.comp, period)?);
        }
        for (pred, used) in sampler.beta_pred.iter_mut().zip(self.beta_used.iter()) {
            *pred = prediction_scale * used.max(0.0);
        }
        sampler.predict_matrices(&mut self.model, q, qd)?;
        // A = M̂/h + Ĉ + K_ξ, b = (M̂/h) ξ_k
        let xi = self.comp.xi_vec();
        sampler.a.copy_from(&sampler.c_hat);
        sampler.a += self.k_xi.matrix();
        sampler.a.zip_apply(&sampler.m_hat, |a, m| *a += m / period);
        sampler.b.gemv(1.0 / period, &sampler.m_hat, xi, 0.0);
        if let Some((xi_prev, u_s_prev)) = &sampler.previous {
            // δ̂ = M̂ (ξ_k − ξ_{k−1})/h + Ĉ ξ_k − u_s,k−1
            sampler.delta.copy_from(u_s_prev);
            sampler.delta.neg_mut();
            sampler.delta.gemv(1.0, &sampler.c_hat, xi, 1.0);
            sampler.delta.gemv(1.0 / period, &sampler.m_hat, xi, 1.0);
            sampler
                .delta
                .gemv(-1.0 / period, &sampler.m_hat, xi_prev, 1.0);
            sampler.b += &sampler.delta;
        }
        sampler.xi_next.copy_from(xi);
        match &self.robust {
            Some(r) => {
                let h_s = r.gain(self.y_norm);
                let stats = sampler.solver.solve(
                    r,
                    h_s,
                    &sampler.a,
                    &sampler.b,
                    &mut sampler.xi_next,
                    &mut self.u_r,
                )?;
                sampler.last_solve = Some(stats);
                self.robust_eval = Some(stats.robust);
            }
            None => {
                sampler.xi_next.copy_from(&sampler.b);
                if !sampler.a.clone().lu().solve_mut(&mut sampler.xi_next) {
                    return Err(ControlError::solve(
                        "implicit sliding feedback",
                        "M̂/h + Ĉ + K_ξ is singular",
                    ));
                }
                self.u_r.fill(0.0);
                self.robust_eval = None;
            }
        }
        let u_r = self.robust.as_ref().map(|_| &self.u_r);
        arc_torque(
            &mut self.u,
            &self.f0,
            &self.y,
            &self.beta_used,
            &self.k_xi,
            &sampler.xi_next,
            u_r,
        );
        u.copy_from_slice(self.u.as_slice());
        let mut u_s = self.u_r.clone();
        u_s.gemv(-1.0, self.k_xi.matrix(), &sampler.xi_next, 1.0);
        sampler.previous = Some((xi.clone(), u_s));
        // the compensator exactly over the period, e held
        sampler.x_c.copy_from_slice(&state[..n]);
        if let Some(step) = &sampler.step {
            step.advance(&sampler.x_c, &self.e, &mut sampler.x_c_next);
        }
        for i in 0..n {
            state_rate[i] = (sampler.x_c_next[i] - sampler.x_c[i]) / period;
        }
        if let Some(gamma) = &self.gamma {
            adaptation_rate(&mut self.tau, &mut self.beta_dot, &self.y, xi, gamma);
            state_rate[n..].copy_from_slice(self.beta_dot.as_slice());
        }
        Ok(())
    }
}
