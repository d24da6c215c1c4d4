//! Case 3, robust control (RC) baseline (docs/model.md §4.4 [D]), with B_u = I:
//!
//! u = f0 + Y(q, q̇, q̇_r, q̈_r) β̂(0) − K_ξ ξ + u_r,
//!
//! the ARC law with the estimate frozen at β̂(0) (no adaptation, so no projection needed) and
//! the same robust term of eq. (12) (same φ, ε1, ε2, K_s, and h_s = ‖Y‖_F β_M + h_f with β_M
//! from the same parameter box).
//!
//! Controller state x_ctrl = [x_c (n)]; step-start reset ξ(T_k⁺) = 0.
//! [`Controller::parameter_estimate`] returns the frozen β̂(0).
//!
//! [`Controller::parameter_estimate`]: crate::control::Controller::parameter_estimate

use crate::LinearInParameters;
use crate::control::shared_law::{LawParts, SharedLaw, delegate_controller};
use crate::control::{ArcGains, ControlError, RobustTerm};

/// The RC baseline (Case 3).
#[derive(Clone, Debug)]
pub struct RobustControl<M> {
    law: SharedLaw<M>,
}

impl<M: LinearInParameters + Send> RobustControl<M> {
    /// Builds the law from the compensator, K_ξ, robust-term gains, parameter box and β̂(0)
    /// of `gains` (Γ is ignored and not validated).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first failing gain among those used, or a
    /// size that does not match the model.
    pub fn new(model: M, gains: &ArcGains) -> Result<Self, ControlError> {
        gains.check_k_xi()?;
        gains.check_beta_hat0()?;
        let parts = LawParts {
            name: "RC",
            comp: gains.compensator()?,
            k_xi: gains.k_xi.clone(),
            gamma: None,
            projection: None,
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
}

delegate_controller!(RobustControl);
