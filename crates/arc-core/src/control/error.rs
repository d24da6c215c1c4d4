//! Typed errors of the control layer.

use thiserror::Error;

use crate::DynamicsError;

/// What went wrong when building or evaluating a controller.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// The model evaluation inside the law failed, or an input slice had the wrong length or a
    /// non-finite entry (reported with the dynamics layer's `DimensionMismatch` / `NonFinite`).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A gain or bound violates its requirement (e.g. K_ξ not positive definite).
    #[error("invalid gain {what}: {reason}")]
    InvalidGain {
        /// Which gain.
        what: &'static str,
        /// Why it is rejected, with the offending value.
        reason: String,
    },
    /// A setting of a disturbance, noise or saturation model is out of range (e.g. a
    /// non-positive period or a negative torque limit).
    #[error("invalid setting {what}: {reason}")]
    InvalidSetting {
        /// Which setting.
        what: &'static str,
        /// Why it is rejected, with the offending value.
        reason: String,
    },
    /// An iterative solve inside a sampled law did not converge (e.g. the implicit robust
    /// term of a sampled ARC law).
    #[error("{what}: {reason}")]
    SolveFailed {
        /// Which solve.
        what: &'static str,
        /// Why, with the residual reached.
        reason: String,
    },
}

impl ControlError {
    /// Shorthand for [`ControlError::InvalidGain`].
    pub(crate) fn gain(what: &'static str, reason: impl Into<String>) -> Self {
        Self::InvalidGain {
            what,
            reason: reason.into(),
        }
    }

    /// Shorthand for [`ControlError::SolveFailed`].
    pub(crate) fn solve(what: &'static str, reason: impl Into<String>) -> Self {
        Self::SolveFailed {
            what,
            reason: reason.into(),
        }
    }

    /// Shorthand for [`ControlError::InvalidSetting`].
    pub(crate) fn setting(what: &'static str, reason: impl Into<String>) -> Self {
        Self::InvalidSetting {
            what,
            reason: reason.into(),
        }
    }
}
