//! Summary numbers of a tracking run, from its recorded rows (e = q − q_d, rows × n).

use serde::Serialize;

use super::problem::TrackingProblem;

/// What a run achieved. Errors in rad (m for prismatic joints), torques in N·m (N).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackingMetrics {
    /// Number of recorded rows.
    pub rows: usize,
    /// √(mean of e² over rows and joints).
    pub rms_error: f64,
    /// The same over the rows with t ≥ duration / 2 (after the transient).
    pub rms_error_second_half: f64,
    /// max |e| over rows and joints.
    pub max_abs_error: f64,
    /// max_i |e_i| at the last row.
    pub final_abs_error: f64,
    /// √(mean of u² over rows and joints).
    pub rms_torque: f64,
    /// max |u_i| over rows, per joint (n).
    pub peak_torque: Vec<f64>,
    /// max over joints with an effort limit of peak |u_i| / limit (`None`: no limits given).
    pub peak_effort_ratio: Option<f64>,
    /// Every q_i within the URDF's position limits at every row.
    pub within_joint_limits: bool,
    /// The estimate the law uses stays in [β_min − ε_β, β_max + ε_β] at every row.
    pub estimate_in_bounds: bool,
    /// The law's estimate at the last row (p).
    pub final_estimate: Vec<f64>,
    /// final_estimate − β_true (p).
    pub final_estimate_error: Vec<f64>,
}

impl TrackingMetrics {
    /// The metrics of rows (t, q, q_d, u: rows × n; `beta_used`: rows × p).
    #[must_use]
    pub fn new(
        problem: &TrackingProblem,
        t: &[f64],
        q: &[f64],
        q_d: &[f64],
        u: &[f64],
        beta_used: &[f64],
    ) -> Self {
        let (n, p) = (problem.ndof(), problem.nparams());
        let rows = t.len();
        let half = 0.5 * problem.setup.duration;
        let (mut sum, mut sum_late, mut late) = (0.0, 0.0, 0usize);
        let mut max_abs: f64 = 0.0;
        let mut within = true;
        for (r, &tr) in t.iter().enumerate() {
            for i in 0..n {
                let k = r * n + i;
                let e = q[k] - q_d[k];
                sum += e * e;
                max_abs = max_abs.max(e.abs());
                if tr >= half {
                    sum_late += e * e;
                }
                within &= q[k] >= problem.lower[i] && q[k] <= problem.upper[i];
            }
            if tr >= half {
                late += n;
            }
        }
        let rms = |s: f64, count: usize| {
            if count == 0 {
                f64::NAN
            } else {
                (s / count as f64).sqrt()
            }
        };
        let final_abs_error = if rows == 0 {
            f64::NAN
        } else {
            (0..n)
                .map(|i| (q[(rows - 1) * n + i] - q_d[(rows - 1) * n + i]).abs())
                .fold(0.0, f64::max)
        };
        let mut peak = vec![0.0_f64; n];
        for row in u.chunks_exact(n.max(1)) {
            for (pk, v) in peak.iter_mut().zip(row) {
                *pk = pk.max(v.abs());
            }
        }
        let peak_effort_ratio = peak
            .iter()
            .zip(&problem.effort)
            .filter(|(_, e)| e.is_finite() && **e > 0.0)
            .map(|(pk, e)| pk / e)
            .reduce(f64::max);
        let estimate_in_bounds = beta_used.chunks_exact(p.max(1)).all(|row| {
            row.iter().enumerate().all(|(c, v)| {
                *v >= problem.beta_min[c] - problem.eps_beta[c]
                    && *v <= problem.beta_max[c] + problem.eps_beta[c]
            })
        });
        let final_estimate = if rows == 0 {
            vec![f64::NAN; p]
        } else {
            beta_used[(rows - 1) * p..rows * p].to_vec()
        };
        let final_estimate_error = final_estimate
            .iter()
            .zip(&problem.beta_true)
            .map(|(e, b)| e - b)
            .collect();
        Self {
            rows,
            rms_error: rms(sum, rows * n),
            rms_error_second_half: rms(sum_late, late),
            max_abs_error: max_abs,
            final_abs_error,
            rms_torque: rms(u.iter().map(|v| v * v).sum(), u.len()),
            peak_torque: peak,
            peak_effort_ratio,
            within_joint_limits: within,
            estimate_in_bounds,
            final_estimate,
            final_estimate_error,
        }
    }
}
