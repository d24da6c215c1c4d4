//! One continuous phase of the closed loop as an ODE ẋ = f(t, x), x = [q (9); q̇ (9); x_ctrl]:
//!
//!   q_d, q̇_d, q̈_d = gait(t);  (q_m, q̇_m) = (q, q̇) + sensor noise(t)
//!   u, ẋ_ctrl = controller(t, q_m, q̇_m, reference, x_ctrl)       (or held, sampled mode)
//!   M(q; β) q̈ + C(q, q̇; β) q̇ + G(q; β) + f̃(t, q, q̇) = u         (paper eq. (1), B_u = I)
//!
//! with the plant's true masses β. The controller sees only (possibly noisy) measurements
//! and its own model; f̃ acts on the plant only.
//!
//! The zero-order-held noise jumps at its sample instants t_k = k·Δ, the square-wave
//! disturbance at its switches: they are the ODE's breakpoints
//! ([`OdeSystem::next_breakpoint`]). The adaptive integrators step onto each of them and
//! integrate every piece between two with its noise sample and sign held, including at the
//! piece's end ([`OdeSystem::enter_piece`]), so that the rhs is smooth inside every step;
//! outside such a driver (rows, RK4) both are the pure functions of t of `noise.rs` and
//! `square_wave.rs`.
//!
//! While a phase is integrated the closed loop also follows the largest |u_i| and ‖f̃‖ of
//! the phase ([`ClosedLoop::track_peaks`]): at every accepted step end
//! ([`OdeSystem::accepted_step`]) and inside the steps (`step_peaks.rs`).

use arc_core::DynamicsError;
use arc_core::control::uncertainty::{SensorNoise, UnmodeledTerm};
use arc_core::control::{ControlError, Controller, ReferenceSample, SampleSpec};
use thiserror::Error;

use super::step_peaks::StepPeaks;
use crate::cancel::CancelToken;
use crate::gait::{Gait, GaitError};
use crate::integrator::OdeSystem;
use crate::{Biped, BipedParams, NDOF, Side};

/// The channels of a phase's extremes: |u_i| of the applied torque (9), then ‖f̃‖.
pub(crate) const EXTREME_CHANNELS: usize = NDOF + 1;

/// Why the right-hand side could not be evaluated.
#[derive(Debug, Error)]
pub enum ClosedLoopError {
    /// The controller failed.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// The reference could not be sampled (e.g. the phase left its allowed range).
    #[error("reference: {0}")]
    Gait(#[from] GaitError),
    /// The plant dynamics failed (non-finite state, singular M).
    #[error("plant: {0}")]
    Dynamics(#[from] DynamicsError),
    /// The phase used up its right-hand-side evaluations (`simulation.budget`).
    #[error("right-hand-side evaluation budget of {0} per step exhausted")]
    BudgetExceeded(u64),
    /// The run was cancelled ([`crate::cancel`]).
    #[error("cancelled")]
    Cancelled,
}

/// The controller's measurements at t: (q, q̇) + η(t) with the sensor noise η, then rounded
/// to the encoder resolutions when the sensor model has them (none: exact), into `measured`
/// (18: q then q̇). Every plant measures through this function.
///
/// # Errors
/// The noise could not be evaluated (non-finite t).
pub fn measure(
    noise: Option<&SensorNoise>,
    t: f64,
    q: &[f64],
    qd: &[f64],
    measured: &mut [f64; 2 * NDOF],
) -> Result<(), ControlError> {
    measure_sample(noise, t, None, q, qd, measured)
}

/// [`measure`] with the noise of sample `held` (the piece's, see the module doc) instead of
/// the sample of t when given.
fn measure_sample(
    noise: Option<&SensorNoise>,
    t: f64,
    held: Option<i64>,
    q: &[f64],
    qd: &[f64],
    measured: &mut [f64; 2 * NDOF],
) -> Result<(), ControlError> {
    measured[..NDOF].copy_from_slice(q);
    measured[NDOF..].copy_from_slice(qd);
    if let Some(noise) = noise {
        let mut eta = [0.0; 2 * NDOF];
        match held {
            Some(k) => noise.eval_sample(k, &mut eta)?,
            None => noise.eval(t, &mut eta)?,
        }
        for (m, e) in measured.iter_mut().zip(eta) {
            *m += e;
        }
        noise.quantize(measured)?;
    }
    Ok(())
}

/// The simulated robot: true masses, dynamics of both stance sides, unmodeled term, noise.
pub struct Plant {
    params: BipedParams,
    bipeds: [Biped; 2],
    unmodeled: Option<Box<dyn UnmodeledTerm>>,
    noise: Option<SensorNoise>,
    cancel: Option<CancelToken>,
}

impl Plant {
    /// The plant with true parameters `params`, an optional unmodeled term f̃ (9) and optional
    /// sensor noise (18 channels: q then q̇).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] for invalid parameters; a dimension error when f̃
    /// is not for 9 joints or the noise does not have 18 channels.
    pub fn new(
        params: BipedParams,
        unmodeled: Option<Box<dyn UnmodeledTerm>>,
        noise: Option<SensorNoise>,
    ) -> Result<Self, DynamicsError> {
        if let Some(term) = &unmodeled {
            if term.ndof() != NDOF {
                return Err(DynamicsError::DimensionMismatch {
                    what: "unmodeled term joints",
                    expected: NDOF.to_string(),
                    got: term.ndof().to_string(),
                });
            }
        }
        if let Some(n) = &noise {
            if n.channels() != 2 * NDOF {
                return Err(DynamicsError::DimensionMismatch {
                    what: "sensor noise channels (q then qd)",
                    expected: (2 * NDOF).to_string(),
                    got: n.channels().to_string(),
                });
            }
        }
        Ok(Self {
            params,
            bipeds: [
                Biped::new(params, Side::Left)?,
                Biped::new(params, Side::Right)?,
            ],
            unmodeled,
            noise,
            cancel: None,
        })
    }

    /// Stops every closed loop of this plant once `cancel` is cancelled (the right-hand
    /// side then fails with [`ClosedLoopError::Cancelled`]).
    pub fn set_cancel(&mut self, cancel: CancelToken) {
        self.cancel = Some(cancel);
    }

    /// The true parameters.
    #[must_use]
    pub fn params(&self) -> &BipedParams {
        &self.params
    }

    /// The plant's dynamics for a stance side.
    pub fn biped(&mut self, side: Side) -> &mut Biped {
        &mut self.bipeds[crate::mode_of(side)]
    }

    /// The a-priori bound of ‖f̃‖ (None: no term or an unbounded one).
    #[must_use]
    pub fn unmodeled_bound(&self) -> Option<f64> {
        self.unmodeled
            .as_ref()
            .map_or(Some(0.0), |t| t.norm_bound())
    }
}

/// The torque and controller-state derivative held over a sample period (sampled mode).
#[derive(Clone, Debug)]
pub(crate) struct Held {
    pub(crate) u: [f64; NDOF],
    pub(crate) state_dot: Vec<f64>,
}

/// The closed loop of one continuous phase (stance side fixed).
pub struct ClosedLoop<'a> {
    plant: &'a mut Plant,
    controller: &'a mut dyn Controller,
    gait: &'a Gait,
    side: Side,
    held: Option<Held>,
    // the noise sample of the piece the integrator is in (None: the sample of t)
    piece_noise_sample: Option<i64>,
    // evaluations left in this phase's budget
    rhs_left: u64,
    rhs_budget: u64,
    // scratch, overwritten by every evaluation
    pub(crate) q_d: [f64; NDOF],
    pub(crate) qd_d: [f64; NDOF],
    pub(crate) qdd_d: [f64; NDOF],
    pub(crate) u: [f64; NDOF],
    pub(crate) f_tilde: [f64; NDOF],
    pub(crate) state_dot: Vec<f64>,
    measured: [f64; 2 * NDOF],
    tau: [f64; NDOF],
    // the phase's extremes: followed while `tracking`, the first failure kept
    peaks: StepPeaks<EXTREME_CHANNELS>,
    tracking: bool,
    peaks_error: Option<ClosedLoopError>,
    peak_x: Vec<f64>,
    // the last accepted step end (t, x), for a jump of the channels there
    last_end: Option<f64>,
    last_x: Vec<f64>,
}

impl<'a> ClosedLoop<'a> {
    /// The closed loop for the active step of `gait` (stance side `gait.side()`).
    pub fn new(plant: &'a mut Plant, controller: &'a mut dyn Controller, gait: &'a Gait) -> Self {
        let m = controller.state_len();
        Self {
            side: gait.side(),
            plant,
            controller,
            gait,
            held: None,
            piece_noise_sample: None,
            rhs_left: u64::MAX,
            rhs_budget: u64::MAX,
            q_d: [0.0; NDOF],
            qd_d: [0.0; NDOF],
            qdd_d: [0.0; NDOF],
            u: [0.0; NDOF],
            f_tilde: [0.0; NDOF],
            state_dot: vec![0.0; m],
            measured: [0.0; 2 * NDOF],
            tau: [0.0; NDOF],
            peaks: StepPeaks::default(),
            tracking: false,
            peaks_error: None,
            peak_x: vec![0.0; 2 * NDOF + m],
            last_end: None,
            last_x: vec![0.0; 2 * NDOF + m],
        }
    }

    /// The stance side of this phase.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// The phase s of the active step at time t.
    #[must_use]
    pub fn phase(&self, t: f64) -> f64 {
        self.gait.phase(t)
    }

    /// The controller's parameter estimate β̂_π in state x (None if it holds none).
    #[must_use]
    pub fn parameter_estimate(&self, x: &[f64]) -> Option<[f64; crate::NPARAMS]> {
        let mut b = [0.0; crate::NPARAMS];
        self.controller
            .parameter_estimate(&x[2 * NDOF..], &mut b)
            .then_some(b)
    }

    /// State length 18 + controller state.
    #[must_use]
    pub fn state_len(&self) -> usize {
        2 * NDOF + self.state_dot.len()
    }

    /// Limits the right-hand-side evaluations of this closed loop to `evals` (the phase's
    /// budget): [`OdeSystem::rhs`] then fails with [`ClosedLoopError::BudgetExceeded`].
    pub fn limit_evaluations(&mut self, evals: u64) {
        self.rhs_left = evals;
        self.rhs_budget = evals;
    }

    /// Holds (u, ẋ_ctrl) constant from now on (sampled mode), or releases the hold.
    pub(crate) fn set_held(&mut self, held: Option<Held>) {
        self.held = held;
    }

    /// Evaluates the reference and the controller at (t, x) into the scratch fields
    /// (q_d, q̇_d, q̈_d, u, ẋ_ctrl), ignoring any hold; the noise is the sample of t.
    ///
    /// # Errors
    /// The reference or the controller failed.
    pub fn evaluate_control(&mut self, t: f64, x: &[f64]) -> Result<(), ClosedLoopError> {
        self.evaluate_control_with(t, None, x)
    }

    /// [`ClosedLoop::evaluate_control`] with the noise of sample `noise_sample` when given.
    fn evaluate_control_with(
        &mut self,
        t: f64,
        noise_sample: Option<i64>,
        x: &[f64],
    ) -> Result<(), ClosedLoopError> {
        self.gait
            .sample(t, &mut self.q_d, &mut self.qd_d, &mut self.qdd_d)?;
        let (q, rest) = x.split_at(NDOF);
        let (qd, xc) = rest.split_at(NDOF);
        let noise = self.plant.noise.as_ref();
        measure_sample(noise, t, noise_sample, q, qd, &mut self.measured)?;
        let reference = ReferenceSample {
            q: &self.q_d,
            qd: &self.qd_d,
            qdd: &self.qdd_d,
        };
        let (q_m, qd_m) = self.measured.split_at(NDOF);
        self.controller.torque(
            t,
            q_m,
            qd_m,
            &reference,
            xc,
            &mut self.u,
            &mut self.state_dot,
        )?;
        Ok(())
    }

    /// The controller's sampled-data evaluation at (t, x) for `sample` (period and
    /// discretization) into the scratch fields: q_d, q̇_d, q̈_d, the torque to hold in `u` and
    /// the controller state's mean rate over the period in `state_dot`.
    ///
    /// # Errors
    /// The reference or the controller failed.
    pub fn evaluate_sample(
        &mut self,
        t: f64,
        x: &[f64],
        sample: SampleSpec,
    ) -> Result<(), ClosedLoopError> {
        self.gait
            .sample(t, &mut self.q_d, &mut self.qd_d, &mut self.qdd_d)?;
        let (q, rest) = x.split_at(NDOF);
        let (qd, xc) = rest.split_at(NDOF);
        measure(self.plant.noise.as_ref(), t, q, qd, &mut self.measured)?;
        let reference = ReferenceSample {
            q: &self.q_d,
            qd: &self.qd_d,
            qdd: &self.qdd_d,
        };
        let (q_m, qd_m) = self.measured.split_at(NDOF);
        self.controller.sample(
            t,
            q_m,
            qd_m,
            &reference,
            sample,
            xc,
            &mut self.u,
            &mut self.state_dot,
        )?;
        Ok(())
    }

    /// The unmodeled term at (t, q, q̇) into the scratch field `f_tilde`.
    ///
    /// # Errors
    /// The term failed (bad sizes or non-finite state).
    pub(crate) fn evaluate_unmodeled(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(), ClosedLoopError> {
        match &mut self.plant.unmodeled {
            Some(term) => term.eval(t, q, qd, &mut self.f_tilde)?,
            None => self.f_tilde = [0.0; NDOF],
        }
        Ok(())
    }

    /// The torque the plant applies at (t, x) (the controller's, or `held` in sampled mode)
    /// and ‖f̃(t, q, q̇)‖; the noise is the sample of t.
    ///
    /// # Errors
    /// The reference, the controller or the unmodeled term failed.
    fn applied(
        &mut self,
        t: f64,
        x: &[f64],
        held: Option<&[f64; NDOF]>,
    ) -> Result<([f64; NDOF], f64), ClosedLoopError> {
        let u = match held {
            Some(u) => *u,
            None => {
                self.evaluate_control(t, x)?;
                self.u
            }
        };
        self.evaluate_unmodeled(t, &x[..NDOF], &x[NDOF..2 * NDOF])?;
        Ok((u, self.f_tilde.iter().map(|f| f * f).sum::<f64>().sqrt()))
    }

    /// The extreme channels at (t, x) under the current hold: |u_i| (9) and ‖f̃‖.
    fn extreme_channels(
        &mut self,
        t: f64,
        x: &[f64],
    ) -> Result<[f64; EXTREME_CHANNELS], ClosedLoopError> {
        let held = self.held.as_ref().map(|h| h.u);
        let (u, f_norm) = self.applied(t, x, held.as_ref())?;
        let mut g = [0.0; EXTREME_CHANNELS];
        for (gi, ui) in g.iter_mut().zip(u) {
            *gi = ui.abs();
        }
        g[NDOF] = f_norm;
        Ok(g)
    }

    /// Starts following the extremes of an integration from (t₀, x₀) (after setting the hold
    /// of a sampled period): every accepted step is then taken into the phase's peaks.
    ///
    /// # Errors
    /// The channels could not be evaluated at (t₀, x₀).
    pub(crate) fn track_peaks(&mut self, t0: f64, x0: &[f64]) -> Result<(), ClosedLoopError> {
        let g0 = self.extreme_channels(t0, x0)?;
        self.peaks.start(t0, g0);
        self.peaks_error = None;
        self.tracking = true;
        self.last_end = None;
        Ok(())
    }

    /// Stops following and returns, per channel, the largest value since
    /// [`ClosedLoop::track_peaks`], located inside the accepted steps.
    ///
    /// # Errors
    /// The first failure of the channels during or after the integration.
    pub(crate) fn finish_peaks(&mut self) -> Result<[f64; EXTREME_CHANNELS], ClosedLoopError> {
        self.tracking = false;
        if let Some(err) = self.peaks_error.take() {
            return Err(err);
        }
        let mut peaks = std::mem::take(&mut self.peaks);
        let mut x = std::mem::take(&mut self.peak_x);
        let best = peaks.finish(&mut x, |t, x| self.extreme_channels(t, x));
        self.peaks = peaks;
        self.peak_x = x;
        best
    }
}

impl OdeSystem for ClosedLoop<'_> {
    type Error = ClosedLoopError;

    fn dim(&self) -> usize {
        self.state_len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ClosedLoopError> {
        if self.plant.cancel.is_some_and(|c| c.is_cancelled()) {
            return Err(ClosedLoopError::Cancelled);
        }
        if self.rhs_left == 0 {
            return Err(ClosedLoopError::BudgetExceeded(self.rhs_budget));
        }
        self.rhs_left -= 1;
        match &self.held {
            None => self.evaluate_control_with(t, self.piece_noise_sample, x)?,
            Some(held) => {
                self.u = held.u;
                self.state_dot.copy_from_slice(&held.state_dot);
            }
        }
        let (q, rest) = x.split_at(NDOF);
        let (qd, _) = rest.split_at(NDOF);
        self.evaluate_unmodeled(t, q, qd)?;
        // plant: M q̈ + C q̇ + G = u − f̃
        for i in 0..NDOF {
            self.tau[i] = self.u[i] - self.f_tilde[i];
        }
        let (dq, rest) = dx.split_at_mut(NDOF);
        let (dqd, dxc) = rest.split_at_mut(NDOF);
        dq.copy_from_slice(qd);
        self.plant.bipeds[crate::mode_of(self.side)]
            .forward_dynamics_into(q, qd, &self.tau, dqd)?;
        dxc.copy_from_slice(&self.state_dot);
        Ok(())
    }

    /// The next jump of the rhs in t after t: a noise instant while the controller measures
    /// inside the ODE (no hold), or a switch of the unmodeled term (the square wave).
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let noise = self
            .plant
            .noise
            .as_ref()
            .filter(|_| self.held.is_none())
            .map(|noise| noise.sample_time(noise.sample_index(t).saturating_add(1)));
        let switch = self.plant.unmodeled.as_ref().and_then(|f| f.next_switch(t));
        match (noise, switch) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Also, while the extremes are followed, a piece entered at the last accepted step end
    /// adds the channels just after the jump there (the square wave's other sign).
    fn enter_piece(&mut self, start: Option<f64>) {
        self.piece_noise_sample = start
            .zip(self.plant.noise.as_ref())
            .map(|(t, noise)| noise.sample_index(t));
        if let Some(term) = &mut self.plant.unmodeled {
            term.enter_piece(start);
        }
        let Some(t) = start.filter(|&t| self.tracking && self.last_end == Some(t)) else {
            return;
        };
        if self.peaks_error.is_some() {
            return;
        }
        let x = std::mem::take(&mut self.last_x);
        match self.extreme_channels(t, &x) {
            Ok(g) => self.peaks.jump(t, g),
            Err(err) => self.peaks_error = Some(err),
        }
        self.last_x = x;
    }

    /// The q̇ columns. The robust term's slope in ξ (eq. (12): K_s in the boundary layer, up
    /// to h_s/‖ξ‖ outside it) changes fast with ‖ξ‖ and reaches q̈ through M(q)⁻¹ (rates
    /// 1e5–1e6 s⁻¹); it enters every column through ∂ξ/∂x (ξ = ė + y_c, eq. (9)), but in the
    /// q̇ columns undamped (∂ξ/∂q̇ = I), so that refreshing these 9 columns alone keeps the
    /// Newton iteration of RADAU5 converging in most steps (docs/work-precision.md).
    fn fast_jacobian_columns(&self) -> std::ops::Range<usize> {
        NDOF..2 * NDOF
    }

    /// Takes the step into the phase's extremes while they are followed
    /// ([`ClosedLoop::track_peaks`]); a failure of the channels is kept for
    /// [`ClosedLoop::finish_peaks`].
    fn accepted_step(&mut self, t0: f64, t1: f64, x1: &[f64], dense: &dyn Fn(f64, &mut [f64])) {
        if !self.tracking || self.peaks_error.is_some() {
            return;
        }
        match self.extreme_channels(t1, x1) {
            Ok(g1) => self.peaks.push(t0, t1, x1.len(), dense, g1),
            Err(err) => self.peaks_error = Some(err),
        }
        self.last_end = Some(t1);
        self.last_x.copy_from_slice(x1);
    }
}
