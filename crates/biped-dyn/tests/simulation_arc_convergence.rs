//! Convergence check of the paper's ARC run (`Setup::paper(ControllerCase::Arc)`, 3 steps,
//! baseline f̃, 0.2 rad / 0.3 rad/s initial errors). The closed loop is stiff (local rates
//! ≈ 1e6 s⁻¹ in the robust term's transition zone, docs/model.md §4.3), so its metrics are
//! trustworthy only if they do not move when the integrator is refined: DOPRI5 at rtol 1e-8,
//! 1e-9 and 1e-10 (atol = rtol/100) must agree on the impact times, the final tracking error,
//! the peak torque and β̂ at the impacts. Measured spreads (release, see
//! docs/work-precision.md): impact times 5e-12 s, final error 3e-12 rad, peak torque 0
//! (the peak is at t0, set by the initial reset), β̂ 1.3e-9 kg. The tolerances below are
//! ~100× those spreads, far below any physically relevant difference. Fixed-step RK4 at
//! dt = 1e-4 s is *wrong* (impact times off by 1e-2 s, peak torque +300 N·m, β̂ off by kg):
//! it is above the stability limit of the stiff loop. At dt = 1e-5 s it agrees at the
//! engineering level (impact times to 1e-5 s, β̂ to 1e-3 kg); at 5e-6 s to 1e-9.
//!
//! Each run is ≈ 1e5–5e5 rhs evaluations (≈ 1 ms each in a debug build), so these tests are
//! `#[ignore]`d: `cargo test --release -p biped-dyn --test simulation_arc_convergence -- --ignored`.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

use biped_dyn::NDOF;
use biped_dyn::simulation::{ControllerCase, IntegratorChoice, Setup, SimulationResult};

struct Metrics {
    ends: Vec<f64>,
    e_final: f64,
    u_peak: f64,
    beta: Vec<f64>,
}

fn run(integrator: IntegratorChoice) -> Metrics {
    let mut s = Setup::paper(ControllerCase::Arc);
    s.simulation.steps = 3;
    s.simulation.integrator = integrator;
    let r: SimulationResult = s.run().expect("valid setup");
    assert_eq!(r.outcome.name(), "completed", "{:?}", r.outcome);
    let pre = r.t.len() - 2; // the last pre-impact row
    Metrics {
        ends: r.steps.iter().map(|s| s.end).collect(),
        e_final: (0..NDOF)
            .map(|i| (r.q[pre * NDOF + i] - r.q_des[pre * NDOF + i]).abs())
            .fold(0.0, f64::max),
        u_peak: r.u.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        beta: r.steps.iter().flat_map(|s| s.beta_hat).collect(),
    }
}

fn dmax(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// (max ΔT_k, Δe_final, Δu_peak, max Δβ̂)
fn diff(a: &Metrics, b: &Metrics) -> [f64; 4] {
    [
        dmax(&a.ends, &b.ends),
        (a.e_final - b.e_final).abs(),
        (a.u_peak - b.u_peak).abs(),
        dmax(&a.beta, &b.beta),
    ]
}

const TOL: [f64; 4] = [1e-9, 1e-9, 1e-6, 1e-7];
const NAMES: [&str; 4] = [
    "impact times [s]",
    "final error [rad]",
    "peak torque [N·m]",
    "β̂ [kg]",
];

fn dopri(rtol: f64) -> IntegratorChoice {
    IntegratorChoice::Dopri5 {
        rtol,
        atol: rtol * 1e-2,
    }
}

#[test]
#[ignore = "≈ 1e6 rhs evaluations: run in release with --ignored"]
fn arc_paper_run_is_converged_in_the_tolerance() {
    let m8 = run(dopri(1e-8));
    let m9 = run(dopri(1e-9));
    let m10 = run(dopri(1e-10));
    println!(
        "rtol 1e-10: impacts {:?} s, e_final {:.6e} rad, u_peak {:.6} N·m, β̂ {:?}",
        m10.ends, m10.e_final, m10.u_peak, m10.beta
    );
    for (name, (a, b)) in [
        ("1e-8 vs 1e-10", (&m8, &m10)),
        ("1e-9 vs 1e-10", (&m9, &m10)),
    ] {
        let d = diff(a, b);
        for i in 0..4 {
            println!(
                "{name}: Δ {} = {:.3e} (tolerance {:e})",
                NAMES[i], d[i], TOL[i]
            );
            assert!(
                d[i] <= TOL[i],
                "{name}: {} differ by {:.3e}",
                NAMES[i],
                d[i]
            );
        }
    }
}

#[test]
#[ignore = "≈ 5e5 rhs evaluations: run in release with --ignored"]
fn rk4_at_1e_4_is_wrong_and_at_1e_5_agrees() {
    let reference = run(dopri(1e-10));
    let coarse = diff(&run(IntegratorChoice::Rk4 { dt: 1e-4 }), &reference);
    let fine = diff(&run(IntegratorChoice::Rk4 { dt: 1e-5 }), &reference);
    for i in 0..4 {
        println!(
            "RK4 vs DOPRI5 1e-10: Δ {}: dt 1e-4 → {:.3e}, dt 1e-5 → {:.3e}",
            NAMES[i], coarse[i], fine[i]
        );
    }
    // dt = 1e-4: visibly wrong — impact times off by > 1 ms, peak torque by > 50 N·m, β̂ by > 1 kg
    assert!(
        coarse[0] > 1e-3 && coarse[2] > 50.0 && coarse[3] > 1.0,
        "{coarse:?}"
    );
    // dt = 1e-5: agrees at the engineering level (measured 9e-6 s, 2e-6 rad, 0, 2.3e-4 kg)
    let engineering = [1e-4, 1e-5, 1e-3, 1e-2];
    for i in 0..4 {
        assert!(
            fine[i] <= engineering[i],
            "dt 1e-5: {} off by {:.3e}",
            NAMES[i],
            fine[i]
        );
    }
}
