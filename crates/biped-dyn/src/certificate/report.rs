//! Markdown and JSON text of a [`Certificate`] (hand-written JSON: the crate has no serde).

use std::fmt::Write;

use arc_core::stability::{Spread, TheoremBounds};

use super::{Certificate, GainPoint, RateCertificate};

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".into()
    }
}

fn spread_json(s: &Spread) -> String {
    format!(
        "{{\"n\":{},\"min\":{},\"max\":{},\"mean\":{},\"median\":{}}}",
        s.n,
        num(s.min),
        num(s.max),
        num(s.mean),
        num(s.median)
    )
}

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(num).collect();
    format!("[{}]", items.join(","))
}

fn bounds_json(b: &TheoremBounds) -> String {
    format!(
        "{{\"k1\":{},\"k2\":{},\"k3\":{},\"lambda_xi\":{},\"kt1\":{},\"kt2\":{},\"kt3\":{},\"eps\":{},\"l_dx\":{},\"b_parameter\":{},\"dt_min\":{},\"dt_max\":{},\"delta_max\":{},\"b_max\":{},\"c5\":{},\"c6\":{},\"c6_margin\":{},\"required_dt_min\":{},\"ultimate_bound\":{}}}",
        num(b.lyapunov.k1),
        num(b.lyapunov.k2),
        num(b.lyapunov.k3),
        num(b.lambda_xi),
        num(b.kt1),
        num(b.kt2),
        num(b.kt3),
        num(b.eps),
        num(b.l_dx),
        num(b.b_parameter),
        num(b.dt_min),
        num(b.dt_max),
        num(b.delta_max),
        num(b.b_max),
        b.c5,
        b.c6,
        num(b.c6_margin),
        num(b.required_dt_min),
        num(b.ultimate_bound)
    )
}

fn rate_json(r: &RateCertificate) -> String {
    let steps: Vec<String> = r
        .steps
        .iter()
        .map(|s| {
            format!(
                "{{\"k\":{},\"dt\":{},\"v_k\":{},\"v_next\":{},\"delta\":{},\"b\":{},\"rhs\":{},\"holds\":{},\"v_pre\":{},\"v_pre_bound\":{}}}",
                s.k, num(s.dt), num(s.v_k), num(s.v_next), num(s.delta), num(s.b), num(s.rhs), s.holds, num(s.v_pre), num(s.v_pre_bound)
            )
        })
        .collect();
    format!(
        "{{\"name\":\"{}\",\"sigma\":{},\"q_block\":{},\"p_block\":{},\"full_residual\":{},\"lambda_w\":{},\"l_t\":{},\"l_x\":{},\"l_beta\":{},\"k_t\":{},\"bounds\":{},\"holds\":{},\"sigma_profile\":[{}],\"steps_45\":[{}],\"violations_45\":{},\"continuous\":{{\"intervals\":{},\"violations\":{},\"violations_without_eps\":{}}},\"post_impact\":{}}}",
        r.name,
        num(r.sigma),
        list(r.q_block.iter().copied()),
        list(r.p_block.iter().copied()),
        num(r.full_residual),
        num(r.lambda_w),
        spread_json(&r.jump.l_t),
        spread_json(&r.jump.l_x),
        spread_json(&r.jump.l_beta),
        spread_json(&r.jump.k_t),
        bounds_json(&r.bounds),
        r.holds(),
        r.sigma_profile
            .iter()
            .map(|(s, m)| format!("[{},{}]", num(*s), num(*m)))
            .collect::<Vec<_>>()
            .join(","),
        steps.join(","),
        r.violations_45,
        r.continuous.intervals,
        r.continuous.violations,
        r.continuous_no_eps.violations,
        list(r.post_impact.iter().map(|p| p.1)),
    )
}

fn bounds_md(out: &mut String, b: &TheoremBounds) {
    let _ = writeln!(
        out,
        "| k1, k2, k3 | {:.4e}, {:.4e}, {:.4} s⁻¹ |",
        b.lyapunov.k1, b.lyapunov.k2, b.lyapunov.k3
    );
    let _ = writeln!(out, "| λ_ξ | {:.3} s⁻¹ |", b.lambda_xi);
    let _ = writeln!(
        out,
        "| k_t1, k_t2, k_t3 | {:.4e}, {:.4e}, {:.4} s⁻¹ |",
        b.kt1, b.kt2, b.kt3
    );
    let _ = writeln!(out, "| ε used | {:.3} |", b.eps);
    let _ = writeln!(out, "| L_Δx | {:.4e} |", b.l_dx);
    let _ = writeln!(out, "| 2 k_t2 L_β² β_M² | {:.4e} |", b.b_parameter);
    let _ = writeln!(
        out,
        "| ΔT_min, ΔT_max | {:.4}, {:.4} s |",
        b.dt_min, b.dt_max
    );
    let _ = writeln!(out, "| δ_max | {:.4e} |", b.delta_max);
    let _ = writeln!(out, "| b_max | {:.4e} |", b.b_max);
    let _ = writeln!(out, "| (C5), (C6) | {}, {} |", b.c5, b.c6);
    let _ = writeln!(
        out,
        "| (C6) margin k_t3 − ln(k_t2 L_Δx/k_t1)/ΔT_min | {:.4} s⁻¹ |",
        b.c6_margin
    );
    let _ = writeln!(
        out,
        "| ΔT_min needed for (C6) | {:.4} s |",
        b.required_dt_min
    );
    let _ = writeln!(
        out,
        "| ultimate bound b_max/(1 − δ_max) | {:.4e} |",
        b.ultimate_bound
    );
}

fn sp(s: &Spread) -> String {
    format!(
        "max {:.4e} (min {:.4e}, median {:.4e}, n = {})",
        s.max, s.min, s.median, s.n
    )
}

fn rate_md(out: &mut String, r: &RateCertificate) {
    let _ = writeln!(
        out,
        "\n### Continuous-phase bound: {} — certificate {}\n",
        r.name,
        if r.holds() { "HOLDS" } else { "DOES NOT HOLD" }
    );
    let _ = writeln!(
        out,
        "Coordinates σ = {:.4e}; Q block = [[{:.4e}, {:.4e}], [{:.4e}, {:.4e}]]; P block = [[{:.4e}, {:.4e}], [{:.4e}, {:.4e}]]; full 18×18 residual {:.1e}; λmin(W) = {:.4e}; {} margin evaluations.\n",
        r.sigma,
        r.q_block[(0, 0)],
        r.q_block[(0, 1)],
        r.q_block[(1, 0)],
        r.q_block[(1, 1)],
        r.p_block[(0, 0)],
        r.p_block[(0, 1)],
        r.p_block[(1, 0)],
        r.p_block[(1, 1)],
        r.full_residual,
        r.lambda_w,
        r.evaluations
    );
    let _ = writeln!(out, "| quantity | value |\n|---|---|");
    let _ = writeln!(out, "| L_T | {} |", sp(&r.jump.l_t));
    let _ = writeln!(out, "| k_T | {} |", sp(&r.jump.k_t));
    let _ = writeln!(out, "| L_x | {} |", sp(&r.jump.l_x));
    let _ = writeln!(out, "| L_β | {} |", sp(&r.jump.l_beta));
    bounds_md(out, &r.bounds);
    let _ = writeln!(
        out,
        "\n(C6) margin vs σ (best over Q): {}",
        r.sigma_profile
            .iter()
            .map(|(s, m)| format!("σ={s:.3e}: {m:.3}"))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(
        out,
        "\nInequality (45), step by step ({} violations of {}):\n",
        r.violations_45,
        r.steps.len()
    );
    let _ = writeln!(
        out,
        "| k | ΔT_k (s) | V(k)⁺ | V(k+1)⁻ | bound on V(k+1)⁻ | V(k+1)⁺ | δ_k | b_k | δ_k V(k)⁺ + b_k | holds |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for s in &r.steps {
        let _ = writeln!(
            out,
            "| {} | {:.4} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.3e} | {:.3e} | {:.3e} | {} |",
            s.k, s.dt, s.v_k, s.v_pre, s.v_pre_bound, s.v_next, s.delta, s.b, s.rhs, s.holds
        );
    }
    let _ = writeln!(
        out,
        "\nContinuous phase V(t+h) ≤ e^(−k_t3 h)V(t) + (ε/k_t3)(1 − e^(−k_t3 h)): {} violations of {} intervals; with ε = 0: {} violations (worst excess {:.3e} at t = {:.4} s). Final post-impact V from Δ_z vs recorded row: relative mismatch {:?}.",
        r.continuous.violations,
        r.continuous.intervals,
        r.continuous_no_eps.violations,
        r.continuous_no_eps.worst_excess,
        r.continuous_no_eps.worst_time,
        r.final_post_impact_mismatch
    );
}

impl Certificate {
    /// A Markdown report.
    #[must_use]
    pub fn to_markdown(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(o, "## Theorem 1 certificate\n");
        let _ = writeln!(
            o,
            "Run: {} after {} steps, {}. Gains: ω_c = {}, λmin(K_ξ) = {}.",
            self.outcome, self.steps, self.integrator, self.omega_c, self.k_xi
        );
        let _ = writeln!(
            o,
            "\n**As printed (paper's k_t3): {}. Corrected (composite bound): {}.**\n",
            if self.holds_as_printed() {
                "holds"
            } else {
                "does not hold"
            },
            if self.holds_corrected() {
                "holds"
            } else {
                "does not hold"
            }
        );
        let m = &self.mass;
        let _ = writeln!(o, "| quantity | value |\n|---|---|");
        let _ = writeln!(o, "| (C5) A_z Hurwitz | {} |", self.c5);
        let _ = writeln!(
            o,
            "| paper coordinates, Q = I: k1, k2, k3 | {:.4e}, {:.4e}, {:.4} |",
            self.paper_coordinates.k1, self.paper_coordinates.k2, self.paper_coordinates.k3
        );
        let _ = writeln!(o, "| k_m, k_M | {:.4e}, {:.4e} kg·m² |", m.k_m, m.k_big_m);
        let _ = writeln!(
            o,
            "| region sampling | {} reference points (stride {}), {} corners each, {} M evaluations; envelope factor {} |",
            m.reference_points,
            m.sampling.stride,
            m.sampling.perturbations,
            m.evaluations,
            m.sampling.envelope_factor
        );
        let _ = writeln!(
            o,
            "| envelope (rad) | {:?} |",
            m.envelope.map(|v| (v * 1e4).round() / 1e4)
        );
        let _ = writeln!(
            o,
            "| eig range on reference / trajectory | [{:.4e}, {:.4e}] / [{:.4e}, {:.4e}] |",
            m.reference_range.0, m.reference_range.1, m.trajectory_range.0, m.trajectory_range.1
        );
        let _ = writeln!(o, "| λ_ξ | {:.3} s⁻¹ |", self.lambda_xi);
        let _ = writeln!(o, "| reset-map samples | {} |", self.jump_samples);
        let _ = writeln!(
            o,
            "| observed \\|T−τ\\|/‖e⁻‖ | {:?} s/rad |",
            self.k_t_observed
        );
        let _ = writeln!(
            o,
            "| max ‖Δ_z(τ, 0, β̂_π)‖ | {:.3e} |",
            self.nominal_residual_max
        );
        let _ = writeln!(o, "| ‖β − β̂_π‖ per impact | {:?} kg |", self.beta_errors);
        let _ = writeln!(o, "| step durations | {:?} s |", self.durations);
        let _ = writeln!(
            o,
            "| ΔT_min, ΔT_max used | {:.4}, {:.4} s (plan limits {:.3}, {:.3} s) |",
            self.dt_min, self.dt_max, self.plan_duration_limits.0, self.plan_duration_limits.1
        );
        let _ = writeln!(
            o,
            "| ε_max = (1+ε2)φ, β_M | {}, {:.4} |",
            self.eps_max, self.beta_m
        );
        let _ = writeln!(
            o,
            "\n### Paper's coordinates, Q_z = I, paper's bound\n\n| quantity | value |\n|---|---|"
        );
        bounds_md(&mut o, &self.paper_coordinates_bounds);
        rate_md(&mut o, &self.paper);
        rate_md(&mut o, &self.composite);
        o
    }

    /// A JSON object with every number of the report.
    #[must_use]
    pub fn to_json(&self) -> String {
        let m = &self.mass;
        format!(
            "{{\"outcome\":\"{}\",\"steps\":{},\"integrator\":\"{}\",\"omega_c\":{},\"k_xi\":{},\"c5\":{},\"paper_coordinates\":{{\"k1\":{},\"k2\":{},\"k3\":{}}},\"paper_coordinates_bounds\":{},\"k_m\":{},\"k_M\":{},\"region\":{{\"reference_points\":{},\"stride\":{},\"perturbations\":{},\"evaluations\":{},\"envelope_factor\":{},\"envelope\":{},\"reference_range\":{},\"trajectory_range\":{}}},\"lambda_xi\":{},\"jump_samples\":{},\"k_t_observed\":{},\"nominal_residual_max\":{},\"beta_errors\":{},\"durations\":{},\"dt_min\":{},\"dt_max\":{},\"eps_max\":{},\"beta_m\":{},\"holds_as_printed\":{},\"holds_corrected\":{},\"paper\":{},\"composite\":{}}}",
            self.outcome,
            self.steps,
            self.integrator,
            num(self.omega_c),
            num(self.k_xi),
            self.c5,
            num(self.paper_coordinates.k1),
            num(self.paper_coordinates.k2),
            num(self.paper_coordinates.k3),
            bounds_json(&self.paper_coordinates_bounds),
            num(m.k_m),
            num(m.k_big_m),
            m.reference_points,
            m.sampling.stride,
            m.sampling.perturbations,
            m.evaluations,
            num(m.sampling.envelope_factor),
            list(m.envelope),
            list([m.reference_range.0, m.reference_range.1]),
            list([m.trajectory_range.0, m.trajectory_range.1]),
            num(self.lambda_xi),
            self.jump_samples,
            list(self.k_t_observed.iter().copied()),
            num(self.nominal_residual_max),
            list(self.beta_errors.iter().copied()),
            list(self.durations.iter().copied()),
            num(self.dt_min),
            num(self.dt_max),
            num(self.eps_max),
            num(self.beta_m),
            self.holds_as_printed(),
            self.holds_corrected(),
            rate_json(&self.paper),
            rate_json(&self.composite)
        )
    }
}

/// A Markdown table of a gain scan.
#[must_use]
pub fn gain_scan_markdown(points: &[GainPoint]) -> String {
    let mut o = String::from(
        "| ω_c | k_ξ | margin (paper) | σ | δ_max | margin (composite) | σ | δ_max |\n|---|---|---|---|---|---|---|---|\n",
    );
    for p in points {
        let _ = writeln!(
            o,
            "| {} | {} | {:.3} | {:.3e} | {:.3e} | {:.3} | {:.3e} | {:.3e} |",
            p.omega,
            p.k_xi,
            p.paper_margin,
            p.paper_sigma,
            p.paper_delta,
            p.composite_margin,
            p.composite_sigma,
            p.composite_delta
        );
    }
    o
}
