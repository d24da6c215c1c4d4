//! Passive continuous phase: with zero joint torque and no guards, one closed-loop phase is
//! the free motion of a pinned 9-link chain (the stance foot is a fixed point contact, the
//! robot falls over), a conservative mechanical system. Its total energy E = T + V must be
//! constant up to the integrator's error: DOPRI5 at rtol 1e-12 keeps the relative drift
//! |E(t) − E(0)|/|E(0)| below 1e-9 over 0.5 s from a walking state. Negative control: a
//! constant torque τ does work ∫τ·q̇ dt = τ·(q(t) − q(0)) (exact for constant τ, no
//! quadrature), so the energy changes by that amount — and by far more than the passive
//! drift bound, which shows the energy check can fail.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

mod simulation_common;

use biped_dyn::Side;
use simulation_common::{
    ConstantTorque, dopri, energy, integrate_phase, paper_biped, reference_state, wide_gait,
};

const T_PHASE: f64 = 0.5;
/// Passive drift bound (relative to |E(0)|): rtol 1e-12 per step, a few thousand steps.
const DRIFT_TOL: f64 = 1e-9;
/// Work identity bound (relative to max(|E(0)|, |W|)).
const WORK_TOL: f64 = 1e-8;

#[test]
fn passive_phase_conserves_energy() {
    let gait = wide_gait(biped_dyn::BipedParams::paper());
    let (t0, x0) = reference_state(&gait, 0.5);
    let mut ctrl = ConstantTorque::zero();
    let (x1, log, evals) = integrate_phase(&mut ctrl, t0, &x0, t0 + T_PHASE, dopri(1e-12, 1e-14));
    let mut biped = paper_biped(Side::Left);
    let e0 = energy(&mut biped, &x0);
    let drift = log
        .x
        .iter()
        .map(|x| (energy(&mut biped, x) - e0).abs() / e0.abs())
        .fold(0.0, f64::max);
    let e1 = energy(&mut biped, &x1);
    // the robot really moved: the hip fell and the chain is far from the start
    let moved = x0
        .iter()
        .zip(&x1)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "passive: E(0) = {e0:.12} J, E(T) = {e1:.12} J, max relative drift over {} accepted steps = {drift:.3e} (bound {DRIFT_TOL:e}); {evals} rhs evals; max |Δx| = {moved:.3}",
        log.t.len()
    );
    assert!(
        moved > 0.1,
        "the passive robot should fall, max |Δx| = {moved}"
    );
    assert!(
        drift <= DRIFT_TOL,
        "relative energy drift {drift:.3e} > {DRIFT_TOL:e}"
    );
}

#[test]
fn constant_torque_changes_energy_by_its_work() {
    let gait = wide_gait(biped_dyn::BipedParams::paper());
    let (t0, x0) = reference_state(&gait, 0.5);
    let tau = [0.3, -0.2, 0.5, 1.0, -0.8, 0.4, -0.3, 0.6, -0.5];
    let mut ctrl = ConstantTorque { u: tau };
    let (x1, log, _) = integrate_phase(&mut ctrl, t0, &x0, t0 + T_PHASE, dopri(1e-12, 1e-14));
    let mut biped = paper_biped(Side::Left);
    let e0 = energy(&mut biped, &x0);
    let mut worst: f64 = 0.0;
    let mut last_work = 0.0;
    for x in &log.x {
        let work: f64 = (0..9).map(|i| tau[i] * (x[i] - x0[i])).sum();
        let de = energy(&mut biped, x) - e0;
        let scale = e0.abs().max(work.abs());
        worst = worst.max((de - work).abs() / scale);
        last_work = work;
    }
    let de1 = energy(&mut biped, &x1) - e0;
    println!(
        "constant torque: ΔE(T) = {de1:.9} J, W(T) = τ·Δq = {last_work:.9} J, worst |ΔE − W|/max(|E0|, |W|) = {worst:.3e} (bound {WORK_TOL:e}); |ΔE|/|E0| = {:.3e} (≫ passive bound {DRIFT_TOL:e})",
        de1.abs() / e0.abs()
    );
    assert!(
        de1.abs() / e0.abs() > 1e3 * DRIFT_TOL,
        "the negative control must change the energy visibly"
    );
    assert!(worst <= WORK_TOL, "work identity off by {worst:.3e}");
}
