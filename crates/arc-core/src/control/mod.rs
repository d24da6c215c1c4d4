//! Joint-space tracking controllers: the adaptive robust law of the paper (Section III) and the
//! baselines of docs/model.md §4.4, all behind the [`Controller`] interface, generic over any model
//! with n joints and p parameters that implements [`LinearInParameters`] (the only model access
//! a controller has).
//!
//! The input matrix is taken as B_u = I throughout (docs/model.md §1.1 \[D\], §1.4): the control law's
//! output f0 + Y β̂ − K_ξ ξ + u_r is the joint torque u itself.
//!
//! | file | content | reference |
//! |---|---|---|
//! | `adaptive_robust.rs` | [`AdaptiveRobustControl`] (Case 4, ARC); the arithmetic of the torque and of the adaptation law | eq. (18), eq. (14)–(15) |
//! | `shared_law.rs` | the law body ARC, AC and RC share: input checks, state layout, buffers, [`LawDiagnostics`] | docs/model.md §4.1, §4.4 |
//! | `compensator.rs` | [`Compensator`]: ẋ_c, y_c, ẏ_c, A_z, step-start reset | docs/model.md §4.1, eq. (10), eq. (13) corrected |
//! | `sliding_variable.rs` | ξ = ė + y_c, q̇_r = q̇_d − y_c, q̈_r = q̈_d − ẏ_c | eq. (9) |
//! | `condition_c5.rs` | A_z Hurwitz, by a test that always terminates | (C5) of Theorem 1 |
//! | `robust_term.rs` | [`RobustTerm`]: u_r of eq. (12), h_s = ‖Y‖_F β_M + h_f | eq. (11)–(12), eq. (17), docs/model.md §4.3 |
//! | `projection.rs` | [`SmoothProjection`]: π(β̂) | C3/C4, docs/model.md §4.3 |
//! | `gain_matrix.rs` | a gain's product G x at the cost of its structure (diagonal or dense) | — |
//! | `gains.rs` | [`ArcGains`]: all gains, paper values, validation | docs/model.md §4.2 |
//! | `baselines/` | [`IoPd`] (Case 1), [`AdaptiveControl`] (Case 2, AC), [`RobustControl`] (Case 3, RC) | docs/model.md §4.4 |
//! | `sampling.rs` | [`Discretization`], [`SampleSpec`]: sampled-data evaluation (explicit zero-order hold or implicit) | docs/model.md §4.6 |
//! | `compensator_step.rs` | [`CompensatorStep`]: the compensator advanced exactly over a sample period (matrix exponential) | docs/model.md §4.6 |
//! | `implicit_robust.rs` | [`ImplicitRobustSolver`]: backward-Euler sliding feedback A ξ̃ − u_r(ξ̃) = (M̂/h) ξ_k | docs/model.md §4.6, eq. (12) |
//! | `shared_law/implicit_sample.rs` | the implicit sample of the shared law (ARC, AC, RC) | docs/model.md §4.6 |
//! | `saturation.rs` | [`TorqueSaturation`]: optional torque limits | — |
//! | `uncertainty/` | plant-side f̃(t, q, q̇) and sensor noise | docs/model.md §4.3 |
//!
//! ARC, AC and RC share one law body (`shared_law.rs`), configured with or without adaptation,
//! projection and robust term; all three evaluate the eq. (18) and eq. (14)–(15) functions of
//! `adaptive_robust.rs`.
//!
//! [`LinearInParameters`]: crate::LinearInParameters

mod adaptive_robust;
mod baselines;
mod checks;
mod compensator;
mod compensator_step;
mod condition_c5;
pub mod controller;
pub mod error;
mod gain_matrix;
mod gains;
mod implicit_robust;
mod projection;
mod robust_term;
mod sampling;
mod saturation;
mod shared_law;
mod sliding_variable;
pub mod uncertainty;

pub use adaptive_robust::AdaptiveRobustControl;
pub use baselines::{AdaptiveControl, IoPd, RobustControl};
pub use compensator::Compensator;
pub use compensator_step::CompensatorStep;
pub use controller::{Controller, ReferenceSample};
pub use error::ControlError;
pub use gains::{ArcGains, ScalarGains};
pub use implicit_robust::{ImplicitRobustSolver, ImplicitSolveStats};
pub use projection::{SmoothProjection, smooth_project, smooth_project_derivative};
pub use robust_term::{RobustEvaluation, RobustRegion, RobustTerm};
pub use sampling::{Discretization, SampleSpec};
pub use saturation::TorqueSaturation;
pub use shared_law::LawDiagnostics;
