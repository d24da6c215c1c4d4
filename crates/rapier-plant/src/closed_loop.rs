//! Tier B closed loop: arcbiped's controller, gait and guard logic driving the free-root
//! [`ContactPlant`]. rapier is the plant only: the controller computes its torques from its
//! own model (`StanceModel`) and the state mapped from rapier.
//!
//! Per rapier step (control at every step, torque held over it; the controller state by
//! forward Euler, as biped-dyn's `ControlTiming::Sampled`):
//! 1. map rapier's state to (q, q̇) (stance labels), sample the gait, evaluate the controller
//!    and the setup's unmodeled term f̃ (applied to the plant as −f̃, as in biped-dyn);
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
//! 4. the impact complete, the new stance tip is held by a spherical impulse joint, the labels
//!    switch, `Gait::on_impact` re-plans with the controller's β̂, `set_mode` and
//!    `reset_at_step_start` are called with the mapped post-impact state.
//!
//! The impact comparison evaluates arcbiped's `impact_map` (true masses) at rapier's state at
//! the start of the first contact step and compares with rapier's mapped state when the contact
//! has completed the impact (and `impulse_window` steps later), and the landing impulse (from the
//! momentum balance over the contact steps) with the map's impulse.

use arc_core::control::uncertainty::{
    BaselineUnmodeled, SmoothFriction, SquareWave, SumOfTerms, UnmodeledTerm,
};
use arc_core::control::{Controller, ReferenceSample};
use biped_dyn::gait::Gait;
use biped_dyn::simulation::{
    FailureKind, ImpactReset, Outcome, Setup, SimulationFailure, SimulationResult, StepRecord,
};
use biped_dyn::{ImpactOutcome, NDOF, NPARAMS, Side, impact_map, mode_of};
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
    /// Record a row every this many rapier steps (plus pre/post-impact rows). Default 10.
    pub record_every: usize,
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
}

impl Default for WalkOptions {
    fn default() -> Self {
        Self {
            contact: ContactOptions::default(),
            unmodeled: true,
            record_every: 10,
            impulse_window: 10,
            landing_speed: 1e-2,
            landing_time_max: 1e-3,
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
    beta: [f64; NPARAMS],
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
    /// The unmodeled-term settings.
    #[error("unmodeled term: {0}")]
    Control(#[from] arc_core::control::ControlError),
}

fn unmodeled_term(setup: &Setup) -> Result<Option<Box<dyn UnmodeledTerm>>, WalkError> {
    let u = &setup.unmodeled;
    let mut terms: Vec<Box<dyn UnmodeledTerm>> = Vec::new();
    if u.baseline {
        terms.push(Box::new(BaselineUnmodeled::paper(NDOF)));
    }
    if let Some((amplitude, period)) = u.square_wave {
        terms.push(Box::new(SquareWave::new(&[amplitude; NDOF], period)?));
    }
    if let Some((coulomb, scale, viscous)) = u.friction {
        terms.push(Box::new(SmoothFriction::uniform(
            NDOF, coulomb, scale, viscous,
        )?));
    }
    Ok(match terms.len() {
        0 => None,
        _ => Some(Box::new(SumOfTerms::new(NDOF, terms)?)),
    })
}

/// The recorded rows.
struct Log {
    r: SimulationResult,
}

struct Row<'a> {
    t: f64,
    q: &'a [f64; NDOF],
    qd: &'a [f64; NDOF],
    q_d: &'a [f64; NDOF],
    qd_d: &'a [f64; NDOF],
    u: &'a [f64; NDOF],
    xc: &'a [f64],
    beta: [f64; NPARAMS],
    f_norm: f64,
    side: Side,
    step: usize,
}

impl Log {
    fn push(&mut self, row: &Row<'_>) {
        let r = &mut self.r;
        r.t.push(row.t);
        r.q.extend_from_slice(row.q);
        r.qd.extend_from_slice(row.qd);
        r.q_des.extend_from_slice(row.q_d);
        r.qd_des.extend_from_slice(row.qd_d);
        r.u.extend_from_slice(row.u);
        r.controller_state.extend_from_slice(row.xc);
        r.beta_hat.extend_from_slice(&row.beta);
        r.unmodeled_norm.push(row.f_norm);
        r.side.push(row.side);
        r.step.push(row.step);
    }
}

fn fail(
    kind: FailureKind,
    t: f64,
    step: usize,
    q: [f64; NDOF],
    qd: [f64; NDOF],
    msg: String,
) -> Outcome {
    Outcome::Failed(SimulationFailure {
        kind,
        t,
        step,
        q,
        qd,
        message: msg,
    })
}

/// Runs `setup`'s controller, gait and initial condition on the rapier contact plant for
/// `setup.simulation.steps` steps (module doc). Physical failures end the run and are its
/// outcome (fell: stance hip below `limits.min_hip_height`; step too long; step too short;
/// diverged or a model failure).
///
/// # Errors
/// Only input errors (setup, plant options).
#[allow(
    clippy::too_many_lines,
    reason = "the step loop reads best as one sequence, as biped-dyn's simulate"
)]
pub fn walk_on_rapier(setup: &Setup, options: &WalkOptions) -> Result<WalkResult, WalkError> {
    let dt = options.contact.dt;
    let mut plant = ContactPlant::new(setup.robot, options.contact)?;
    let mut controller = setup.build_controller()?;
    let mut gait: Gait = setup.build_gait()?;
    let mut reset = ImpactReset::new(setup.robot);
    let mut unmodeled = if options.unmodeled {
        unmodeled_term(setup)?
    } else {
        None
    };
    let ctrl_len = controller.state_len();
    let mut log = Log {
        r: SimulationResult::empty(
            ctrl_len,
            format!(
                "rapier3d-f64 contact plant, dt={dt:e} s, {} substep(s), {} PGS iterations",
                options.contact.substeps, options.contact.pgs_iterations
            ),
        ),
    };
    let mut out = WalkResult {
        result: log.r.clone(),
        touchdowns: Vec::new(),
        slip: Vec::new(),
        sink: Vec::new(),
        missed_anticipations: 0,
        scuff_impulse_max: 0.0,
        rapier_steps: 0,
    };
    let config = &setup.simulation;
    let period = gait.period();
    let mut t = gait.planned_step_start() + config.initial.start_phase * period;
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    let outcome = 'run: {
        if let Err(e) = gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d) {
            break 'run fail(FailureKind::ModelFailure, t, 1, q_d, qd_d, e.to_string());
        }
        let q0: [f64; NDOF] = std::array::from_fn(|i| q_d[i] + config.initial.position_error[i]);
        let qd0: [f64; NDOF] = std::array::from_fn(|i| qd_d[i] + config.initial.velocity_error[i]);
        if let Err(e) = plant.set_state(gait.side(), &q0, &qd0, &Vector3::zeros()) {
            break 'run fail(FailureKind::ModelFailure, t, 1, q0, qd0, e.to_string());
        }
        let mut xc = vec![0.0; ctrl_len];
        let mut xdot = vec![0.0; ctrl_len];
        controller.initial_state(&mut xc);
        let mut u = [0.0; NDOF];
        let mut f = [0.0; NDOF];
        let mut beta = [f64::NAN; NPARAMS];
        let start_step = |controller: &mut Box<dyn Controller>,
                          gait: &Gait,
                          t: f64,
                          q: &[f64; NDOF],
                          qd: &[f64; NDOF],
                          xc: &mut [f64]|
         -> Result<(), String> {
            let (mut a, mut b, mut c) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
            gait.sample(t, &mut a, &mut b, &mut c)
                .map_err(|e| e.to_string())?;
            controller
                .set_mode(mode_of(gait.side()))
                .map_err(|e| e.to_string())?;
            let reference = ReferenceSample {
                q: &a,
                qd: &b,
                qdd: &c,
            };
            controller
                .reset_at_step_start(t, q, qd, &reference, xc)
                .map_err(|e| e.to_string())
        };
        if let Err(e) = start_step(&mut controller, &gait, t, &q0, &qd0, &mut xc) {
            break 'run fail(FailureKind::ModelFailure, t, 1, q0, qd0, e);
        }
        let mut k = 1;
        let mut step_start = t;
        let mut n_step = 0usize;
        let mut z_prev = plant.foot_position(gait.side().other()).z;
        let (mut slip, mut sink) = (0.0_f64, 0.0_f64);
        // pending window after an impact: (record index, steps left)
        let mut window: Option<(usize, usize)> = None;
        let mut landing: Option<Landing> = None;
        let mut post_row = false;
        loop {
            // after the last impact: the post-impact row and the impulse window, then stop
            if k > config.steps && window.is_none() && !post_row {
                break 'run Outcome::Completed;
            }
            let side = plant.stance();
            let (q, qd) = match plant.state() {
                Ok(s) => s,
                Err(e) => break 'run fail(FailureKind::Diverged, t, k, q_d, qd_d, e.to_string()),
            };
            if let Err(e) = gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d) {
                break 'run fail(FailureKind::StepTooLong, t, k, q, qd, e.to_string());
            }
            let reference = ReferenceSample {
                q: &q_d,
                qd: &qd_d,
                qdd: &qdd_d,
            };
            if let Some(l) = &landing {
                // an impact in progress: the controller's output and state are held until the
                // contact has completed it, so that the controller meets the
                // impact as one instant, as in the paper's model
                u = l.u;
                xdot.fill(0.0);
            } else if let Err(e) = controller.torque(t, &q, &qd, &reference, &xc, &mut u, &mut xdot)
            {
                break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string());
            }
            if !controller.parameter_estimate(&xc, &mut beta) {
                beta = [f64::NAN; NPARAMS];
            }
            match &mut unmodeled {
                Some(term) => {
                    if let Err(e) = term.eval(t, &q, &qd, &mut f) {
                        break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string());
                    }
                }
                None => f = [0.0; NDOF],
            }
            let f_norm = f.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n_step % options.record_every == 0 || post_row {
                log.push(&Row {
                    t,
                    q: &q,
                    qd: &qd,
                    q_d: &q_d,
                    qd_d: &qd_d,
                    u: &u,
                    xc: &xc,
                    beta,
                    f_norm,
                    side,
                    step: k,
                });
                post_row = false;
            }
            // stance-foot slip against its hold anchor
            if let Some((held, anchor)) = plant.held() {
                if held == side {
                    let d = plant.foot_position(side) - anchor;
                    slip = slip.max(d.xy().norm());
                    sink = sink.max(d.z.abs());
                }
            }
            let hip = plant.hip_position(side).z - plant.foot_position(side).z;
            if hip < config.limits.min_hip_height {
                break 'run fail(
                    FailureKind::Fell,
                    t,
                    k,
                    q,
                    qd,
                    format!("stance hip at {hip:.3} m"),
                );
            }
            let tau: [f64; NDOF] = std::array::from_fn(|i| u[i] - f[i]);
            let swing = side.other();
            let z_sw = plant.foot_position(swing).z;
            let armed = t >= gait.guard_arm_time();
            let anticipate = armed && 2.0 * z_sw - z_prev < 0.0;
            // what an impact beginning in this step needs from its start: the landing foot's
            // velocity, the robot's momentum and the controller state
            let pre_contact = (anticipate && landing.is_none()).then(|| {
                (
                    plant.foot_velocity(swing),
                    plant.linear_momentum(),
                    xc.clone(),
                )
            });
            let old_anchor = plant.held();
            if anticipate {
                plant.release();
            }
            for (i, x) in xc.iter_mut().enumerate() {
                *x += dt * xdot[i];
            }
            if let Err(e) = plant.step(&tau) {
                break 'run fail(FailureKind::Diverged, t, k, q, qd, e.to_string());
            }
            t += dt;
            n_step += 1;
            out.rapier_steps += 1;
            let impulse_sw = plant.contact_impulse(swing);
            if !armed {
                out.scuff_impulse_max = out.scuff_impulse_max.max(impulse_sw.norm());
            }
            // the window of the previous impact
            if let Some((idx, left)) = window {
                let rec = &mut out.touchdowns[idx];
                rec.impulse_window += plant.contact_impulse(side)
                    + plant.hold_impulse().unwrap_or_else(Vector3::zeros);
                if left == 1 {
                    if let Ok((_, qd_w)) = plant.state() {
                        rec.qd_plus_window = qd_w;
                    }
                    window = None;
                } else {
                    window = Some((idx, left - 1));
                }
            }
            z_prev = z_sw;
            if let Some(l) = landing.as_mut() {
                l.normal_impulse += impulse_sw;
                l.old_foot_impulse += plant.contact_impulse(side);
                l.steps += 1;
            } else {
                let Some((velocity_before, momentum_before, xc_before)) = pre_contact else {
                    continue;
                };
                if impulse_sw.z <= 0.0 {
                    out.missed_anticipations += 1;
                    if let Some((held, _)) = old_anchor {
                        // re-hold the old foot where it is (it stayed on the ground while
                        // released)
                        if let Err(e) = plant.hold(held) {
                            break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string());
                        }
                    }
                    continue;
                }
                // first contact step of a touchdown on rapier
                if let Some(why) = config.limits.step_too_short(&gait, k, step_start, t) {
                    break 'run fail(FailureKind::StepTooShort, t, k, q, qd, why);
                }
                let map = match impact_map(&setup.robot, side, &q, &qd) {
                    Ok(m) => m,
                    Err(e) => {
                        break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string());
                    }
                };
                landing = Some(Landing {
                    q,
                    qd,
                    q_d,
                    qd_d,
                    u,
                    xc: xc_before,
                    beta,
                    f_norm,
                    map,
                    momentum_before,
                    normal_impulse: impulse_sw,
                    old_foot_impulse: plant.contact_impulse(side),
                    steps: 1,
                    velocity_before,
                });
            }
            // the contact has completed the impact once the foot's contact point no longer
            // approaches the ground and does not slide
            let landing_v1 = plant.foot_velocity(swing);
            let contact_velocity = plant.foot_contact_velocity(swing);
            let at_rest = contact_velocity.z >= -options.landing_speed
                && contact_velocity.xy().norm() <= options.landing_speed;
            // or once the contact has stopped pushing (the foot left the ground again)
            let released = impulse_sw.z <= 0.0;
            let Some(l) = landing.take_if(|l| {
                at_rest || released || l.steps as f64 * dt >= options.landing_time_max
            }) else {
                continue;
            };
            let old_foot_vz = plant.foot_velocity(side).z;
            let contact_duration = l.steps as f64 * dt;
            let mass = setup.robot.total_mass();
            // Δp = J_landing + J_old + (0, 0, −m g)·duration
            let contact_impulse = plant.linear_momentum() - l.momentum_before - l.old_foot_impulse
                + Vector3::new(0.0, 0.0, mass * setup.robot.gravity * contact_duration);
            if let Err(e) = plant.hold(swing) {
                break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string());
            }
            plant.set_stance(swing);
            let (q_plus, qd_plus) = match plant.state() {
                Ok(s) => s,
                Err(e) => break 'run fail(FailureKind::Diverged, t, k, q, qd, e.to_string()),
            };
            let beta_hat = if beta.iter().all(|b| b.is_finite()) {
                beta
            } else {
                setup.robot.masses
            };
            let planned_start = gait.planned_step_start();
            let replan = match gait.on_impact(t, side, beta_hat, &mut reset) {
                Ok(r) => r.mass_floored.iter().any(|x| *x),
                Err(e) => break 'run fail(FailureKind::ModelFailure, t, k, q, qd, e.to_string()),
            };
            // the pre-impact row (state, torque and controller at the start of the first
            // contact step), at the time the impact is complete
            log.push(&Row {
                t,
                q: &l.q,
                qd: &l.qd,
                q_d: &l.q_d,
                qd_d: &l.qd_d,
                u: &l.u,
                xc: &l.xc,
                beta: l.beta,
                f_norm: l.f_norm,
                side,
                step: k,
            });
            out.touchdowns.push(TouchdownRecord {
                step: k,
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
                    * setup.robot.gravity
                    * dt
                    * (l.steps + options.impulse_window) as f64,
                old_foot_vertical_velocity: old_foot_vz,
                landing_velocity: [l.velocity_before, landing_v1],
            });
            window = Some((out.touchdowns.len() - 1, options.impulse_window));
            log.r.steps.push(StepRecord {
                index: k,
                side,
                start: step_start,
                planned_start,
                end: t,
                planned_end: gait.planned_step_start(),
                q_minus: l.q,
                qd_minus: l.qd,
                q_plus,
                qd_plus,
                impulse: contact_impulse.into(),
                friction_ratio: contact_impulse.xy().norm() / contact_impulse.z,
                old_foot_vertical_velocity: old_foot_vz,
                touchdown_velocity: l.velocity_before.into(),
                kinetic_energy: [l.map.kinetic_energy_before, f64::NAN],
                beta_hat,
                planning_mass_floored: replan,
            });
            out.slip.push(slip);
            out.sink.push(sink);
            slip = 0.0;
            sink = 0.0;
            if let Err(e) = start_step(&mut controller, &gait, t, &q_plus, &qd_plus, &mut xc) {
                break 'run fail(FailureKind::ModelFailure, t, k, q_plus, qd_plus, e);
            }
            z_prev = plant.foot_position(swing.other()).z;
            step_start = t;
            k += 1;
            post_row = true;
        }
    };
    log.r.outcome = outcome;
    out.result = log.r;
    Ok(out)
}
