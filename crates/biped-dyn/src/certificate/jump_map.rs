//! The closed-loop jump map Δ_z around the simulated impacts (docs/model.md §2.1, §3.2, §6.1) and
//! its finite-difference constants L_T, L_x, L_β, k_T.
//!
//! For the impact ending step k (stance `side`, reference b_k, planned impact τ_{k+1}) and the
//! re-planned next reference b_{k+1} (built with the planning masses β̂_π of that impact), the
//! physical part maps (T, e⁻, ė⁻, β) to (e⁺, ė⁺):
//!
//!   q⁻ = b_k((T − τ_k)/T_s) + e⁻,  q̇⁻ = b_k′/T_s + ė⁻,
//!   (q⁺, q̇⁺) = impact and relabeling with masses β,
//!   e⁺ = q⁺ − b_{k+1}((T − τ_{k+1})/T_s),  ė⁺ = q̇⁺ − b_{k+1}′/T_s.
//!
//! The controller part is linear: ė⁻ = ξ⁻ − C_c x_c⁻ − D_c e⁻ and the step-start reset
//! x_c⁺ = C_c⁻¹(−ė⁺ − D_c e⁺), ξ⁺ = 0. In the scaled coordinates z′ = (σ x_c, e) this gives
//! Δ_z′(T, x′⁻, β) and its Jacobian R · J_phys · L (see [`JumpJacobian::constants`]) for any
//! compensator gains without new impact-map evaluations. By construction of the plan
//! Δ_z(τ_{k+1}, 0, β̂_π) = 0 ([`ImpactContext::nominal_residual`] checks it).
//!
//! Sampling: the Jacobian of the physical map is taken by central differences at
//! `segment_points` points on the segment from the nominal point (τ_{k+1}, 0, 0, β̂_π) to the
//! actual one (T_{k+1}, e⁻, ė⁻, β) of every impact: that segment is where the Lipschitz
//! inequality ‖Δ_z(actual) − Δ_z(nominal)‖ ≤ L_T|T − τ| + L_x‖x⁻‖ + L_β‖β − β̂_π‖ is used.

use arc_core::singular_values::singular_value_range;
use arc_core::stability::{Spread, StabilityError, estimate_lipschitz};
use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::Serialize;

use crate::gait::Bezier;
use crate::simulation::{EstimatedImpactMap, Setup, SimulationResult};
use crate::{Biped, BipedParams, NDOF, NPARAMS, Side, impact_map};

use super::CertificateError;

/// Inputs of the physical map: [T, e⁻ (9), ė⁻ (9), β (3)].
pub const PHYS_INPUTS: usize = 1 + 2 * NDOF + NPARAMS;
/// Finite-difference steps: time (s), errors (rad, rad/s), masses (kg).
const H_T: f64 = 1e-7;
const H_E: f64 = 1e-6;
const H_BETA: f64 = 1e-6;

/// Everything needed to evaluate Δ_z at one simulated impact.
#[derive(Clone, Debug)]
pub struct ImpactContext {
    /// Index k of the step the impact ends (1-based).
    pub step: usize,
    /// Stance side of step k.
    pub side: Side,
    /// Actual start T_k of step k (s).
    pub start: f64,
    /// Planned start τ_k of step k (s).
    pub planned_start: f64,
    /// Actual impact time T_{k+1} (s).
    pub time: f64,
    /// Planned impact time τ_{k+1} (s).
    pub planned_time: f64,
    /// Step period T_s (s).
    pub period: f64,
    /// Reference of step k.
    pub before: Bezier<NDOF>,
    /// Re-planned reference of step k + 1.
    pub after: Bezier<NDOF>,
    /// The masses the planner used at this impact (β̂_π floored), kg.
    pub planning_masses: [f64; NPARAMS],
    /// The true masses β (kg).
    pub true_masses: [f64; NPARAMS],
    /// Robot geometry.
    pub params: BipedParams,
    /// Recorded pre-impact e⁻ (rad).
    pub e_minus: [f64; NDOF],
    /// Recorded pre-impact ė⁻ (rad/s).
    pub ed_minus: [f64; NDOF],
    /// Recorded pre-impact compensator state x_c⁻.
    pub xc_minus: [f64; NDOF],
}

fn eval(b: &Bezier<NDOF>, s: f64, period: f64) -> ([f64; NDOF], [f64; NDOF]) {
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    b.eval_time(s, period, &mut q, &mut qd, &mut qdd);
    (q, qd)
}

impl ImpactContext {
    /// The physical map [T, e⁻, ė⁻, β] ↦ [e⁺, ė⁺] (18).
    ///
    /// # Errors
    /// The impact map's error (e.g. a non-positive mass or a singular configuration).
    pub fn physical(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        let t = p[0];
        let (qd_k, qdd_k) = eval(
            &self.before,
            (t - self.planned_start) / self.period,
            self.period,
        );
        let mut q = [0.0; NDOF];
        let mut qd = [0.0; NDOF];
        for i in 0..NDOF {
            q[i] = qd_k[i] + p[1 + i];
            qd[i] = qdd_k[i] + p[1 + NDOF + i];
        }
        let masses = [p[19], p[20], p[21]];
        let out = impact_map(&self.params.with_masses(masses), self.side, &q, &qd)
            .map_err(|e| e.to_string())?;
        let (q_n, qd_n) = eval(
            &self.after,
            (t - self.planned_time) / self.period,
            self.period,
        );
        let mut r = vec![0.0; 2 * NDOF];
        for i in 0..NDOF {
            r[i] = out.q_plus[i] - q_n[i];
            r[NDOF + i] = out.qd_plus[i] - qd_n[i];
        }
        Ok(r)
    }

    /// The nominal input (τ_{k+1}, 0, 0, β̂_π).
    #[must_use]
    pub fn nominal_point(&self) -> Vec<f64> {
        let mut p = vec![0.0; PHYS_INPUTS];
        p[0] = self.planned_time;
        p[19..22].copy_from_slice(&self.planning_masses);
        p
    }

    /// The actual input (T_{k+1}, e⁻, ė⁻, β).
    #[must_use]
    pub fn actual_point(&self) -> Vec<f64> {
        let mut p = vec![0.0; PHYS_INPUTS];
        p[0] = self.time;
        p[1..10].copy_from_slice(&self.e_minus);
        p[10..19].copy_from_slice(&self.ed_minus);
        p[19..22].copy_from_slice(&self.true_masses);
        p
    }

    /// ‖Δ_z(τ_{k+1}, 0, β̂_π)‖ as (e⁺, ė⁺): zero by construction of the plan (round-off only).
    ///
    /// # Errors
    /// The impact map's error.
    pub fn nominal_residual(&self) -> Result<f64, String> {
        let r = self.physical(&self.nominal_point())?;
        Ok(r.iter().map(|v| v * v).sum::<f64>().sqrt())
    }

    /// ∂T/∂e of the frozen-error guard z_sw(b_k((T − τ_k)/T_s) + e) = 0 at (T, e):
    /// −∇z_sw/(∇z_sw · q̇_d); its norm is the local timing constant k_T (s/rad).
    ///
    /// # Errors
    /// Kinematics errors.
    pub fn guard_time_gradient(&self, t: f64, e: &[f64; NDOF]) -> Result<f64, CertificateError> {
        let mut biped = Biped::new(self.params, self.side)?;
        let (qd, qdd) = eval(
            &self.before,
            (t - self.planned_start) / self.period,
            self.period,
        );
        let mut q: [f64; NDOF] = std::array::from_fn(|i| qd[i] + e[i]);
        let mut grad = [0.0; NDOF];
        for i in 0..NDOF {
            let q0 = q[i];
            q[i] = q0 + H_E;
            let zp = biped.swing_foot_position(&q)?.z;
            q[i] = q0 - H_E;
            let zm = biped.swing_foot_position(&q)?.z;
            q[i] = q0;
            grad[i] = (zp - zm) / (2.0 * H_E);
        }
        let zdot: f64 = (0..NDOF).map(|i| grad[i] * qdd[i]).sum();
        let gnorm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        Ok(gnorm / zdot.abs())
    }
}

/// Rebuilds the gait of `setup` and replays the recorded impacts of `result` (same times and
/// estimates, hence the same re-planned references).
///
/// # Errors
/// Setup or re-planning errors, or a result without the pre-impact rows.
pub fn replay_impacts(
    setup: &Setup,
    result: &SimulationResult,
) -> Result<Vec<ImpactContext>, CertificateError> {
    let mut gait = setup.build_gait()?;
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let len = result.controller_state_len;
    if len < NDOF {
        return Err(CertificateError::Data(format!(
            "controller state has {len} entries, the compensator needs {NDOF}"
        )));
    }
    let mut out = Vec::new();
    for s in &result.steps {
        let before = gait.bezier().clone();
        let planned_start = gait.planned_step_start();
        let side = gait.side();
        let row = (0..result.t.len())
            .rev()
            .find(|&j| result.step[j] == s.index && result.t[j] == s.end)
            .ok_or_else(|| {
                CertificateError::Data(format!("no pre-impact row for step {}", s.index))
            })?;
        let report = *gait.on_impact(s.end, side, s.beta_hat, &mut reset)?;
        let mut e_minus = [0.0; NDOF];
        let mut ed_minus = [0.0; NDOF];
        let mut xc_minus = [0.0; NDOF];
        for i in 0..NDOF {
            e_minus[i] = result.q[row * NDOF + i] - result.q_des[row * NDOF + i];
            ed_minus[i] = result.qd[row * NDOF + i] - result.qd_des[row * NDOF + i];
            xc_minus[i] = result.controller_state[row * len + i];
        }
        out.push(ImpactContext {
            step: s.index,
            side,
            start: s.start,
            planned_start,
            time: s.end,
            planned_time: gait.planned_step_start(),
            period: gait.period(),
            before,
            after: gait.bezier().clone(),
            planning_masses: report.planning_masses,
            true_masses: setup.robot.masses,
            params: setup.robot,
            e_minus,
            ed_minus,
            xc_minus,
        });
    }
    Ok(out)
}

/// Jacobians of the physical map at the sampled points of all impacts.
#[derive(Clone, Debug)]
pub struct JumpJacobian {
    /// (impact step index, segment parameter s ∈ [0, 1], J_phys 18 × 22).
    pub samples: Vec<(usize, f64, DMatrix<f64>)>,
    /// Local timing constants ‖∂T/∂e‖ of the frozen-error guard at the same points (s/rad).
    pub k_t_linear: Vec<f64>,
    /// Observed |T_{k+1} − τ_{k+1}| / ‖e⁻‖ per impact (s/rad).
    pub k_t_observed: Vec<f64>,
    /// ‖Δ_z(τ, 0, β̂_π)‖ per impact (should be round-off).
    pub nominal_residuals: Vec<f64>,
    /// ‖β − β̂_π‖ per impact (kg).
    pub beta_errors: Vec<f64>,
}

/// The jump constants in one coordinate system, with their spread over the samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct JumpSpreads {
    /// L_T = ‖∂Δ_z′/∂T‖.
    pub l_t: Spread,
    /// L_x = ‖∂Δ_z′/∂x′⁻‖₂.
    pub l_x: Spread,
    /// L_β = ‖∂Δ_z′/∂β‖₂.
    pub l_beta: Spread,
    /// k_T: max(linearized guard, observed ratio) (s/rad).
    pub k_t: Spread,
}

/// Samples the physical map's Jacobian around every impact.
///
/// # Errors
/// A failing impact-map evaluation or kinematics.
pub fn sample_jacobians(
    contexts: &[ImpactContext],
    segment_points: usize,
) -> Result<JumpJacobian, CertificateError> {
    let mut h = vec![H_E; PHYS_INPUTS];
    h[0] = H_T;
    for v in &mut h[19..22] {
        *v = H_BETA;
    }
    let mut out = JumpJacobian {
        samples: Vec::new(),
        k_t_linear: Vec::new(),
        k_t_observed: Vec::new(),
        nominal_residuals: Vec::new(),
        beta_errors: Vec::new(),
    };
    let n = segment_points.max(1);
    for c in contexts {
        let (a, b) = (c.nominal_point(), c.actual_point());
        let points: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let s = if n == 1 {
                    1.0
                } else {
                    i as f64 / (n - 1) as f64
                };
                a.iter().zip(&b).map(|(x, y)| x + s * (y - x)).collect()
            })
            .collect();
        let est = estimate_lipschitz(
            |p: &[f64]| c.physical(p),
            &points,
            &h,
            &[("all", 0..PHYS_INPUTS)],
        )?;
        for (i, j) in est.jacobians.into_iter().enumerate() {
            let s = if n == 1 {
                1.0
            } else {
                i as f64 / (n - 1) as f64
            };
            let p = &points[i];
            let e: [f64; NDOF] = std::array::from_fn(|k| p[1 + k]);
            out.k_t_linear.push(c.guard_time_gradient(p[0], &e)?);
            out.samples.push((c.step, s, j));
        }
        let e_norm = c.e_minus.iter().map(|v| v * v).sum::<f64>().sqrt();
        out.k_t_observed
            .push((c.time - c.planned_time).abs() / e_norm);
        out.nominal_residuals
            .push(c.nominal_residual().map_err(CertificateError::Data)?);
        out.beta_errors.push(
            (0..NPARAMS)
                .map(|i| (c.true_masses[i] - c.planning_masses[i]).powi(2))
                .sum::<f64>()
                .sqrt(),
        );
    }
    Ok(out)
}

/// The linear controller maps for compensator gains (C_c, D_c) and scaling σ:
/// L (18 × 27): x′ = (σx_c, e, ξ) ↦ (e⁻, ė⁻); R (18 × 18): (e⁺, ė⁺) ↦ z′⁺ = (σx_c⁺, e⁺).
#[must_use]
pub fn controller_maps(
    c_c: &DMatrix<f64>,
    d_c: &DMatrix<f64>,
    sigma: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = NDOF;
    let c_inv = c_c
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
    let mut l = DMatrix::zeros(2 * n, 3 * n);
    let mut r = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        l[(i, n + i)] = 1.0;
        l[(n + i, 2 * n + i)] = 1.0;
        r[(n + i, i)] = 1.0;
    }
    l.view_mut((n, 0), (n, n)).copy_from(&(-c_c / sigma));
    l.view_mut((n, n), (n, n)).copy_from(&(-d_c));
    r.view_mut((0, 0), (n, n))
        .copy_from(&(-(&c_inv * d_c) * sigma));
    r.view_mut((0, n), (n, n)).copy_from(&(-&c_inv * sigma));
    (l, r)
}

/// Δ_z′ at a physical input p for gains (C_c, D_c), scaling σ: z′⁺ = R · [e⁺; ė⁺].
///
/// # Errors
/// The impact map's error.
pub fn delta_z(
    c: &ImpactContext,
    p: &[f64],
    c_c: &DMatrix<f64>,
    d_c: &DMatrix<f64>,
    sigma: f64,
) -> Result<DVector<f64>, String> {
    let (_, r) = controller_maps(c_c, d_c, sigma);
    Ok(r * DVector::from_vec(c.physical(p)?))
}

impl JumpJacobian {
    /// L_T, L_x, L_β, k_T in the coordinates (σ, gains).
    #[must_use]
    pub fn constants(&self, c_c: &DMatrix<f64>, d_c: &DMatrix<f64>, sigma: f64) -> JumpSpreads {
        let (l, r) = controller_maps(c_c, d_c, sigma);
        let mut lt = Vec::new();
        let mut lx = Vec::new();
        let mut lb = Vec::new();
        for (_, _, j) in &self.samples {
            let rj = &r * j;
            lt.push(rj.column(0).norm());
            let jx = rj.columns(1, 2 * NDOF) * &l;
            let spectral_norm =
                |m: &DMatrix<f64>| singular_value_range(m).map_or(f64::NAN, |r| r.1);
            lx.push(spectral_norm(&jx));
            lb.push(spectral_norm(&rj.columns(19, NPARAMS).into_owned()));
        }
        let worst_obs = self.k_t_observed.iter().copied().fold(0.0, f64::max);
        let kt: Vec<f64> = self.k_t_linear.iter().map(|k| k.max(worst_obs)).collect();
        JumpSpreads {
            l_t: Spread::of(&lt),
            l_x: Spread::of(&lx),
            l_beta: Spread::of(&lb),
            k_t: Spread::of(&kt),
        }
    }
}

impl From<StabilityError> for CertificateError {
    fn from(e: StabilityError) -> Self {
        CertificateError::Stability(e)
    }
}
