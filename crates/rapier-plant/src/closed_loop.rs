//! Tier B closed loop: arcbiped's controller, gait and guard logic driving the free-root
//! [`ContactPlant`]. rapier is the plant only: the controller computes its torques from its
//! own model (`StanceModel`) and the state mapped from rapier.
//!
//! The step sequence is biped-dyn's hybrid loop (`biped_dyn::simulation::run_hybrid`: the
//! eq. (13) reset, the phase to touchdown, the step-too-short check, re-planning from β̂, the
//! controller's mode and reset, the recording); this module is the contact plant's
//! [`HybridPlant`]: how one phase runs on rapier and how its impact happens. The setup's
//! sensor noise, unmodeled term, failure limits, steps and recording period apply as on
//! biped-dyn's plant. Settings it cannot honour are errors naming them
//! ([`SimulationSetupError::Unsupported`]): a `simulation.integrator` other than the default
//! (rapier integrates with its own scheme at its step dt), and a sampled
//! `simulation.timing.control_period` that is not a whole multiple of dt. Continuous timing
//! evaluates the controller at every rapier step (its finest time), a sampled period of m·dt
//! every m steps with the torque and the controller-state derivative held in between (the
//! samples restart at each step start, as on biped-dyn's plant). Rows are recorded at the
//! rapier step nearest each `record_period` grid time.
//!
//! Per rapier step (torque held over it; the controller state at its rate, which a sampled
//! timing's discretization sets as on biped-dyn's `ControlTiming::Sampled`; the one-sample
//! computation delay is not supported here):
//! 1. map rapier's state to (q, q̇) (stance labels), sample the gait, evaluate the controller
//!    on the noisy measurements and the setup's unmodeled term f̃ (applied to the plant as −f̃,
//!    as in biped-dyn);
//! 2. touchdown anticipation: once the guard is armed (`Gait::guard_arm_time`), if the swing
//!    tip's height extrapolated one step ahead is below 0, the stance hold is released so that
//!    the impact happens with the old stance foot free (only its unilateral ground contact), as
//!    in the paper's impact model — and the ankle torques have nothing to push against in that
//!    step, so they are not applied;
//! 3. step rapier; if the swing foot's contact carried a positive normal impulse in that step,
//!    the impact has begun (if it did not, the old foot is held again where it now is: a
//!    missed anticipation, counted). rapier's contact (restitution 0, friction) then does the
//!    impact: the steps go on, the controller's output and state held, until the foot's
//!    contact point no longer approaches the ground nor slides (`landing_speed`), or the
//!    contact stops pushing (a rebound), at most `landing_time_max`. Two or three steps at
//!    1e-5 s, during which a controller running on would react to the velocity jump with its
//!    full sliding gain and press the foot into the ground (tried: rate gaps of 0.35–1.5
//!    rad/s and twice the map's impulse).
//! 4. the impact complete (the phase's touchdown, at that time, with the pre-impact sample of
//!    the first contact step), the new stance tip is held by a spherical impulse joint and the
//!    labels switch (the plant's impact); the loop then re-plans from the controller's β̂ at
//!    the pre-impact sample and resets the controller at the mapped post-impact state.
//!
//! The impact comparison evaluates arcbiped's `impact_map` (true masses) at rapier's state at
//! the start of the first contact step and compares with rapier's mapped state when the contact
//! has completed the impact (and `impulse_window` steps later), and the landing impulse (from the
//! momentum balance over the contact steps) with the map's impulse.

use arc_core::control::uncertainty::{SensorNoise, UnmodeledTerm};
use arc_core::control::{Controller, ReferenceSample, SampleSpec};
use biped_dyn::cancel::CancelToken;
use biped_dyn::gait::Gait;
use biped_dyn::simulation::hybrid_loop::{Stop, failure};
use biped_dyn::simulation::{
    ControlTiming, EstimatedImpactMap, FailureKind, HybridPlant, Impact, IntegratorChoice,
    LoopObserver, Phase, Sample, Setup, SimulationConfig, SimulationResult, SimulationSetupError,
    Touchdown, measure, run_hybrid,
};
use biped_dyn::{ImpactOutcome, NDOF, NPARAMS, Side, impact_map};
use nalgebra::Vector3;
use thiserror::Error;

use crate::PlantError;
use crate::contact_plant::{ContactOptions, ContactPlant};

/// Settings of a Tier B run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkOptions {
    /// The contact plant (dt = control period).
    pub contact: ContactOptions,
    /// Apply the setup's unmodeled term f̃ to the plant (as biped-dyn does). Default true.
    pub unmodeled: bool,
    /// Steps after the touchdown over which the hold's impulses and the settled post-impact
    /// rates are also taken. Default 10 (0.1 ms at the default dt = 1e-5 s).
    pub impulse_window: usize,
    /// The contact has completed the impact when the landing foot's contact point approaches
    /// the ground at most this fast and slides at most this fast (m/s), or when the contact
    /// stops pushing; only then is the tip held and the controller reset. Default 1e-2
    /// (landing speeds are 0.3–0.5 m/s). Ending on a rebound, the tip is held where it is,
    /// a few µm above the ground at most.
    pub landing_speed: f64,
    /// At most this long in contact (s) before the tip is held anyway. Default 1e-3.
    pub landing_time_max: f64,
    /// Stops the run (outcome `cancelled`) once cancelled ([`biped_dyn::cancel`]): checked at
    /// every rapier step. Default None.
    pub cancel: Option<CancelToken>,
}

impl Default for WalkOptions {
    fn default() -> Self {
        Self {
            contact: ContactOptions::default(),
            unmodeled: true,
            impulse_window: 10,
            landing_speed: 1e-2,
            landing_time_max: 1e-3,
            cancel: None,
        }
    }
}

/// One touchdown on rapier against arcbiped's impact map at rapier's pre-impact state.
#[derive(Clone, Debug)]
pub struct TouchdownRecord {
    /// Step index ended by this touchdown (1-based).
    pub step: usize,
    /// The stance side before the impact.
    pub side: Side,
    /// Time at which the contact had completed the impact and the tip was held (s).
    pub t: f64,
    /// rapier's mapped state at the start of the first contact step (old labels).
    pub q_minus: [f64; NDOF],
    /// Pre-impact rates.
    pub qd_minus: [f64; NDOF],
    /// rapier's mapped rates when the contact had completed the impact (new labels).
    pub qd_plus: [f64; NDOF],
    /// rapier's mapped rates `impulse_window` steps after that (new labels, tip held).
    pub qd_plus_window: [f64; NDOF],
    /// arcbiped's rigid plastic impact map at (q⁻, q̇⁻), true masses.
    pub map: ImpactOutcome,
    /// Rapier steps the contact took to complete the impact (`WalkOptions::landing_speed`; the
    /// impact's duration is `contact_steps · dt`).
    pub contact_steps: usize,
    /// Impulse of the ground on the landing foot over the contact steps (N·s, world), from the
    /// momentum balance Δp = J_landing + J_old + (0, 0, −m g)·duration (rapier reports only the
    /// normal part of a contact impulse, so the old foot's friction, at most μ times its small
    /// normal impulse, is counted in J_landing).
    pub contact_impulse: Vector3<f64>,
    /// The normal part as rapier's contact solver reports it (N·s, world).
    pub contact_normal_impulse: Vector3<f64>,
    /// Normal contact impulse on the old stance foot over the contact steps (N·s; 0 if it
    /// lifts off).
    pub old_foot_impulse: Vector3<f64>,
    /// Landing-foot impulse over the contact steps and the window (contact, then the hold).
    pub impulse_window: Vector3<f64>,
    /// The weight impulse m g (contact steps + window)·dt included in `impulse_window` in
    /// quasi-static support (N·s, vertical), for reference.
    pub weight_impulse_window: f64,
    /// Vertical velocity of the old stance foot after the contact steps (m/s).
    pub old_foot_vertical_velocity: f64,
    /// Landing-foot velocity before the first contact step / after the last (m/s, world).
    pub landing_velocity: [Vector3<f64>; 2],
}

/// A touchdown in progress: the contact is stopping the landing foot. Holds the
/// pre-impact sample (state, reference, torque and controller state at the start of the first
/// contact step) and what the contact steps have accumulated.
struct Landing {
    q: [f64; NDOF],
    qd: [f64; NDOF],
    q_d: [f64; NDOF],
    qd_d: [f64; NDOF],
    u: [f64; NDOF],
    xc: Vec<f64>,
    beta: Option<[f64; NPARAMS]>,
    f_norm: f64,
    map: ImpactOutcome,
    momentum_before: Vector3<f64>,
    normal_impulse: Vector3<f64>,
    old_foot_impulse: Vector3<f64>,
    steps: usize,
    velocity_before: Vector3<f64>,
}

impl TouchdownRecord {
    /// max_i |q̇⁺_rapier,i − q̇⁺_map,i| when the contact had completed the impact (rad/s).
    #[must_use]
    pub fn rate_gap(&self) -> f64 {
        max_abs_diff(&self.qd_plus, &self.map.qd_plus)
    }

    /// The same `impulse_window` steps later (rad/s).
    #[must_use]
    pub fn rate_gap_window(&self) -> f64 {
        max_abs_diff(&self.qd_plus_window, &self.map.qd_plus)
    }

    /// max_i |q̇⁺_map,i|, the scale for relative statements (rad/s).
    #[must_use]
    pub fn rate_scale(&self) -> f64 {
        self.map.qd_plus.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}

fn max_abs_diff(a: &[f64; NDOF], b: &[f64; NDOF]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Everything a Tier B run produced.
#[derive(Clone, Debug)]
pub struct WalkResult {
    /// Samples and steps in biped-dyn's format (so `run_metrics` applies).
    pub result: SimulationResult,
    /// One record per touchdown.
    pub touchdowns: Vec<TouchdownRecord>,
    /// Per step: max horizontal displacement of the stance foot from its hold anchor (m).
    pub slip: Vec<f64>,
    /// Per step: max vertical displacement of the stance foot from its anchor (m).
    pub sink: Vec<f64>,
    /// Anticipated releases without a touchdown in that step (the foot was re-held).
    pub missed_anticipations: usize,
    /// Largest contact impulse on the swing foot before the guard was armed (N·s; scuffing).
    pub scuff_impulse_max: f64,
    /// rapier steps taken.
    pub rapier_steps: usize,
}

/// Why a Tier B run could not start.
#[derive(Debug, Error)]
pub enum WalkError {
    /// The setup could not be built.
    #[error("setup: {0}")]
    Setup(#[from] biped_dyn::simulation::SetupError),
    /// The plant could not be built.
    #[error("plant: {0}")]
    Plant(#[from] PlantError),
    /// A simulation setting is invalid or one the contact plant cannot honour (its message
    /// names the setting's key path).
    #[error(transparent)]
    Simulation(#[from] SimulationSetupError),
}

/// The contact plant as a [`HybridPlant`] (module doc), with what only a contact plant
/// measures.
struct ContactWalk<'s> {
    plant: ContactPlant,
    setup: &'s Setup,
    options: WalkOptions,
    unmodeled: Option<Box<dyn UnmodeledTerm>>,
    noise: Option<SensorNoise>,
    /// The extra measurements, returned with the result.
    out: WalkResult,
    /// The touchdown record still collecting its window: (index, steps left).
    window: Option<(usize, usize)>,
    /// The impact the last phase ended with, until the plant applies it.
    landing: Option<Landing>,
    /// The swing tip's height one rapier step ago (m), for the touchdown anticipation.
    z_prev: f64,
    /// The stance foot's largest slip and sink from its anchor in this step (m).
    slip: f64,
    sink: f64,
}

/// The closed loop evaluated at one rapier instant.
struct Evaluation {
    q_d: [f64; NDOF],
    qd_d: [f64; NDOF],
    qdd_d: [f64; NDOF],
    f: [f64; NDOF],
}

/// Controller evaluations per control sample: 1 for continuous timing (every rapier step),
/// m for a sampled period m·dt (`None` if the period is not a whole multiple of dt).
fn steps_per_sample(timing: ControlTiming, dt: f64) -> Option<usize> {
    match timing {
        ControlTiming::Continuous => Some(1),
        ControlTiming::Sampled { period, .. } => {
            let m = (period / dt).round();
            let whole = m >= 1.0 && (period / dt - m).abs() <= 1e-9 * m;
            whole.then_some(m as usize)
        }
    }
}

/// The sampled-data evaluation of a sampled timing at its realised period (None: continuous).
fn sample_spec(timing: ControlTiming, period: f64) -> Option<SampleSpec> {
    timing
        .sample_spec()
        .map(|spec| SampleSpec { period, ..spec })
}

impl ContactWalk<'_> {
    /// The reference at t and the plant's unmodeled term at (t, q, q̇).
    fn reference_and_unmodeled(
        &mut self,
        gait: &Gait,
        t: f64,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
    ) -> Result<Evaluation, String> {
        let mut e = Evaluation {
            q_d: [0.0; NDOF],
            qd_d: [0.0; NDOF],
            qdd_d: [0.0; NDOF],
            f: [0.0; NDOF],
        };
        gait.sample(t, &mut e.q_d, &mut e.qd_d, &mut e.qdd_d)
            .map_err(|err| err.to_string())?;
        if let Some(term) = &mut self.unmodeled {
            term.eval(t, q, qd, &mut e.f)
                .map_err(|err| err.to_string())?;
        }
        Ok(e)
    }

    /// The controller's torque and state derivative from the measurements at t (`sample`:
    /// the sampled-data evaluation of a sampled timing, whose state rate is the mean over the
    /// period).
    #[allow(
        clippy::too_many_arguments,
        reason = "the controller's full input, named"
    )]
    fn control(
        &self,
        controller: &mut dyn Controller,
        e: &Evaluation,
        sample: Option<SampleSpec>,
        t: f64,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
        xc: &[f64],
        u: &mut [f64; NDOF],
        xdot: &mut [f64],
    ) -> Result<(), String> {
        let mut measured = [0.0; 2 * NDOF];
        measure(self.noise.as_ref(), t, q, qd, &mut measured).map_err(|err| err.to_string())?;
        let reference = ReferenceSample {
            q: &e.q_d,
            qd: &e.qd_d,
            qdd: &e.qdd_d,
        };
        let (q_m, qd_m) = measured.split_at(NDOF);
        match sample {
            None => controller.torque(t, q_m, qd_m, &reference, xc, u, xdot),
            Some(spec) => controller.sample(t, q_m, qd_m, &reference, spec, xc, u, xdot),
        }
        .map_err(|err| err.to_string())
    }

    /// The rapier steps of one phase up to its touchdown; with `until_window_done` (after the
    /// last impact) only until the window of the last touchdown is complete (None).
    #[allow(
        clippy::too_many_lines,
        reason = "one rapier step reads best as one sequence"
    )]
    fn steps(
        &mut self,
        phase: Phase<'_>,
        until_window_done: bool,
    ) -> Result<Option<Touchdown>, Stop> {
        let Phase {
            step: k,
            mut t,
            xc,
            controller,
            gait,
            config,
            recording,
            ..
        } = phase;
        let dt = self.options.contact.dt;
        let per_sample = steps_per_sample(config.timing, dt).unwrap_or(1);
        let record_period = config.record_period;
        let next_grid = |after: f64| ((after / record_period).floor() + 1.0) * record_period;
        let mut next_record = next_grid(t + 0.5 * dt);
        let mut u = [0.0; NDOF];
        let mut xdot = vec![0.0; xc.len()];
        let mut since_sample = 0_usize;
        let mut rapier_steps = 0_u64;
        loop {
            if until_window_done && self.window.is_none() {
                return Ok(None);
            }
            if self.options.cancel.is_some_and(|c| c.is_cancelled()) {
                let (q, qd) = self.plant.state().unwrap_or(([0.0; NDOF], [0.0; NDOF]));
                let message = "cancelled".to_owned();
                return Err(failure(FailureKind::Cancelled, t, k, &q, &qd, message));
            }
            rapier_steps += 1;
            if rapier_steps > config.budget.steps_per_step {
                let (q, qd) = self.plant.state().unwrap_or(([0.0; NDOF], [0.0; NDOF]));
                let message = format!(
                    "budget exceeded: more than simulation.budget.steps_per_step = {} rapier \
                     steps in this phase",
                    config.budget.steps_per_step
                );
                return Err(failure(FailureKind::BudgetExceeded, t, k, &q, &qd, message));
            }
            let side = self.plant.stance();
            let (q, qd) = self.plant.state().map_err(|e| {
                failure(
                    FailureKind::Diverged,
                    t,
                    k,
                    &[0.0; NDOF],
                    &[0.0; NDOF],
                    e.to_string(),
                )
            })?;
            let e = self
                .reference_and_unmodeled(gait, t, &q, &qd)
                .map_err(|m| failure(FailureKind::StepTooLong, t, k, &q, &qd, m))?;
            if let Some(l) = &self.landing {
                // an impact in progress: the controller's output and state are held until the
                // contact has completed it, so that the controller meets the impact as one
                // instant, as in the paper's model
                u = l.u;
                xdot.fill(0.0);
            } else if since_sample % per_sample == 0 {
                let spec = sample_spec(config.timing, per_sample as f64 * dt);
                self.control(controller, &e, spec, t, &q, &qd, xc, &mut u, &mut xdot)
                    .map_err(|m| failure(FailureKind::ModelFailure, t, k, &q, &qd, m))?;
            }
            since_sample += 1;
            let mut b = [0.0; NPARAMS];
            let beta = controller.parameter_estimate(xc, &mut b).then_some(b);
            let f_norm = e.f.iter().map(|x| x * x).sum::<f64>().sqrt();
            let sample = || Sample {
                t,
                q,
                qd,
                q_d: e.q_d,
                qd_d: e.qd_d,
                u,
                xc: xc.to_vec(),
                beta,
                f_norm,
            };
            if t + 0.5 * dt >= next_record {
                recording.push(&sample(), side, k);
                while next_record <= t + 0.5 * dt {
                    next_record += record_period;
                }
            } else {
                recording.extreme(k, &u, f_norm);
            }
            // stance-foot slip against its hold anchor
            if let Some((held, anchor)) = self.plant.held() {
                if held == side {
                    let d = self.plant.foot_position(side) - anchor;
                    self.slip = self.slip.max(d.xy().norm());
                    self.sink = self.sink.max(d.z.abs());
                }
            }
            let hip = self.plant.hip_position(side).z - self.plant.foot_position(side).z;
            if hip < config.limits.min_hip_height {
                let message = format!("stance hip at {hip:.3} m");
                return Err(failure(FailureKind::Fell, t, k, &q, &qd, message));
            }
            let tau: [f64; NDOF] = std::array::from_fn(|i| u[i] - e.f[i]);
            let swing = side.other();
            let z_sw = self.plant.foot_position(swing).z;
            let armed = t >= gait.guard_arm_time();
            if !armed && z_sw < -config.limits.scuff_depth {
                let message = format!(
                    "swing foot {} m below the ground before the guard armed",
                    config.limits.scuff_depth
                );
                return Err(failure(FailureKind::Scuffed, t, k, &q, &qd, message));
            }
            let anticipate = !until_window_done && armed && 2.0 * z_sw - self.z_prev < 0.0;
            // what an impact beginning in this step needs from its start: the landing foot's
            // velocity, the robot's momentum and the controller state
            let pre_contact = (anticipate && self.landing.is_none()).then(|| {
                (
                    self.plant.foot_velocity(swing),
                    self.plant.linear_momentum(),
                    xc.to_vec(),
                )
            });
            let old_anchor = self.plant.held();
            if anticipate {
                self.plant.release();
            }
            for (x, d) in xc.iter_mut().zip(&xdot) {
                *x += dt * d;
            }
            self.plant
                .step(&tau)
                .map_err(|err| failure(FailureKind::Diverged, t, k, &q, &qd, err.to_string()))?;
            t += dt;
            self.out.rapier_steps += 1;
            let impulse_sw = self.plant.contact_impulse(swing);
            if !armed {
                self.out.scuff_impulse_max = self.out.scuff_impulse_max.max(impulse_sw.norm());
            }
            // the window of the previous impact
            if let Some((idx, left)) = self.window {
                let rec = &mut self.out.touchdowns[idx];
                rec.impulse_window += self.plant.contact_impulse(side)
                    + self.plant.hold_impulse().unwrap_or_else(Vector3::zeros);
                if left == 1 {
                    if let Ok((_, qd_w)) = self.plant.state() {
                        rec.qd_plus_window = qd_w;
                    }
                    self.window = None;
                } else {
                    self.window = Some((idx, left - 1));
                }
            }
            self.z_prev = z_sw;
            if let Some(l) = self.landing.as_mut() {
                l.normal_impulse += impulse_sw;
                l.old_foot_impulse += self.plant.contact_impulse(side);
                l.steps += 1;
            } else {
                let Some((velocity_before, momentum_before, xc_before)) = pre_contact else {
                    continue;
                };
                if impulse_sw.z <= 0.0 {
                    self.out.missed_anticipations += 1;
                    if let Some((held, _)) = old_anchor {
                        // re-hold the old foot where it is (it stayed on the ground while
                        // released)
                        self.plant.hold(held).map_err(|err| {
                            failure(FailureKind::ModelFailure, t, k, &q, &qd, err.to_string())
                        })?;
                    }
                    continue;
                }
                // first contact step of a touchdown on rapier
                let map = impact_map(&self.setup.robot, side, &q, &qd).map_err(|err| {
                    failure(FailureKind::ModelFailure, t, k, &q, &qd, err.to_string())
                })?;
                self.landing = Some(Landing {
                    q,
                    qd,
                    q_d: e.q_d,
                    qd_d: e.qd_d,
                    u,
                    xc: xc_before,
                    beta,
                    f_norm,
                    map,
                    momentum_before,
                    normal_impulse: impulse_sw,
                    old_foot_impulse: self.plant.contact_impulse(side),
                    steps: 1,
                    velocity_before,
                });
            }
            // the contact has completed the impact once the foot's contact point no longer
            // approaches the ground and does not slide
            let contact_velocity = self.plant.foot_contact_velocity(swing);
            let at_rest = contact_velocity.z >= -self.options.landing_speed
                && contact_velocity.xy().norm() <= self.options.landing_speed;
            // or once the contact has stopped pushing (the foot left the ground again)
            let released = impulse_sw.z <= 0.0;
            let Some(l) = &self.landing else { continue };
            if at_rest || released || l.steps as f64 * dt >= self.options.landing_time_max {
                // the pre-impact sample (state, torque and controller at the start of the
                // first contact step), at the time the impact is complete
                let pre = Sample {
                    t,
                    q: l.q,
                    qd: l.qd,
                    q_d: l.q_d,
                    qd_d: l.qd_d,
                    u: l.u,
                    xc: l.xc.clone(),
                    beta: l.beta,
                    f_norm: l.f_norm,
                };
                return Ok(Some(Touchdown { pre }));
            }
        }
    }
}

impl HybridPlant for ContactWalk<'_> {
    fn describe(&self, _config: &SimulationConfig) -> String {
        let c = &self.options.contact;
        format!(
            "rapier3d-f64 contact plant, dt={:e} s, {} substep(s), {} PGS iterations",
            c.dt, c.substeps, c.pgs_iterations
        )
    }

    fn check(&self, config: &SimulationConfig) -> Result<(), SimulationSetupError> {
        let dt = self.options.contact.dt;
        if config.integrator != IntegratorChoice::default() {
            return Err(SimulationSetupError::Unsupported {
                key: "simulation.integrator",
                reason: format!(
                    "the rapier plant integrates with rapier's own scheme at its step \
                     dt = {dt:e} s, not with {}; leave the integrator at its default",
                    config.integrator.describe()
                ),
            });
        }
        if let ControlTiming::Sampled {
            computation_delay: true,
            ..
        } = config.timing
        {
            return Err(SimulationSetupError::Unsupported {
                key: "simulation.timing.computation_delay",
                reason: "the rapier plant applies each sample's torque at once".into(),
            });
        }
        if let ControlTiming::Sampled { period, .. } = config.timing {
            if steps_per_sample(config.timing, dt).is_none() {
                return Err(SimulationSetupError::Unsupported {
                    key: "simulation.timing.control_period",
                    reason: format!(
                        "the rapier plant samples the controller at whole multiples of its \
                         step dt = {dt:e} s, got {period:e} s"
                    ),
                });
            }
        }
        Ok(())
    }

    fn true_masses(&self) -> [f64; NPARAMS] {
        self.setup.robot.masses
    }

    fn start(
        &mut self,
        _t: f64,
        side: Side,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
    ) -> Result<(), String> {
        self.plant
            .set_state(side, q, qd, &Vector3::zeros())
            .map_err(|e| e.to_string())?;
        self.z_prev = self.plant.foot_position(side.other()).z;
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
        let e = self.reference_and_unmodeled(gait, t, q, qd)?;
        let mut u = [0.0; NDOF];
        let mut xdot = vec![0.0; xc.len()];
        self.control(controller, &e, None, t, q, qd, xc, &mut u, &mut xdot)?;
        let mut b = [0.0; NPARAMS];
        Ok(Sample {
            t,
            q: *q,
            qd: *qd,
            q_d: e.q_d,
            qd_d: e.qd_d,
            u,
            xc: xc.to_vec(),
            beta: controller.parameter_estimate(xc, &mut b).then_some(b),
            f_norm: e.f.iter().map(|x| x * x).sum::<f64>().sqrt(),
        })
    }

    fn run_phase(&mut self, phase: Phase<'_>) -> Result<Touchdown, Stop> {
        let (t, step) = (phase.t, phase.step);
        self.steps(phase, false)?.ok_or_else(|| {
            let message = "the phase ended without a touchdown";
            failure(
                FailureKind::ModelFailure,
                t,
                step,
                &[0.0; NDOF],
                &[0.0; NDOF],
                message,
            )
        })
    }

    fn impact(&mut self, step: usize, side: Side, touchdown: &Touchdown) -> Result<Impact, Stop> {
        let pre = &touchdown.pre;
        let t = pre.t;
        let Some(l) = self.landing.take() else {
            let message = "impact without a touchdown in progress";
            return Err(failure(
                FailureKind::ModelFailure,
                t,
                step,
                &pre.q,
                &pre.qd,
                message,
            ));
        };
        let swing = side.other();
        let dt = self.options.contact.dt;
        let landing_v1 = self.plant.foot_velocity(swing);
        let old_foot_vz = self.plant.foot_velocity(side).z;
        let contact_duration = l.steps as f64 * dt;
        let params = &self.setup.robot;
        let mass = params.total_mass();
        // Δp = J_landing + J_old + (0, 0, −m g)·duration
        let contact_impulse = self.plant.linear_momentum() - l.momentum_before - l.old_foot_impulse
            + Vector3::new(0.0, 0.0, mass * params.gravity * contact_duration);
        self.plant.hold(swing).map_err(|e| {
            failure(
                FailureKind::ModelFailure,
                t,
                step,
                &l.q,
                &l.qd,
                e.to_string(),
            )
        })?;
        self.plant.set_stance(swing);
        let (q_plus, qd_plus) = self
            .plant
            .state()
            .map_err(|e| failure(FailureKind::Diverged, t, step, &l.q, &l.qd, e.to_string()))?;
        self.out.touchdowns.push(TouchdownRecord {
            step,
            side,
            t,
            q_minus: l.q,
            qd_minus: l.qd,
            qd_plus,
            qd_plus_window: qd_plus,
            map: l.map,
            contact_steps: l.steps,
            contact_impulse,
            contact_normal_impulse: l.normal_impulse,
            old_foot_impulse: l.old_foot_impulse,
            impulse_window: contact_impulse,
            weight_impulse_window: mass
                * params.gravity
                * dt
                * (l.steps + self.options.impulse_window) as f64,
            old_foot_vertical_velocity: old_foot_vz,
            landing_velocity: [l.velocity_before, landing_v1],
        });
        self.window = Some((self.out.touchdowns.len() - 1, self.options.impulse_window));
        self.out.slip.push(self.slip);
        self.out.sink.push(self.sink);
        self.slip = 0.0;
        self.sink = 0.0;
        self.z_prev = self.plant.foot_position(swing.other()).z;
        Ok(Impact {
            t,
            q_plus,
            qd_plus,
            impulse: contact_impulse.into(),
            friction_ratio: contact_impulse.xy().norm() / contact_impulse.z,
            old_foot_vertical_velocity: old_foot_vz,
            touchdown_velocity: l.velocity_before.into(),
            kinetic_energy: [l.map.kinetic_energy_before, f64::NAN],
        })
    }

    fn complete(&mut self, phase: Phase<'_>) -> Result<(), Stop> {
        self.steps(phase, true).map(|_| ())
    }
}

/// Runs `setup`'s controller, gait, initial condition, noise, unmodeled term, limits and
/// recording on the rapier contact plant for `setup.simulation.steps` steps, through
/// biped-dyn's hybrid loop (module doc). Physical failures end the run and are its outcome.
///
/// # Errors
/// Only input errors (setup, plant options, a setting the contact plant cannot honour).
pub fn walk_on_rapier(setup: &Setup, options: &WalkOptions) -> Result<WalkResult, WalkError> {
    walk_on_rapier_observed(setup, options, &mut ())
}

/// [`walk_on_rapier`] with an observer of the hybrid loop's step sequence.
///
/// # Errors
/// As [`walk_on_rapier`].
pub fn walk_on_rapier_observed(
    setup: &Setup,
    options: &WalkOptions,
    observer: &mut dyn LoopObserver,
) -> Result<WalkResult, WalkError> {
    let mut controller = setup.build_controller()?;
    let mut gait: Gait = setup.build_gait()?;
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let unmodeled = if options.unmodeled {
        setup.build_unmodeled()?
    } else {
        None
    };
    let mut walk = ContactWalk {
        plant: ContactPlant::new(setup.robot, options.contact)?,
        setup,
        options: *options,
        unmodeled,
        noise: setup.build_noise()?,
        out: WalkResult {
            result: SimulationResult::empty(0, String::new()),
            touchdowns: Vec::new(),
            slip: Vec::new(),
            sink: Vec::new(),
            missed_anticipations: 0,
            scuff_impulse_max: 0.0,
            rapier_steps: 0,
        },
        window: None,
        landing: None,
        z_prev: 0.0,
        slip: 0.0,
        sink: 0.0,
    };
    let result = run_hybrid(
        &mut walk,
        controller.as_mut(),
        &mut gait,
        &mut reset,
        &setup.simulation,
        observer,
    )?;
    Ok(WalkResult { result, ..walk.out })
}
