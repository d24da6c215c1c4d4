//! The hybrid step loop: integrate a continuous phase until touchdown (or a failure), apply the
//! impact map with the plant's true masses, relabel, re-plan the reference from the
//! controller's estimate, switch the controller's mode and reset it (corrected eq. (13)), and
//! go on until the requested number of steps is completed.
//!
//! Guards of a phase (all terminal, crossing downward):
//! - touchdown z_sw(q) = 0, armed from `Gait::guard_arm_time` (the swing foot starts on the
//!   ground, MODEL.md §3.2), located to 1e-12 s on the dense output;
//! - fall: stance hip height = `FailureLimits::min_hip_height`;
//! - scuff: z_sw = −`FailureLimits::scuff_depth` (before arming; afterwards touchdown fires
//!   first);
//!
//! The phase ends without touchdown at the end of the allowed phase range (step too long).

use arc_core::control::Controller;
use nalgebra::Vector3;
use thiserror::Error;

use super::closed_loop::{ClosedLoop, Held, Plant};
use super::config::{ControlTiming, SimulationConfig};
use super::outcome::{FailureKind, Outcome, SimulationFailure, SimulationResult, StepRecord};
use super::reset::ImpactReset;
use crate::gait::Gait;
use crate::integrator::{
    Arming, Direction, Event, Failure, IntegrateOptions, Outcome as PhaseOutcome, Recorder,
    Sampling, Stats, integrate_until_observed,
};
use crate::model::body;
use crate::{NDOF, NPARAMS, impact_map, mode_of};

/// A state component beyond this magnitude (rad, rad/s or controller state) is divergence:
/// a model failure there is reported as `FailureKind::Diverged`.
const DIVERGED_STATE: f64 = 1e6;

/// A configuration that cannot be run (an input error, raised before anything is simulated).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationSetupError {
    /// A setting is out of range.
    #[error("invalid simulation setting {what} = {value}: {requirement}")]
    InvalidSetting {
        /// The setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The requirement.
        requirement: &'static str,
    },
    /// The controller is not for 9 joints.
    #[error("controller has {0} joints, the biped 9")]
    ControllerSize(usize),
}

fn check_setting(
    what: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), SimulationSetupError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SimulationSetupError::InvalidSetting {
            what,
            value,
            requirement,
        })
    }
}

pub(crate) fn validate(config: &SimulationConfig) -> Result<(), SimulationSetupError> {
    check_setting(
        "steps",
        config.steps as f64,
        config.steps >= 1,
        "at least 1",
    )?;
    check_setting(
        "record_period",
        config.record_period,
        config.record_period > 0.0,
        "positive (s)",
    )?;
    let s0 = config.initial.start_phase;
    check_setting(
        "initial.start_phase",
        s0,
        (0.0..1.0).contains(&s0),
        "in [0, 1)",
    )?;
    for v in config
        .initial
        .position_error
        .iter()
        .chain(&config.initial.velocity_error)
    {
        check_setting("initial error", *v, true, "finite")?;
    }
    match config.integrator {
        super::IntegratorChoice::Dopri5 { rtol, atol }
        | super::IntegratorChoice::Radau5 { rtol, atol } => {
            check_setting("rtol", rtol, rtol > 0.0, "positive")?;
            check_setting("atol", atol, atol > 0.0, "positive")?;
        }
        super::IntegratorChoice::Rk4 { dt } => check_setting("dt", dt, dt > 0.0, "positive (s)")?,
    }
    if let ControlTiming::Sampled { period } = config.timing {
        check_setting("control period", period, period > 0.0, "positive (s)")?;
    }
    let l = &config.limits;
    check_setting(
        "min_hip_height",
        l.min_hip_height,
        true,
        "finite (m; a negative height never trips the fall guard)",
    )?;
    check_setting(
        "scuff_depth",
        l.scuff_depth,
        l.scuff_depth > 0.0,
        "positive (m)",
    )?;
    check_setting(
        "min_step_fraction",
        l.min_step_fraction,
        (0.0..1.0).contains(&l.min_step_fraction),
        "in [0, 1)",
    )?;
    Ok(())
}

/// Accumulates the recorded rows.
struct Log {
    result: SimulationResult,
    ctrl_len: usize,
}

impl Log {
    fn push(
        &mut self,
        cl: &mut ClosedLoop<'_>,
        t: f64,
        x: &[f64],
        held: Option<&[f64; NDOF]>,
        step: usize,
    ) -> Result<(), super::ClosedLoopError> {
        let (side, controller_beta) = (cl.side(), cl.parameter_estimate(x));
        cl.evaluate_control(t, x)?;
        let (q, rest) = x.split_at(NDOF);
        let (qd, xc) = rest.split_at(NDOF);
        cl.evaluate_unmodeled(t, q, qd)?;
        let r = &mut self.result;
        r.t.push(t);
        r.q.extend_from_slice(q);
        r.qd.extend_from_slice(qd);
        r.q_des.extend_from_slice(&cl.q_d);
        r.qd_des.extend_from_slice(&cl.qd_d);
        r.u.extend_from_slice(held.unwrap_or(&cl.u));
        r.controller_state.extend_from_slice(&xc[..self.ctrl_len]);
        r.beta_hat
            .extend_from_slice(&controller_beta.unwrap_or([f64::NAN; NPARAMS]));
        r.unmodeled_norm
            .push(cl.f_tilde.iter().map(|f| f * f).sum::<f64>().sqrt());
        r.side.push(side);
        r.step.push(step);
        Ok(())
    }
}

fn state_parts(x: &[f64]) -> ([f64; NDOF], [f64; NDOF]) {
    let mut q = [0.0; NDOF];
    let mut qd = [0.0; NDOF];
    q.copy_from_slice(&x[..NDOF]);
    qd.copy_from_slice(&x[NDOF..2 * NDOF]);
    (q, qd)
}

fn failure(
    kind: FailureKind,
    t: f64,
    step: usize,
    x: &[f64],
    message: impl Into<String>,
) -> Outcome {
    let (q, qd) = state_parts(x);
    Outcome::Failed(SimulationFailure {
        kind,
        t,
        step,
        q,
        qd,
        message: message.into(),
    })
}

fn add_stats(total: &mut Stats, s: &Stats) {
    *total += *s;
}

/// Grid times k·period in [from, to) on the global clock.
fn grid(from: f64, to: f64, period: f64) -> Vec<f64> {
    let first = (from / period).ceil() as i64;
    let last = (to / period).ceil() as i64;
    (first..last)
        .map(|k| k as f64 * period)
        .filter(|t| *t >= from && *t < to)
        .collect()
}

/// How one integration segment ended.
enum Segment {
    /// Touchdown at (t, x).
    Touchdown(f64, Vec<f64>),
    /// The run ends here.
    Stop(Outcome),
}

/// Runs the closed loop of `plant`, `controller` and `gait` for `config.steps` steps.
///
/// `gait` must be freshly started (step 1, `Gait::new`); `controller` is used from its
/// initial state. The run never panics or raises on a physical failure: it returns a
/// [`SimulationResult`] whose `outcome` says how it ended.
///
/// # Errors
/// [`SimulationSetupError`] for an invalid configuration or a controller of the wrong size.
pub fn simulate(
    plant: &mut Plant,
    controller: &mut dyn Controller,
    gait: &mut Gait,
    reset: &mut ImpactReset,
    config: &SimulationConfig,
) -> Result<SimulationResult, SimulationSetupError> {
    validate(config)?;
    if controller.ndof() != NDOF {
        return Err(SimulationSetupError::ControllerSize(controller.ndof()));
    }
    let ctrl_len = controller.state_len();
    let mut log = Log {
        result: SimulationResult::empty(ctrl_len, config.integrator.describe()),
        ctrl_len,
    };
    let outcome = run_steps(plant, controller, gait, reset, config, &mut log);
    log.result.outcome = outcome;
    Ok(log.result)
}

#[allow(
    clippy::too_many_lines,
    reason = "the step loop reads best as one sequence of phases"
)]
fn run_steps(
    plant: &mut Plant,
    controller: &mut dyn Controller,
    gait: &mut Gait,
    reset: &mut ImpactReset,
    config: &SimulationConfig,
    log: &mut Log,
) -> Outcome {
    let ctrl_len = log.ctrl_len;
    let period = gait.period();
    let t0 = gait.planned_step_start() + config.initial.start_phase * period;
    let mut x = vec![0.0; 2 * NDOF + ctrl_len];
    // initial state: reference at t0 plus the configured error
    {
        let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        if let Err(e) = gait.sample(t0, &mut q_d, &mut qd_d, &mut qdd_d) {
            return failure(
                FailureKind::ModelFailure,
                t0,
                1,
                &x,
                format!("reference at t0: {e}"),
            );
        }
        for i in 0..NDOF {
            x[i] = q_d[i] + config.initial.position_error[i];
            x[NDOF + i] = qd_d[i] + config.initial.velocity_error[i];
        }
    }
    controller.initial_state(&mut x[2 * NDOF..]);
    let mut t = t0;
    for k in 1..=config.steps {
        let side = gait.side();
        if let Err(e) = controller.set_mode(mode_of(side)) {
            return failure(
                FailureKind::ModelFailure,
                t,
                k,
                &x,
                format!("controller mode: {e}"),
            );
        }
        let options_for = |sampling: Sampling| IntegrateOptions {
            sampling,
            ..IntegrateOptions::new(config.integrator.method())
        };
        let t_arm = gait.guard_arm_time().max(t);
        let t_end = gait.planned_step_start() + gait.options().phase_range.max * period;
        let step_start = t;
        let mut foot = plant.biped(side).clone();
        let mut hip = plant.biped(side).clone();
        let mut scuff_foot = plant.biped(side).clone();
        let (min_hip, scuff_depth) = (config.limits.min_hip_height, config.limits.scuff_depth);
        let mut cl = ClosedLoop::new(plant, controller, gait);
        // step start: corrected eq. (13) resets the controller so that ξ(T_k⁺) = 0
        if let Err(e) = cl.reset_controller(t, &mut x) {
            return failure(
                FailureKind::ModelFailure,
                t,
                k,
                &x,
                format!("controller reset: {e}"),
            );
        }
        if k == 1 {
            if let Err(e) = log.push(&mut cl, t, &x, None, k) {
                return failure(FailureKind::ModelFailure, t, k, &x, e.to_string());
            }
        }
        let mut events = [
            Event::new(move |_, x: &[f64]| {
                foot.swing_foot_position(&x[..NDOF])
                    .map_or(f64::NAN, |p| p.z)
            })
            .with_direction(Direction::Down)
            .with_arming(Arming::AfterTime(t_arm)),
            Event::new(move |_, x: &[f64]| {
                hip.point_position(&x[..NDOF], body::TRUNK, &Vector3::zeros())
                    .map_or(f64::NAN, |p| p.z - min_hip)
            })
            .with_direction(Direction::Down),
            Event::new(move |_, x: &[f64]| {
                scuff_foot
                    .swing_foot_position(&x[..NDOF])
                    .map_or(f64::NAN, |p| p.z + scuff_depth)
            })
            .with_direction(Direction::Down),
        ];
        let segment_end = |from: f64| match config.timing {
            ControlTiming::Continuous => t_end,
            ControlTiming::Sampled { period } => (from + period).min(t_end),
        };
        // integrate the phase, segment by segment in sampled mode
        let touchdown = loop {
            let seg_end = segment_end(t);
            let held = match config.timing {
                ControlTiming::Continuous => None,
                ControlTiming::Sampled { .. } => {
                    cl.set_held(None);
                    if let Err(e) = cl.evaluate_control(t, &x) {
                        break Segment::Stop(failure(
                            FailureKind::ModelFailure,
                            t,
                            k,
                            &x,
                            e.to_string(),
                        ));
                    }
                    let held = Held {
                        u: cl.u,
                        state_dot: cl.state_dot.clone(),
                    };
                    let u = held.u;
                    cl.set_held(Some(held));
                    Some(u)
                }
            };
            let mut recorder = Recorder::default();
            let options = options_for(Sampling::At(grid(t, seg_end, config.record_period)));
            let run = match integrate_until_observed(
                &mut cl,
                t,
                &x,
                seg_end,
                &mut events,
                &options,
                &mut recorder,
            ) {
                Ok(run) => run,
                Err(e) => {
                    break Segment::Stop(failure(
                        FailureKind::ModelFailure,
                        t,
                        k,
                        &x,
                        format!("integrator setup: {e}"),
                    ));
                }
            };
            add_stats(&mut log.result.stats, &run.stats);
            let n = x.len();
            let recorded = recorder.t.iter().enumerate().try_for_each(|(i, ts)| {
                let xs = &recorder.x[i * n..(i + 1) * n];
                log.push(&mut cl, *ts, xs, held.as_ref(), k)
            });
            if let Err(e) = recorded {
                break Segment::Stop(failure(
                    FailureKind::ModelFailure,
                    t,
                    k,
                    &x,
                    format!("recording: {e}"),
                ));
            }
            match run.outcome {
                PhaseOutcome::Reached { t: te, x: xe } => {
                    if te >= t_end {
                        break Segment::Stop(failure(
                            FailureKind::StepTooLong,
                            te,
                            k,
                            &xe,
                            format!("no touchdown by phase {:.3}", cl.phase(te)),
                        ));
                    }
                    x = xe;
                    t = te;
                }
                PhaseOutcome::Event {
                    index: 0,
                    t: te,
                    x: xe,
                } => break Segment::Touchdown(te, xe),
                PhaseOutcome::Event {
                    index: 1,
                    t: te,
                    x: xe,
                } => {
                    break Segment::Stop(failure(
                        FailureKind::Fell,
                        te,
                        k,
                        &xe,
                        format!("stance hip below {min_hip} m"),
                    ));
                }
                PhaseOutcome::Event { t: te, x: xe, .. } => {
                    break Segment::Stop(failure(
                        FailureKind::Scuffed,
                        te,
                        k,
                        &xe,
                        format!(
                            "swing foot {scuff_depth} m below the ground before the guard armed"
                        ),
                    ));
                }
                PhaseOutcome::Failed {
                    t: te,
                    x: xe,
                    failure: f,
                } => {
                    // a model failure on a blown-up state (e.g. the controller's gain
                    // overflowing at |q| ~ 1e21 inside an RK4 stage) is divergence
                    let blown_up = xe
                        .iter()
                        .any(|v| !v.is_finite() || v.abs() > DIVERGED_STATE);
                    let kind = match f {
                        Failure::Rhs { .. } if !blown_up => FailureKind::ModelFailure,
                        _ => FailureKind::Diverged,
                    };
                    let message = match &f {
                        Failure::Rhs { source, t_eval } => format!("at t = {t_eval}: {source}"),
                        other => other.to_string(),
                    };
                    break Segment::Stop(failure(kind, te, k, &xe, message));
                }
            }
        };
        let (te, x_minus) = match touchdown {
            Segment::Touchdown(te, xe) => (te, xe),
            Segment::Stop(outcome) => return outcome,
        };
        // the pre-impact row
        let held_u = match config.timing {
            ControlTiming::Continuous => None,
            ControlTiming::Sampled { .. } => Some(cl.u),
        };
        let beta_minus = cl.parameter_estimate(&x_minus);
        if let Err(e) = log.push(&mut cl, te, &x_minus, held_u.as_ref(), k) {
            return failure(FailureKind::ModelFailure, te, k, &x_minus, e.to_string());
        }
        drop(cl);
        if let Some(why) = config.limits.step_too_short(gait, k, step_start, te) {
            return failure(FailureKind::StepTooShort, te, k, &x_minus, why);
        }
        // impact with the plant's true masses, then relabeling
        let (q_minus, qd_minus) = state_parts(&x_minus);
        let impact = match impact_map(plant.params(), side, &q_minus, &qd_minus) {
            Ok(i) => i,
            Err(e) => {
                return failure(
                    FailureKind::ModelFailure,
                    te,
                    k,
                    &x_minus,
                    format!("impact map: {e}"),
                );
            }
        };
        if !impact.validity.normal_impulse_positive() {
            return failure(
                FailureKind::InvalidImpact,
                te,
                k,
                &x_minus,
                format!(
                    "normal impulse {:.4e} N·s ≤ 0",
                    impact.validity.normal_impulse
                ),
            );
        }
        let beta_hat = beta_minus.unwrap_or(plant.params().masses);
        let planned_start = gait.planned_step_start();
        let replan = match gait.on_impact(te, side, beta_hat, reset) {
            Ok(report) => *report,
            Err(e) => {
                return failure(
                    FailureKind::ModelFailure,
                    te,
                    k,
                    &x_minus,
                    format!("re-planning: {e}"),
                );
            }
        };
        log.result.steps.push(StepRecord {
            index: k,
            side,
            start: step_start,
            planned_start,
            end: te,
            planned_end: gait.planned_step_start(),
            q_minus,
            qd_minus,
            q_plus: impact.q_plus,
            qd_plus: impact.qd_plus,
            impulse: impact.impulse.into(),
            friction_ratio: impact.validity.friction_ratio,
            old_foot_vertical_velocity: impact.validity.old_stance_foot_velocity.z,
            touchdown_velocity: impact.validity.swing_foot_velocity_before.into(),
            kinetic_energy: [impact.kinetic_energy_before, impact.kinetic_energy_after],
            beta_hat,
            planning_mass_floored: replan.mass_floored.iter().any(|f| *f),
        });
        x[..NDOF].copy_from_slice(&impact.q_plus);
        x[NDOF..2 * NDOF].copy_from_slice(&impact.qd_plus);
        x[2 * NDOF..].copy_from_slice(&x_minus[2 * NDOF..]);
        t = te;
        if k == config.steps {
            // the post-impact row of the last step, with the controller reset for the next one
            if let Err(e) = controller.set_mode(mode_of(gait.side())) {
                return failure(
                    FailureKind::ModelFailure,
                    t,
                    k,
                    &x,
                    format!("controller mode: {e}"),
                );
            }
            let mut cl = ClosedLoop::new(plant, controller, gait);
            if let Err(e) = cl.reset_controller(t, &mut x) {
                return failure(
                    FailureKind::ModelFailure,
                    t,
                    k,
                    &x,
                    format!("controller reset: {e}"),
                );
            }
            if let Err(e) = log.push(&mut cl, t, &x, None, k + 1) {
                return failure(FailureKind::ModelFailure, t, k, &x, e.to_string());
            }
            return Outcome::Completed;
        }
    }
    Outcome::Completed
}
