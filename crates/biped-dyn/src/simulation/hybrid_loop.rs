//! The hybrid walking loop, written once for every plant (docs/model.md §3–§4): for step
//! k = 1, 2, …
//!
//! 1. step start: the controller's mode is set to the stance side and its state reset with
//!    the corrected eq. (13) (ξ(T_k⁺) = 0) at the post-impact state (the initial state for
//!    k = 1); the row of that instant is recorded;
//! 2. the continuous phase runs until the touchdown guard (or a failure, which ends the run);
//! 3. the pre-impact row is recorded and the step checked against
//!    `FailureLimits::step_too_short`;
//! 4. the plant applies the impact and relabels the legs;
//! 5. the gait re-plans the next step from the controller's β̂ when the impact is complete
//!    (`Gait::on_impact`; the true masses for a controller without an estimate) and the step's
//!    record is kept;
//!
//! until `steps` impacts are reached; the post-impact row of the last impact closes the
//! record. What differs between plants (how a phase is integrated, how an impact happens) is
//! the [`HybridPlant`] interface: biped-dyn's rigid plant (`RigidPlant`: the integrator, the
//! touchdown guard and the rigid impact map) and the rapier contact plant.

use arc_core::control::{Controller, ReferenceSample};

use super::config::SimulationConfig;
use super::estimated_impact_map::EstimatedImpactMap;
use super::outcome::{FailureKind, Outcome, SimulationFailure, SimulationResult, StepRecord};
use super::recording::{Recording, Sample};
use super::run::{SimulationSetupError, validate};
use crate::gait::Gait;
use crate::{NDOF, NPARAMS, Side, mode_of};

/// The end of a continuous phase at the touchdown guard.
#[derive(Clone, Debug)]
pub struct Touchdown {
    /// The closed loop just before the impact (the pre-impact row; its time is the touchdown
    /// instant).
    pub pre: Sample,
}

/// An impact applied by the plant, legs relabeled.
#[derive(Clone, Debug)]
pub struct Impact {
    /// When the impact is complete (s): the touchdown instant for a rigid impact, the end of
    /// the contact steps on a contact plant. The next step starts here.
    pub t: f64,
    /// Post-impact state q⁺ (rad, 9, the new stance labels).
    pub q_plus: [f64; NDOF],
    /// Post-impact rates q̇⁺ (rad/s, 9).
    pub qd_plus: [f64; NDOF],
    /// Contact impulse on the landing foot (N·s, world).
    pub impulse: [f64; 3],
    /// |F_xy| / F_z of that impulse.
    pub friction_ratio: f64,
    /// Post-impact vertical velocity of the old stance foot (m/s; ≥ 0 means lift-off).
    pub old_foot_vertical_velocity: f64,
    /// Swing foot velocity just before touchdown (m/s, world).
    pub touchdown_velocity: [f64; 3],
    /// Kinetic energy before and after the impact (J; NaN where the plant cannot tell).
    pub kinetic_energy: [f64; 2],
}

/// What a continuous phase works with.
pub struct Phase<'a> {
    /// The step (1-based).
    pub step: usize,
    /// Its start T_k (s).
    pub t: f64,
    /// The state at T_k⁺: q (rad, 9).
    pub q: [f64; NDOF],
    /// q̇ (rad/s, 9).
    pub qd: [f64; NDOF],
    /// The controller's state at T_k⁺ (after the reset); the phase leaves it at the
    /// touchdown (the value the next step starts from).
    pub xc: &'a mut [f64],
    /// The controller.
    pub controller: &'a mut dyn Controller,
    /// The reference, in step `step`.
    pub gait: &'a Gait,
    /// The run's settings (timing, recording period, failure limits).
    pub config: &'a SimulationConfig,
    /// The rows and extremes.
    pub recording: &'a mut Recording,
}

/// A plant the hybrid loop can walk: one continuous phase at a time, and its impact.
pub trait HybridPlant {
    /// What integrates the plant, for the result's `integrator` field.
    fn describe(&self, config: &SimulationConfig) -> String;

    /// Checks that the plant can honour every setting of `config`.
    ///
    /// # Errors
    /// [`SimulationSetupError::Unsupported`] naming the first setting it cannot honour.
    fn check(&self, config: &SimulationConfig) -> Result<(), SimulationSetupError>;

    /// The plant's true masses β (kg).
    fn true_masses(&self) -> [f64; NPARAMS];

    /// Puts the plant at the initial state (stance `side`, time t).
    ///
    /// # Errors
    /// A message when the state cannot be set.
    fn start(
        &mut self,
        t: f64,
        side: Side,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
    ) -> Result<(), String>;

    /// The closed loop evaluated at (t, q, q̇, x_ctrl) in the stance of `gait` (a recorded
    /// row: the controller's torque from its measurements, the plant's f̃).
    ///
    /// # Errors
    /// A message when the reference, controller or unmodeled term fails.
    fn sample(
        &mut self,
        controller: &mut dyn Controller,
        gait: &Gait,
        t: f64,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
        xc: &[f64],
    ) -> Result<Sample, String>;

    /// Runs the continuous phase of `phase.step` from its start to the touchdown guard,
    /// recording rows on the `record_period` grid and the extremes at every instant the plant
    /// computes.
    ///
    /// # Errors
    /// The failure that ends the run (fell, scuffed, step too long, diverged, …).
    fn run_phase(&mut self, phase: Phase<'_>) -> Result<Touchdown, Stop>;

    /// Applies the impact that ends step `step` (stance `side`) at `touchdown` and relabels
    /// the legs; the plant is then in the post-impact state of the next step.
    ///
    /// # Errors
    /// The failure that ends the run (e.g. a non-positive normal impulse).
    fn impact(&mut self, step: usize, side: Side, touchdown: &Touchdown) -> Result<Impact, Stop>;

    /// After the last impact, lets the plant complete measurements still pending (e.g. a
    /// window of steps after the touchdown); the phase is that of the step after the last.
    /// Default: nothing to complete.
    ///
    /// # Errors
    /// The failure that ends the run.
    fn complete(&mut self, phase: Phase<'_>) -> Result<(), Stop> {
        let _ = phase;
        Ok(())
    }
}

/// Watches the step sequence of [`run_hybrid`] (instrumentation and tests). Every method
/// defaults to doing nothing.
pub trait LoopObserver {
    /// The controller was reset at the start of step `step` at time t (eq. (13)).
    fn controller_reset(&mut self, _step: usize, _t: f64) {}
    /// The continuous phase of step `step` starts at t.
    fn phase_started(&mut self, _step: usize, _t: f64) {}
    /// The phase of step `step` reached the touchdown guard at t.
    fn touchdown(&mut self, _step: usize, _t: f64) {}
    /// The impact ending step `step` was applied and the gait re-planned at t.
    fn impact(&mut self, _step: usize, _t: f64) {}
}

impl LoopObserver for () {}

/// The failure that ends a run (boxed: it carries the state).
pub type Stop = Box<SimulationFailure>;

/// The failure `kind` at time t in step `step`, state (q, q̇) (the first 9 values of each).
#[must_use]
pub fn failure(
    kind: FailureKind,
    t: f64,
    step: usize,
    q: &[f64],
    qd: &[f64],
    message: impl Into<String>,
) -> Stop {
    let mut qa = [0.0; NDOF];
    let mut qda = [0.0; NDOF];
    qa.copy_from_slice(&q[..NDOF]);
    qda.copy_from_slice(&qd[..NDOF]);
    Box::new(SimulationFailure {
        kind,
        t,
        step,
        q: qa,
        qd: qda,
        message: message.into(),
    })
}

/// Runs `plant` with `controller` and `gait` for `config.steps` steps (module doc).
///
/// `gait` must be freshly started (step 1); `controller` is used from its initial state;
/// `reset` is the map the planner re-plans with. A physical failure ends the run and is its
/// outcome, never an error.
///
/// # Errors
/// [`SimulationSetupError`] for an invalid configuration, a setting the plant cannot honour or
/// a controller of the wrong size.
pub fn run_hybrid<P: HybridPlant + ?Sized>(
    plant: &mut P,
    controller: &mut dyn Controller,
    gait: &mut Gait,
    reset: &mut EstimatedImpactMap,
    config: &SimulationConfig,
    observer: &mut dyn LoopObserver,
) -> Result<SimulationResult, SimulationSetupError> {
    validate(config)?;
    plant.check(config)?;
    if controller.ndof() != NDOF {
        return Err(SimulationSetupError::ControllerSize(controller.ndof()));
    }
    let mut recording = Recording::new(controller.state_len(), plant.describe(config));
    let outcome = walk(
        plant,
        controller,
        gait,
        reset,
        config,
        observer,
        &mut recording,
    );
    let mut result = recording.finish();
    result.outcome = outcome;
    Ok(result)
}

/// Step start: mode, eq. (13) reset of `xc` at (t, q, q̇), and the row of that instant.
#[allow(
    clippy::too_many_arguments,
    reason = "the step start's full input, named"
)]
fn start_step<P: HybridPlant + ?Sized>(
    plant: &mut P,
    controller: &mut dyn Controller,
    gait: &Gait,
    step: usize,
    t: f64,
    q: &[f64; NDOF],
    qd: &[f64; NDOF],
    xc: &mut [f64],
    recording: &mut Recording,
    observer: &mut dyn LoopObserver,
) -> Result<(), Stop> {
    let fail = |what: &str, e: &dyn std::fmt::Display| {
        failure(
            FailureKind::ModelFailure,
            t,
            step,
            q,
            qd,
            format!("{what}: {e}"),
        )
    };
    controller
        .set_mode(mode_of(gait.side()))
        .map_err(|e| fail("controller mode", &e))?;
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
        .map_err(|e| fail("controller reset: reference", &e))?;
    let reference = ReferenceSample {
        q: &q_d,
        qd: &qd_d,
        qdd: &qdd_d,
    };
    controller
        .reset_at_step_start(t, q, qd, &reference, xc)
        .map_err(|e| fail("controller reset", &e))?;
    observer.controller_reset(step, t);
    let row = plant
        .sample(controller, gait, t, q, qd, xc)
        .map_err(|e| fail("recording", &e))?;
    recording.push(&row, gait.side(), step);
    Ok(())
}

fn walk<P: HybridPlant + ?Sized>(
    plant: &mut P,
    controller: &mut dyn Controller,
    gait: &mut Gait,
    reset: &mut EstimatedImpactMap,
    config: &SimulationConfig,
    observer: &mut dyn LoopObserver,
    recording: &mut Recording,
) -> Outcome {
    let mut t = gait.planned_step_start() + config.initial.start_phase * gait.period();
    let (mut q, mut qd) = ([0.0; NDOF], [0.0; NDOF]);
    let mut xc = vec![0.0; controller.state_len()];
    {
        // the initial state: the reference at t0 plus the configured error
        let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        if let Err(e) = gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d) {
            let message = format!("reference at t0: {e}");
            return Outcome::Failed(*failure(FailureKind::ModelFailure, t, 1, &q, &qd, message));
        }
        for i in 0..NDOF {
            q[i] = q_d[i] + config.initial.position_error[i];
            qd[i] = qd_d[i] + config.initial.velocity_error[i];
        }
    }
    if let Err(e) = plant.start(t, gait.side(), &q, &qd) {
        return Outcome::Failed(*failure(FailureKind::ModelFailure, t, 1, &q, &qd, e));
    }
    controller.initial_state(&mut xc);
    if let Err(f) = start_step(
        plant, controller, gait, 1, t, &q, &qd, &mut xc, recording, observer,
    ) {
        return Outcome::Failed(*f);
    }
    for k in 1..=config.steps {
        let side = gait.side();
        let step_start = t;
        observer.phase_started(k, t);
        let touchdown = match plant.run_phase(Phase {
            step: k,
            t,
            q,
            qd,
            xc: &mut xc,
            controller,
            gait,
            config,
            recording,
        }) {
            Ok(td) => td,
            Err(f) => return Outcome::Failed(*f),
        };
        let pre = &touchdown.pre;
        observer.touchdown(k, pre.t);
        recording.push(pre, side, k);
        if let Some(why) = config.limits.step_too_short(gait, k, step_start, pre.t) {
            return Outcome::Failed(*failure(
                FailureKind::StepTooShort,
                pre.t,
                k,
                &pre.q,
                &pre.qd,
                why,
            ));
        }
        let impact = match plant.impact(k, side, &touchdown) {
            Ok(i) => i,
            Err(f) => return Outcome::Failed(*f),
        };
        let te = impact.t;
        let pre = &touchdown.pre;
        // the estimate the controller holds when the impact is complete (on a contact plant
        // its state advanced over the first contact step, then held)
        let mut estimate = [0.0; NPARAMS];
        let beta_hat = if controller.parameter_estimate(&xc, &mut estimate) {
            estimate
        } else {
            plant.true_masses()
        };
        let planned_start = gait.planned_step_start();
        let replan = match gait.on_impact(te, side, beta_hat, reset) {
            Ok(report) => report.mass_floored.iter().any(|f| *f),
            Err(e) => {
                let message = format!("re-planning: {e}");
                return Outcome::Failed(*failure(
                    FailureKind::ModelFailure,
                    te,
                    k,
                    &pre.q,
                    &pre.qd,
                    message,
                ));
            }
        };
        observer.impact(k, te);
        recording.result_mut().steps.push(StepRecord {
            index: k,
            side,
            start: step_start,
            planned_start,
            end: te,
            planned_end: gait.planned_step_start(),
            q_minus: pre.q,
            qd_minus: pre.qd,
            q_plus: impact.q_plus,
            qd_plus: impact.qd_plus,
            impulse: impact.impulse,
            friction_ratio: impact.friction_ratio,
            old_foot_vertical_velocity: impact.old_foot_vertical_velocity,
            touchdown_velocity: impact.touchdown_velocity,
            kinetic_energy: impact.kinetic_energy,
            beta_hat,
            planning_mass_floored: replan,
        });
        (t, q, qd) = (te, impact.q_plus, impact.qd_plus);
        if let Err(f) = start_step(
            plant,
            controller,
            gait,
            k + 1,
            t,
            &q,
            &qd,
            &mut xc,
            recording,
            observer,
        ) {
            return Outcome::Failed(*f);
        }
    }
    let last = Phase {
        step: config.steps + 1,
        t,
        q,
        qd,
        xc: &mut xc,
        controller,
        gait,
        config,
        recording,
    };
    match plant.complete(last) {
        Ok(()) => Outcome::Completed,
        Err(f) => Outcome::Failed(*f),
    }
}
