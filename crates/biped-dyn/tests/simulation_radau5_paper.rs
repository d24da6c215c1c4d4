//! The paper's 3-step ARC run (`Setup::paper(ControllerCase::Arc)`) with RADAU5 agrees with
//! DOPRI5 at rtol 1e-10 (the convergence-checked reference of docs/work-precision.md) in every
//! metric a result is judged by, to 1e-6: the impact times, the pre-impact states (q⁻, q̇⁻)
//! of every step, the final tracking error, the peak torque and β̂ at the impacts.
//!
//! DOPRI5 at rtol 1e-10 costs ≈ 5.6e5 rhs evaluations (≈ 1 ms each in a debug build), so the
//! test is `#[ignore]`d: `cargo test --release -p biped-dyn --test simulation_radau5_paper --
//! --ignored` (measured numbers in docs/work-precision.md).
#![allow(
    clippy::print_stdout,
    reason = "the test prints the measured differences"
)]

use biped_dyn::NDOF;
use biped_dyn::simulation::{ControllerCase, IntegratorChoice, Setup, SimulationResult};

struct Metrics {
    ends: Vec<f64>,
    states: Vec<f64>,
    e_final: f64,
    u_peak: f64,
    beta: Vec<f64>,
}

fn run(integrator: IntegratorChoice) -> (Metrics, SimulationResult) {
    let mut s = Setup::paper(ControllerCase::Arc);
    s.simulation.steps = 3;
    s.simulation.integrator = integrator;
    let r = s.run().expect("valid setup");
    assert_eq!(r.outcome.name(), "completed", "{:?}", r.outcome);
    let pre = r.t.len() - 2; // the last pre-impact row
    let m = Metrics {
        ends: r.steps.iter().map(|s| s.end).collect(),
        states: r
            .steps
            .iter()
            .flat_map(|s| s.q_minus.iter().chain(&s.qd_minus).copied())
            .collect(),
        e_final: (0..NDOF)
            .map(|i| (r.q[pre * NDOF + i] - r.q_des[pre * NDOF + i]).abs())
            .fold(0.0, f64::max),
        u_peak: r.u.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        beta: r.steps.iter().flat_map(|s| s.beta_hat).collect(),
    };
    (m, r)
}

fn dmax(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
#[ignore = "DOPRI5 at rtol 1e-10 is ≈ 5.6e5 rhs evaluations: run in release with --ignored"]
fn radau5_paper_run_agrees_with_tight_dopri5() {
    let (reference, ref_run) = run(IntegratorChoice::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
    });
    let (m, r) = run(IntegratorChoice::Radau5 {
        rtol: 1e-8,
        atol: 1e-10,
    });
    let d = [
        ("impact times [s]", dmax(&m.ends, &reference.ends)),
        ("pre-impact states", dmax(&m.states, &reference.states)),
        ("final error [rad]", (m.e_final - reference.e_final).abs()),
        ("peak torque [N·m]", (m.u_peak - reference.u_peak).abs()),
        ("β̂ [kg]", dmax(&m.beta, &reference.beta)),
    ];
    println!("DOPRI5 rtol 1e-10: {:?}", ref_run.stats);
    println!("RADAU5 rtol 1e-8:  {:?}", r.stats);
    for (name, v) in d {
        println!("Δ {name} = {v:.3e}");
        assert!(v <= 1e-6, "{name} differ by {v:e}");
    }
    // the point of the method: far fewer steps than the stability-limited DOPRI5
    assert!(r.stats.accepted * 10 < ref_run.stats.accepted);
}
