//! Sampled-data evaluation of a controller: the torque is computed once per sample period h
//! and held (zero-order hold on the torque), and the controller's own state is advanced over
//! the period. [`Discretization`] says how (docs/model.md §4.6):
//!
//! - `zoh_explicit`: the continuous law evaluated at the sample instant, its torque held, its
//!   state advanced by its derivative held over the period (forward Euler);
//! - `implicit`: the compensator advanced exactly (compensator_step.rs), the adaptation by one
//!   step per sample with the projection applied at the sample, and the high-gain feedback
//!   −K_ξ ξ + u_r(ξ) evaluated at the sliding variable the controller's own model predicts for
//!   the end of the period (backward Euler, implicit_robust.rs), so that it cannot overshoot
//!   within a sample.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// How a sampled controller computes the torque it holds and advances its state (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
pub enum Discretization {
    /// Explicit zero-order hold of the continuous law, controller state by forward Euler.
    #[default]
    #[serde(rename = "zoh_explicit")]
    ZohExplicit,
    /// Exact compensator step, per-sample projected adaptation, implicit (backward-Euler)
    /// sliding-mode feedback.
    #[serde(rename = "implicit")]
    Implicit,
}

impl Discretization {
    /// The serde name ("zoh_explicit", "implicit").
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Discretization::ZohExplicit => "zoh_explicit",
            Discretization::Implicit => "implicit",
        }
    }
}

/// One sample of a sampled controller: its period and discretization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleSpec {
    /// The sample period h (s), > 0.
    pub period: f64,
    /// How the held torque and the state's advance are computed.
    pub discretization: Discretization,
    /// κ > 0: the implicit discretization predicts with the estimate κ·β̂_π (1: the
    /// controller's own estimate; below 1 a lighter, conservative prediction model).
    pub prediction_scale: f64,
}
