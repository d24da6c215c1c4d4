//! biped-dyn's own plant for the hybrid loop: each continuous phase integrated as the ODE of
//! [`ClosedLoop`] (controller inside the ODE, or sampled with a zero-order hold), the impact by
//! the rigid plastic impact map with the plant's true masses, then the legs relabeled
//! (docs/model.md §2–§3).
//!
//! Guards of a phase (all terminal, crossing downward):
//! - touchdown z_sw(q) = 0, armed from `Gait::guard_arm_time` (the swing foot starts on the
//!   ground, docs/model.md §3.2), located to 1e-12 s on the dense output;
//! - fall: stance hip height = `FailureLimits::min_hip_height`;
//! - scuff: z_sw = −`FailureLimits::scuff_depth` (before arming; afterwards touchdown fires
//!   first);
//!
//! The phase ends without touchdown at the end of the allowed phase range (step too long).
//! The step's extremes are taken at every accepted integrator step and at the recorded rows,
//! and located inside the steps on the dense output, by the closed loop while it is
//! integrated ([`ClosedLoop::track_peaks`], [`super::step_peaks`]).

use arc_core::control::Controller;
use nalgebra::Vector3;

use super::closed_loop::{ClosedLoop, ClosedLoopError, Held, Plant};
use super::config::{ControlTiming, SimulationConfig};
use super::hybrid_loop::{HybridPlant, Impact, Phase, Stop, Touchdown, failure};
use super::outcome::FailureKind;
use super::recording::Sample;
use super::run::SimulationSetupError;
use crate::gait::Gait;
use crate::integrator::{
    Arming, Direction, Event, Failure, IntegrateOptions, Observer, Outcome as PhaseOutcome,
    Sampling, integrate_until_observed,
};
use crate::model::body;
use crate::{NDOF, NPARAMS, Side, impact_map};

/// A state component beyond this magnitude (rad, rad/s or controller state) is divergence:
/// a model failure there is reported as `FailureKind::Diverged`.
const DIVERGED_STATE: f64 = 1e6;

/// The rigid plant of the hybrid loop (module doc).
pub struct RigidPlant<'a> {
    plant: &'a mut Plant,
    /// With a one-sample computation delay: the torque computed at the last sample, applied
    /// over the next period (None before the first sample).
    delayed: Option<[f64; NDOF]>,
}

impl<'a> RigidPlant<'a> {
    /// The hybrid-loop plant of `plant` (true masses, unmodeled term, sensor noise).
    pub fn new(plant: &'a mut Plant) -> Self {
        Self {
            plant,
            delayed: None,
        }
    }
}

/// The closed loop evaluated at (t, x) into a row; `held` is the torque held over a sample
/// period (sampled mode).
fn evaluate(
    cl: &mut ClosedLoop<'_>,
    t: f64,
    x: &[f64],
    held: Option<&[f64; NDOF]>,
) -> Result<Sample, ClosedLoopError> {
    let beta = cl.parameter_estimate(x);
    cl.evaluate_control(t, x)?;
    let (q, rest) = x.split_at(NDOF);
    let (qd, xc) = rest.split_at(NDOF);
    cl.evaluate_unmodeled(t, q, qd)?;
    let mut sample = Sample {
        t,
        q: [0.0; NDOF],
        qd: [0.0; NDOF],
        q_d: cl.q_d,
        qd_d: cl.qd_d,
        u: *held.unwrap_or(&cl.u),
        xc: xc.to_vec(),
        beta,
        f_norm: cl.f_tilde.iter().map(|f| f * f).sum::<f64>().sqrt(),
    };
    sample.q.copy_from_slice(q);
    sample.qd.copy_from_slice(qd);
    Ok(sample)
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

/// Keeps the requested samples of a segment (row-major, n values per sample).
#[derive(Default)]
struct Samples {
    t: Vec<f64>,
    x: Vec<f64>,
}

impl Samples {
    /// Empty, keeping the buffers.
    fn clear(&mut self) {
        self.t.clear();
        self.x.clear();
    }
}

impl Observer for Samples {
    fn sample(&mut self, t: f64, x: &[f64]) {
        self.t.push(t);
        self.x.extend_from_slice(x);
    }
}

/// How one integration segment ended.
enum Segment {
    /// Touchdown at (t, x).
    Touchdown(f64, Vec<f64>),
    /// The end of a sample period (or of the allowed phase range) at (t, x).
    Reached(f64, Vec<f64>),
}

fn segment_failure(
    outcome: PhaseOutcome<ClosedLoopError>,
    k: usize,
    limits: (f64, f64),
    steps_budget: u64,
) -> Stop {
    let (min_hip, scuff_depth) = limits;
    match outcome {
        PhaseOutcome::Event { index: 1, t, x, .. } => failure(
            FailureKind::Fell,
            t,
            k,
            &x[..NDOF],
            &x[NDOF..],
            format!("stance hip below {min_hip} m"),
        ),
        PhaseOutcome::Event { t, x, .. } => failure(
            FailureKind::Scuffed,
            t,
            k,
            &x[..NDOF],
            &x[NDOF..],
            format!("swing foot {scuff_depth} m below the ground before the guard armed"),
        ),
        PhaseOutcome::Failed { t, x, failure: f } => {
            // a model failure on a blown-up state (e.g. the controller's gain overflowing at
            // |q| ~ 1e21 inside an RK4 stage) is divergence
            let blown_up = x.iter().any(|v| !v.is_finite() || v.abs() > DIVERGED_STATE);
            let kind = match &f {
                Failure::Rhs {
                    source: ClosedLoopError::BudgetExceeded(_),
                    ..
                }
                | Failure::MaxSteps(_) => FailureKind::BudgetExceeded,
                Failure::Rhs {
                    source: ClosedLoopError::Cancelled,
                    ..
                } => FailureKind::Cancelled,
                Failure::StepSizeUnderflow { .. } => FailureKind::StepSizeUnderflow,
                Failure::Rhs { .. } if !blown_up => FailureKind::ModelFailure,
                _ => FailureKind::Diverged,
            };
            let message = match &f {
                Failure::Rhs { source, t_eval } => format!("at t = {t_eval}: {source}"),
                Failure::MaxSteps(_) => {
                    format!("integrator step budget of {steps_budget} per step exhausted")
                }
                other => other.to_string(),
            };
            failure(kind, t, k, &x[..NDOF], &x[NDOF..], message)
        }
        PhaseOutcome::Reached { t, x } => failure(
            FailureKind::ModelFailure,
            t,
            k,
            &x[..NDOF],
            &x[NDOF..],
            "segment end taken for a failure",
        ),
    }
}

impl HybridPlant for RigidPlant<'_> {
    fn describe(&self, config: &SimulationConfig) -> String {
        config.integrator.describe()
    }

    fn check(&self, _config: &SimulationConfig) -> Result<(), SimulationSetupError> {
        // the rigid plant honours every setting
        Ok(())
    }

    fn true_masses(&self) -> [f64; NPARAMS] {
        self.plant.params().masses
    }

    fn start(
        &mut self,
        _t: f64,
        _side: Side,
        _q: &[f64; NDOF],
        _qd: &[f64; NDOF],
    ) -> Result<(), String> {
        // the state lives in the loop and is handed to every phase
        Ok(())
    }

    fn sample(
        &mut self,
        controller: &mut dyn Controller,
        gait: &Gait,
        t: f64,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
        xc: &[f64],
    ) -> Result<Sample, String> {
        let x: Vec<f64> = q.iter().chain(qd).chain(xc).copied().collect();
        let mut cl = ClosedLoop::new(self.plant, controller, gait);
        evaluate(&mut cl, t, &x, None).map_err(|e| e.to_string())
    }

    #[allow(
        clippy::too_many_lines,
        reason = "the phase reads best as one sequence of segments"
    )]
    fn run_phase(&mut self, phase: Phase<'_>) -> Result<Touchdown, Stop> {
        let Phase {
            step: k,
            mut t,
            q,
            qd,
            xc,
            controller,
            gait,
            config,
            recording,
        } = phase;
        let side = gait.side();
        let period = gait.period();
        let mut x: Vec<f64> = q.iter().chain(&qd).chain(xc.iter()).copied().collect();
        let budget = config.budget;
        let options_for = |sampling: Sampling, steps_left: u64| IntegrateOptions {
            sampling,
            max_steps: steps_left,
            ..IntegrateOptions::new(budget.apply(config.integrator.method()))
        };
        let mut steps_used = 0_u64;
        let t_arm = gait.guard_arm_time().max(t);
        let t_end = gait.planned_step_start() + gait.options().phase_range.max * period;
        let mut foot = self.plant.biped(side).clone();
        let mut hip = self.plant.biped(side).clone();
        let mut scuff_foot = self.plant.biped(side).clone();
        let (min_hip, scuff_depth) = (config.limits.min_hip_height, config.limits.scuff_depth);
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
            ControlTiming::Sampled { period, .. } => (from + period).min(t_end),
        };
        let mut cl = ClosedLoop::new(self.plant, controller, gait);
        cl.limit_evaluations(budget.rhs_evals_per_step);
        let mut trace = Samples::default();
        // integrate the phase, segment by segment in sampled mode
        let (te, x_minus, held_u) = loop {
            let seg_end = segment_end(t);
            let fail_here = |x: &[f64], message: String| {
                failure(
                    FailureKind::ModelFailure,
                    t,
                    k,
                    &x[..NDOF],
                    &x[NDOF..],
                    message,
                )
            };
            let computation_delay = matches!(
                config.timing,
                ControlTiming::Sampled {
                    computation_delay: true,
                    ..
                }
            );
            let held = match config.timing.sample_spec() {
                None => None,
                Some(spec) => {
                    cl.set_held(None);
                    cl.evaluate_sample(t, &x, spec)
                        .map_err(|e| fail_here(&x, e.to_string()))?;
                    let applied = match (computation_delay, self.delayed) {
                        (true, Some(previous)) => previous,
                        _ => cl.u,
                    };
                    self.delayed = Some(cl.u);
                    let held = Held {
                        u: applied,
                        state_dot: cl.state_dot.clone(),
                    };
                    let u = held.u;
                    cl.set_held(Some(held));
                    Some(u)
                }
            };
            trace.clear();
            cl.track_peaks(t, &x)
                .map_err(|e| fail_here(&x, format!("recording: {e}")))?;
            let steps_left = budget.steps_per_step.saturating_sub(steps_used);
            let options = options_for(
                Sampling::At(grid(t, seg_end, config.record_period)),
                steps_left,
            );
            let run = integrate_until_observed(
                &mut cl,
                t,
                &x,
                seg_end,
                &mut events,
                &options,
                &mut trace,
            )
            .map_err(|e| fail_here(&x, format!("integrator setup: {e}")))?;
            recording.add_stats(&run.stats);
            steps_used += run.stats.accepted;
            let n = x.len();
            let recorded = trace.t.iter().enumerate().try_for_each(|(i, ts)| {
                let row = evaluate(&mut cl, *ts, &trace.x[i * n..(i + 1) * n], held.as_ref())?;
                recording.push(&row, side, k);
                Ok::<(), ClosedLoopError>(())
            });
            recorded.map_err(|e| fail_here(&x, format!("recording: {e}")))?;
            let peaks = cl
                .finish_peaks()
                .map_err(|e| fail_here(&x, format!("recording: {e}")))?;
            let u_peak: [f64; NDOF] = std::array::from_fn(|i| peaks[i]);
            recording.extreme(k, &u_peak, peaks[NDOF]);
            let segment = match run.outcome {
                PhaseOutcome::Reached { t: te, x: xe } => Segment::Reached(te, xe),
                PhaseOutcome::Event {
                    index: 0,
                    t: te,
                    x: xe,
                } => Segment::Touchdown(te, xe),
                other => {
                    let limits = (min_hip, scuff_depth);
                    return Err(segment_failure(other, k, limits, budget.steps_per_step));
                }
            };
            match segment {
                Segment::Touchdown(te, xe) => break (te, xe, held),
                Segment::Reached(te, xe) => {
                    if te >= t_end {
                        let message = format!("no touchdown by phase {:.3}", cl.phase(te));
                        return Err(failure(
                            FailureKind::StepTooLong,
                            te,
                            k,
                            &xe[..NDOF],
                            &xe[NDOF..],
                            message,
                        ));
                    }
                    x = xe;
                    t = te;
                }
            }
        };
        // the pre-impact row (in sampled mode with the torque held over the last period)
        let pre = evaluate(&mut cl, te, &x_minus, held_u.as_ref()).map_err(|e| {
            failure(
                FailureKind::ModelFailure,
                te,
                k,
                &x_minus[..NDOF],
                &x_minus[NDOF..],
                e.to_string(),
            )
        })?;
        xc.copy_from_slice(&x_minus[2 * NDOF..]);
        Ok(Touchdown { pre })
    }

    fn impact(&mut self, step: usize, side: Side, touchdown: &Touchdown) -> Result<Impact, Stop> {
        let pre = &touchdown.pre;
        let fail = |kind, message: String| failure(kind, pre.t, step, &pre.q, &pre.qd, message);
        // the impact with the plant's true masses, then relabeling
        let impact = impact_map(self.plant.params(), side, &pre.q, &pre.qd)
            .map_err(|e| fail(FailureKind::ModelFailure, format!("impact map: {e}")))?;
        if !impact.validity.normal_impulse_positive() {
            return Err(fail(
                FailureKind::InvalidImpact,
                format!(
                    "normal impulse {:.4e} N·s ≤ 0",
                    impact.validity.normal_impulse
                ),
            ));
        }
        Ok(Impact {
            t: pre.t,
            q_plus: impact.q_plus,
            qd_plus: impact.qd_plus,
            impulse: impact.impulse.into(),
            friction_ratio: impact.validity.friction_ratio,
            old_foot_vertical_velocity: impact.validity.old_stance_foot_velocity.z,
            touchdown_velocity: impact.validity.swing_foot_velocity_before.into(),
            kinetic_energy: [impact.kinetic_energy_before, impact.kinetic_energy_after],
        })
    }
}
