//! diffsol 0.20.3 (BDF, ESDIRK34, TR-BDF2; nalgebra LU) against biped-dyn's RADAU5 and DOPRI5
//! on the two stiff model problems of docs/work-precision.md.
#![allow(clippy::print_stdout)]
mod closed_loop;
use std::cell::Cell;
use std::time::Instant;

use biped_dyn::integrator::{
    Dopri5Options, FnOde, IntegrateOptions, Method, Outcome, Radau5Options, Recorder, Sampling,
    integrate_until_observed,
};
use diffsol::{
    NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverConfig, OdeSolverMethod, OdeSolverStopReason,
    Vector,
};

#[derive(Clone, Copy)]
enum Problem {
    Sliding,
    Linear,
}

const K: f64 = 100.0;
const C: f64 = 20.0;
const BIGK: f64 = 30.0;
const PHI: f64 = 3e-4;
const LAM: f64 = 10.0;

fn sliding_f(t: f64, x: &[f64], dx: &mut [f64]) {
    let s = x[1] + LAM * x[0];
    let ft = 5.0 * (2.0 * std::f64::consts::PI * t).sin() + 4.0 * (x[1] / 0.1).tanh();
    dx[0] = x[1];
    dx[1] = -K * x[0] - C * x[1] + ft - BIGK * (s / PHI).tanh();
}

fn sliding_jac(_t: f64, x: &[f64], v: &[f64], y: &mut [f64]) {
    let s = x[1] + LAM * x[0];
    let sech2 = |z: f64| 1.0 - z.tanh().powi(2);
    let ds = BIGK / PHI * sech2(s / PHI);
    let j10 = -K - ds * LAM;
    let j11 = -C + 40.0 * sech2(x[1] / 0.1) - ds;
    y[0] = v[1];
    y[1] = j10 * v[0] + j11 * v[1];
}

// Stiff linear: diagonal A with eigenvalues -1 .. -1e6, x' = A(x - g) + g', g = (sin t, cos t, sin 2t, cos 2t)
const L: [f64; 4] = [-1.0, -1e2, -1e4, -1e6];
fn g(t: f64) -> [f64; 4] {
    [t.sin(), t.cos(), (2.0 * t).sin(), (2.0 * t).cos()]
}
fn dg(t: f64) -> [f64; 4] {
    [
        t.cos(),
        -t.sin(),
        2.0 * (2.0 * t).cos(),
        -2.0 * (2.0 * t).sin(),
    ]
}
// a fixed rotation couples the components (A = Q diag(L) Q^T, Q a Householder reflection)
fn q() -> [[f64; 4]; 4] {
    let v = [1.0, 2.0, -1.0, 0.5];
    let vv: f64 = v.iter().map(|x| x * x).sum();
    std::array::from_fn(|i| {
        std::array::from_fn(|j| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv)
    })
}
fn a_mat() -> [[f64; 4]; 4] {
    let q = q();
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| q[i][k] * L[k] * q[j][k]).sum()))
}
fn linear_f(a: &[[f64; 4]; 4], t: f64, x: &[f64], dx: &mut [f64]) {
    let (gg, d) = (g(t), dg(t));
    for i in 0..4 {
        dx[i] = d[i] + (0..4).map(|j| a[i][j] * (x[j] - gg[j])).sum::<f64>();
    }
}
fn linear_exact(t: f64) -> Vec<f64> {
    let q = q();
    let g0 = g(0.0);
    let d: Vec<f64> = (0..4).map(|i| X0L[i] - g0[i]).collect();
    let c: Vec<f64> = (0..4)
        .map(|k| (0..4).map(|i| q[i][k] * d[i]).sum::<f64>() * (L[k] * t).exp())
        .collect();
    let gt = g(t);
    (0..4)
        .map(|i| gt[i] + (0..4).map(|k| q[i][k] * c[k]).sum::<f64>())
        .collect()
}
const X0L: [f64; 4] = [1.0, 0.0, -1.0, 2.0];

struct Res {
    name: String,
    rhs: usize,
    jac: String,
    steps: usize,
    err_end: f64,
    err_samples: f64,
    wall_us: f64,
}

fn span(p: Problem) -> (f64, Vec<f64>, f64) {
    match p {
        Problem::Sliding => (2.0, vec![0.2, 0.3], 0.01),
        Problem::Linear => (1.0, X0L.to_vec(), 0.01),
    }
}

fn samples(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|k| (k as f64 * dt).min(t_end)).collect()
}

fn ours(p: Problem, method: Method, name: String) -> (Res, Vec<f64>) {
    let (t_end, x0, dt) = span(p);
    let a = a_mat();
    let mut rec = Recorder::default();
    let mut opts = IntegrateOptions::new(method);
    opts.sampling = Sampling::At(samples(t_end, dt));
    let start = Instant::now();
    let run = match p {
        Problem::Sliding => integrate_until_observed(
            &mut FnOde::new(2, sliding_f),
            0.0,
            &x0,
            t_end,
            &mut [],
            &opts,
            &mut rec,
        ),
        Problem::Linear => integrate_until_observed(
            &mut FnOde::new(4, |t, x: &[f64], dx: &mut [f64]| linear_f(&a, t, x, dx)),
            0.0,
            &x0,
            t_end,
            &mut [],
            &opts,
            &mut rec,
        ),
    }
    .expect("valid");
    let wall_us = start.elapsed().as_secs_f64() * 1e6;
    assert!(
        matches!(run.outcome, Outcome::Reached { .. }),
        "{name}: {:?}",
        run.outcome
    );
    let s = run.stats;
    (
        Res {
            name,
            rhs: s.rhs_evals as usize,
            jac: format!("{} Jacobians, {} LU", s.jac_evals, s.lu_decomps),
            steps: s.accepted as usize,
            err_end: 0.0,
            err_samples: 0.0,
            wall_us,
        },
        rec.x,
    )
}

fn diffsol_run(p: Problem, which: &str, rtol: f64, atol: f64) -> (Res, Vec<f64>) {
    let (t_end, x0, dt) = span(p);
    let n = x0.len();
    let evals = Cell::new(0_usize);
    let jvps = Cell::new(0_usize);
    let a = a_mat();
    let x0c = x0.clone();
    let builder = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(rtol)
        .atol(vec![atol; n])
        .rhs_implicit(
            |x, _p, t, y| {
                evals.set(evals.get() + 1);
                match p {
                    Problem::Sliding => sliding_f(t, x, y),
                    Problem::Linear => linear_f(&a, t, x, y),
                }
            },
            |x, _p, t, v, y| {
                jvps.set(jvps.get() + 1);
                match p {
                    Problem::Sliding => sliding_jac(t, x, v, y),
                    Problem::Linear => {
                        for i in 0..4 {
                            y[i] = (0..4).map(|j| a[i][j] * v[j]).sum();
                        }
                    }
                }
            },
        )
        .init(move |_p, _t, y| y.copy_from_slice(&x0c), n);
    let problem = builder.build().expect("problem");
    let ts = samples(t_end, dt);
    let start = Instant::now();
    let mut out = Vec::new();
    macro_rules! drive {
        ($solver:expr) => {{
            let mut solver = $solver;
            *solver.config_mut().as_base_mut().maximum_number_timesteps = 100_000_000;
            solver.set_stop_time(t_end).expect("tstop");
            let mut next = 0;
            out.extend_from_slice(&x0);
            next += 1;
            loop {
                let reason = solver.step().expect("step");
                let t_now = solver.state().t;
                while next < ts.len() && ts[next] <= t_now {
                    let y = solver.interpolate(ts[next]).expect("interp");
                    out.extend_from_slice(&y.clone_as_vec());
                    next += 1;
                }
                if matches!(reason, OdeSolverStopReason::TstopReached) {
                    break;
                }
            }
            let st = solver.get_statistics().clone();
            (st.number_of_steps, st.number_of_linear_solver_setups)
        }};
    }
    let (steps, setups) = match which {
        "BDF" => drive!(problem.bdf::<NalgebraLU<f64>>().expect("bdf")),
        "ESDIRK34" => drive!(problem.esdirk34::<NalgebraLU<f64>>().expect("esdirk")),
        _ => drive!(problem.tr_bdf2::<NalgebraLU<f64>>().expect("trbdf2")),
    };
    let wall_us = start.elapsed().as_secs_f64() * 1e6;
    (
        Res {
            name: format!("diffsol {which} | rtol {rtol:.0e}"),
            rhs: evals.get(),
            jac: format!("{} jvp, {setups} setups", jvps.get()),
            steps,
            err_end: 0.0,
            err_samples: 0.0,
            wall_us,
        },
        out,
    )
}

fn main() {
    if std::env::args().any(|a| a == "--closed-loop") {
        closed_loop::run();
        return;
    }
    for p in [Problem::Sliding, Problem::Linear] {
        let (t_end, x0, _) = span(p);
        let n = x0.len();
        let reference: Vec<f64> = match p {
            Problem::Sliding => {
                ours(
                    p,
                    Method::Dopri5(Dopri5Options::with_tol(1e-13, 1e-13)),
                    String::new(),
                )
                .1
            }
            Problem::Linear => samples(t_end, 0.01)
                .iter()
                .flat_map(|&t| linear_exact(t))
                .collect(),
        };
        println!(
            "\n### {}\n",
            match p {
                Problem::Sliding =>
                    "sliding-mode oscillator, K/φ = 1e5 s⁻¹, t ∈ [0, 2] (reference DOPRI5 rtol 1e-13)",
                Problem::Linear =>
                    "stiff linear system, eigenvalues −1 … −1e6, t ∈ [0, 1] (exact solution)",
            }
        );
        println!(
            "| solver | setting | rhs evals | Jacobian work | steps | error at t_end | max error on 10 ms samples | time [µs] |"
        );
        println!("|---|---|---:|---|---:|---:|---:|---:|");
        let mut rows = Vec::new();
        for rtol in [1e-6, 1e-8, 1e-10] {
            let atol = rtol * 1e-2;
            rows.push(ours(
                p,
                Method::Radau5(Radau5Options::with_tol(rtol, atol)),
                format!("biped-dyn RADAU5 | rtol {rtol:.0e}"),
            ));
            for which in ["BDF", "ESDIRK34", "TR-BDF2"] {
                rows.push(diffsol_run(p, which, rtol, atol));
            }
        }
        rows.push(ours(
            p,
            Method::Dopri5(Dopri5Options::with_tol(1e-8, 1e-10)),
            "biped-dyn DOPRI5 | rtol 1e-8".into(),
        ));
        for (mut r, xs) in rows {
            let m = reference.len().min(xs.len());
            r.err_samples = (0..m)
                .map(|i| (xs[i] - reference[i]).abs())
                .fold(0.0, f64::max);
            if xs.len() != reference.len() {
                r.err_samples = f64::NAN;
            }
            r.err_end = (0..n)
                .map(|i| (xs[xs.len() - n + i] - reference[reference.len() - n + i]).abs())
                .fold(0.0, f64::max);
            println!(
                "| {} | {} | {} | {} | {:.1e} | {:.1e} | {:.0} |",
                r.name, r.rhs, r.jac, r.steps, r.err_end, r.err_samples, r.wall_us
            );
        }
    }
}
