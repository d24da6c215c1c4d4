//! Work-precision study on the real closed loop: the paper's 3-step ARC run
//! (`Setup::paper(ControllerCase::Arc)`, baseline f̃, 0.2 rad / 0.3 rad/s initial errors),
//! integrated with DOPRI5 at rtol 1e-6 … 1e-11 (atol = rtol/100), with RADAU5 (implicit,
//! finite-difference Jacobian) at rtol 1e-4 … 1e-10 and with fixed-step RK4 at several dt. Every run is compared with a DOPRI5 reference at rtol 1e-12 (atol 1e-14) on the
//! metrics a result is judged by: the impact times T_2..T_4, the pre-impact state of the last
//! step (q⁻, q̇⁻), the final tracking error, the peak torque and β̂ at the impacts.
//!
//! Run: `cargo run --release -p biped-dyn --example work_precision_closed_loop [--quick]
//! [--stiff]` (`--quick` skips the RK4 runs below dt = 1e-5 s, `--stiff` runs only DOPRI5 at
//! rtol 1e-8 and 1e-10 beside RADAU5). Output: a Markdown table (stdout).
#![allow(clippy::print_stdout)] // a report printer

use std::time::Instant;

use biped_dyn::NDOF;
use biped_dyn::simulation::{ControllerCase, IntegratorChoice, Outcome, Setup, SimulationResult};

/// The metrics of one run.
struct Metrics {
    outcome: String,
    step_ends: Vec<f64>,
    state: Vec<f64>,
    e_final: f64,
    u_peak: f64,
    beta: Vec<f64>,
    rhs: u64,
    accepted: u64,
    rejected: u64,
    jac: u64,
    lu: u64,
    wall: f64,
}

fn metrics(r: &SimulationResult, wall: f64) -> Metrics {
    let last = r.steps.last();
    let state = last.map_or_else(Vec::new, |s| {
        s.q_minus.iter().chain(&s.qd_minus).copied().collect()
    });
    // tracking error at the last pre-impact row (the row before the last impact's post row)
    let rows = r.t.len();
    let pre = if matches!(r.outcome, Outcome::Completed) && rows >= 2 {
        rows - 2
    } else {
        rows - 1
    };
    let e_final = (0..NDOF)
        .map(|i| (r.q[pre * NDOF + i] - r.q_des[pre * NDOF + i]).abs())
        .fold(0.0, f64::max);
    Metrics {
        outcome: r.outcome.name().to_owned(),
        step_ends: r.steps.iter().map(|s| s.end).collect(),
        state,
        e_final,
        u_peak: r.u.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        beta: r.steps.iter().flat_map(|s| s.beta_hat).collect(),
        rhs: r.stats.rhs_evals,
        accepted: r.stats.accepted,
        rejected: r.stats.rejected,
        jac: r.stats.jac_evals,
        lu: r.stats.lu_decomps,
        wall,
    }
}

fn run(integrator: IntegratorChoice) -> Result<Metrics, Box<dyn std::error::Error>> {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 3;
    setup.simulation.integrator = integrator;
    let start = Instant::now();
    let r = setup.run()?;
    Ok(metrics(&r, start.elapsed().as_secs_f64()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn row(name: &str, m: &Metrics, r: &Metrics) -> String {
    format!(
        "| {name} | {} | {} | {} | {} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2} | {} |",
        m.rhs,
        m.jac,
        m.lu,
        m.accepted,
        m.rejected,
        max_diff(&m.step_ends, &r.step_ends),
        max_diff(&m.state, &r.state),
        (m.e_final - r.e_final).abs(),
        (m.u_peak - r.u_peak).abs(),
        max_diff(&m.beta, &r.beta),
        m.wall,
        m.outcome
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let quick = std::env::args().any(|a| a == "--quick");
    let stiff = std::env::args().any(|a| a == "--stiff");
    let reference = run(IntegratorChoice::Dopri5 {
        rtol: 1e-12,
        atol: 1e-14,
    })?;
    println!(
        "Reference: DOPRI5 rtol 1e-12 atol 1e-14: outcome {}, impacts at {:?} s, final |e|_inf {:.6e} rad, peak |u| {:.6} N·m, beta_hat at impacts {:?} kg, {} rhs evals, {:.2} s\n",
        reference.outcome,
        reference.step_ends,
        reference.e_final,
        reference.u_peak,
        reference.beta,
        reference.rhs,
        reference.wall
    );
    println!(
        "| method | setting | rhs evals | Jacobians | LU | accepted | rejected | max ΔT_k [s] | final state Δ | Δ e_final [rad] | Δ u_peak [N·m] | Δ β̂ [kg] | wall [s] | outcome |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    let dopri_rtols: &[f64] = if stiff {
        &[1e-8, 1e-10]
    } else {
        &[1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
    };
    for &rtol in dopri_rtols {
        let m = run(IntegratorChoice::Dopri5 {
            rtol,
            atol: rtol * 1e-2,
        })?;
        let name = format!("DOPRI5 | rtol {rtol:.0e}, atol {:.0e}", rtol * 1e-2);
        println!("{}", row(&name, &m, &reference));
    }
    for rtol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        let m = run(IntegratorChoice::Radau5 {
            rtol,
            atol: rtol * 1e-2,
        })?;
        let name = format!("RADAU5 | rtol {rtol:.0e}, atol {:.0e}", rtol * 1e-2);
        println!("{}", row(&name, &m, &reference));
    }
    let dts: &[f64] = if stiff {
        &[]
    } else if quick {
        &[1e-4, 5e-5, 2e-5, 1e-5]
    } else {
        &[1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6]
    };
    for &dt in dts {
        let m = run(IntegratorChoice::Rk4 { dt })?;
        let name = format!("RK4 | dt {dt:.0e} s");
        println!("{}", row(&name, &m, &reference));
    }
    println!("\nPer-run metrics (for the record):");
    println!(
        "reference u_peak {:.6}, e_final {:.6e}",
        reference.u_peak, reference.e_final
    );
    Ok(())
}
