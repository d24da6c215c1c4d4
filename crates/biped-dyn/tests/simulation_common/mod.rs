//! Helpers shared by the `simulation_*` tests: a test-only constant-torque controller, the
//! passive closed-loop phase, energy, and small state utilities.
#![allow(dead_code, unreachable_pub, reason = "each test binary uses a subset")]

use arc_core::control::{ControlError, Controller, ReferenceSample};
use biped_dyn::gait::{Gait, GaitOptions, NominalGaitSpec, PhaseRange};
use biped_dyn::integrator::{
    Dopri5Options, IntegrateOptions, Method, Observer, Outcome, integrate_until_observed,
};
use biped_dyn::simulation::{ClosedLoop, EstimatedImpactMap, Plant};
use biped_dyn::{Biped, BipedParams, NDOF, Side};

/// A test-only controller that applies the same torque u (N·m) at every instant and has no
/// state. `ConstantTorque::zero()` is the passive robot.
pub struct ConstantTorque {
    pub u: [f64; NDOF],
}

impl ConstantTorque {
    pub fn zero() -> Self {
        Self { u: [0.0; NDOF] }
    }
}

impl Controller for ConstantTorque {
    fn name(&self) -> &str {
        "constant torque (test)"
    }
    fn ndof(&self) -> usize {
        NDOF
    }
    fn state_len(&self) -> usize {
        0
    }
    fn initial_state(&self, _state: &mut [f64]) {}
    fn torque(
        &mut self,
        _t: f64,
        _q: &[f64],
        _qd: &[f64],
        _reference: &ReferenceSample<'_>,
        _state: &[f64],
        u: &mut [f64],
        _state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        u.copy_from_slice(&self.u);
        Ok(())
    }
    fn reset_at_step_start(
        &mut self,
        _t: f64,
        _q: &[f64],
        _qd: &[f64],
        _reference: &ReferenceSample<'_>,
        _state: &mut [f64],
    ) -> Result<(), ControlError> {
        Ok(())
    }
    fn set_mode(&mut self, _mode: usize) -> Result<(), ControlError> {
        Ok(())
    }
    fn parameter_estimate(&self, _state: &[f64], _out: &mut [f64]) -> bool {
        false
    }
}

/// The paper's gait with a phase range wide enough for a 0.5 s passive phase started at
/// mid-step (the torque of `ConstantTorque` ignores the reference, but the closed loop samples it).
pub fn wide_gait(params: BipedParams) -> Gait {
    let options = GaitOptions {
        phase_range: PhaseRange {
            min: -0.25,
            max: 3.0,
        },
        ..GaitOptions::default()
    };
    let mut reset = EstimatedImpactMap::new(params);
    Gait::new(
        params,
        NominalGaitSpec::default(),
        options,
        Side::Left,
        params.masses,
        &mut reset,
    )
    .expect("the paper's gait plans")
}

/// A walking-like state: the reference at phase `s` of step 1 (left stance).
pub fn reference_state(gait: &Gait, s: f64) -> (f64, Vec<f64>) {
    let t = s * gait.period();
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t, &mut q, &mut qd, &mut qdd).expect("in range");
    (t, q.iter().chain(&qd).copied().collect())
}

/// Stores the state at every accepted step end.
#[derive(Default)]
pub struct StepLog {
    pub t: Vec<f64>,
    pub x: Vec<Vec<f64>>,
}

impl Observer for StepLog {
    fn step(&mut self, t: f64, x: &[f64]) {
        self.t.push(t);
        self.x.push(x.to_vec());
    }
}

/// Integrates the closed loop of `controller` (left stance, no events) from (t0, x0) to t1.
/// Returns the final state, the accepted-step log and the rhs evaluations.
pub fn integrate_phase(
    controller: &mut dyn Controller,
    t0: f64,
    x0: &[f64],
    t1: f64,
    method: Method,
) -> (Vec<f64>, StepLog, u64) {
    let params = BipedParams::paper();
    let gait = wide_gait(params);
    let mut plant = Plant::new(params, None, None).expect("plant");
    let mut cl = ClosedLoop::new(&mut plant, controller, &gait);
    let mut log = StepLog::default();
    let run = integrate_until_observed(
        &mut cl,
        t0,
        x0,
        t1,
        &mut [],
        &IntegrateOptions::new(method),
        &mut log,
    )
    .expect("valid integration input");
    match run.outcome {
        Outcome::Reached { x, .. } => (x, log, run.stats.rhs_evals),
        other => panic!("the phase did not reach t1: {other:?}"),
    }
}

/// DOPRI5 at (rtol, atol).
pub fn dopri(rtol: f64, atol: f64) -> Method {
    Method::Dopri5(Dopri5Options::with_tol(rtol, atol))
}

/// Total mechanical energy T + V (J) of the left-stance biped with the paper's masses.
pub fn energy(biped: &mut Biped, x: &[f64]) -> f64 {
    biped
        .kinetic_energy(&x[..NDOF], &x[NDOF..2 * NDOF])
        .expect("T")
        + biped.potential_energy(&x[..NDOF]).expect("V")
}

/// The left-stance biped with the paper's parameters.
pub fn paper_biped(side: Side) -> Biped {
    Biped::new(BipedParams::paper(), side).expect("biped")
}

/// max_i |a_i − b_i|.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// "[1.23e-4, …]" for a report.
pub fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", items.join(", "))
}
