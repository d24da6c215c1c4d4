//! Case 2, adaptive control (AC) baseline (docs/model.md §4.4 [D]), with B_u = I:
//!
//! u = f0 + Y(q, q̇, q̇_r, q̈_r) β̂ − K_ξ ξ,   β̂̇ = −Γ Yᵀ ξ,
//!
//! the ARC law without projection (the estimate is unbounded) and without robust term, on the
//! same compensator. Default K_ξ = 60 I (= the ARC linear gain K_ξ + K_s inside the boundary
//! layer; K_ξ = 40 I is reported too, docs/model.md §4.4): biped-dyn's `ControllerSpec::paper` sets it.
//! With V = ½ξᵀMξ + ½β̃ᵀΓ⁻¹β̃ (β̃ = β̂ − β) and f̃ = 0, V̇ = −ξᵀK_ξξ ≤ 0 exactly.
//!
//! Controller state x_ctrl = [x_c (n); β̂ (p)]; step-start reset as for ARC (ξ(T_k⁺) = 0,
//! β̂ continuous). [`Controller::parameter_estimate`] returns the raw β̂.
//!
//! [`Controller::parameter_estimate`]: crate::control::Controller::parameter_estimate

use crate::LinearInParameters;
use crate::control::shared_law::{LawParts, SharedLaw, delegate_controller};
use crate::control::{ArcGains, ControlError};

/// The AC baseline (Case 2).
#[derive(Clone, Debug)]
pub struct AdaptiveControl<M> {
    law: SharedLaw<M>,
}

impl<M: LinearInParameters + Send> AdaptiveControl<M> {
    /// The default K_ξ = 60 I of docs/model.md §4.4.
    pub const DEFAULT_K_XI: f64 = 60.0;

    /// Builds the law from the compensator, K_ξ, Γ and β̂(0) of `gains` (the other fields
    /// are ignored and not validated).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first failing gain among those used, or a
    /// size that does not match the model.
    pub fn new(model: M, gains: &ArcGains) -> Result<Self, ControlError> {
        gains.check_k_xi()?;
        gains.check_adaptation()?;
        let parts = LawParts {
            name: "AC",
            comp: gains.compensator()?,
            k_xi: gains.k_xi.clone(),
            gamma: Some(gains.gamma.clone()),
            projection: None,
            robust: None,
            beta_hat0: gains.beta_hat0.clone(),
        };
        Ok(Self {
            law: SharedLaw::new(model, parts)?,
        })
    }
}

delegate_controller!(AdaptiveControl);
