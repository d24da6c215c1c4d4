//! The closed-loop stability analysis of the paper's Section IV (Theorem 1, docs/model.md §6), as
//! general numerical tools that do not know the robot:
//!
//! | file | content |
//! |---|---|
//! | `hurwitz.rs` | [`is_hurwitz`], [`spectral_abscissa`], [`symmetric_eigen_range`]: eigenvalue tests with an iteration limit, Lyapunov-criterion fallback (always terminate) |
//! | `lyapunov.rs` | [`solve_lyapunov`]: AᵀP + PA = −Q (Kronecker form), Hurwitz and PD checks |
//! | `bounds.rs` | [`theorem_bounds`]: k1, k2, k3, λ_ξ, k_t1..3, L_Δx, δ_max, b_max, (C5), (C6) |
//! | `lipschitz.rs` | [`estimate_lipschitz`]: finite-difference Jacobians of any f: ℝᵐ → ℝᵏ over sampled points, per input block, with spread statistics |
//! | `search.rs` | [`search_q_and_scaling`]: Q_z and compensator-coordinate scaling z′ = S z maximizing a margin |
//!
//! The biped-specific certificate (mass-matrix bounds, reset-map constants around simulated
//! impacts, V_t along a run) lives in `biped_dyn::certificate`. The derivation, the proof gap of
//! docs/model.md §6.3 erratum 8 and how it is handled: `docs/theorem1.md`.

pub mod bounds;
mod error;
pub mod hurwitz;
pub mod lipschitz;
pub mod lyapunov;
pub mod search;

pub use bounds::{
    ContinuousRate, JumpConstants, LyapunovConstants, PlantConstants, TheoremBounds,
    composite_rate, theorem_bounds,
};
pub use error::StabilityError;
pub use hurwitz::{is_hurwitz, lyapunov_criterion, spectral_abscissa, symmetric_eigen_range};
pub use lipschitz::{
    LipschitzEstimate, Spread, estimate_lipschitz, jacobian_central, weighted_block_norm,
};
pub use lyapunov::{LyapunovSolution, solve_lyapunov};
pub use search::{Candidate, SearchResult, SearchSpace, q_matrix, scaled_a, search_q_and_scaling};
