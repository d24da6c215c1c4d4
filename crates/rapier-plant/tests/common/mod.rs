//! Shared fixtures: the recorded computed-torque walk, gravity compensation, random states.

#![allow(dead_code, unreachable_pub, reason = "each test binary uses a subset")]

use biped_dyn::simulation::{ControllerCase, InitialCondition, Setup, UnmodeledSpec};
use biped_dyn::{Biped, BipedParams, NDOF, Side};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier_plant::TorqueHistory;

/// One recorded step of the exact-model computed-torque walk (no unmodeled term, no noise,
/// started on the reference at phase 0): (q0, q̇0, τ(t) with t = 0 at the start, duration).
pub struct RecordedStep {
    pub q0: [f64; NDOF],
    pub qd0: [f64; NDOF],
    pub torque: TorqueHistory,
    /// The recorded q(t) and q̇(t) (same sample times, linear interpolation).
    pub q: TorqueHistory,
    pub qd: TorqueHistory,
    pub duration: f64,
}

pub fn computed_torque_step() -> RecordedStep {
    let mut setup = Setup::paper(ControllerCase::ComputedTorque);
    setup.unmodeled = UnmodeledSpec::default();
    setup.noise = None;
    setup.simulation.steps = 1;
    setup.simulation.record_period = 1e-3;
    setup.simulation.initial = InitialCondition::on_reference(0.0);
    let result = setup.run().expect("the paper's setup runs");
    let t0 = result.t[0];
    let end = result.steps.first().map_or(f64::INFINITY, |s| s.end);
    let mut t = Vec::new();
    let mut tau = Vec::new();
    let mut qs = Vec::new();
    let mut qds = Vec::new();
    for (k, &tk) in result.t.iter().enumerate() {
        if result.step[k] != 1 || tk >= end || t.last().is_some_and(|&last| tk <= last + t0) {
            continue;
        }
        t.push(tk - t0);
        tau.push(std::array::from_fn(|i| result.u[k * NDOF + i]));
        qs.push(std::array::from_fn(|i| result.q[k * NDOF + i]));
        qds.push(std::array::from_fn(|i| result.qd[k * NDOF + i]));
    }
    let q0 = std::array::from_fn(|i| result.q[i]);
    let qd0 = std::array::from_fn(|i| result.qd[i]);
    let duration = *t.last().expect("samples");
    RecordedStep {
        q0,
        qd0,
        q: TorqueHistory::new(t.clone(), qs).expect("a valid history"),
        qd: TorqueHistory::new(t.clone(), qds).expect("a valid history"),
        torque: TorqueHistory::new(t, tau).expect("a valid history"),
        duration,
    }
}

/// τ = G(q) from biped-dyn's model (gravity compensation as state feedback).
pub fn gravity_compensation(
    side: Side,
) -> impl FnMut(f64, &[f64; NDOF], &[f64; NDOF]) -> [f64; NDOF] {
    let mut biped = Biped::new(BipedParams::paper(), side).expect("valid robot");
    move |_t, q, _qd| {
        let mut g = [0.0; NDOF];
        biped.gravity_into(q, &mut g).expect("finite state");
        g
    }
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random configuration with every joint in [−a, a].
pub fn random_q(rng: &mut ChaCha8Rng, a: f64) -> [f64; NDOF] {
    std::array::from_fn(|_| rng.random_range(-a..a))
}

/// The recorded walk's torques plus PD tracking of its recorded trajectory (kp, kd per joint):
/// τ = τ_rec(t) + kp (q_rec(t) − q) + kd (q̇_rec(t) − q̇).
pub fn replay_with_pd(
    rec: &RecordedStep,
    kp: f64,
    kd: f64,
) -> impl FnMut(f64, &[f64; NDOF], &[f64; NDOF]) -> [f64; NDOF] + '_ {
    move |t, q, qd| {
        let (tau, qr, qdr) = (rec.torque.at(t), rec.q.at(t), rec.qd.at(t));
        std::array::from_fn(|i| tau[i] + kp * (qr[i] - q[i]) + kd * (qdr[i] - qd[i]))
    }
}

/// Gravity compensation plus a smooth synthetic torque a·sin(2π f t + i) on joint i.
pub fn gravity_plus_sines(
    side: Side,
    amplitude: f64,
    frequency: f64,
) -> impl FnMut(f64, &[f64; NDOF], &[f64; NDOF]) -> [f64; NDOF] {
    let mut g = gravity_compensation(side);
    move |t, q, qd| {
        let base = g(t, q, qd);
        std::array::from_fn(|i| {
            base[i] + amplitude * (2.0 * std::f64::consts::PI * frequency * t + i as f64).sin()
        })
    }
}
