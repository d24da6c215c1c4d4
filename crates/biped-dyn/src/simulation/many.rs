//! Many independent runs in parallel (rayon), for comparisons and sweeps: each run is
//! [`Setup::run`] followed by [`run_metrics`], so only the metrics travel back (a 3-step run
//! records ~1200 samples; 10 000 of them would not fit in memory as trajectories). A run whose
//! gait cannot be planned is reported as a model failure by [`run_summary`], never as an
//! aborted batch; invalid inputs are caught up front by [`validate_all`]. The Python batch
//! calls check first with [`plan_all`] (inputs and planning), so both raise for an
//! unplannable gait before anything runs.

use rayon::prelude::*;

use super::metrics::{RunMetrics, run_metrics};
use super::outcome::Outcome;
use super::setup::{Setup, SetupError};
use crate::cancel::CancelToken;
use crate::integrator::Stats;

/// The summary of one run of a batch.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// The metrics (outcome, tracking, torque, estimates).
    pub metrics: RunMetrics,
    /// When the run failed: its time (s); NaN when it completed.
    pub failure_t: f64,
    /// The failure message ("" when it completed).
    pub message: String,
    /// Integrator statistics.
    pub stats: Stats,
}

/// Checks every setup; the error names the first invalid one's index.
///
/// # Errors
/// `(index, error)` of the first invalid setup.
pub fn validate_all(setups: &[Setup]) -> Result<(), (usize, SetupError)> {
    setups
        .iter()
        .enumerate()
        .try_for_each(|(i, s)| s.validate().map_err(|e| (i, e)))
}

/// Checks every setup and plans its gait (in parallel); the error names the first failing
/// one's index.
///
/// # Errors
/// `(index, error)` of the first setup that is invalid or whose gait cannot be planned.
pub fn plan_all(setups: &[Setup]) -> Result<(), (usize, SetupError)> {
    plan_all_cancellable(setups, CancelToken::now())
}

/// [`plan_all`], stopped when `cancel` is cancelled (the setups not checked yet are then
/// skipped: the caller must not run the batch).
///
/// # Errors
/// As [`plan_all`].
pub fn plan_all_cancellable(
    setups: &[Setup],
    cancel: CancelToken,
) -> Result<(), (usize, SetupError)> {
    let planned: Vec<Result<(), SetupError>> = setups
        .par_iter()
        .map(|s| {
            if cancel.is_cancelled() {
                return Ok(());
            }
            s.validate()?;
            s.build_gait().map(|_| ())
        })
        .collect();
    planned
        .into_iter()
        .enumerate()
        .try_for_each(|(i, r)| r.map_err(|e| (i, e)))
}

/// Runs one setup to its summary; planning failures become a model-failure summary.
#[must_use]
pub fn run_summary(setup: &Setup) -> RunSummary {
    run_summary_cancellable(setup, CancelToken::now())
}

/// [`run_summary`], stopped when `cancel` is cancelled (the summary's outcome is then
/// `cancelled`).
#[must_use]
pub fn run_summary_cancellable(setup: &Setup, cancel: CancelToken) -> RunSummary {
    match setup.run_cancellable(cancel) {
        Ok(result) => {
            let (failure_t, message) = match &result.outcome {
                Outcome::Completed => (f64::NAN, String::new()),
                Outcome::Failed(f) => (f.t, f.message.clone()),
            };
            RunSummary {
                metrics: run_metrics(&result, setup.robot.masses),
                failure_t,
                message,
                stats: result.stats,
            }
        }
        Err(e) => RunSummary {
            metrics: RunMetrics {
                outcome: super::FailureKind::ModelFailure.name(),
                steps_completed: 0,
                steps: Vec::new(),
                time_to_threshold: f64::NAN,
                settling_time: f64::NAN,
                u_peak: [f64::NAN; crate::NDOF],
                u_rms: [f64::NAN; crate::NDOF],
                chattering: [f64::NAN; crate::NDOF],
                beta_hat_final: [f64::NAN; 3],
                beta_error_final: f64::NAN,
                unmodeled_norm_max: f64::NAN,
                final_error_inf: f64::NAN,
                duration: 0.0,
            },
            failure_t: f64::NAN,
            message: e.to_string(),
            stats: Stats::default(),
        },
    }
}

/// Runs every setup in parallel on the current rayon pool; results in input order.
#[must_use]
pub fn run_many(setups: &[Setup]) -> Vec<RunSummary> {
    run_many_cancellable(setups, CancelToken::now())
}

/// [`run_many`], stopped when `cancel` is cancelled: runs in flight end as `cancelled` and
/// runs not started yet are not run (their summaries are `cancelled` too).
#[must_use]
pub fn run_many_cancellable(setups: &[Setup], cancel: CancelToken) -> Vec<RunSummary> {
    setups
        .par_iter()
        .map(|s| run_summary_cancellable(s, cancel))
        .collect()
}
