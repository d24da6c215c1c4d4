//! The interface between a hybrid simulator and any joint-torque controller.
//!
//! A controller maps (t, q, q̇, reference, internal state x_ctrl) to the torque u and to
//! ẋ_ctrl; the simulator integrates x_ctrl together with the plant (continuous-time control,
//! as in the paper) or holds u between samples (sampled-data control). At the start of every
//! step (t = 0 and each impact) the simulator calls [`Controller::reset_at_step_start`], which
//! is where the ARC law applies the corrected eq. (13) (docs/model.md §4.1: ξ(T_k⁺) = 0).

use crate::control::{ControlError, SampleSpec};

/// The reference a controller tracks at one instant, each slice of length n.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceSample<'a> {
    /// Desired joint positions q_d (rad).
    pub q: &'a [f64],
    /// Desired joint velocities q̇_d (rad/s).
    pub qd: &'a [f64],
    /// Desired joint accelerations q̈_d (rad/s²).
    pub qdd: &'a [f64],
}

/// A joint-torque controller with an optional continuous internal state.
pub trait Controller: Send {
    /// Short name used in reports (e.g. "ARC", "IO-PD").
    fn name(&self) -> &str;

    /// Number of joints n.
    fn ndof(&self) -> usize;

    /// Length of the internal state x_ctrl integrated with the plant (0 for a static law).
    fn state_len(&self) -> usize;

    /// Writes the internal state at t = 0 (before the first step-start reset).
    fn initial_state(&self, state: &mut [f64]);

    /// Computes the torque u (n) and the internal-state derivative ẋ_ctrl (`state_len()`).
    ///
    /// # Errors
    /// A [`ControlError`] when the model evaluation fails (non-finite state, wrong sizes).
    #[allow(
        clippy::too_many_arguments,
        reason = "the controller's full input, named"
    )]
    fn torque(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError>;

    /// Sampled-data evaluation (sampling.rs): the torque u (n) to hold over
    /// [t, t + h) and the mean rate of the internal state over that period, (x_ctrl(t + h) −
    /// x_ctrl(t))/h (`state_len()`), for the sample period and discretization of `sample`.
    /// The default is the explicit zero-order hold: [`Controller::torque`] at t, whose state
    /// derivative held over the period is forward Euler. A law with its own discretizations
    /// (the ARC law and the AC and RC baselines) overrides it.
    ///
    /// # Errors
    /// As [`Controller::torque`], and a [`ControlError::SolveFailed`] when an implicit
    /// discretization's solve fails.
    #[allow(
        clippy::too_many_arguments,
        reason = "the controller's full input, named"
    )]
    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        sample: SampleSpec,
        state: &[f64],
        u: &mut [f64],
        state_rate: &mut [f64],
    ) -> Result<(), ControlError> {
        let _ = sample;
        self.torque(t, q, qd, reference, state, u, state_rate)
    }

    /// Resets the internal state at the start of a step (t = 0 and every impact).
    ///
    /// # Errors
    /// A [`ControlError`] when the reset cannot be computed.
    fn reset_at_step_start(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &mut [f64],
    ) -> Result<(), ControlError>;

    /// Switches the discrete mode of the controller's model (e.g. the stance side after an
    /// impact; see [`crate::LinearInParameters::set_mode`]). The simulator calls it before
    /// [`Controller::reset_at_step_start`].
    ///
    /// # Errors
    /// A [`ControlError`] when the model has no such mode.
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError>;

    /// Writes the parameter estimate used for planning (β̂_π) into `out` and returns true, or
    /// returns false when the controller holds no estimate of its own.
    fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool;
}

/// A boxed controller is a controller (so wrappers such as torque saturation compose with
/// `Box<dyn Controller>`).
impl<C: Controller + ?Sized> Controller for Box<C> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn ndof(&self) -> usize {
        (**self).ndof()
    }
    fn state_len(&self) -> usize {
        (**self).state_len()
    }
    fn initial_state(&self, state: &mut [f64]) {
        (**self).initial_state(state);
    }
    fn torque(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        (**self).torque(t, q, qd, reference, state, u, state_dot)
    }
    fn sample(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        sample: SampleSpec,
        state: &[f64],
        u: &mut [f64],
        state_rate: &mut [f64],
    ) -> Result<(), ControlError> {
        (**self).sample(t, q, qd, reference, sample, state, u, state_rate)
    }
    fn reset_at_step_start(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &mut [f64],
    ) -> Result<(), ControlError> {
        (**self).reset_at_step_start(t, q, qd, reference, state)
    }
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        (**self).set_mode(mode)
    }
    fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool {
        (**self).parameter_estimate(state, out)
    }
}
