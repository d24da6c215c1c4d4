//! What a simulation run does: number of steps, integrator and tolerance, control timing,
//! the limits that declare a failure, and the initial tracking error (docs/model.md §3.2, §4.2).

use arc_core::control::{Discretization, SampleSpec};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::budget::RunBudget;
use super::key_error::{KeyError, check_range};
use crate::NDOF;
use crate::gait::Gait;
use crate::integrator::{Dopri5Options, Method, Radau5Options};

/// Most walking steps a run may ask for (`simulation.steps`).
pub const MAX_STEPS: usize = 10_000;
/// Largest initial position error per joint (rad): beyond a half turn the angle wraps.
pub const MAX_POSITION_ERROR: f64 = std::f64::consts::PI;
/// Largest initial rate error per joint (rad/s).
pub const MAX_VELOCITY_ERROR: f64 = 100.0;

/// The integrator of the continuous phases (the result states it; see docs/work-precision.md).
/// Serde form: a table tagged by `method` (`"dopri5"`, `"rk4"`, `"radau5"`); a new variant is
/// one more arm here, in [`Self::method`], [`Self::describe`] and [`Self::refined`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "method", rename_all = "lowercase", deny_unknown_fields)]
pub enum IntegratorChoice {
    /// Adaptive Dormand–Prince 5(4), mixed tolerance |err_i| ≤ atol + rtol |x_i|.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// Classic fixed-step RK4.
    Rk4 {
        /// Step (s).
        dt: f64,
    },
    /// Adaptive Radau IIA(5), implicit and L-stable (for the stiff closed loop), tolerances
    /// as for DOPRI5.
    Radau5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// RADAU5 at rtol 1e-8, atol 1e-10: on the paper's runs every metric within 1e-6 of a DOPRI5
/// rtol 1e-11 reference at an eleventh of DOPRI5's evaluations at the same tolerance
/// (docs/work-precision.md, "RADAU5 as the default").
impl Default for IntegratorChoice {
    fn default() -> Self {
        IntegratorChoice::Radau5 {
            rtol: 1e-8,
            atol: 1e-10,
        }
    }
}

impl IntegratorChoice {
    /// The driver's method.
    #[must_use]
    pub fn method(&self) -> Method {
        match *self {
            IntegratorChoice::Dopri5 { rtol, atol } => Method::Dopri5(Dopri5Options {
                rtol,
                atol: crate::integrator::Atol::Scalar(atol),
                ..Dopri5Options::default()
            }),
            IntegratorChoice::Rk4 { dt } => Method::Rk4 { dt },
            IntegratorChoice::Radau5 { rtol, atol } => {
                Method::Radau5(Radau5Options::with_tol(rtol, atol))
            }
        }
    }

    /// A one-line description for reports, e.g. "DOPRI5 rtol=1e-8 atol=1e-10".
    #[must_use]
    pub fn describe(&self) -> String {
        match *self {
            IntegratorChoice::Dopri5 { rtol, atol } => {
                format!("DOPRI5 rtol={rtol:e} atol={atol:e}")
            }
            IntegratorChoice::Rk4 { dt } => format!("RK4 dt={dt:e} s"),
            IntegratorChoice::Radau5 { rtol, atol } => {
                format!("RADAU5 rtol={rtol:e} atol={atol:e}")
            }
        }
    }

    /// The same method refined for a convergence check: a tenth of the tolerances (DOPRI5,
    /// RADAU5) or half the step (RK4).
    #[must_use]
    pub fn refined(&self) -> IntegratorChoice {
        match *self {
            IntegratorChoice::Dopri5 { rtol, atol } => IntegratorChoice::Dopri5 {
                rtol: rtol * 0.1,
                atol: atol * 0.1,
            },
            IntegratorChoice::Rk4 { dt } => IntegratorChoice::Rk4 { dt: dt * 0.5 },
            IntegratorChoice::Radau5 { rtol, atol } => IntegratorChoice::Radau5 {
                rtol: rtol * 0.1,
                atol: atol * 0.1,
            },
        }
    }
}

/// When the controller is evaluated. Serde form: a table tagged by `mode`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "mode", rename_all = "lowercase", deny_unknown_fields)]
pub enum ControlTiming {
    /// Inside the ODE at every evaluation, as in the paper.
    Continuous,
    /// Sampled at a fixed period with a zero-order hold on the torque (docs/model.md §4.6).
    /// Samples restart at every impact, where the controller is evaluated at once
    /// (event-triggered update).
    Sampled {
        /// Sample period (s), e.g. 1e-3 for 1 kHz.
        #[serde(rename = "control_period")]
        period: f64,
        /// How the held torque and the controller's state over the period are computed:
        /// `"zoh_explicit"` (default; the continuous law at the sample, its state by forward
        /// Euler) or `"implicit"` (exact compensator step, per-sample adaptation, backward-Euler
        /// sliding feedback; the laws without one fall back to the explicit hold).
        #[serde(default)]
        discretization: Discretization,
        /// One-sample computation delay: the torque computed at a sample is applied from the
        /// next sample on (default false).
        #[serde(default)]
        computation_delay: bool,
        /// κ > 0 of the implicit discretization: its prediction model uses κ·β̂_π (default 1,
        /// the controller's own estimate; it must not be heavier than the plant by more than
        /// a third, docs/model.md §4.6).
        #[serde(default = "unit_scale")]
        prediction_scale: f64,
    },
}

fn unit_scale() -> f64 {
    1.0
}

impl ControlTiming {
    /// Sampled with the explicit zero-order hold and no delay, at `period` (s).
    #[must_use]
    pub fn zoh(period: f64) -> Self {
        ControlTiming::Sampled {
            period,
            discretization: Discretization::ZohExplicit,
            computation_delay: false,
            prediction_scale: 1.0,
        }
    }

    /// The controller's sampled-data evaluation (None: continuous).
    #[must_use]
    pub fn sample_spec(&self) -> Option<SampleSpec> {
        match *self {
            ControlTiming::Continuous => None,
            ControlTiming::Sampled {
                period,
                discretization,
                prediction_scale,
                ..
            } => Some(SampleSpec {
                period,
                discretization,
                prediction_scale,
            }),
        }
    }

    /// The sample period (None: continuous).
    #[must_use]
    pub fn period(&self) -> Option<f64> {
        match *self {
            ControlTiming::Continuous => None,
            ControlTiming::Sampled { period, .. } => Some(period),
        }
    }
}

/// The limits beyond which a run is a failure (docs/model.md §3.2, §4.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FailureLimits {
    /// The robot has fallen when the stance hip drops below this height (m). Default 0.30;
    /// a negative height disables the fall guard.
    pub min_hip_height: f64,
    /// The swing foot scuffs when it is this far below the ground before the touchdown guard
    /// is armed (m). Default 0.005.
    pub scuff_depth: f64,
    /// A step is too short when it lasts less than this fraction of T_s. Default 0.5.
    pub min_step_fraction: f64,
}

impl FailureLimits {
    /// Why step `k` (1-based), started at `step_start`, is too short if it ends at `end`:
    /// step 1 starts at phase s0, so it is measured against its planned remainder
    /// (1 − s0)·T_s; every later step against T_s (`gait` is still in step `k`).
    #[must_use]
    pub fn step_too_short(
        &self,
        gait: &Gait,
        k: usize,
        step_start: f64,
        end: f64,
    ) -> Option<String> {
        let duration = end - step_start;
        let planned = if k == 1 {
            gait.planned_step_start() + gait.period() - step_start
        } else {
            gait.period()
        };
        (duration < self.min_step_fraction * planned)
            .then(|| format!("step lasted {duration:.4} s of a planned {planned:.4} s"))
    }
}

impl Default for FailureLimits {
    fn default() -> Self {
        Self {
            min_hip_height: 0.30,
            scuff_depth: 0.005,
            min_step_fraction: 0.5,
        }
    }
}

/// The start of a run: phase s0 of step 1 and the error added to the reference there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialCondition {
    /// s0: the run starts at t0 = s0·T_s (the swing foot is on the ground at s = 0, so an
    /// offset there may put it below ground; docs/model.md §3.2). Default 0.15.
    pub start_phase: f64,
    /// q(t0) − q_d(t0) (rad, 9). Default 0.2 on every joint (paper §V, sign \[D\]).
    pub position_error: [f64; NDOF],
    /// q̇(t0) − q̇_d(t0) (rad/s, 9). Default 0.3 on every joint.
    pub velocity_error: [f64; NDOF],
}

impl Default for InitialCondition {
    fn default() -> Self {
        Self {
            start_phase: 0.15,
            position_error: [0.2; NDOF],
            velocity_error: [0.3; NDOF],
        }
    }
}

impl InitialCondition {
    /// Start exactly on the reference at phase `start_phase`.
    #[must_use]
    pub fn on_reference(start_phase: f64) -> Self {
        Self {
            start_phase,
            position_error: [0.0; NDOF],
            velocity_error: [0.0; NDOF],
        }
    }
}

/// Everything about a run except the robot, gait and controller objects.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Steps to complete (impacts to reach), in [1, 10000].
    pub steps: usize,
    /// Integrator of the continuous phases.
    pub integrator: IntegratorChoice,
    /// When the controller runs.
    pub timing: ControlTiming,
    /// Period of the recorded samples (s), in [1e-6, 1]. Default 1e-3.
    pub record_period: f64,
    /// Failure limits.
    pub limits: FailureLimits,
    /// Initial condition.
    pub initial: InitialCondition,
    /// The run's work budget (limits on integrator steps, evaluations and the smallest step).
    #[serde(default)]
    pub budget: RunBudget,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            steps: 3,
            integrator: IntegratorChoice::default(),
            timing: ControlTiming::Continuous,
            record_period: 1e-3,
            limits: FailureLimits::default(),
            initial: InitialCondition::default(),
            budget: RunBudget::default(),
        }
    }
}

impl SimulationConfig {
    /// Checks every setting's range; errors name the key path under `simulation`.
    ///
    /// # Errors
    /// The first setting out of range.
    pub fn validate(&self) -> Result<(), KeyError> {
        const POSITIVE: &str = "a positive number";
        const UNIT: &str = "a number in [0, 1)";
        if !(1..=MAX_STEPS).contains(&self.steps) {
            return Err(KeyError::range(
                "simulation.steps",
                "an integer in [1, 10000]",
                self.steps as f64,
            ));
        }
        self.budget.validate()?;
        let p = self.record_period;
        let period_range = "a period in [1e-6, 1] s";
        check_range(
            "simulation.record_period",
            p,
            (1e-6..=1.0).contains(&p),
            period_range,
        )?;
        match self.integrator {
            IntegratorChoice::Dopri5 { rtol, atol } | IntegratorChoice::Radau5 { rtol, atol } => {
                // below 1e-14 the error estimate is round-off: the integrator cannot meet it
                let r = "a tolerance in [1e-14, 0.1]";
                let ok = (1e-14..=0.1).contains(&rtol);
                check_range("simulation.integrator.rtol", rtol, ok, r)?;
                let ok = atol > 0.0 && atol <= 1.0;
                check_range(
                    "simulation.integrator.atol",
                    atol,
                    ok,
                    "a tolerance in (0, 1]",
                )?;
            }
            IntegratorChoice::Rk4 { dt } => {
                let min = self.budget.min_step;
                let ok = dt >= min && dt <= 0.1;
                let r = format!("a step in [simulation.budget.min_step = {min:e}, 0.1] s");
                check_range("simulation.integrator.dt", dt, ok, &r)?;
            }
        }
        if let ControlTiming::Sampled {
            period,
            prediction_scale,
            ..
        } = self.timing
        {
            let path = "simulation.timing.control_period";
            check_range(path, period, (1e-6..=1.0).contains(&period), period_range)?;
            let path = "simulation.timing.prediction_scale";
            let k = prediction_scale;
            check_range(path, k, k > 0.0 && k <= 10.0, "a scale in (0, 10]")?;
        }
        let l = &self.limits;
        let h = l.min_hip_height;
        check_range(
            "simulation.limits.min_hip_height",
            h,
            true,
            "a finite number",
        )?;
        let d = l.scuff_depth;
        check_range("simulation.limits.scuff_depth", d, d > 0.0, POSITIVE)?;
        let f = l.min_step_fraction;
        let path = "simulation.limits.min_step_fraction";
        check_range(path, f, (0.0..1.0).contains(&f), UNIT)?;
        let i = &self.initial;
        let s0 = i.start_phase;
        check_range(
            "simulation.initial.start_phase",
            s0,
            (0.0..1.0).contains(&s0),
            UNIT,
        )?;
        for (key, values, bound, unit) in [
            (
                "position_error",
                &i.position_error,
                MAX_POSITION_ERROR,
                "rad",
            ),
            (
                "velocity_error",
                &i.velocity_error,
                MAX_VELOCITY_ERROR,
                "rad/s",
            ),
        ] {
            for (j, v) in values.iter().enumerate() {
                let path = format!("simulation.initial.{key}[{j}]");
                let r = format!("a number in [-{bound}, {bound}] {unit}");
                check_range(&path, *v, v.abs() <= bound, &r)?;
            }
        }
        Ok(())
    }
}
