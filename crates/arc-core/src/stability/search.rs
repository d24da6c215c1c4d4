//! Search over the Lyapunov weight Q_z and a scaling of the compensator coordinates that
//! maximizes a margin (the (C6) margin in the certificate).
//!
//! Coordinates: z′ = S z, S = diag(σ I_{n_c}, I_n), so A_z′ = S A_z S⁻¹ and V_z = z′ᵀ P z′. In the
//! paper's coordinates (σ = 1) k3 is very small (docs/model.md §6.2). Q_z′ is parameterised as
//! Q = s·[[r I, c√r I], [c√r I, I]] (|c| < 1 keeps it positive definite; with n_c ≠ n only
//! c = 0 is used): r weighs x_c′ against e, c couples them, s scales V_z against V_ξ (it moves
//! k1, k2 relative to k_m/2, k_M/2 and leaves k3 unchanged). For each (σ, r, c) one Lyapunov
//! equation is solved; P for s·Q is s·P. After the grid a coordinate pattern search in
//! (log σ, log r, c, log s) refines the best point.

use nalgebra::DMatrix;

use super::StabilityError;
use super::bounds::LyapunovConstants;
use super::lyapunov::{LyapunovSolution, solve_lyapunov};

/// The searched grid.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSpace {
    /// σ values.
    pub sigma: Vec<f64>,
    /// r values (> 0).
    pub ratio: Vec<f64>,
    /// c values (|c| < 1).
    pub coupling: Vec<f64>,
    /// s values (> 0).
    pub scale: Vec<f64>,
    /// Pattern-search halvings after the grid (0: grid only).
    pub refine_iterations: usize,
}

/// `n` logarithmically spaced values from `a` to `b` (n ≥ 2).
#[must_use]
pub fn log_space(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (a.ln() + (b.ln() - a.ln()) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

impl Default for SearchSpace {
    fn default() -> Self {
        Self {
            sigma: log_space(1e-3, 1.0, 19),
            ratio: log_space(1e-2, 1e2, 9),
            coupling: vec![-0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9],
            scale: log_space(1e-4, 1e2, 13),
            refine_iterations: 12,
        }
    }
}

/// Q = s·[[r I, c√r I], [c√r I, I]] of size n_c + n.
#[must_use]
pub fn q_matrix(n_c: usize, n: usize, ratio: f64, coupling: f64, scale: f64) -> DMatrix<f64> {
    let mut q = DMatrix::zeros(n_c + n, n_c + n);
    for i in 0..n_c {
        q[(i, i)] = ratio * scale;
    }
    for i in 0..n {
        q[(n_c + i, n_c + i)] = scale;
    }
    if n_c == n {
        let off = coupling * ratio.sqrt() * scale;
        for i in 0..n {
            q[(i, n_c + i)] = off;
            q[(n_c + i, i)] = off;
        }
    }
    q
}

/// S A S⁻¹ with S = diag(σ I_{n_c}, I).
#[must_use]
pub fn scaled_a(a_z: &DMatrix<f64>, n_c: usize, sigma: f64) -> DMatrix<f64> {
    let m = a_z.nrows();
    let w = |i: usize| if i < n_c { sigma } else { 1.0 };
    DMatrix::from_fn(m, m, |i, j| a_z[(i, j)] * w(i) / w(j))
}

/// One evaluated point.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// σ.
    pub sigma: f64,
    /// r.
    pub ratio: f64,
    /// c.
    pub coupling: f64,
    /// s.
    pub scale: f64,
    /// A_z′ = S A_z S⁻¹.
    pub a: DMatrix<f64>,
    /// Q_z′.
    pub q: DMatrix<f64>,
    /// P_z′ and its checks.
    pub solution: LyapunovSolution,
    /// k1, k2, k3.
    pub constants: LyapunovConstants,
}

/// The search outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    /// The best point.
    pub best: Candidate,
    /// Its margin.
    pub best_margin: f64,
    /// Number of margin evaluations.
    pub evaluations: usize,
    /// Best margin over (r, c, s) for each grid σ: (σ, margin).
    pub sigma_profile: Vec<(f64, f64)>,
}

fn candidate(
    a_z: &DMatrix<f64>,
    n_c: usize,
    sigma: f64,
    ratio: f64,
    coupling: f64,
    scale: f64,
) -> Result<Candidate, StabilityError> {
    let n = a_z.nrows() - n_c;
    let a = scaled_a(a_z, n_c, sigma);
    let q = q_matrix(n_c, n, ratio, coupling, 1.0);
    let mut solution = solve_lyapunov(&a, &q)?;
    solution.p *= scale;
    solution.eig_min *= scale;
    solution.eig_max *= scale;
    solution.q_eig_min *= scale;
    let constants = LyapunovConstants::from_solution(&solution);
    Ok(Candidate {
        sigma,
        ratio,
        coupling,
        scale,
        a,
        q: q * scale,
        solution,
        constants,
    })
}

/// Maximizes `margin` over the space. `a_z` is (n_c + n) square in the paper's coordinates.
///
/// # Errors
/// [`StabilityError::Setting`] for an empty or invalid grid; Lyapunov errors (A_z not Hurwitz).
pub fn search_q_and_scaling<F>(
    a_z: &DMatrix<f64>,
    n_c: usize,
    space: &SearchSpace,
    mut margin: F,
) -> Result<SearchResult, StabilityError>
where
    F: FnMut(&Candidate) -> f64,
{
    let bad = |what: &'static str, ok: bool| {
        if ok {
            Ok(())
        } else {
            Err(StabilityError::Setting {
                what,
                reason: "must be non-empty with valid values".into(),
            })
        }
    };
    bad(
        "sigma",
        !space.sigma.is_empty() && space.sigma.iter().all(|v| *v > 0.0),
    )?;
    bad(
        "ratio",
        !space.ratio.is_empty() && space.ratio.iter().all(|v| *v > 0.0),
    )?;
    bad(
        "coupling",
        !space.coupling.is_empty() && space.coupling.iter().all(|v| v.abs() < 1.0),
    )?;
    bad(
        "scale",
        !space.scale.is_empty() && space.scale.iter().all(|v| *v > 0.0),
    )?;
    if !a_z.is_square() || n_c >= a_z.nrows() {
        return Err(StabilityError::Dimension {
            what: "A_z",
            expected: format!("square, larger than n_c = {n_c}"),
            got: format!("{}x{}", a_z.nrows(), a_z.ncols()),
        });
    }
    let n = a_z.nrows() - n_c;
    let couplings: Vec<f64> = if n_c == n {
        space.coupling.clone()
    } else {
        vec![0.0]
    };
    let mut evaluations = 0;
    let mut best: Option<(f64, Candidate)> = None;
    let mut sigma_profile = Vec::new();
    for &sigma in &space.sigma {
        let mut best_here = f64::NEG_INFINITY;
        for &ratio in &space.ratio {
            for &coupling in &couplings {
                let base = candidate(a_z, n_c, sigma, ratio, coupling, 1.0)?;
                for &scale in &space.scale {
                    let mut c = base.clone();
                    c.scale = scale;
                    c.q *= scale;
                    c.solution.p *= scale;
                    c.solution.eig_min *= scale;
                    c.solution.eig_max *= scale;
                    c.solution.q_eig_min *= scale;
                    c.constants = c.constants.scaled(scale);
                    let m = margin(&c);
                    evaluations += 1;
                    best_here = best_here.max(m);
                    if best.as_ref().is_none_or(|(bm, _)| m > *bm) {
                        best = Some((m, c));
                    }
                }
            }
        }
        sigma_profile.push((sigma, best_here));
    }
    let (mut best_margin, mut best) = best.ok_or_else(|| StabilityError::Setting {
        what: "grid",
        reason: "no point evaluated".into(),
    })?;
    // pattern search in (log σ, log r, c, log s)
    let mut step = [0.5_f64, 0.5, 0.2, 0.5];
    for _ in 0..space.refine_iterations {
        let mut improved = false;
        for dim in 0..4 {
            for sign in [-1.0, 1.0] {
                let d = sign * step[dim];
                let (mut s, mut r, mut c, mut k) =
                    (best.sigma, best.ratio, best.coupling, best.scale);
                match dim {
                    0 => s *= d.exp(),
                    1 => r *= d.exp(),
                    2 => c = (c + d).clamp(-0.99, 0.99),
                    _ => k *= d.exp(),
                }
                if n_c != n {
                    c = 0.0;
                }
                let Ok(cand) = candidate(a_z, n_c, s, r, c, k) else {
                    continue;
                };
                let m = margin(&cand);
                evaluations += 1;
                if m > best_margin {
                    best_margin = m;
                    best = cand;
                    improved = true;
                }
            }
        }
        if !improved {
            for s in &mut step {
                *s *= 0.5;
            }
        }
    }
    Ok(SearchResult {
        best,
        best_margin,
        evaluations,
        sigma_profile,
    })
}
