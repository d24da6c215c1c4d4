//! The law body shared by the ARC law (Case 4) and the AC (Case 2) and RC (Case 3) baselines
//! (docs/model.md §4.1, §4.4): input checks, state layout, buffers and diagnostics. Its torque
//! is eq. (18) and its adaptation eq. (14)–(15), both computed by the functions of
//! adaptive_robust.rs ([`arc_torque`], [`adaptation_rate`]), with Y, f0 evaluated at
//! (q, q̇, q̇_r, q̈_r) from the compensator (compensator.rs, sliding_variable.rs), and
//! - ARC: β̂_used = π(β̂) (projection.rs), u_r from eq. (12) (robust_term.rs), β̂ adapted;
//! - AC: β̂_used = β̂ (no projection), u_r = 0, β̂ adapted;
//! - RC: β̂_used = β̂(0) frozen, u_r from eq. (12).
//!
//! Controller state x_ctrl = [x_c (n); β̂ raw (p)] when adapting, [x_c (n)] otherwise.

mod implicit_sample;

use nalgebra::{DMatrix, DVector};

use crate::LinearInParameters;
use crate::control::adaptive_robust::{adaptation_rate, arc_torque};
use crate::control::checks::{check_input, check_slice};
use crate::control::gain_matrix::GainMatrix;
use crate::control::{
    Compensator, ControlError, Controller, Discretization, ReferenceSample, RobustEvaluation,
    RobustTerm, SampleSpec, SmoothProjection,
};
use implicit_sample::ImplicitSampler;

/// A borrowed view of the last evaluation of a law (after a [`Controller::torque`] call), for
/// logging. Every slice has length n unless noted. Before the first call all entries are 0.
#[derive(Clone, Copy, Debug)]
pub struct LawDiagnostics<'a> {
    /// e = q − q_d.
    pub e: &'a [f64],
    /// ė = q̇ − q̇_d.
    pub ed: &'a [f64],
    /// ξ = q̇ − q̇_r.
    pub xi: &'a [f64],
    /// q̇_r.
    pub qd_r: &'a [f64],
    /// q̈_r.
    pub qdd_r: &'a [f64],
    /// f0(q, q̇, q̇_r, q̈_r).
    pub f0: &'a [f64],
    /// The robust term u_r (zeros for a law without one).
    pub u_r: &'a [f64],
    /// The torque u.
    pub u: &'a [f64],
    /// The estimate used in the law (p): β̂_π for ARC, raw β̂ for AC, β̂(0) for RC.
    pub beta_hat_used: &'a [f64],
    /// The raw estimate β̂ (p) from the state (β̂(0) for RC).
    pub beta_hat_raw: &'a [f64],
    /// ‖Y‖_F.
    pub y_norm_fro: f64,
    /// h_s, φ_h, ‖ξ‖, c1 and the active region of eq. (12); `None` for a law without u_r.
    pub robust: Option<RobustEvaluation>,
}

/// The shared law body; configured by the public controller types.
#[derive(Clone, Debug)]
pub(crate) struct SharedLaw<M> {
    name: &'static str,
    model: M,
    /// n.
    n: usize,
    /// p.
    p: usize,
    comp: Compensator,
    /// K_ξ (n × n).
    k_xi: GainMatrix,
    /// Γ (p × p) when adapting, `None` for a frozen estimate.
    gamma: Option<GainMatrix>,
    /// The smooth projection, `None` to use the raw estimate.
    projection: Option<SmoothProjection>,
    /// The robust term, `None` for u_r = 0.
    robust: Option<RobustTerm>,
    /// β̂(0) (p).
    beta_hat0: DVector<f64>,
    // Buffers, preallocated so that `torque` never allocates.
    /// e (n).
    e: DVector<f64>,
    /// ė (n).
    ed: DVector<f64>,
    /// Y (n × p).
    y: DMatrix<f64>,
    /// f0 (n).
    f0: DVector<f64>,
    /// β̂ raw (p).
    beta_raw: DVector<f64>,
    /// β̂ used (p).
    beta_used: DVector<f64>,
    /// τ = Yᵀ ξ (p), eq. (15).
    tau: DVector<f64>,
    /// β̂̇ (p).
    beta_dot: DVector<f64>,
    /// u_r (n).
    u_r: DVector<f64>,
    /// u (n).
    u: DVector<f64>,
    /// ‖Y‖_F of the last evaluation.
    y_norm: f64,
    /// Robust-term scalars of the last evaluation.
    robust_eval: Option<RobustEvaluation>,
    /// Buffers of the implicit discretization, built at its first sample.
    implicit: Option<Box<ImplicitSampler>>,
}

/// Which pieces a [`SharedLaw`] uses.
pub(crate) struct LawParts {
    pub(crate) name: &'static str,
    pub(crate) comp: Compensator,
    pub(crate) k_xi: DMatrix<f64>,
    pub(crate) gamma: Option<DMatrix<f64>>,
    pub(crate) projection: Option<SmoothProjection>,
    pub(crate) robust: Option<RobustTerm>,
    pub(crate) beta_hat0: DVector<f64>,
}

impl<M: LinearInParameters + Send> SharedLaw<M> {
    /// Checks the model's sizes against the parts (already validated individually).
    pub(crate) fn new(model: M, parts: LawParts) -> Result<Self, ControlError> {
        let n = model.ndof();
        let p = model.nparams();
        let dim = |what: &'static str, expected: String, got: String| {
            Err(ControlError::gain(
                what,
                format!("expected {expected} to match the model (n = {n}, p = {p}), got {got}"),
            ))
        };
        if parts.comp.ndof() != n {
            return dim(
                "A_c",
                format!("{n}x{n}"),
                format!("{0}x{0}", parts.comp.ndof()),
            );
        }
        if parts.k_xi.nrows() != n {
            return dim(
                "K_xi",
                format!("{n}x{n}"),
                format!("{0}x{0}", parts.k_xi.nrows()),
            );
        }
        if parts.beta_hat0.len() != p {
            return dim(
                "beta_hat0",
                p.to_string(),
                parts.beta_hat0.len().to_string(),
            );
        }
        let gamma_dim = parts.gamma.as_ref().map_or(p, DMatrix::nrows);
        if gamma_dim != p {
            return dim(
                "Gamma",
                format!("{p}x{p}"),
                format!("{gamma_dim}x{gamma_dim}"),
            );
        }
        let box_len = parts.projection.as_ref().map_or(p, SmoothProjection::len);
        if box_len != p {
            return dim("beta_min", p.to_string(), box_len.to_string());
        }
        let k_s_dim = parts.robust.as_ref().map_or(n, RobustTerm::ndof);
        if k_s_dim != n {
            return dim("K_s", format!("{n}x{n}"), format!("{k_s_dim}x{k_s_dim}"));
        }
        let mut beta_raw = parts.beta_hat0.clone();
        let mut beta_used = parts.beta_hat0.clone();
        if let Some(pr) = &parts.projection {
            pr.project_into(parts.beta_hat0.as_slice(), beta_used.as_mut_slice())?;
        }
        beta_raw.copy_from(&parts.beta_hat0);
        Ok(Self {
            name: parts.name,
            model,
            n,
            p,
            comp: parts.comp,
            k_xi: GainMatrix::new(parts.k_xi),
            gamma: parts.gamma.map(GainMatrix::new),
            projection: parts.projection,
            robust: parts.robust,
            beta_hat0: parts.beta_hat0,
            e: DVector::zeros(n),
            ed: DVector::zeros(n),
            y: DMatrix::zeros(n, p),
            f0: DVector::zeros(n),
            beta_raw,
            beta_used,
            tau: DVector::zeros(p),
            beta_dot: DVector::zeros(p),
            u_r: DVector::zeros(n),
            u: DVector::zeros(n),
            y_norm: 0.0,
            robust_eval: None,
            implicit: None,
        })
    }

    pub(crate) fn model(&self) -> &M {
        &self.model
    }

    pub(crate) fn compensator(&self) -> &Compensator {
        &self.comp
    }

    pub(crate) fn robust_term(&self) -> Option<&RobustTerm> {
        self.robust.as_ref()
    }

    pub(crate) fn projection(&self) -> Option<&SmoothProjection> {
        self.projection.as_ref()
    }

    pub(crate) fn diagnostics(&self) -> LawDiagnostics<'_> {
        LawDiagnostics {
            e: self.e.as_slice(),
            ed: self.ed.as_slice(),
            xi: self.comp.xi(),
            qd_r: self.comp.qd_r(),
            qdd_r: self.comp.qdd_r(),
            f0: self.f0.as_slice(),
            u_r: self.u_r.as_slice(),
            u: self.u.as_slice(),
            beta_hat_used: self.beta_used.as_slice(),
            beta_hat_raw: self.beta_raw.as_slice(),
            y_norm_fro: self.y_norm,
            robust: self.robust_eval,
        }
    }

    fn adapts(&self) -> bool {
        self.gamma.is_some()
    }

    /// Loads e, ė from (q, q̇, reference) after checking every length and finiteness.
    fn load_errors(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        check_input("q", q, n)?;
        check_input("qd", qd, n)?;
        check_input("reference.q", reference.q, n)?;
        check_input("reference.qd", reference.qd, n)?;
        check_input("reference.qdd", reference.qdd, n)?;
        check_input("state", state, self.state_len())?;
        for i in 0..n {
            self.e[i] = q[i] - reference.q[i];
            self.ed[i] = qd[i] - reference.qd[i];
        }
        check_input("e", self.e.as_slice(), n)?;
        check_input("ed", self.ed.as_slice(), n)
    }

    /// Everything the law's torque is built from at (q, q̇, reference, state), after checking
    /// the output lengths: e, ė, the compensator's y_c, q̇_r, q̈_r and ξ, Y(q, q̇, q̇_r, q̈_r)
    /// and f0, β̂ and β̂_used, ‖Y‖_F.
    fn load_sample(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &[f64],
        state_dot: &[f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        self.load_errors(q, qd, reference, state)?;
        check_slice("u", u, n)?;
        check_slice("state_dot", state_dot, self.state_len())?;
        self.comp.evaluate_checked(
            &state[..n],
            self.e.as_slice(),
            self.ed.as_slice(),
            reference.qd,
            reference.qdd,
        );
        self.model.regressor_into(
            q,
            qd,
            self.comp.qd_r(),
            self.comp.qdd_r(),
            &mut self.y,
            &mut self.f0,
        )?;
        self.load_estimate(state)?;
        self.y_norm = self.y.norm();
        Ok(())
    }

    /// Loads β̂ raw from the state (or β̂(0)) and β̂_used = π(β̂) or β̂.
    fn load_estimate(&mut self, state: &[f64]) -> Result<(), ControlError> {
        if self.adapts() {
            self.beta_raw
                .copy_from_slice(&state[self.n..self.n + self.p]);
        } else {
            self.beta_raw.copy_from(&self.beta_hat0);
        }
        match &self.projection {
            Some(pr) => pr.project_into(self.beta_raw.as_slice(), self.beta_used.as_mut_slice())?,
            None => self.beta_used.copy_from(&self.beta_raw),
        }
        Ok(())
    }
}

impl<M: LinearInParameters + Send> Controller for SharedLaw<M> {
    fn name(&self) -> &str {
        self.name
    }

    fn ndof(&self) -> usize {
        self.n
    }

    fn state_len(&self) -> usize {
        if self.adapts() {
            self.n + self.p
        } else {
            self.n
        }
    }

    /// x_c = 0 and, when adapting, β̂ = β̂(0). Writes only the entries that fit.
    fn initial_state(&self, state: &mut [f64]) {
        let n = self.n;
        for (i, s) in state.iter_mut().enumerate().take(self.state_len()) {
            *s = if i < n { 0.0 } else { self.beta_hat0[i - n] };
        }
    }

    fn torque(
        &mut self,
        _t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        self.load_sample(q, qd, reference, state, u, state_dot)?;
        let xi = self.comp.xi_vec();
        self.robust_eval = match &self.robust {
            Some(r) => {
                let h_s = r.gain(self.y_norm);
                Some(r.eval(xi.as_slice(), h_s, self.u_r.as_mut_slice())?)
            }
            None => None,
        };
        let u_r = self.robust.as_ref().map(|_| &self.u_r);
        arc_torque(
            &mut self.u,
            &self.f0,
            &self.y,
            &self.beta_used,
            &self.k_xi,
            xi,
            u_r,
        );
        u.copy_from_slice(self.u.as_slice());
        state_dot[..n].copy_from_slice(self.comp.xc_dot());
        if let Some(gamma) = &self.gamma {
            adaptation_rate(&mut self.tau, &mut self.beta_dot, &self.y, xi, gamma);
            state_dot[n..].copy_from_slice(self.beta_dot.as_slice());
        }
        Ok(())
    }

    /// The explicit zero-order hold is [`Controller::torque`]; the implicit discretization is
    /// implicit_sample.rs.
    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        sample: SampleSpec,
        state: &[f64],
        u: &mut [f64],
        state_rate: &mut [f64],
    ) -> Result<(), ControlError> {
        match sample.discretization {
            Discretization::ZohExplicit => self.torque(t, q, qd, reference, state, u, state_rate),
            Discretization::Implicit => {
                self.sample_implicit(q, qd, reference, sample, state, u, state_rate)
            }
        }
    }

    /// Corrected eq. (13): x_c such that ξ(T_k⁺) = 0; β̂ is left untouched (continuous).
    fn reset_at_step_start(
        &mut self,
        _t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        self.load_errors(q, qd, reference, state)?;
        if let Some(sampler) = &mut self.implicit {
            sampler.previous = None;
        }
        self.comp
            .reset_at_step_start(self.e.as_slice(), self.ed.as_slice(), &mut state[..n])
    }

    /// β̂_used from the state: π(β̂) for ARC, β̂ for AC, β̂(0) for RC. False when `state` or
    /// `out` has the wrong length or the state is not finite.
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        Ok(self.model.set_mode(mode)?)
    }

    fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool {
        if out.len() != self.p || state.len() != self.state_len() {
            return false;
        }
        if self.adapts() {
            let raw = &state[self.n..];
            if raw.iter().any(|v| !v.is_finite()) {
                return false;
            }
            match &self.projection {
                Some(pr) => pr.project_into(raw, out).is_ok(),
                None => {
                    out.copy_from_slice(raw);
                    true
                }
            }
        } else {
            out.copy_from_slice(self.beta_hat0.as_slice());
            true
        }
    }
}

/// Implements [`Controller`] for a newtype `$ty<M>` around a `SharedLaw<M>` in field `law`,
/// and the accessors every sliding law shares (diagnostics, model, compensator).
macro_rules! delegate_controller {
    ($ty:ident) => {
        impl<M: $crate::LinearInParameters + Send> $ty<M> {
            /// The detailed evaluation of the last torque call (ξ, u_r, h_s, region, β̂, ‖Y‖_F,
            /// …), borrowed from preallocated buffers.
            #[must_use]
            pub fn last_evaluation(&self) -> $crate::control::LawDiagnostics<'_> {
                self.law.diagnostics()
            }

            /// The last backward-Euler solve of the implicit discretization (its iterations,
            /// relative residual and eq. (12) evaluation at ξ̃); None before the first implicit
            /// sample or for a law without a robust term.
            #[must_use]
            pub fn last_implicit_solve(&self) -> Option<$crate::control::ImplicitSolveStats> {
                self.law.last_implicit_solve()
            }

            /// The model.
            #[must_use]
            pub fn model(&self) -> &M {
                self.law.model()
            }

            /// The compensator.
            #[must_use]
            pub fn compensator(&self) -> &$crate::control::Compensator {
                self.law.compensator()
            }
        }

        impl<M: $crate::LinearInParameters + Send> $crate::control::Controller for $ty<M> {
            fn name(&self) -> &str {
                self.law.name()
            }
            fn ndof(&self) -> usize {
                self.law.ndof()
            }
            fn state_len(&self) -> usize {
                self.law.state_len()
            }
            fn initial_state(&self, state: &mut [f64]) {
                self.law.initial_state(state);
            }
            fn torque(
                &mut self,
                t: f64,
                q: &[f64],
                qd: &[f64],
                reference: &$crate::control::ReferenceSample<'_>,
                state: &[f64],
                u: &mut [f64],
                state_dot: &mut [f64],
            ) -> Result<(), $crate::control::ControlError> {
                self.law.torque(t, q, qd, reference, state, u, state_dot)
            }
            fn sample(
                &mut self,
                t: f64,
                q: &[f64],
                qd: &[f64],
                reference: &$crate::control::ReferenceSample<'_>,
                sample: $crate::control::SampleSpec,
                state: &[f64],
                u: &mut [f64],
                state_rate: &mut [f64],
            ) -> Result<(), $crate::control::ControlError> {
                self.law
                    .sample(t, q, qd, reference, sample, state, u, state_rate)
            }
            fn reset_at_step_start(
                &mut self,
                t: f64,
                q: &[f64],
                qd: &[f64],
                reference: &$crate::control::ReferenceSample<'_>,
                state: &mut [f64],
            ) -> Result<(), $crate::control::ControlError> {
                self.law.reset_at_step_start(t, q, qd, reference, state)
            }
            fn set_mode(&mut self, mode: usize) -> Result<(), $crate::control::ControlError> {
                self.law.set_mode(mode)
            }
            fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool {
                self.law.parameter_estimate(state, out)
            }
        }
    };
}
pub(crate) use delegate_controller;
