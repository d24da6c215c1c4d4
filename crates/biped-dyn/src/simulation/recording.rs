//! What a run records, for every plant alike: the rows of the recorded arrays (every
//! `record_period` on the global clock, plus each impact instant twice: the pre-impact row of
//! step k and the post-impact row of step k + 1, after the eq. (13) reset), and the per-step
//! extremes, taken at every instant the plant computes (each accepted integrator step's end,
//! each rapier step, and the recorded rows; biped-dyn's plant also inside its steps,
//! `super::step_peaks`), not only on the recording grid.

use super::outcome::{SimulationResult, StepExtremes};
use crate::integrator::Stats;
use crate::{NDOF, NPARAMS, Side};

/// The closed loop evaluated at one instant: state, reference, applied torque, the plant's
/// unmodeled term and the controller's estimate.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint positions q (rad, 9, stance labels of the sample's step).
    pub q: [f64; NDOF],
    /// Joint rates q̇ (rad/s, 9).
    pub qd: [f64; NDOF],
    /// Reference q_d (rad, 9).
    pub q_d: [f64; NDOF],
    /// Reference q̇_d (rad/s, 9).
    pub qd_d: [f64; NDOF],
    /// The torque applied (N·m, 9).
    pub u: [f64; NDOF],
    /// The controller's internal state (its `state_len()`).
    pub xc: Vec<f64>,
    /// The controller's estimate β̂_π (kg, 3; None if it holds none).
    pub beta: Option<[f64; NPARAMS]>,
    /// ‖f̃‖ of the plant's unmodeled term (N·m).
    pub f_norm: f64,
}

/// The recorded arrays of a run being built, with the per-step extremes.
#[derive(Debug)]
pub struct Recording {
    result: SimulationResult,
}

impl Recording {
    /// An empty recording for a controller state of `controller_state_len`, the plant and its
    /// integration described by `description`.
    #[must_use]
    pub fn new(controller_state_len: usize, description: String) -> Self {
        Self {
            result: SimulationResult::empty(controller_state_len, description),
        }
    }

    /// Appends a row for `sample`, taken in step `step` (1-based) with stance `side`; the row
    /// also counts for the step's extremes.
    pub fn push(&mut self, sample: &Sample, side: Side, step: usize) {
        let r = &mut self.result;
        r.t.push(sample.t);
        r.q.extend_from_slice(&sample.q);
        r.qd.extend_from_slice(&sample.qd);
        r.q_des.extend_from_slice(&sample.q_d);
        r.qd_des.extend_from_slice(&sample.qd_d);
        r.u.extend_from_slice(&sample.u);
        r.controller_state.extend_from_slice(&sample.xc);
        r.beta_hat
            .extend_from_slice(&sample.beta.unwrap_or([f64::NAN; NPARAMS]));
        r.unmodeled_norm.push(sample.f_norm);
        r.side.push(side);
        r.step.push(step);
        self.extreme(step, &sample.u, sample.f_norm);
    }

    /// Counts the torque `u` (N·m, 9) and ‖f̃‖ `f_norm` the plant applied at one instant of
    /// step `step` (1-based) towards that step's extremes.
    pub fn extreme(&mut self, step: usize, u: &[f64; NDOF], f_norm: f64) {
        let extremes = &mut self.result.extremes;
        while extremes.len() < step {
            extremes.push(StepExtremes::default());
        }
        let e = &mut extremes[step - 1];
        for (peak, ui) in e.u_peak.iter_mut().zip(u) {
            *peak = peak.max(ui.abs());
        }
        e.unmodeled_norm_max = e.unmodeled_norm_max.max(f_norm);
    }

    /// Adds integrator statistics.
    pub fn add_stats(&mut self, s: &Stats) {
        self.result.stats += *s;
    }

    /// The result so far (the completed steps are added by the loop).
    pub(crate) fn result_mut(&mut self) -> &mut SimulationResult {
        &mut self.result
    }

    /// The finished result.
    #[must_use]
    pub fn finish(self) -> SimulationResult {
        self.result
    }
}
