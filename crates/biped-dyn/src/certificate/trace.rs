//! V_t = V_z + μV_ξ along a simulation (μ = 1 is the paper's V_t), its jumps, the post-impact
//! sequence V_t(T_k⁺), and the step-by-step check of inequality (45)
//! V_t(k+1)⁺ ≤ δ_k V_t(k)⁺ + b_k, plus the continuous-phase inequality
//! V̇ ≤ −k_t3 V + ε between consecutive samples (its integrated form
//! V(t+h) ≤ e^{−k_t3 h}V(t) + (ε/k_t3)(1 − e^{−k_t3 h})).
//!
//! Per row: e = q − q_d, ė = q̇ − q̇_d, x_c from the controller state, ξ = ė + C_c x_c + D_c e,
//! z′ = (σ x_c, e), V_z = z′ᵀP′z′, V_ξ = ½ξᵀM(q)ξ with the true M. V_t(1)⁺ is the first row
//! (after the initial reset, ξ = 0). V_t(k+1)⁺ = V_z(Δ_z′(T_{k+1}, x⁻, β)) from the recorded
//! pre-impact row through the replayed jump map (intermediate post-impact rows are not
//! recorded); the last one is compared with the recorded final post-impact row.

use arc_core::stability::TheoremBounds;
use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::Serialize;

use crate::simulation::SimulationResult;
use crate::{Biped, BipedParams, NDOF, Side};

use super::CertificateError;
use super::jump_map::{ImpactContext, delta_z};

/// The Lyapunov function's coordinates and weights.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceWeights {
    /// σ of z′ = (σ x_c, e).
    pub sigma: f64,
    /// P′ (18 × 18).
    pub p: DMatrix<f64>,
    /// μ (weight of V_ξ).
    pub mu: f64,
    /// C_c.
    pub c_c: DMatrix<f64>,
    /// D_c.
    pub d_c: DMatrix<f64>,
}

/// The trace.
#[derive(Clone, Debug, PartialEq)]
pub struct LyapunovTrace {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Step index of each sample.
    pub step: Vec<usize>,
    /// V_z per sample.
    pub v_z: Vec<f64>,
    /// V_ξ per sample.
    pub v_xi: Vec<f64>,
    /// V = V_z + μV_ξ per sample.
    pub v: Vec<f64>,
    /// (T_k, V(T_k⁺)) for k = 1..K+1.
    pub post_impact: Vec<(f64, f64)>,
    /// (T_{k+1}, V(T_{k+1}⁻)) for k = 1..K.
    pub pre_impact: Vec<(f64, f64)>,
    /// |V(T_{K+1}⁺) from Δ_z − V of the recorded final post-impact row| / V (consistency).
    pub final_post_impact_mismatch: Option<f64>,
}

fn quad(p: &DMatrix<f64>, z: &DVector<f64>) -> f64 {
    (z.transpose() * p * z)[(0, 0)]
}

/// Computes the trace of `result` (robot `params`, impacts `contexts` from
/// [`super::jump_map::replay_impacts`]).
///
/// # Errors
/// Dynamics or reset-map errors.
pub fn lyapunov_trace(
    params: BipedParams,
    result: &SimulationResult,
    contexts: &[ImpactContext],
    w: &TraceWeights,
) -> Result<LyapunovTrace, CertificateError> {
    let n = NDOF;
    let len = result.controller_state_len;
    let mut bipeds = [
        Biped::new(params, Side::Left)?,
        Biped::new(params, Side::Right)?,
    ];
    let mut m = DMatrix::zeros(n, n);
    let rows = result.t.len();
    let mut tr = LyapunovTrace {
        t: result.t.clone(),
        step: result.step.clone(),
        v_z: Vec::with_capacity(rows),
        v_xi: Vec::with_capacity(rows),
        v: Vec::with_capacity(rows),
        post_impact: Vec::new(),
        pre_impact: Vec::new(),
        final_post_impact_mismatch: None,
    };
    for j in 0..rows {
        let e = DVector::from_fn(n, |i, _| result.q[j * n + i] - result.q_des[j * n + i]);
        let ed = DVector::from_fn(n, |i, _| result.qd[j * n + i] - result.qd_des[j * n + i]);
        let xc = DVector::from_fn(n, |i, _| result.controller_state[j * len + i]);
        let xi = &ed + &w.c_c * &xc + &w.d_c * &e;
        let mut z = DVector::zeros(2 * n);
        z.rows_mut(0, n).copy_from(&(&xc * w.sigma));
        z.rows_mut(n, n).copy_from(&e);
        let b = &mut bipeds[usize::from(result.side[j] == Side::Right)];
        b.mass_matrix_into(&result.q[j * n..(j + 1) * n], &mut m)?;
        let v_z = quad(&w.p, &z);
        let v_xi = 0.5 * quad(&m, &xi);
        tr.v_z.push(v_z);
        tr.v_xi.push(v_xi);
        tr.v.push(v_z + w.mu * v_xi);
    }
    if rows > 0 {
        tr.post_impact.push((result.t[0], tr.v[0]));
    }
    for c in contexts {
        let row = (0..rows)
            .rev()
            .find(|&j| result.step[j] == c.step && result.t[j] == c.time);
        if let Some(j) = row {
            tr.pre_impact.push((c.time, tr.v[j]));
        }
        let zp = delta_z(c, &c.actual_point(), &w.c_c, &w.d_c, w.sigma)
            .map_err(CertificateError::Data)?;
        tr.post_impact.push((c.time, quad(&w.p, &zp)));
    }
    if let (Some(last), Some(&(t_last, v_last))) = (contexts.last(), tr.post_impact.last()) {
        if rows > 0 && result.step[rows - 1] == last.step + 1 && result.t[rows - 1] == t_last {
            let v_rec = tr.v[rows - 1];
            tr.final_post_impact_mismatch = Some((v_last - v_rec).abs() / v_rec.abs().max(1e-300));
        }
    }
    Ok(tr)
}

/// One step of the (45) check.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Step45 {
    /// k.
    pub k: usize,
    /// ΔT_k = T_{k+1} − T_k (s).
    pub dt: f64,
    /// V(k)⁺.
    pub v_k: f64,
    /// V(k+1)⁺.
    pub v_next: f64,
    /// δ_k.
    pub delta: f64,
    /// b_k.
    pub b: f64,
    /// δ_k V(k)⁺ + b_k.
    pub rhs: f64,
    /// V(k+1)⁺ ≤ rhs.
    pub holds: bool,
    /// V(T_{k+1}⁻) (before the jump; NaN if not recorded, null in the serialized report).
    #[schemars(with = "Option<f64>")]
    pub v_pre: f64,
    /// The continuous-phase prediction e^{−k_t3ΔT}V(k)⁺ + (ε/k_t3)(1 − e^{−k_t3ΔT}) of V(T_{k+1}⁻).
    pub v_pre_bound: f64,
}

/// Checks (45) step by step with the bounds' δ_k, b_k.
#[must_use]
pub fn check_45(trace: &LyapunovTrace, bounds: &TheoremBounds) -> Vec<Step45> {
    let mut out = Vec::new();
    for k in 0..trace.post_impact.len().saturating_sub(1) {
        let (t0, v0) = trace.post_impact[k];
        let (t1, v1) = trace.post_impact[k + 1];
        let dt = t1 - t0;
        let (delta, b) = (bounds.delta(dt), bounds.b(dt));
        let rhs = delta * v0 + b;
        let decay = (-bounds.kt3 * dt).exp();
        out.push(Step45 {
            k: k + 1,
            dt,
            v_k: v0,
            v_next: v1,
            delta,
            b,
            rhs,
            holds: v1 <= rhs,
            v_pre: trace.pre_impact.get(k).map_or(f64::NAN, |p| p.1),
            v_pre_bound: decay * v0 + bounds.eps / bounds.kt3 * (1.0 - decay),
        });
    }
    out
}

/// Continuous-phase inequality between consecutive samples of the same step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ContinuousCheck {
    /// Intervals checked.
    pub intervals: usize,
    /// Intervals where V(t+h) > e^{−k_t3 h}V(t) + (ε/k_t3)(1 − e^{−k_t3 h}).
    pub violations: usize,
    /// Largest violation V(t+h) − bound.
    pub worst_excess: f64,
    /// Time of the largest violation (s; NaN without violations, null in the serialized
    /// report).
    #[schemars(with = "Option<f64>")]
    pub worst_time: f64,
}

/// Checks V̇ ≤ −k_t3 V + ε in integrated form on every sampled interval.
#[must_use]
pub fn check_continuous(trace: &LyapunovTrace, bounds: &TheoremBounds) -> ContinuousCheck {
    let mut c = ContinuousCheck {
        intervals: 0,
        violations: 0,
        worst_excess: 0.0,
        worst_time: f64::NAN,
    };
    for j in 0..trace.t.len().saturating_sub(1) {
        let h = trace.t[j + 1] - trace.t[j];
        if trace.step[j] != trace.step[j + 1] || h <= 0.0 {
            continue;
        }
        let decay = (-bounds.kt3 * h).exp();
        let bound = decay * trace.v[j] + bounds.eps / bounds.kt3 * (1.0 - decay);
        c.intervals += 1;
        let excess = trace.v[j + 1] - bound;
        if excess > 1e-12 * trace.v[j].abs().max(1e-300) {
            c.violations += 1;
            if excess > c.worst_excess {
                c.worst_excess = excess;
                c.worst_time = trace.t[j + 1];
            }
        }
    }
    c
}
