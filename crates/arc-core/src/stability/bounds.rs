//! The constants and conditions of Theorem 1 (paper Section IV, docs/model.md §6.1), in whatever
//! coordinates P_z, Q_z and the jump constants were computed in (all must agree).
//!
//! - k1 = λmin(P_z), k2 = λmax(P_z), k3 = λmin(Q_z)/k2 (eq. (23)); λ_ξ = 2λmin(K_ξ)/k_M.
//! - Continuous phase V̇_t ≤ −k_t3 V_t + ε with, as printed ([`ContinuousRate::Paper`]):
//!   k_t1 = min(k1, k_m/2), k_t2 = max(k2, k_M/2), k_t3 = min(k3, λ_ξ), ε = ε_max.
//!   This rests on eq. (25) V̇_z ≤ −k3 V_z, which drops the coupling 2zᵀP_zB_zξ (docs/model.md §6.3
//!   erratum 8). [`ContinuousRate::Composite`] is the corrected bound for V = V_z + μV_ξ:
//!   V̇ ≤ −xᵀW_μx + με_max with W_μ = [[Q_z, −P_zB_z], [−B_zᵀP_z, μK_ξ]], so
//!   k_t1 = min(k1, μk_m/2), k_t2 = max(k2, μk_M/2), k_t3 = λmin(W_μ)/k_t2, ε = με_max
//!   ([`composite_rate`] gives λmin(W_μ)).
//! - Jump ‖z⁺‖ ≤ (L_T k_T + L_x)‖x⁻‖ + L_β β_M; L_Δx = 2(L_T k_T + L_x)².
//! - Step map V_t(k+1)⁺ ≤ δ_k V_t(k)⁺ + b_k with δ_k = (k_t2 L_Δx/k_t1) e^{−k_t3 ΔT_k},
//!   b_k = 2k_t2 L_β² β_M² + (k_t2 L_Δx ε/(k_t1 k_t3))(1 − e^{−k_t3 ΔT_k});
//!   δ_max = δ(ΔT_min), b_max = b(ΔT_max).
//! - (C6): δ_max < 1 ⇔ margin k_t3 − ln(k_t2 L_Δx/k_t1)/ΔT_min > 0; then V_t⁺ converges to at
//!   most b_max/(1 − δ_max).

use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::Serialize;

use super::hurwitz::symmetric_eigen_range;
use super::lyapunov::LyapunovSolution;

/// k1, k2, k3 of eq. (23).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct LyapunovConstants {
    /// λmin(P_z).
    pub k1: f64,
    /// λmax(P_z).
    pub k2: f64,
    /// λmin(Q_z)/k2 (s⁻¹).
    pub k3: f64,
}

impl LyapunovConstants {
    /// From a Lyapunov solution.
    #[must_use]
    pub fn from_solution(s: &LyapunovSolution) -> Self {
        Self {
            k1: s.eig_min,
            k2: s.eig_max,
            k3: s.q_eig_min / s.eig_max,
        }
    }

    /// The constants of c·P for c·Q (k3 is scale-free).
    #[must_use]
    pub fn scaled(&self, c: f64) -> Self {
        Self {
            k1: self.k1 * c,
            k2: self.k2 * c,
            k3: self.k3,
        }
    }
}

/// Plant and sliding-gain constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantConstants {
    /// k_m: lower eigenvalue bound of M(q) over the walking region (kg·m²).
    pub k_m: f64,
    /// k_M: upper eigenvalue bound of M(q) over the walking region (kg·m²).
    pub k_big_m: f64,
    /// λmin(K_ξ).
    pub k_xi_min: f64,
    /// ε_max, the bound on ξᵀ(u_r + Yβ̃_π − f̃) (docs/model.md §6.3 erratum 9: (1 + ε2)φ).
    pub eps_max: f64,
}

impl PlantConstants {
    /// λ_ξ = 2λmin(K_ξ)/k_M.
    #[must_use]
    pub fn lambda_xi(&self) -> f64 {
        2.0 * self.k_xi_min / self.k_big_m
    }
}

/// The reset-map constants and the timing bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpConstants {
    /// L_T: Lipschitz constant of Δ_z in the impact time.
    pub l_t: f64,
    /// k_T: |T_{k+1} − τ_{k+1}| ≤ k_T ‖x⁻‖.
    pub k_t: f64,
    /// L_x: Lipschitz constant of Δ_z in the pre-impact state x⁻ = (z⁻, ξ⁻).
    pub l_x: f64,
    /// L_β: Lipschitz constant of Δ_z in the parameters.
    pub l_beta: f64,
    /// β_M = ‖β_max − β_min + ε_β‖.
    pub beta_m: f64,
}

impl JumpConstants {
    /// L_Δx = 2(L_T k_T + L_x)².
    #[must_use]
    pub fn l_dx(&self) -> f64 {
        2.0 * (self.l_t * self.k_t + self.l_x).powi(2)
    }
}

/// Which continuous-phase bound is used; serialized as `rate: "paper"` or
/// `rate: "composite"` beside its data.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "rate", rename_all = "lowercase")]
pub enum ContinuousRate {
    /// As printed in the paper (k_t3 = min(k3, λ_ξ)); not established (erratum 8).
    Paper,
    /// V = V_z + μ V_ξ with the coupling term bounded through W_μ; λmin(W_μ) from
    /// [`composite_rate`].
    Composite {
        /// μ > 0.
        mu: f64,
        /// λmin(W_μ).
        lambda_w: f64,
    },
}

/// λmin(W_μ), W_μ = [[Q, −P B_z], [−B_zᵀ P, μ K_ξ]], B_z = [0; I] (the last `k_xi.nrows()`
/// coordinates of z are e). Positive means V_z + μV_ξ decreases outside a neighbourhood of zero
/// set by ε. NaN when an input is not finite or the eigenvalue iteration does not converge
/// (a NaN rate fails every margin downstream).
#[must_use]
pub fn composite_rate(p: &DMatrix<f64>, q: &DMatrix<f64>, k_xi: &DMatrix<f64>, mu: f64) -> f64 {
    let nz = p.nrows();
    let n = k_xi.nrows();
    let mut w = DMatrix::zeros(nz + n, nz + n);
    w.view_mut((0, 0), (nz, nz)).copy_from(q);
    // P B_z = last n columns of P
    let pb = p.columns(nz - n, n).into_owned();
    w.view_mut((0, nz), (nz, n)).copy_from(&(-&pb));
    w.view_mut((nz, 0), (n, nz)).copy_from(&(-pb.transpose()));
    w.view_mut((nz, nz), (n, n)).copy_from(&(k_xi * mu));
    symmetric_eigen_range("W_mu", &w).map_or(f64::NAN, |(lo, _)| lo)
}

/// Every derived quantity of Theorem 1; serialized flat (the rate's and k1, k2, k3 beside the
/// rest).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct TheoremBounds {
    /// The rate bound used.
    #[serde(flatten)]
    pub rate: ContinuousRate,
    /// k1, k2, k3.
    #[serde(flatten)]
    pub lyapunov: LyapunovConstants,
    /// λ_ξ = 2λmin(K_ξ)/k_M.
    pub lambda_xi: f64,
    /// k_t1.
    pub kt1: f64,
    /// k_t2.
    pub kt2: f64,
    /// k_t3 (s⁻¹).
    pub kt3: f64,
    /// ε used in the continuous-phase bound (ε_max, or μ ε_max).
    pub eps: f64,
    /// L_Δx = 2(L_T k_T + L_x)².
    pub l_dx: f64,
    /// 2 k_t2 L_β² β_M², the worst-case parameter part of b.
    pub b_parameter: f64,
    /// ΔT_min (s).
    pub dt_min: f64,
    /// ΔT_max (s).
    pub dt_max: f64,
    /// δ_max = δ(ΔT_min).
    pub delta_max: f64,
    /// b_max = b(ΔT_max).
    pub b_max: f64,
    /// (C5): A_z Hurwitz (as supplied).
    pub c5: bool,
    /// (C6): δ_max < 1 (and k_t3 > 0).
    pub c6: bool,
    /// (C6) margin k_t3 − ln(k_t2 L_Δx/k_t1)/ΔT_min (s⁻¹); > 0 ⇔ (C6).
    pub c6_margin: f64,
    /// ln(k_t2 L_Δx/k_t1)/k_t3: the smallest ΔT_min for which (C6) would hold (s; not finite
    /// when k_t3 ≤ 0, null in the serialized report).
    #[schemars(with = "Option<f64>")]
    pub required_dt_min: f64,
    /// b_max/(1 − δ_max) (∞ when (C6) fails, null in the serialized report).
    #[schemars(with = "Option<f64>")]
    pub ultimate_bound: f64,
}

impl TheoremBounds {
    /// δ_k for a step of duration `dt`.
    #[must_use]
    pub fn delta(&self, dt: f64) -> f64 {
        self.kt2 * self.l_dx / self.kt1 * (-self.kt3 * dt).exp()
    }

    /// b_k for a step of duration `dt`.
    #[must_use]
    pub fn b(&self, dt: f64) -> f64 {
        self.b_parameter
            + self.kt2 * self.l_dx * self.eps / (self.kt1 * self.kt3)
                * (1.0 - (-self.kt3 * dt).exp())
    }
}

/// Evaluates Theorem 1 for the given constants. `c5` is whether A_z is Hurwitz.
#[must_use]
pub fn theorem_bounds(
    lyapunov: LyapunovConstants,
    plant: PlantConstants,
    jump: JumpConstants,
    dt_min: f64,
    dt_max: f64,
    rate: ContinuousRate,
    c5: bool,
) -> TheoremBounds {
    let LyapunovConstants { k1, k2, k3 } = lyapunov;
    let lambda_xi = plant.lambda_xi();
    let (kt1, kt2, kt3, eps) = match rate {
        ContinuousRate::Paper => (
            k1.min(plant.k_m / 2.0),
            k2.max(plant.k_big_m / 2.0),
            k3.min(lambda_xi),
            plant.eps_max,
        ),
        ContinuousRate::Composite { mu, lambda_w } => {
            let kt2 = k2.max(mu * plant.k_big_m / 2.0);
            (
                k1.min(mu * plant.k_m / 2.0),
                kt2,
                lambda_w / kt2,
                mu * plant.eps_max,
            )
        }
    };
    let l_dx = jump.l_dx();
    let log_gain = (kt2 * l_dx / kt1).ln();
    let mut out = TheoremBounds {
        rate,
        lyapunov,
        lambda_xi,
        kt1,
        kt2,
        kt3,
        eps,
        l_dx,
        b_parameter: 2.0 * kt2 * jump.l_beta.powi(2) * jump.beta_m.powi(2),
        dt_min,
        dt_max,
        delta_max: f64::NAN,
        b_max: f64::NAN,
        c5,
        c6: false,
        c6_margin: kt3 - log_gain / dt_min,
        required_dt_min: if kt3 > 0.0 {
            log_gain / kt3
        } else {
            f64::INFINITY
        },
        ultimate_bound: f64::INFINITY,
    };
    out.delta_max = out.delta(dt_min);
    out.b_max = out.b(dt_max);
    out.c6 = kt3 > 0.0 && out.delta_max < 1.0 && out.delta_max.is_finite();
    if out.c6 {
        out.ultimate_bound = out.b_max / (1.0 - out.delta_max);
    }
    out
}
