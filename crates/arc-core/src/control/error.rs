//! Typed errors of the control layer.

use thiserror::Error;

use crate::DynamicsError;

/// What went wrong when building or evaluating a controller.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// The model evaluation inside the law failed.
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
}
