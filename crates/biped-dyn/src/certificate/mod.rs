//! A numerical certificate of the paper's Theorem 1 (Section IV, docs/model.md §6) for a simulated
//! setup: every constant of the theorem, (C5) and (C6), the ultimate bound, and the check of
//! inequality (45) along the run. General math: `arc_core::stability`; derivation, sampling
//! choices and what this does and does not prove: `docs/theorem1.md`.
//!
//! - [`mass_bounds`]: k_m, k_M over the walking region (reference ± error envelope).
//! - [`jump_map`]: Δ_z around the simulated impacts (replayed plan), L_T, L_x, L_β, k_T.
//! - [`trace`]: V_t along the run, V_t(T_k⁺), (45) step by step, continuous-phase check.
//! - [`report`](mod@report): Markdown and JSON text of a [`Certificate`].
//!
//! Two continuous-phase bounds are evaluated side by side ([`ContinuousRate`]): the paper's as
//! printed (k_t3 = min(k3, λ_ξ), which drops the coupling term, erratum 8) and the composite
//! bound that accounts for it. For each, Q_z and the coordinate scaling σ are searched to
//! maximize the (C6) margin. The compensator must be uniform (A_c, B_c, C_c, D_c, K_ξ scalar
//! multiples of I) so the search can use the per-joint 2 × 2 block; the best point is re-checked
//! on the full 18 × 18 equation.

pub mod jump_map;
pub mod mass_bounds;
pub mod options;
/// Markdown and JSON text of a certificate.
pub mod report;
pub mod trace;

use std::collections::HashMap;

use arc_core::DynamicsError;
use arc_core::control::ArcGains;
use arc_core::stability::{
    ContinuousRate, JumpConstants, LyapunovConstants, PlantConstants, SearchSpace, StabilityError,
    TheoremBounds, composite_rate, scaled_a, search_q_and_scaling, solve_lyapunov, theorem_bounds,
};
use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::{Serialize, Serializer};
use thiserror::Error;

use crate::NDOF;
use crate::gait::GaitError;
use crate::simulation::{Setup, SetupError, SimulationResult};

pub use jump_map::{ImpactContext, JumpJacobian, JumpSpreads, replay_impacts, sample_jacobians};
pub use mass_bounds::{MassBounds, RegionSampling, walking_region_mass_bounds};
pub use options::{CertificateOptions, certifiable, read_grid};
pub use trace::{
    ContinuousCheck, LyapunovTrace, Step45, TraceWeights, check_45, check_continuous,
    lyapunov_trace,
};

/// Why a certificate could not be computed.
#[derive(Debug, Error)]
pub enum CertificateError {
    /// Building the setup's objects failed.
    #[error("setup: {0}")]
    Setup(#[from] SetupError),
    /// Replaying the gait failed.
    #[error("gait: {0}")]
    Gait(#[from] GaitError),
    /// Dynamics failed.
    #[error("dynamics: {0}")]
    Dynamics(#[from] DynamicsError),
    /// A stability computation failed.
    #[error("stability: {0}")]
    Stability(StabilityError),
    /// The data do not allow the computation.
    #[error("{0}")]
    Data(String),
}

/// Gain-independent data of a run: impacts, reset-map Jacobians, mass bounds, timing.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The replayed impacts.
    pub contexts: Vec<ImpactContext>,
    /// Physical reset-map Jacobians at the sampled points.
    pub jacobian: JumpJacobian,
    /// k_m, k_M.
    pub mass: MassBounds,
    /// Step durations T_{k+1} − T_k of the run (s).
    pub durations: Vec<f64>,
    /// ΔT_min = min simulated duration (s).
    pub dt_min: f64,
    /// ΔT_max = max(simulated durations, T_s) (s).
    pub dt_max: f64,
    /// Plan period T_s (s).
    pub period: f64,
    /// Plan-side limits on a step duration: (min_step_fraction·T_s, (phase max − phase min)·T_s).
    pub plan_duration_limits: (f64, f64),
}

/// Replays the run and samples everything that does not depend on the gains.
///
/// # Errors
/// [`CertificateError`].
pub fn analyze(
    setup: &Setup,
    result: &SimulationResult,
    options: &CertificateOptions,
) -> Result<Analysis, CertificateError> {
    if result.steps.is_empty() {
        return Err(CertificateError::Data(
            "the run completed no step (no impact to analyse)".into(),
        ));
    }
    let contexts = replay_impacts(setup, result)?;
    let jacobian = sample_jacobians(&contexts, options.segment_points)?;
    let mass = walking_region_mass_bounds(setup.robot, result, options.region)?;
    let durations: Vec<f64> = result.steps.iter().map(|s| s.end - s.start).collect();
    let period = contexts[0].period;
    let dt_min = durations.iter().copied().fold(f64::INFINITY, f64::min);
    let dt_max = durations.iter().copied().fold(period, f64::max);
    let range = setup.gait.options.phase_range;
    Ok(Analysis {
        contexts,
        jacobian,
        mass,
        durations,
        dt_min,
        dt_max,
        period,
        plan_duration_limits: (
            setup.simulation.limits.min_step_fraction * period,
            (range.max - range.min) * period,
        ),
    })
}

/// The certificate under one continuous-phase bound, at its best searched point.
/// Serialized with the per-joint blocks as lists of rows, the reset-map spreads beside the
/// rest, `steps` as `steps_45`; without the Lyapunov constants (in `bounds`) and the
/// post-impact sequence (in the trace).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RateCertificate {
    /// "paper" or "composite".
    pub name: &'static str,
    /// σ of z′ = (σ x_c, e).
    pub sigma: f64,
    /// Q_z′ per-joint block (2 × 2).
    #[serde(serialize_with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub q_block: DMatrix<f64>,
    /// P_z′ per-joint block (2 × 2).
    #[serde(serialize_with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub p_block: DMatrix<f64>,
    /// Residual of the full 18 × 18 Lyapunov equation at this point.
    pub full_residual: f64,
    /// k1, k2, k3.
    #[serde(skip)]
    pub lyapunov: LyapunovConstants,
    /// L_T, L_x, L_β, k_T with spreads (in these coordinates).
    #[serde(flatten)]
    pub jump: JumpSpreads,
    /// λmin(W_μ) (composite only; NaN for the paper's bound, null in the serialized report).
    #[schemars(with = "Option<f64>")]
    pub lambda_w: f64,
    /// All constants and conditions.
    pub bounds: TheoremBounds,
    /// Best (C6) margin for each searched σ.
    pub sigma_profile: Vec<(f64, f64)>,
    /// Margin evaluations of the search.
    pub evaluations: usize,
    /// (45) step by step (only for the gains of the simulated run).
    #[serde(rename = "steps_45")]
    pub steps: Vec<Step45>,
    /// Number of (45) violations.
    pub violations_45: usize,
    /// V̇ ≤ −k_t3 V + ε on the sampled intervals.
    pub continuous: ContinuousCheck,
    /// The same with ε = 0 (pure exponential decay at k_t3).
    pub continuous_no_eps: ContinuousCheck,
    /// The trace's post-impact sequence (T_k, V(T_k⁺)).
    #[serde(skip)]
    pub post_impact: Vec<(f64, f64)>,
    /// Consistency of the replayed jump map with the recorded final post-impact row.
    pub final_post_impact_mismatch: Option<f64>,
}

/// The definitions of the serialized report types by Rust name ([`Certificate`] and everything
/// it holds, [`GainPoint`]): properties, required keys and the doc comments as descriptions.
#[must_use]
pub fn report_schema() -> serde_json::Value {
    let mut g = schemars::SchemaGenerator::default();
    g.subschema_for::<Certificate>();
    g.subschema_for::<GainPoint>();
    serde_json::Value::Object(g.take_definitions(true))
}

/// A matrix as a list of rows.
fn rows<S: Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(
        m.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<f64>>()),
    )
}

impl RateCertificate {
    /// Whether (C5) and (C6) hold.
    #[must_use]
    pub fn holds(&self) -> bool {
        self.bounds.c5 && self.bounds.c6
    }
}

/// Everything of Section IV for one setup and run. Serialized with the paper-coordinate bounds
/// as `paper_coordinates` (their k1, k2, k3 included).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Certificate {
    /// How the run ended.
    pub outcome: String,
    /// Completed steps.
    pub steps: usize,
    /// Integrator of the run.
    pub integrator: String,
    /// Compensator frequency ω_c if B_c = ω² I, D_c = 2ω I (else NaN, null in the serialized
    /// report).
    #[schemars(with = "Option<f64>")]
    pub omega_c: f64,
    /// λmin(K_ξ).
    pub k_xi: f64,
    /// (C5): A_z Hurwitz.
    pub c5: bool,
    /// k1, k2, k3 in the paper's coordinates with Q_z = I (docs/model.md §6.2).
    #[serde(skip)]
    pub paper_coordinates: LyapunovConstants,
    /// Theorem 1 in the paper's coordinates, Q_z = I, paper's rate.
    #[serde(rename = "paper_coordinates")]
    pub paper_coordinates_bounds: TheoremBounds,
    /// k_m, k_M and their sampling.
    pub mass: MassBounds,
    /// λ_ξ = 2λmin(K_ξ)/k_M.
    pub lambda_xi: f64,
    /// Reset-map samples (impacts × segment points).
    pub jump_samples: usize,
    /// Observed |T − τ|/‖e⁻‖ per impact (s/rad).
    pub k_t_observed: Vec<f64>,
    /// max ‖Δ_z(τ, 0, β̂_π)‖ (plan consistency, should be round-off).
    pub nominal_residual_max: f64,
    /// ‖β − β̂_π‖ per impact (kg).
    pub beta_errors: Vec<f64>,
    /// Step durations (s).
    pub durations: Vec<f64>,
    /// ΔT_min used (s).
    pub dt_min: f64,
    /// ΔT_max used (s).
    pub dt_max: f64,
    /// Plan-side duration limits (s).
    pub plan_duration_limits: (f64, f64),
    /// ε_max = (1 + ε2)φ.
    pub eps_max: f64,
    /// β_M.
    pub beta_m: f64,
    /// As printed in the paper (k_t3 = min(k3, λ_ξ)), best Q_z, σ.
    pub paper: RateCertificate,
    /// Corrected composite bound (coupling term included), best Q_z, σ.
    pub composite: RateCertificate,
}

impl Certificate {
    /// Whether the certificate holds with the paper's continuous-phase bound (as printed).
    #[must_use]
    pub fn holds_as_printed(&self) -> bool {
        self.paper.holds()
    }
    /// Whether it holds with the corrected composite bound.
    #[must_use]
    pub fn holds_corrected(&self) -> bool {
        self.composite.holds()
    }
}

/// The scalar s if m = s I.
fn scalar_of(m: &DMatrix<f64>) -> Option<f64> {
    let s = m[(0, 0)];
    let ok = m.is_square()
        && (0..m.nrows())
            .all(|i| (0..m.ncols()).all(|j| m[(i, j)] == if i == j { s } else { 0.0 }));
    ok.then_some(s)
}

/// Per-joint data of uniform gains: A_z block (2 × 2), k_ξ.
fn per_joint(gains: &ArcGains) -> Result<(DMatrix<f64>, f64), CertificateError> {
    let s = |what: &str, m: &DMatrix<f64>| {
        scalar_of(m).ok_or_else(|| {
            CertificateError::Data(format!(
                "{what} is not a multiple of I (uniform gains needed)"
            ))
        })
    };
    let (a, b, c, d, k) = (
        s("A_c", &gains.a_c)?,
        s("B_c", &gains.b_c)?,
        s("C_c", &gains.c_c)?,
        s("D_c", &gains.d_c)?,
        s("K_xi", &gains.k_xi)?,
    );
    Ok((DMatrix::from_row_slice(2, 2, &[a, b, -c, -d]), k))
}

/// The 18 × 18 matrix [[a I, b I], [c I, d I]] of a 2 × 2 block.
#[must_use]
pub fn expand_block(block: &DMatrix<f64>) -> DMatrix<f64> {
    let n = NDOF;
    let mut m = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        m[(i, i)] = block[(0, 0)];
        m[(i, n + i)] = block[(0, 1)];
        m[(n + i, i)] = block[(1, 0)];
        m[(n + i, n + i)] = block[(1, 1)];
    }
    m
}

struct Evaluator<'a> {
    analysis: &'a Analysis,
    gains: &'a ArcGains,
    plant: PlantConstants,
    beta_m: f64,
    k_xi: f64,
    c5: bool,
    cache: HashMap<u64, (JumpSpreads, JumpConstants)>,
}

impl Evaluator<'_> {
    fn jump(&mut self, sigma: f64) -> (JumpSpreads, JumpConstants) {
        let (an, g, beta_m) = (self.analysis, self.gains, self.beta_m);
        *self.cache.entry(sigma.to_bits()).or_insert_with(|| {
            let s = an.jacobian.constants(&g.c_c, &g.d_c, sigma);
            (
                s,
                JumpConstants {
                    l_t: s.l_t.max,
                    k_t: s.k_t.max,
                    l_x: s.l_x.max,
                    l_beta: s.l_beta.max,
                    beta_m,
                },
            )
        })
    }

    fn bounds(
        &mut self,
        sigma: f64,
        k: LyapunovConstants,
        p: &DMatrix<f64>,
        q: &DMatrix<f64>,
        composite: bool,
    ) -> (TheoremBounds, f64) {
        let (_, jump) = self.jump(sigma);
        let (rate, lw) = if composite {
            let lw = composite_rate(p, q, &(DMatrix::identity(1, 1) * self.k_xi), 1.0);
            (
                ContinuousRate::Composite {
                    mu: 1.0,
                    lambda_w: lw,
                },
                lw,
            )
        } else {
            (ContinuousRate::Paper, f64::NAN)
        };
        let an = self.analysis;
        (
            theorem_bounds(k, self.plant, jump, an.dt_min, an.dt_max, rate, self.c5),
            lw,
        )
    }
}

fn search_rate(
    ev: &mut Evaluator<'_>,
    a_block: &DMatrix<f64>,
    space: &SearchSpace,
    composite: bool,
) -> Result<RateCertificate, CertificateError> {
    let r = search_q_and_scaling(a_block, 1, space, |c| {
        ev.bounds(c.sigma, c.constants, &c.solution.p, &c.q, composite)
            .0
            .c6_margin
    })?;
    let best = r.best;
    let (bounds, lambda_w) = ev.bounds(
        best.sigma,
        best.constants,
        &best.solution.p,
        &best.q,
        composite,
    );
    let (jump, _) = ev.jump(best.sigma);
    let full_a = scaled_a(&expand_block(a_block), NDOF, best.sigma);
    let full = solve_lyapunov(&full_a, &expand_block(&best.q))?;
    Ok(RateCertificate {
        name: if composite { "composite" } else { "paper" },
        sigma: best.sigma,
        q_block: best.q.clone(),
        p_block: best.solution.p.clone(),
        full_residual: full.residual,
        lyapunov: best.constants,
        jump,
        lambda_w,
        bounds,
        sigma_profile: r.sigma_profile,
        evaluations: r.evaluations,
        steps: Vec::new(),
        violations_45: 0,
        continuous: ContinuousCheck {
            intervals: 0,
            violations: 0,
            worst_excess: 0.0,
            worst_time: f64::NAN,
        },
        continuous_no_eps: ContinuousCheck {
            intervals: 0,
            violations: 0,
            worst_excess: 0.0,
            worst_time: f64::NAN,
        },
        post_impact: Vec::new(),
        final_post_impact_mismatch: None,
    })
}

fn plant_constants(analysis: &Analysis, gains: &ArcGains, k_xi: f64) -> PlantConstants {
    PlantConstants {
        k_m: analysis.mass.k_m,
        k_big_m: analysis.mass.k_big_m,
        k_xi_min: k_xi,
        eps_max: (1.0 + gains.eps2) * gains.phi,
    }
}

/// Theorem 1 for `gains` on the analysed run, without the trace (the run may have used other
/// gains): the best (C6) margins under both bounds.
///
/// # Errors
/// Non-uniform gains, A_z not Hurwitz, Lyapunov failures.
pub fn evaluate_gains(
    analysis: &Analysis,
    gains: &ArcGains,
    space: &SearchSpace,
) -> Result<(RateCertificate, RateCertificate), CertificateError> {
    let (a_block, k_xi) = per_joint(gains)?;
    let mut ev = Evaluator {
        analysis,
        gains,
        plant: plant_constants(analysis, gains, k_xi),
        beta_m: gains
            .beta_m()
            .map_err(|e| CertificateError::Data(e.to_string()))?,
        k_xi,
        c5: arc_core::stability::is_hurwitz(&a_block),
        cache: HashMap::new(),
    };
    Ok((
        search_rate(&mut ev, &a_block, space, false)?,
        search_rate(&mut ev, &a_block, space, true)?,
    ))
}

/// Checks, before anything is simulated, that `gains` have the structure the certificate needs:
/// A_c, B_c, C_c, D_c and K_ξ scalar multiples of I, and a finite β_M.
///
/// # Errors
/// [`CertificateError::Data`] naming the offending gain.
pub fn check_gains(gains: &ArcGains) -> Result<(), CertificateError> {
    per_joint(gains)?;
    gains
        .beta_m()
        .map_err(|e| CertificateError::Data(e.to_string()))?;
    Ok(())
}

/// The V_t trace of the run under `rc`'s Lyapunov function (its σ and P_z′ block, μ = 1): the
/// per-sample V_z, V_ξ, V_t and the pre-/post-impact sequences that the (45) check of `rc` used.
/// `rc` must come from [`certify`] / [`certify_analysis`] on the same `setup`, `result` and
/// `analysis`.
///
/// # Errors
/// Dynamics or reset-map errors.
pub fn trace_of(
    rc: &RateCertificate,
    setup: &Setup,
    result: &SimulationResult,
    analysis: &Analysis,
) -> Result<LyapunovTrace, CertificateError> {
    let g = &setup.controller.gains;
    let w = TraceWeights {
        sigma: rc.sigma,
        p: expand_block(&rc.p_block),
        mu: 1.0,
        c_c: g.c_c.clone(),
        d_c: g.d_c.clone(),
    };
    lyapunov_trace(setup.robot, result, &analysis.contexts, &w)
}

fn attach_trace(
    rc: &mut RateCertificate,
    setup: &Setup,
    result: &SimulationResult,
    analysis: &Analysis,
) -> Result<(), CertificateError> {
    let tr = trace_of(rc, setup, result, analysis)?;
    rc.steps = check_45(&tr, &rc.bounds);
    rc.violations_45 = rc.steps.iter().filter(|s| !s.holds).count();
    rc.continuous = check_continuous(&tr, &rc.bounds);
    let mut no_eps = rc.bounds;
    no_eps.eps = 0.0;
    rc.continuous_no_eps = check_continuous(&tr, &no_eps);
    rc.post_impact = tr.post_impact;
    rc.final_post_impact_mismatch = tr.final_post_impact_mismatch;
    Ok(())
}

/// The certificate of `setup` on its run `result` (the run must use `setup`'s gains).
///
/// # Errors
/// [`CertificateError`].
pub fn certify(
    setup: &Setup,
    result: &SimulationResult,
    options: &CertificateOptions,
) -> Result<Certificate, CertificateError> {
    let analysis = analyze(setup, result, options)?;
    certify_analysis(setup, result, &analysis, options)
}

/// [`certify`] with a precomputed [`Analysis`].
///
/// # Errors
/// [`CertificateError`].
pub fn certify_analysis(
    setup: &Setup,
    result: &SimulationResult,
    analysis: &Analysis,
    options: &CertificateOptions,
) -> Result<Certificate, CertificateError> {
    let gains = &setup.controller.gains;
    let (a_block, k_xi) = per_joint(gains)?;
    let (mut paper, mut composite) = evaluate_gains(analysis, gains, &options.search)?;
    attach_trace(&mut paper, setup, result, analysis)?;
    attach_trace(&mut composite, setup, result, analysis)?;
    let c5 = arc_core::stability::is_hurwitz(&a_block);
    let beta_m = gains
        .beta_m()
        .map_err(|e| CertificateError::Data(e.to_string()))?;
    let plant = plant_constants(analysis, gains, k_xi);
    // the paper's own coordinates, Q = I
    let s1 = solve_lyapunov(&a_block, &DMatrix::identity(2, 2))?;
    let k_paper = LyapunovConstants::from_solution(&s1);
    let js = analysis.jacobian.constants(&gains.c_c, &gains.d_c, 1.0);
    let jump1 = JumpConstants {
        l_t: js.l_t.max,
        k_t: js.k_t.max,
        l_x: js.l_x.max,
        l_beta: js.l_beta.max,
        beta_m,
    };
    let paper_coordinates_bounds = theorem_bounds(
        k_paper,
        plant,
        jump1,
        analysis.dt_min,
        analysis.dt_max,
        ContinuousRate::Paper,
        c5,
    );
    let omega = if a_block[(1, 0)] == -1.0
        && a_block[(0, 0)] == 0.0
        && (a_block[(1, 1)] * a_block[(1, 1)] - 4.0 * a_block[(0, 1)]).abs() < 1e-9
    {
        -a_block[(1, 1)] / 2.0
    } else {
        f64::NAN
    };
    Ok(Certificate {
        outcome: result.outcome.name().to_string(),
        steps: result.steps.len(),
        integrator: result.integrator.clone(),
        omega_c: omega,
        k_xi,
        c5,
        paper_coordinates: k_paper,
        paper_coordinates_bounds,
        mass: analysis.mass.clone(),
        lambda_xi: plant.lambda_xi(),
        jump_samples: analysis.jacobian.samples.len(),
        k_t_observed: analysis.jacobian.k_t_observed.clone(),
        nominal_residual_max: analysis
            .jacobian
            .nominal_residuals
            .iter()
            .copied()
            .fold(0.0, f64::max),
        beta_errors: analysis.jacobian.beta_errors.clone(),
        durations: analysis.durations.clone(),
        dt_min: analysis.dt_min,
        dt_max: analysis.dt_max,
        plan_duration_limits: analysis.plan_duration_limits,
        eps_max: plant.eps_max,
        beta_m,
        paper,
        composite,
    })
}

/// The paper's compensator structure at frequency ω (A_c = 0, B_c = ω² I, C_c = I, D_c = 2ω I:
/// double pole at −ω) and K_ξ = k_ξ I, other gains from `base`.
#[must_use]
pub fn gains_with(base: &ArcGains, omega: f64, k_xi: f64) -> ArcGains {
    let n = base.ndof();
    let mut g = base.clone();
    g.a_c = DMatrix::zeros(n, n);
    g.b_c = DMatrix::identity(n, n) * (omega * omega);
    g.c_c = DMatrix::identity(n, n);
    g.d_c = DMatrix::identity(n, n) * (2.0 * omega);
    g.with_k_xi(k_xi)
}

/// One point of a gain scan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct GainPoint {
    /// ω_c.
    pub omega: f64,
    /// k_ξ.
    pub k_xi: f64,
    /// Best (C6) margin, paper's bound (s⁻¹).
    pub paper_margin: f64,
    /// Its σ.
    pub paper_sigma: f64,
    /// δ_max there.
    pub paper_delta: f64,
    /// Best (C6) margin, composite bound (s⁻¹).
    pub composite_margin: f64,
    /// Its σ.
    pub composite_sigma: f64,
    /// δ_max there.
    pub composite_delta: f64,
}

/// The best (C6) margins over ω_c × k_ξ, evaluated on the impacts and walking region of the
/// analysed run (the reset-map Jacobians of the physical map do not depend on the gains; the
/// sample points do, so a candidate must be re-certified on its own run).
///
/// # Errors
/// As [`evaluate_gains`].
pub fn scan_gains(
    analysis: &Analysis,
    base: &ArcGains,
    omegas: &[f64],
    k_xis: &[f64],
    space: &SearchSpace,
) -> Result<Vec<GainPoint>, CertificateError> {
    let mut out = Vec::new();
    for &omega in omegas {
        for &k_xi in k_xis {
            let g = gains_with(base, omega, k_xi);
            let (p, c) = evaluate_gains(analysis, &g, space)?;
            out.push(GainPoint {
                omega,
                k_xi,
                paper_margin: p.bounds.c6_margin,
                paper_sigma: p.sigma,
                paper_delta: p.bounds.delta_max,
                composite_margin: c.bounds.c6_margin,
                composite_sigma: c.sigma,
                composite_delta: c.bounds.delta_max,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod serialized_form_tests {
    use serde_json::{Value, json};

    use super::*;

    fn bounds(rate: ContinuousRate) -> TheoremBounds {
        TheoremBounds {
            rate,
            lyapunov: LyapunovConstants {
                k1: 1.0,
                k2: 2.0,
                k3: 3.0,
            },
            lambda_xi: 4.0,
            kt1: 5.0,
            kt2: 6.0,
            kt3: 7.0,
            eps: 8.0,
            l_dx: 9.0,
            b_parameter: 10.0,
            dt_min: 0.5,
            dt_max: 0.6,
            delta_max: 0.9,
            b_max: 11.0,
            c5: true,
            c6: true,
            c6_margin: 0.1,
            required_dt_min: 0.4,
            ultimate_bound: 12.0,
        }
    }

    #[test]
    fn bounds_carry_their_rate_and_constants_flat() {
        let paper = serde_json::to_value(bounds(ContinuousRate::Paper)).unwrap();
        assert_eq!(paper["rate"], "paper");
        assert_eq!(paper.get("mu"), None);
        assert_eq!(
            (paper["k1"].clone(), paper["k3"].clone()),
            (json!(1.0), json!(3.0))
        );
        let composite = ContinuousRate::Composite {
            mu: 0.25,
            lambda_w: 0.5,
        };
        let c = serde_json::to_value(bounds(composite)).unwrap();
        assert_eq!(
            (c["rate"].clone(), c["mu"].clone()),
            (json!("composite"), json!(0.25))
        );
        assert_eq!(c["ultimate_bound"], 12.0);
    }

    #[test]
    fn mass_bounds_are_flat() {
        let m = MassBounds {
            k_m: 0.1,
            k_big_m: 9.0,
            sampling: RegionSampling::default(),
            envelope: [0.01; NDOF],
            reference_points: 3,
            evaluations: 27,
            trajectory_range: (0.2, 8.0),
            reference_range: (0.3, 7.0),
        };
        let v = serde_json::to_value(&m).unwrap();
        assert_eq!(v["k_M"], 9.0);
        assert_eq!(v["stride"], RegionSampling::default().stride);
        assert_eq!(v["trajectory_range"], json!([0.2, 8.0]));
        assert!(matches!(&v["envelope"], Value::Array(a) if a.len() == NDOF));
    }

    #[test]
    fn blocks_serialize_as_rows() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let rows = rows(&m, serde_json::value::Serializer).unwrap();
        assert_eq!(rows, json!([[1.0, 2.0], [3.0, 4.0]]));
    }
}
