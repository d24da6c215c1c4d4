//! Optional torque limits around any controller (docs/model.md §5 asks for peak torques; the paper
//! itself has no limits): u_i ← clamp(u_i, −u_max,i, u_max,i), per joint.
//!
//! The wrapped law does not know about the clipping (its adaptation keeps using ξ), so the
//! Lyapunov arguments of the unsaturated law do not hold while clipping is active; the wrapper
//! reports when it clipped so that a run can say so.

use crate::control::checks::check_slice;
use crate::control::{ControlError, Controller, ReferenceSample, SampleSpec};

/// A controller whose torque is clipped to |u_i| ≤ u_max,i.
#[derive(Clone, Debug)]
pub struct TorqueSaturation<C> {
    inner: C,
    /// `"<inner name>+sat"`.
    name: String,
    /// u_max (n), each > 0 (N·m; may be +∞ for an unlimited joint).
    u_max: Vec<f64>,
    /// Per joint: clipped in the last torque call (n).
    clipped: Vec<bool>,
    /// Number of torque calls in which at least one joint was clipped.
    clip_events: u64,
    /// Number of torque calls.
    calls: u64,
}

impl<C: Controller> TorqueSaturation<C> {
    /// Wraps `inner` with per-joint limits `u_max` (n, each > 0, +∞ allowed).
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] when `u_max` has the wrong length or an entry is NaN
    /// or ≤ 0.
    pub fn new(inner: C, u_max: &[f64]) -> Result<Self, ControlError> {
        let n = inner.ndof();
        if u_max.len() != n {
            return Err(ControlError::setting(
                "u_max",
                format!("expected {n} limits, got {}", u_max.len()),
            ));
        }
        if let Some(i) = u_max.iter().position(|v| v.is_nan() || *v <= 0.0) {
            return Err(ControlError::setting(
                "u_max",
                format!("entry {i} must be > 0, got {}", u_max[i]),
            ));
        }
        let name = format!("{}+sat", inner.name());
        Ok(Self {
            inner,
            name,
            u_max: u_max.to_vec(),
            clipped: vec![false; n],
            clip_events: 0,
            calls: 0,
        })
    }

    /// True when the last torque call clipped at least one joint.
    #[must_use]
    pub fn last_clipped(&self) -> bool {
        self.clipped.iter().any(|c| *c)
    }

    /// Per joint (n): clipped in the last torque call.
    #[must_use]
    pub fn last_clipped_joints(&self) -> &[bool] {
        &self.clipped
    }

    /// (calls that clipped, all calls) since construction.
    #[must_use]
    pub fn clip_counts(&self) -> (u64, u64) {
        (self.clip_events, self.calls)
    }

    /// The limits u_max (n).
    #[must_use]
    pub fn limits(&self) -> &[f64] {
        &self.u_max
    }

    /// The wrapped controller.
    #[must_use]
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The wrapped controller, mutably.
    pub fn inner_mut(&mut self) -> &mut C {
        &mut self.inner
    }

    /// Unwraps.
    #[must_use]
    pub fn into_inner(self) -> C {
        self.inner
    }

    /// Clips `u` to the limits and counts the call and any clipping.
    fn clip(&mut self, u: &mut [f64]) {
        self.calls += 1;
        for ((ui, lim), c) in u.iter_mut().zip(&self.u_max).zip(&mut self.clipped) {
            let v = ui.clamp(-*lim, *lim);
            *c = v != *ui;
            *ui = v;
        }
        if self.last_clipped() {
            self.clip_events += 1;
        }
    }
}

impl<C: Controller> Controller for TorqueSaturation<C> {
    fn name(&self) -> &str {
        &self.name
    }

    fn ndof(&self) -> usize {
        self.inner.ndof()
    }

    fn state_len(&self) -> usize {
        self.inner.state_len()
    }

    fn initial_state(&self, state: &mut [f64]) {
        self.inner.initial_state(state);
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
        check_slice("u", u, self.u_max.len())?;
        self.inner
            .torque(t, q, qd, reference, state, u, state_dot)?;
        self.clip(u);
        Ok(())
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
        check_slice("u", u, self.u_max.len())?;
        self.inner
            .sample(t, q, qd, reference, sample, state, u, state_rate)?;
        self.clip(u);
        Ok(())
    }

    fn reset_at_step_start(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &mut [f64],
    ) -> Result<(), ControlError> {
        self.inner.reset_at_step_start(t, q, qd, reference, state)
    }

    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        self.inner.set_mode(mode)
    }

    fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool {
        self.inner.parameter_estimate(state, out)
    }
}
