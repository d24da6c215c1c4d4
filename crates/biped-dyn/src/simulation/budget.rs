//! The work budget of a run: a limit on the integrator's accepted steps and right-hand-side
//! evaluations per walking step, and the smallest admissible integrator step
//! (docs/conventions.md "Budgets and cancellation"). A run that exhausts its budget ends with
//! the outcome `budget_exceeded`, one whose adaptive step falls below `min_step` with
//! `step_size_underflow`, each with its time, step, state and counts; a run never runs
//! without end. The defaults are far above what a walking step of the paper's setup needs
//! (≈ 10⁴ accepted DOPRI5 steps and 6·10⁴ evaluations; RK4 at dt = 1e-6 s: 5·10⁵ steps), so
//! only a run that crawls hits them.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::key_error::{KeyError, check_range};
use crate::integrator::Method;

/// Largest admissible limit on accepted steps or evaluations per walking step.
pub const MAX_BUDGET: u64 = 1_000_000_000_000;

/// The work budget of a run (the setup's `simulation.budget` section; a missing key takes
/// the [`Default`] value).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct RunBudget {
    /// Accepted integrator steps allowed per walking step, in [1, 1e12]. Default 2·10⁶.
    pub steps_per_step: u64,
    /// Right-hand-side evaluations allowed per walking step, in [1, 1e12]. Default 2·10⁷.
    pub rhs_evals_per_step: u64,
    /// Smallest admissible integrator step (s), in [1e-15, 1e-3]: an adaptive step below it
    /// ends the run (`step_size_underflow`), a fixed RK4 step below it is refused. Default
    /// 1e-12.
    pub min_step: f64,
}

impl Default for RunBudget {
    fn default() -> Self {
        Self {
            steps_per_step: 2_000_000,
            rhs_evals_per_step: 20_000_000,
            min_step: 1e-12,
        }
    }
}

impl RunBudget {
    /// Checks the ranges; errors name the key path under `simulation.budget`.
    ///
    /// # Errors
    /// The first value out of range.
    pub fn validate(&self) -> Result<(), KeyError> {
        for (key, value) in [
            ("steps_per_step", self.steps_per_step),
            ("rhs_evals_per_step", self.rhs_evals_per_step),
        ] {
            if !(1..=MAX_BUDGET).contains(&value) {
                return Err(KeyError::range(
                    format!("simulation.budget.{key}"),
                    "an integer in [1, 1e12]",
                    value as f64,
                ));
            }
        }
        let h = self.min_step;
        check_range(
            "simulation.budget.min_step",
            h,
            (1e-15..=1e-3).contains(&h),
            "a step in [1e-15, 1e-3] s",
        )
    }

    /// `method` with its smallest step set to `min_step` (RK4's fixed step is checked
    /// against it by [`super::SimulationConfig::validate`]).
    #[must_use]
    pub fn apply(&self, method: Method) -> Method {
        match method {
            Method::Dopri5(mut o) => {
                o.h_min = self.min_step;
                Method::Dopri5(o)
            }
            Method::Radau5(mut o) => {
                o.h_min = self.min_step;
                Method::Radau5(o)
            }
            rk4 @ Method::Rk4 { .. } => rk4,
        }
    }
}
