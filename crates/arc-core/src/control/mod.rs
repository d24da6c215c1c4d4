//! Joint-space tracking controllers: the adaptive robust law of the paper (Section III) and the
//! baselines of MODEL.md §4.4, all behind the [`Controller`] interface, generic over any model
//! with n joints and p parameters that implements [`LinearInParameters`] (the only model access
//! a controller has).
//!
//! The input matrix is taken as B_u = I throughout (MODEL.md §1.1 \[D\], §1.4): the control law's
//! output f0 + Y β̂ − K_ξ ξ + u_r is the joint torque u itself.
//!
//! | file | content | reference |
//! |---|---|---|
//! | `compensator.rs` | [`Compensator`]: x_c, q̇_r, q̈_r, ξ, A_z, step-start reset | MODEL.md §4.1, eq. (13) corrected |
//! | `robust_term.rs` | [`RobustTerm`]: u_r of eq. (12), h_s = ‖Y‖_F β_M + h_f | eq. (12), MODEL.md §4.1, §4.3 |
//! | `projection.rs` | [`SmoothProjection`]: π(β̂) | C3/C4, MODEL.md §4.3 |
//! | `gains.rs` | [`ArcGains`]: all gains, paper values, validation | MODEL.md §4.2 |
//! | `adaptive_robust.rs` | [`AdaptiveRobustControl`] (Case 4, ARC) | eq. (18), MODEL.md §4.1 |
//! | `adaptive.rs` | [`AdaptiveControl`] (Case 2, AC) | MODEL.md §4.4 |
//! | `robust.rs` | [`RobustControl`] (Case 3, RC) | MODEL.md §4.4 |
//! | `io_pd.rs` | [`IoPd`] (Case 1, IO-PD) | MODEL.md §4.4 |
//! | `saturation.rs` | [`TorqueSaturation`]: optional torque limits | — |
//! | `uncertainty/` | plant-side f̃(t, q, q̇) and sensor noise | MODEL.md §4.3 |
//!
//! ARC, AC and RC share one law body (`sliding.rs`), configured with or without adaptation,
//! projection and robust term.
//!
//! [`LinearInParameters`]: crate::LinearInParameters

mod adaptive;
mod adaptive_robust;
mod checks;
mod compensator;
pub mod controller;
pub mod error;
mod gains;
mod io_pd;
mod projection;
mod robust;
mod robust_term;
mod saturation;
mod sliding;
pub mod uncertainty;

pub use adaptive::AdaptiveControl;
pub use adaptive_robust::AdaptiveRobustControl;
pub use compensator::Compensator;
pub use controller::{Controller, ReferenceSample};
pub use error::ControlError;
pub use gains::ArcGains;
pub use io_pd::IoPd;
pub use projection::{SmoothProjection, smooth_project, smooth_project_derivative};
pub use robust::RobustControl;
pub use robust_term::{RobustEvaluation, RobustRegion, RobustTerm};
pub use saturation::TorqueSaturation;
pub use sliding::LawDiagnostics;
