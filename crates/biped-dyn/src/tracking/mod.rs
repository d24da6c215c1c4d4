//! Joint-space tracking of any fixed-base robot loaded from a URDF (`arc_core::urdf`) by the
//! paper's ARC law (compensator, eq. (12) robust term, smooth projection, eq. (14)–(15)
//! adaptation, eq. (18) torque) or a baseline (AC, RC, IO-PD; docs/model.md §4.4), through the
//! same `arc_core::control::Controller` interface the biped uses, with uncertain payloads or
//! link masses (the plant's true β differs from the controller's β̂(0)), simulated with this
//! crate's integrators. Nothing here is biped-specific; it lives in biped-dyn because the
//! integrators do (arc-core knows no integrator).
//!
//! | file | content |
//! |---|---|
//! | `setup.rs` | [`TrackingSetup`]: the experiment as plain data (serde, defaults, key-path errors) |
//! | `problem.rs` | [`TrackingProblem`]: the setup resolved on a robot (β, box, plant, law) |
//! | `reference.rs` | [`JointReference`]: sum of sines inside the limits, or quintic Hermite samples |
//! | `closed_loop.rs` | the ODEs: continuous control, and the plant under a held torque |
//! | `run.rs` | [`track`]: continuous or sampled control, recorded rows, [`TrackingResult`] |
//! | `metrics.rs` | [`TrackingMetrics`]: RMS and peak errors, torques, estimate in its box |
//! | `error.rs` | [`TrackingError`] |

mod closed_loop;
mod error;
mod metrics;
mod problem;
mod reference;
mod run;
mod setup;

pub use closed_loop::{HeldTorquePlant, ReferenceBuffer, TrackingLoop, TrackingLoopError};
pub use error::TrackingError;
pub use metrics::TrackingMetrics;
pub use problem::TrackingProblem;
pub use reference::JointReference;
pub use run::{TrackingResult, TrackingStats, track, track_cancellable};
pub use setup::{
    TrackingCase, TrackingGains, TrackingReference, TrackingSetup, UncertainEntry, UncertainKind,
};
