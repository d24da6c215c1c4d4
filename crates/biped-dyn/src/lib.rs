//! biped-dyn: the paper's 9-DOF fully actuated 3-D biped (Design C of docs/model.md §1.3, parameters
//! of §1.4) and its hybrid walking simulation. Conventions: `docs/conventions.md`.
//!
//! - [`Biped`]: dynamics of one stance side (M, C, G, regressor, swing foot), [`batch`] for N
//!   states in parallel, [`to_urdf`] for other tools.
//! - [`integrator`]: ODE integrators (RK4, DOPRI5, RADAU5 with dense output), event location and the
//!   `integrate_until` driver that runs the closed loop's continuous phases.
//! - [`impact`], [`relabel`]: the rigid plastic touchdown impact on the 12-DOF extended model
//!   and the stance/swing relabeling (docs/model.md §2.2).
//! - [`gait`]: the reference gait (task-space plan, IK, per-step Bezier polynomials with
//!   reset-consistent first coefficients, docs/model.md §3.2).
//! - [`simulation`]: the hybrid closed loop and [`simulation::simulate`].
//! - [`cancel`]: cooperative cancellation of runs in flight (Ctrl-C).
//! - [`skeleton`]: world positions of the joint points (stick figures).

pub mod batch;
mod biped;
pub mod cancel;
pub mod certificate;
pub mod closed_loop_timing;
pub mod gait;
pub mod impact;
pub mod integrator;
pub mod model;
mod params;
pub mod relabel;
mod side;
pub mod simulation;
pub mod skeleton;
pub mod stance_model;
pub mod timing;
pub mod tracking;
mod urdf;

pub use biped::{Biped, NDOF, NPARAMS};
pub use impact::{ImpactOutcome, ImpactValidity, extended_model, impact_map};
pub use params::{BipedParams, PAPER_MASSES};
pub use relabel::{NDOF_EXTENDED, relabel_positions, relabel_velocities};
pub use side::{MIRROR_SIGNS, Side, mirror};
pub use stance_model::{StanceModel, mode_of};
pub use urdf::to_urdf;
