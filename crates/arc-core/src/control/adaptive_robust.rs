//! Case 4, the adaptive robust control (ARC) law of the paper (Section III; docs/model.md
//! §4.1), with B_u = I (docs/model.md §1.4: u is the joint torque itself). The arithmetic of the
//! law's two equations is here, one function each:
//!
//! - eq. (18), [`arc_torque`]: u = u_r + f0(q, q̇, q̇_r, q̈_r) + Y(q, q̇, q̇_r, q̈_r) β̂_π − K_ξ ξ,
//!   with β̂_π = π(β̂) (smooth projection, projection.rs) and u_r = h̃(ξ) of eq. (11)–(12) with
//!   h_s = ‖Y‖_F β_M + h_f (robust_term.rs);
//! - eq. (14)–(15), [`adaptation_rate`]: β̂̇ = −Γ τ with the adaptation function τ = Yᵀ ξ.
//!
//! q̇_r, q̈_r come from the dynamic compensator (compensator.rs) and ξ = q̇ − q̇_r from the
//! sliding variable of eq. (9) (sliding_variable.rs). The sign of the adaptation follows from
//! the Lyapunov argument: the closed loop is M ξ̇ + (C + K_ξ) ξ = u_r + Y β̃_π − f̃ with
//! β̃_π = β̂_π − β (docs/model.md §4.1, §6.3 erratum 2), and with V = ½ξᵀMξ + ½β̃ᵀΓ⁻¹β̃ the
//! term −β̃ᵀYᵀξ from the adaptation cancels ξᵀYβ̃ whenever the projection is the identity.
//!
//! The state handling, input checks and buffers of the law live in shared_law.rs, which the AC
//! and RC baselines (control/baselines/) configure with or without projection, adaptation and
//! robust term; they evaluate these same two functions.
//!
//! Controller state x_ctrl = [x_c (n); β̂ raw (p)]. At every step start (t = 0 and each impact)
//! [`Controller::reset_at_step_start`] applies the corrected eq. (13) (ξ(T_k⁺) = 0) and leaves
//! β̂ continuous. [`Controller::parameter_estimate`] returns β̂_π.
//!
//! [`Controller::reset_at_step_start`]: crate::control::Controller::reset_at_step_start
//! [`Controller::parameter_estimate`]: crate::control::Controller::parameter_estimate

use nalgebra::{DMatrix, DVector};

use crate::LinearInParameters;
use crate::control::gain_matrix::GainMatrix;
use crate::control::shared_law::{LawParts, SharedLaw, delegate_controller};
use crate::control::{ArcGains, ControlError, RobustTerm, SmoothProjection};

/// The ARC law (Case 4) over any model linear in its parameters.
#[derive(Clone, Debug)]
pub struct AdaptiveRobustControl<M> {
    law: SharedLaw<M>,
}

impl<M: LinearInParameters + Send> AdaptiveRobustControl<M> {
    /// Builds the law; validates every gain ([`ArcGains::validate`]) and that the gains'
    /// n, p match `model.ndof()`, `model.nparams()`.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first failing gain.
    pub fn new(model: M, gains: &ArcGains) -> Result<Self, ControlError> {
        gains.validate()?;
        let parts = LawParts {
            name: "ARC",
            comp: gains.compensator()?,
            k_xi: gains.k_xi.clone(),
            gamma: Some(gains.gamma.clone()),
            projection: Some(gains.projection()?),
            robust: Some(gains.robust_term()?),
            beta_hat0: gains.beta_hat0.clone(),
        };
        Ok(Self {
            law: SharedLaw::new(model, parts)?,
        })
    }

    /// The robust term of eq. (12).
    #[must_use]
    pub fn robust_term(&self) -> Option<&RobustTerm> {
        self.law.robust_term()
    }

    /// The smooth projection.
    #[must_use]
    pub fn projection(&self) -> Option<&SmoothProjection> {
        self.law.projection()
    }
}

delegate_controller!(AdaptiveRobustControl);

/// Eq. (18) with B_u = I: writes into `u` (n) the torque u = u_r + f0 + Y β̂_used − K_ξ ξ.
/// `f0` (n), `y` = Y (n × p), `beta_used` (p: β̂_π for ARC, β̂ for AC, β̂(0) for RC),
/// `k_xi` = K_ξ (n × n), `xi` = ξ (n), `u_r` (n) the robust term of eq. (12) or `None` for a law
/// without one (AC). Allocation-free; the sum is formed in the order f0, + Y β̂, − K_ξ ξ, + u_r.
pub(crate) fn arc_torque(
    u: &mut DVector<f64>,
    f0: &DVector<f64>,
    y: &DMatrix<f64>,
    beta_used: &DVector<f64>,
    k_xi: &GainMatrix,
    xi: &DVector<f64>,
    u_r: Option<&DVector<f64>>,
) {
    u.copy_from(f0);
    u.gemv(1.0, y, beta_used, 1.0);
    k_xi.gemv(u.as_mut_slice(), -1.0, xi.as_slice(), 1.0);
    if let Some(u_r) = u_r {
        *u += u_r;
    }
}

/// Eq. (14)–(15): writes into `tau` (p) the adaptation function τ = Yᵀ ξ (eq. (15)) and into
/// `beta_dot` (p) the adaptation law β̂̇ = −Γ τ (eq. (14)). `y` = Y (n × p), `xi` = ξ (n),
/// `gamma` = Γ (p × p). Allocation-free.
pub(crate) fn adaptation_rate(
    tau: &mut DVector<f64>,
    beta_dot: &mut DVector<f64>,
    y: &DMatrix<f64>,
    xi: &DVector<f64>,
    gamma: &GainMatrix,
) {
    tau.gemv_tr(1.0, y, xi, 0.0);
    gamma.gemv(beta_dot.as_mut_slice(), -1.0, tau.as_slice(), 0.0);
}
