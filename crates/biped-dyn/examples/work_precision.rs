//! Work-precision study of RK4 (fixed dt) and DOPRI5 (rtol) on two stiff-ish test problems.
//!
//! 1. Van der Pol, μ = 10, x(0) = (2, 0), t ∈ [0, 12]: slow branch plus one fast jump.
//! 2. A boundary-layer sliding-mode oscillator that mimics the ARC closed loop's stiffness
//!    (docs/model.md §4.3): ẍ = −k x − c ẋ + f̃(t, ẋ) − K tanh(s/φ), s = ẋ + λ x, with
//!    K/φ = 1e5 s⁻¹ (the robust term's slope inside the boundary layer) and the baseline
//!    disturbance f̃ = 5 sin(2πt) + 4 tanh(ẋ/0.1); t ∈ [0, 2].
//!
//! The reference is DOPRI5 at rtol = atol = 1e-13; its own error is estimated against a
//! second reference at rtol = atol = 1e-12 and printed. Errors are max-norms of the state
//! error, at t_end and over samples every 10 ms (through dense output / Hermite).
//!
//! Run: `cargo run --release -p biped-dyn --example work_precision`.
#![allow(clippy::print_stdout)] // a report printer

use std::convert::Infallible;
use std::time::Instant;

use biped_dyn::integrator::{
    Dopri5Options, FnOde, IntegrateOptions, Method, OdeSystem, Outcome, Recorder, Sampling,
    integrate_until_observed,
};

const SAMPLE: f64 = 0.01;

struct Problem {
    name: &'static str,
    x0: Vec<f64>,
    t_end: f64,
    make: fn() -> Box<dyn OdeSystem<Error = Infallible>>,
    dts: &'static [f64],
    rtols: &'static [f64],
}

fn vdp() -> Box<dyn OdeSystem<Error = Infallible>> {
    let mu = 10.0;
    Box::new(FnOde::new(2, move |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }))
}

fn sliding() -> Box<dyn OdeSystem<Error = Infallible>> {
    let (k, c, big_k, phi, lambda) = (100.0, 20.0, 30.0, 3e-4, 10.0);
    Box::new(FnOde::new(2, move |t, x: &[f64], dx: &mut [f64]| {
        let s = x[1] + lambda * x[0];
        let ft = 5.0 * (2.0 * std::f64::consts::PI * t).sin() + 4.0 * (x[1] / 0.1).tanh();
        dx[0] = x[1];
        dx[1] = -k * x[0] - c * x[1] + ft - big_k * (s / phi).tanh();
    }))
}

struct Row {
    evals: u64,
    accepted: u64,
    rejected: u64,
    err_end: f64,
    err_traj: f64,
    micros: u128,
    status: &'static str,
}

fn solve(p: &Problem, method: Method) -> (Recorder, Row, Vec<f64>) {
    let mut sys = (p.make)();
    let mut rec = Recorder::default();
    let mut opts = IntegrateOptions::new(method);
    opts.sampling = Sampling::Every(SAMPLE);
    let start = Instant::now();
    let run = integrate_until_observed(&mut sys, 0.0, &p.x0, p.t_end, &mut [], &opts, &mut rec);
    let micros = start.elapsed().as_micros();
    let (status, x_end, stats) = match run {
        Ok(r) => {
            let status = match r.outcome {
                Outcome::Reached { .. } => "ok",
                Outcome::Failed { .. } => "FAILED",
                Outcome::Event { .. } => "event?",
            };
            (status, r.outcome.x().to_vec(), r.stats)
        }
        Err(_) => (
            "config error",
            vec![f64::NAN; p.x0.len()],
            Default::default(),
        ),
    };
    let row = Row {
        evals: stats.rhs_evals,
        accepted: stats.accepted,
        rejected: stats.rejected,
        err_end: f64::NAN,
        err_traj: f64::NAN,
        micros,
        status,
    };
    (rec, row, x_end)
}

fn max_err(a: &[f64], b: &[f64]) -> f64 {
    let e = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if a.iter().all(|v| v.is_finite()) {
        e
    } else {
        f64::INFINITY
    }
}

fn compare(row: &mut Row, rec: &Recorder, x_end: &[f64], reference: &(Recorder, Vec<f64>)) {
    row.err_end = max_err(x_end, &reference.1);
    row.err_traj = if rec.x.len() == reference.0.x.len() {
        max_err(&rec.x, &reference.0.x)
    } else {
        f64::INFINITY // stopped early (failure): trajectory incomplete
    };
}

fn fmt_e(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1e}")
    } else {
        "—".to_string()
    }
}

fn main() {
    let problems = [
        Problem {
            name: "Van der Pol μ = 10, t ∈ [0, 12]",
            x0: vec![2.0, 0.0],
            t_end: 12.0,
            make: vdp,
            dts: &[1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4],
            rtols: &[1e-4, 1e-6, 1e-8, 1e-10, 1e-12],
        },
        Problem {
            name: "sliding-mode oscillator, K/φ = 1e5 s⁻¹, t ∈ [0, 2]",
            x0: vec![0.2, 0.3],
            t_end: 2.0,
            make: sliding,
            dts: &[1e-4, 5e-5, 2.5e-5, 2e-5, 1e-5, 5e-6, 2e-6],
            rtols: &[1e-4, 1e-6, 1e-8, 1e-10, 1e-12],
        },
    ];
    for p in &problems {
        let refm = |tol: f64| Method::Dopri5(Dopri5Options::with_tol(tol, tol));
        let (r13, _, x13) = solve(p, refm(1e-13));
        let (r12, _, x12) = solve(p, refm(1e-12));
        let reference = (r13, x13);
        let ref_err = max_err(&r12.x, &reference.0.x).max(max_err(&x12, &reference.1));
        println!("### {}\n", p.name);
        println!(
            "Reference: DOPRI5 rtol = atol = 1e-13 (differs from rtol 1e-12 by {ref_err:.1e}).\n"
        );
        println!(
            "| method | setting | rhs evals | accepted | rejected | error at t_end | max error on 10 ms samples | time [µs] | status |"
        );
        println!("|---|---|---:|---:|---:|---:|---:|---:|---|");
        for &dt in p.dts {
            let (rec, mut row, x) = solve(p, Method::Rk4 { dt });
            compare(&mut row, &rec, &x, &reference);
            print_row("RK4", &format!("dt = {dt:e}"), &row);
        }
        for &rtol in p.rtols {
            let (rec, mut row, x) = solve(
                p,
                Method::Dopri5(Dopri5Options::with_tol(rtol, rtol * 1e-2)),
            );
            compare(&mut row, &rec, &x, &reference);
            print_row(
                "DOPRI5",
                &format!("rtol = {rtol:.0e}, atol = {:.0e}", rtol * 1e-2),
                &row,
            );
        }
        println!();
    }
}

fn print_row(method: &str, setting: &str, r: &Row) {
    println!(
        "| {method} | {setting} | {} | {} | {} | {} | {} | {} | {} |",
        r.evals,
        r.accepted,
        r.rejected,
        fmt_e(r.err_end),
        fmt_e(r.err_traj),
        r.micros,
        r.status
    );
}
