//! The hybrid closed-loop walking simulation (MODEL.md §2–§4): continuous single-support
//! phases integrated with the controller inside the ODE (or sampled with a zero-order hold),
//! touchdown located by root finding on z_sw with ż_sw < 0, the rigid impact map and leg
//! relabeling, re-planning of the reference from the controller's estimate, the controller's
//! step-start reset, and a structured outcome for every way a run can end.
//!
//! - [`config`]: what to simulate (steps, integrator and tolerance, control timing, failure
//!   limits, initial error).
//! - [`closed_loop`]: the ODE ẋ = f(t, x) of one continuous phase, x = [q; q̇; x_ctrl].
//! - [`reset`]: the reset map the gait planner uses (the real impact map with estimated masses).
//! - [`many`]: many runs in parallel, reduced to their metrics (sweeps).
//! - [`metrics`]: the scalar metrics of a run (tracking, torque, chattering, estimates).
//! - [`outcome`]: how a run ended ([`Outcome`]) and the per-step records.
//! - [`run`]: [`simulate`], the step loop.
//! - [`setup`]: a whole experiment as plain data ([`Setup`], [`Setup::paper`]) and its run.

pub mod closed_loop;
pub mod config;
pub mod many;
pub mod metrics;
pub mod outcome;
pub mod reset;
pub mod run;
pub mod setup;

pub use closed_loop::{ClosedLoop, ClosedLoopError, Plant};
pub use config::{
    ControlTiming, FailureLimits, InitialCondition, IntegratorChoice, SimulationConfig,
};
pub use many::{RunSummary, run_many, run_summary, validate_all};
pub use metrics::{RunMetrics, StepMetrics, run_metrics};
pub use outcome::{FailureKind, Outcome, SimulationFailure, SimulationResult, StepRecord};
pub use reset::ImpactReset;
pub use run::{SimulationSetupError, simulate};
pub use setup::{ControllerCase, ControllerSpec, NoiseSpec, Setup, SetupError, UnmodeledSpec};
