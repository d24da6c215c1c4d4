//! Runs a [`TrackingProblem`]: the closed loop from q(0) = q_d(0) + e₀, q̇(0) = q̇_d(0), with the
//! controller's step-start reset at t = 0 (corrected eq. (13): ξ(0) = 0), integrated by the
//! setup's integrator. Continuous control integrates plant and controller together
//! ([`TrackingLoop`]); sampled control holds u over each period and advances the controller's
//! state by its derivative held over the period (forward Euler), as the walking simulation's
//! sampled mode does. Rows are recorded every `record_period` (in sampled mode at the control
//! instants nearest to it); u and β̂ of a row are the controller's at that row's state.

use arc_core::control::{Controller, SampleSpec};
use serde::Serialize;

use crate::cancel::CancelToken;

use super::closed_loop::{HeldTorquePlant, ReferenceBuffer, TrackingLoop};
use super::error::TrackingError;
use super::metrics::TrackingMetrics;
use super::problem::TrackingProblem;
use crate::integrator::{
    IntegrateOptions, Outcome, Recorder, Sampling, Stats, integrate_until, integrate_until_observed,
};

/// Accepted steps allowed within one control period of sampled control: a held torque over a
/// period is smooth, so more means a diverging loop (a period too long for the robot's fastest
/// closed-loop rate), which then ends as a failure instead of crawling.
const MAX_STEPS_PER_PERIOD: u64 = 10_000;

/// Integrator counters of a run (the integrator's `Stats`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TrackingStats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Jacobian evaluations (RADAU5).
    pub jac_evals: u64,
}

impl From<Stats> for TrackingStats {
    fn from(s: Stats) -> Self {
        Self {
            accepted: s.accepted,
            rejected: s.rejected,
            rhs_evals: s.rhs_evals,
            jac_evals: s.jac_evals,
        }
    }
}

/// A recorded run. Arrays are row-major: `rows` rows of n (joint quantities) or p (parameter
/// quantities) values, in joint order ([`Self::joint_names`]) and β order
/// ([`Self::parameter_names`]).
#[derive(Clone, Debug, Serialize)]
pub struct TrackingResult {
    /// The robot's name.
    pub robot: String,
    /// The law (e.g. "ARC").
    pub controller: String,
    /// Joint names (n).
    pub joint_names: Vec<String>,
    /// Names of the entries of β (p).
    pub parameter_names: Vec<String>,
    /// Time of each row (s).
    pub t: Vec<f64>,
    /// q (rows × n).
    pub q: Vec<f64>,
    /// q̇ (rows × n).
    pub qd: Vec<f64>,
    /// q_d (rows × n).
    pub q_d: Vec<f64>,
    /// q̇_d (rows × n).
    pub qd_d: Vec<f64>,
    /// u (rows × n), N·m or N.
    pub u: Vec<f64>,
    /// The raw estimate β̂ (rows × p); β̂(0) for laws that do not adapt.
    pub beta_hat_raw: Vec<f64>,
    /// The estimate the law uses (rows × p): π(β̂) for ARC, β̂ for AC, β̂(0) for RC and IO-PD.
    pub beta_hat: Vec<f64>,
    /// The plant's β (p).
    pub beta_true: Vec<f64>,
    /// β_min (p).
    pub beta_min: Vec<f64>,
    /// β_max (p).
    pub beta_max: Vec<f64>,
    /// ε_β (p): π(β̂) stays in [β_min − ε_β, β_max + ε_β].
    pub eps_beta: Vec<f64>,
    /// β̂(0) (p).
    pub beta_hat0: Vec<f64>,
    /// Effort limits (n), ∞ where none.
    pub effort_limits: Vec<f64>,
    /// True when the run reached the duration.
    pub completed: bool,
    /// Why it stopped early (empty when completed).
    pub message: String,
    /// The integrator, e.g. "DOPRI5 rtol=1e-8 atol=1e-10".
    pub integrator: String,
    /// "continuous" or "sampled T=… s".
    pub timing: String,
    /// Integrator counters.
    pub stats: TrackingStats,
    /// Summary numbers.
    pub metrics: TrackingMetrics,
}

/// Rows being recorded.
struct Rows {
    n: usize,
    p: usize,
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    q_d: Vec<f64>,
    qd_d: Vec<f64>,
    u: Vec<f64>,
    raw: Vec<f64>,
    used: Vec<f64>,
}

impl Rows {
    fn new(n: usize, p: usize) -> Self {
        Self {
            n,
            p,
            t: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            q_d: Vec::new(),
            qd_d: Vec::new(),
            u: Vec::new(),
            raw: Vec::new(),
            used: Vec::new(),
        }
    }

    /// Appends the row at (t, q, q̇, x_ctrl) with torque u.
    #[allow(clippy::too_many_arguments, reason = "one row's columns, named")]
    fn push(
        &mut self,
        controller: &dyn Controller,
        beta_hat0: &[f64],
        t: f64,
        x: &[f64],
        reference: &ReferenceBuffer,
        u: &[f64],
    ) {
        let (n, p) = (self.n, self.p);
        let state = &x[2 * n..];
        self.t.push(t);
        self.q.extend_from_slice(&x[..n]);
        self.qd.extend_from_slice(&x[n..2 * n]);
        self.q_d.extend_from_slice(&reference.q);
        self.qd_d.extend_from_slice(&reference.qd);
        self.u.extend_from_slice(u);
        if state.len() == n + p {
            self.raw.extend_from_slice(&state[n..]);
        } else {
            self.raw.extend_from_slice(beta_hat0);
        }
        let mut used = vec![0.0; p];
        if !controller.parameter_estimate(state, &mut used) {
            used.copy_from_slice(beta_hat0);
        }
        self.used.extend_from_slice(&used);
    }
}

/// Runs `problem`.
///
/// # Errors
/// [`TrackingError`] when the controller cannot be built, the initial reset fails or the
/// integrator rejects its options. A failure during the run (e.g. a non-finite state) is the
/// result's `completed = false` with a message, not an error.
pub fn track(problem: &TrackingProblem) -> Result<TrackingResult, TrackingError> {
    track_cancellable(problem, CancelToken::now())
}

/// [`track`], stopped when `cancel` is cancelled (the result then has `completed = false` and
/// the message "cancelled").
///
/// # Errors
/// As [`track`].
pub fn track_cancellable(
    problem: &TrackingProblem,
    cancel: CancelToken,
) -> Result<TrackingResult, TrackingError> {
    let setup = &problem.setup;
    let (n, p) = (problem.ndof(), problem.nparams());
    let mut controller = problem.controller()?;
    let s = controller.state_len();
    let mut reference = ReferenceBuffer::new(n);
    reference.load(&problem.reference, 0.0);
    let mut x0 = vec![0.0; 2 * n + s];
    for i in 0..n {
        x0[i] = reference.q[i] + setup.initial_error;
        x0[n + i] = reference.qd[i];
    }
    {
        let (plant_state, state) = x0.split_at_mut(2 * n);
        controller.initial_state(state);
        controller.reset_at_step_start(
            0.0,
            &plant_state[..n],
            &plant_state[n..],
            &reference.view(),
            state,
        )?;
    }
    let mut rows = Rows::new(n, p);
    let (stats, failure, timing) = match setup.timing.sample_spec() {
        None => {
            let (stats, failure) =
                continuous(problem, controller.as_mut(), &x0, cancel, &mut rows)?;
            (stats, failure, "continuous".to_owned())
        }
        Some(spec) => {
            let (stats, failure) =
                sampled(problem, controller.as_mut(), x0, spec, cancel, &mut rows)?;
            let name = spec.discretization.name();
            (
                stats,
                failure,
                format!("sampled T={:e} s, {name}", spec.period),
            )
        }
    };
    let metrics = TrackingMetrics::new(problem, &rows.t, &rows.q, &rows.q_d, &rows.u, &rows.used);
    Ok(TrackingResult {
        robot: problem.robot.clone(),
        controller: controller.name().to_owned(),
        joint_names: problem.joint_names.clone(),
        parameter_names: problem.selection.names.clone(),
        t: rows.t,
        q: rows.q,
        qd: rows.qd,
        q_d: rows.q_d,
        qd_d: rows.qd_d,
        u: rows.u,
        beta_hat_raw: rows.raw,
        beta_hat: rows.used,
        beta_true: problem.beta_true.clone(),
        beta_min: problem.beta_min.clone(),
        beta_max: problem.beta_max.clone(),
        eps_beta: problem.eps_beta.clone(),
        beta_hat0: problem.beta_hat0.clone(),
        effort_limits: problem.effort.clone(),
        completed: failure.is_none(),
        message: failure.unwrap_or_default(),
        integrator: setup.integrator.describe(),
        timing,
        stats: stats.into(),
        metrics,
    })
}

/// Continuous control: one integration with rows from the dense output; u re-evaluated there.
fn continuous(
    problem: &TrackingProblem,
    controller: &mut dyn Controller,
    x0: &[f64],
    cancel: CancelToken,
    rows: &mut Rows,
) -> Result<(Stats, Option<String>), TrackingError> {
    let setup = &problem.setup;
    let n = problem.ndof();
    let options = IntegrateOptions {
        sampling: Sampling::Every(setup.record_period),
        ..IntegrateOptions::new(setup.integrator.method())
    };
    let mut recorder = Recorder::default();
    let run = {
        let mut system =
            TrackingLoop::new(&problem.plant, controller, &problem.reference).with_cancel(cancel);
        integrate_until_observed(
            &mut system,
            0.0,
            x0,
            setup.duration,
            &mut [],
            &options,
            &mut recorder,
        )?
    };
    let dim = x0.len();
    let mut reference = ReferenceBuffer::new(n);
    let mut u = vec![0.0; n];
    let mut state_dot = vec![0.0; dim - 2 * n];
    for (t, x) in recorder.t.iter().zip(recorder.x.chunks_exact(dim)) {
        reference.load(&problem.reference, *t);
        let (plant_state, state) = x.split_at(2 * n);
        controller.torque(
            *t,
            &plant_state[..n],
            &plant_state[n..],
            &reference.view(),
            state,
            &mut u,
            &mut state_dot,
        )?;
        rows.push(controller, &problem.beta_hat0, *t, x, &reference, &u);
    }
    let failure = match run.outcome {
        Outcome::Failed { t, failure, .. } => Some(format!("at t = {t}: {failure}")),
        Outcome::Reached { .. } | Outcome::Event { .. } => None,
    };
    Ok((run.stats, failure))
}

/// Sampled control with a zero-order hold on u and forward Euler on the controller's state:
/// K = ⌈duration / T⌉ periods, the last one shortened to end at the duration.
fn sampled(
    problem: &TrackingProblem,
    controller: &mut dyn Controller,
    mut x: Vec<f64>,
    spec: SampleSpec,
    cancel: CancelToken,
    rows: &mut Rows,
) -> Result<(Stats, Option<String>), TrackingError> {
    let setup = &problem.setup;
    let period = spec.period;
    let n = problem.ndof();
    let stride = ((setup.record_period / period).round() as u64).max(1);
    let periods = (setup.duration / period).ceil() as u64;
    let options = IntegrateOptions {
        max_steps: MAX_STEPS_PER_PERIOD,
        ..IntegrateOptions::new(setup.integrator.method())
    };
    let mut plant = HeldTorquePlant::new(&problem.plant);
    let mut reference = ReferenceBuffer::new(n);
    let mut state_dot = vec![0.0; x.len() - 2 * n];
    let mut stats = Stats::default();
    for k in 0..=periods {
        let t = (period * k as f64).min(setup.duration);
        if cancel.is_cancelled() {
            return Ok((stats, Some(format!("at t = {t}: cancelled"))));
        }
        reference.load(&problem.reference, t);
        let (plant_state, state) = x.split_at(2 * n);
        if let Err(e) = controller.sample(
            t,
            &plant_state[..n],
            &plant_state[n..],
            &reference.view(),
            spec,
            state,
            &mut plant.u,
            &mut state_dot,
        ) {
            return Ok((stats, Some(format!("at t = {t}: controller: {e}"))));
        }
        if k % stride == 0 || k == periods {
            rows.push(controller, &problem.beta_hat0, t, &x, &reference, &plant.u);
        }
        if k == periods {
            break;
        }
        let t_next = (t + period).min(setup.duration);
        let run = integrate_until(&mut plant, t, &x[..2 * n], t_next, &mut [], &options)?;
        stats += run.stats;
        if let Outcome::Failed { t, failure, .. } = &run.outcome {
            return Ok((stats, Some(format!("at t = {t}: {failure}"))));
        }
        x[..2 * n].copy_from_slice(run.outcome.x());
        let h = t_next - t;
        for (s, d) in x[2 * n..].iter_mut().zip(&state_dot) {
            *s += h * d;
        }
    }
    Ok((stats, None))
}
