//! The hybrid closed-loop walking simulation (docs/model.md §2–§4): continuous single-support
//! phases integrated with the controller inside the ODE (or sampled with a zero-order hold),
//! touchdown located by root finding on z_sw with ż_sw < 0, the rigid impact map and leg
//! relabeling, re-planning of the reference from the controller's estimate, the controller's
//! step-start reset, and a structured outcome for every way a run can end.
//!
//! - [`budget`]: the work budget of a run (steps, evaluations, smallest step).
//! - [`config`]: what to simulate (steps, integrator and tolerance, control timing, failure
//!   limits, initial error).
//! - [`closed_loop`]: the ODE ẋ = f(t, x) of one continuous phase, x = [q; q̇; x_ctrl].
//! - [`estimated_impact_map`]: the planner impact map (the real impact map with estimated masses).
//! - [`many`]: many runs in parallel, reduced to their metrics (sweeps).
//! - [`metrics`]: the scalar metrics of a run (tracking, torque, chattering, estimates).
//! - [`outcome`]: how a run ended ([`Outcome`]) and the per-step records.
//! - [`hybrid_loop`]: [`run_hybrid`], the step sequence, written once for every plant
//!   ([`HybridPlant`]).
//! - [`rigid_plant`]: biped-dyn's plant for it (integrator, touchdown guard, impact map).
//! - [`recording`]: the recorded rows and the per-step extremes.
//! - [`run`]: [`simulate`] (the rigid plant through the loop) and the settings checks.
//! - [`setup`]: a whole experiment as plain data ([`Setup`]) and its run.
//! - [`setup_bounds`]: the ranges of gains, uncertainty, noise and recording size.
//! - [`start_check`]: checks against the planned gait at t0 (a fall guard that can fire).
//! - [`paper`]: the paper's Section V setup, the one place its values are written.
//! - [`setup_tree`]: a setup as a value tree (TOML, Python dicts): strict reading over the
//!   paper's defaults, key-path errors ([`key_error`]), the JSON schema.

pub mod budget;
pub mod closed_loop;
pub mod config;
pub mod estimated_impact_map;
pub mod hybrid_loop;
pub mod key_error;
pub mod many;
pub mod metrics;
pub mod outcome;
pub mod paper;
pub mod recording;
pub mod rigid_plant;
pub mod run;
pub mod setup;
pub mod setup_bounds;
pub mod setup_tree;
pub mod start_check;
pub mod step_peaks;

pub use budget::RunBudget;
pub use closed_loop::{ClosedLoop, ClosedLoopError, Plant, measure};
pub use config::{
    ControlTiming, FailureLimits, InitialCondition, IntegratorChoice, SimulationConfig,
};
pub use estimated_impact_map::EstimatedImpactMap;
pub use hybrid_loop::{HybridPlant, Impact, LoopObserver, Phase, Touchdown, run_hybrid};
pub use key_error::{KeyError, KeyProblem};
pub use many::{
    RunSummary, plan_all, plan_all_cancellable, run_many, run_many_cancellable, run_summary,
    run_summary_cancellable, validate_all,
};
pub use metrics::{RunMetrics, StepMetrics, run_metrics};
pub use outcome::{
    FailureKind, Outcome, SimulationFailure, SimulationResult, StepExtremes, StepRecord,
};
pub use recording::{Recording, Sample};
pub use rigid_plant::RigidPlant;
pub use run::{SimulationSetupError, simulate};
pub use setup::{
    ControllerCase, ControllerSpec, GaitSetup, NoiseSpec, Setup, SetupError, UnmodeledSpec,
};
pub use setup_tree::{expand_setup, read_setup, setup_schema, setup_tree};
