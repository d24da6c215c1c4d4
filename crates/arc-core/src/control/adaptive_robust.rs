//! Case 4, the adaptive robust control (ARC) law of the paper (Section III, eq. (18);
//! MODEL.md §4.1), with B_u = I (MODEL.md §1.4: u is the joint torque itself):
//!
//! u = f0(q, q̇, q̇_r, q̈_r) + Y(q, q̇, q̇_r, q̈_r) β̂_π − K_ξ ξ + u_r,
//! β̂_π = π(β̂) (smooth projection, projection.rs),   β̂̇ = −Γ Yᵀ ξ,
//! u_r = h̃(ξ) from eq. (12) with h_s = ‖Y‖_F β_M + h_f (robust_term.rs),
//!
//! q̇_r, q̈_r, ξ from the dynamic compensator (compensator.rs). The sign of the adaptation
//! follows from the Lyapunov argument: the closed loop is M ξ̇ + (C + K_ξ) ξ = u_r + Y β̃_π − f̃
//! with β̃_π = β̂_π − β (MODEL.md §4.1, §6.3 erratum 2), and with V = ½ξᵀMξ + ½β̃ᵀΓ⁻¹β̃ the
//! term −β̃ᵀYᵀξ from the adaptation cancels ξᵀYβ̃ whenever the projection is the identity.
//!
//! Controller state x_ctrl = [x_c (n); β̂ raw (p)]. At every step start (t = 0 and each impact)
//! [`Controller::reset_at_step_start`] applies the corrected eq. (13) (ξ(T_k⁺) = 0) and leaves
//! β̂ continuous. [`Controller::parameter_estimate`] returns β̂_π.

use crate::LinearInParameters;
use crate::control::sliding::{LawParts, SlidingLaw, delegate_controller};
use crate::control::{ArcGains, ControlError, RobustTerm, SmoothProjection};

/// The ARC law (Case 4) over any model linear in its parameters.
#[derive(Clone, Debug)]
pub struct AdaptiveRobustControl<M> {
    law: SlidingLaw<M>,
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
            law: SlidingLaw::new(model, parts)?,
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
