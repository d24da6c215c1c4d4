//! Scalar metrics of a run (docs/model.md §5 "proposed metrics"), computed once in Rust so that
//! single runs, comparisons and sweeps report the same numbers:
//!
//! - per step: RMS of each joint's tracking error e = q − q_d over the step's samples, and
//!   ‖e‖∞ at the step's end (just before touchdown);
//! - the first time ‖e‖∞ < 0.01 rad, and the time after which it stays below (settling);
//! - peak |u_i| per joint, per step and over the run, and the largest ‖f̃‖, over every instant
//!   the plant computed (`SimulationResult::extremes`: each accepted integrator step, not only
//!   the recording grid, which misses short torque peaks);
//! - RMS torque per joint and the chattering index: the total variation
//!   Σ_k |u(t_{k+1}) − u(t_k)| per joint divided by the duration (N·m/s, on the recorded grid);
//! - ‖β̂_π − β‖ at the end, step durations against the plan, and the jump of ‖e‖ and ‖ė‖
//!   across each impact (the pre-impact row and the post-impact row that follows it).

use super::outcome::SimulationResult;
use crate::NDOF;

/// The tracking threshold of the "time until ‖e‖∞ < 0.01 rad" metric (rad).
pub const TRACKING_THRESHOLD: f64 = 0.01;

/// Metrics of one step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepMetrics {
    /// Step index (1-based).
    pub index: usize,
    /// RMS of e_i over the step's samples (rad), per joint.
    pub rms_error: [f64; NDOF],
    /// ‖e‖∞ at the end of the step (rad).
    pub final_error_inf: f64,
    /// Actual duration (s).
    pub duration: f64,
    /// Planned duration (s).
    pub planned_duration: f64,
    /// ‖e‖₂ just before and just after the impact (rad).
    pub error_jump: [f64; 2],
    /// ‖ė‖₂ just before and just after the impact (rad/s).
    pub rate_error_jump: [f64; 2],
    /// Peak |u_i| per joint over the step's computed instants (N·m).
    pub u_peak: [f64; NDOF],
}

/// Metrics of a whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunMetrics {
    /// "completed" or the failure kind.
    pub outcome: &'static str,
    /// Steps completed (impacts reached).
    pub steps_completed: usize,
    /// Per-step metrics of the completed steps.
    pub steps: Vec<StepMetrics>,
    /// First time ‖e‖∞ < 0.01 rad (s, NaN if never).
    pub time_to_threshold: f64,
    /// Time from which ‖e‖∞ stays below 0.01 rad to the end (s, NaN if it does not end below).
    pub settling_time: f64,
    /// Peak |u_i| per joint over every computed instant of the run (N·m).
    pub u_peak: [f64; NDOF],
    /// RMS of u_i per joint (N·m).
    pub u_rms: [f64; NDOF],
    /// Total variation of u_i per joint per second (N·m/s): the chattering index.
    pub chattering: [f64; NDOF],
    /// β̂_π at the end (kg; NaN if the controller holds none).
    pub beta_hat_final: [f64; 3],
    /// ‖β̂_π − β‖ at the end (kg).
    pub beta_error_final: f64,
    /// Largest ‖f̃‖ seen by the plant at a computed instant.
    pub unmodeled_norm_max: f64,
    /// ‖e‖∞ at the last sample (rad).
    pub final_error_inf: f64,
    /// Simulated duration (s).
    pub duration: f64,
}

fn row(v: &[f64], k: usize) -> &[f64] {
    &v[k * NDOF..(k + 1) * NDOF]
}

fn error_inf(r: &SimulationResult, k: usize) -> f64 {
    row(&r.q, k)
        .iter()
        .zip(row(&r.q_des, k))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

fn norm_of_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Computes the metrics of `result` against the true masses `beta` (kg).
#[must_use]
pub fn run_metrics(result: &SimulationResult, beta: [f64; 3]) -> RunMetrics {
    let n = result.t.len();
    let mut steps = Vec::with_capacity(result.steps.len());
    for record in &result.steps {
        let rows: Vec<usize> = (0..n).filter(|&k| result.step[k] == record.index).collect();
        let mut rms = [0.0; NDOF];
        for &k in &rows {
            for (i, r) in rms.iter_mut().enumerate() {
                let e = result.q[k * NDOF + i] - result.q_des[k * NDOF + i];
                *r += e * e;
            }
        }
        let count = rows.len().max(1) as f64;
        rms.iter_mut().for_each(|r| *r = (*r / count).sqrt());
        // the pre-impact row is the last row of the step; the post-impact row follows it
        let pre = rows.last().copied();
        let post = pre.map(|k| k + 1).filter(|&k| k < n);
        let jump = |k: Option<usize>, a: &[f64], b: &[f64]| {
            k.map_or(f64::NAN, |k| norm_of_difference(row(a, k), row(b, k)))
        };
        steps.push(StepMetrics {
            index: record.index,
            rms_error: rms,
            final_error_inf: pre.map_or(f64::NAN, |k| error_inf(result, k)),
            duration: record.end - record.start,
            planned_duration: record.planned_end - record.planned_start,
            error_jump: [
                jump(pre, &result.q, &result.q_des),
                jump(post, &result.q, &result.q_des),
            ],
            rate_error_jump: [
                jump(pre, &result.qd, &result.qd_des),
                jump(post, &result.qd, &result.qd_des),
            ],
            u_peak: result
                .extremes
                .get(record.index - 1)
                .map_or([f64::NAN; NDOF], |e| e.u_peak),
        });
    }
    let errors: Vec<f64> = (0..n).map(|k| error_inf(result, k)).collect();
    let time_to_threshold = errors
        .iter()
        .position(|e| *e < TRACKING_THRESHOLD)
        .map_or(f64::NAN, |k| result.t[k] - result.t[0]);
    let settling_time = match errors.iter().rposition(|e| *e >= TRACKING_THRESHOLD) {
        None if n > 0 => 0.0,
        Some(k) if k + 1 < n => result.t[k + 1] - result.t[0],
        _ => f64::NAN,
    };
    let (mut u_peak, mut u_rms, mut chattering) = ([0.0_f64; NDOF], [0.0; NDOF], [0.0; NDOF]);
    for k in 0..n {
        for i in 0..NDOF {
            let u = result.u[k * NDOF + i];
            u_peak[i] = u_peak[i].max(u.abs());
            u_rms[i] += u * u;
            if k > 0 {
                chattering[i] += (u - result.u[(k - 1) * NDOF + i]).abs();
            }
        }
    }
    let duration = if n > 1 {
        result.t[n - 1] - result.t[0]
    } else {
        0.0
    };
    for e in &result.extremes {
        for (peak, step_peak) in u_peak.iter_mut().zip(&e.u_peak) {
            *peak = peak.max(*step_peak);
        }
    }
    for i in 0..NDOF {
        u_rms[i] = (u_rms[i] / (n.max(1) as f64)).sqrt();
        chattering[i] = if duration > 0.0 {
            chattering[i] / duration
        } else {
            0.0
        };
    }
    let beta_hat_final = if n > 0 {
        let b = &result.beta_hat[(n - 1) * 3..n * 3];
        [b[0], b[1], b[2]]
    } else {
        [f64::NAN; 3]
    };
    RunMetrics {
        outcome: result.outcome.name(),
        steps_completed: result.steps.len(),
        steps,
        time_to_threshold,
        settling_time,
        u_peak,
        u_rms,
        chattering,
        beta_hat_final,
        beta_error_final: norm_of_difference(&beta_hat_final, &beta),
        unmodeled_norm_max: result
            .unmodeled_norm
            .iter()
            .copied()
            .chain(result.extremes.iter().map(|e| e.unmodeled_norm_max))
            .fold(0.0, f64::max),
        final_error_inf: errors.last().copied().unwrap_or(f64::NAN),
        duration,
    }
}
