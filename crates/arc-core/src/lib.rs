//! arc-core: rigid-body dynamics written for adaptive control, and the adaptive robust
//! control law of Gu & Yuan (ARC for hybrid 3-D bipedal walking) with its baselines.
//!
//! Dynamics follow Featherstone, *Rigid Body Dynamics Algorithms* (2008): spatial vectors in
//! (angular; linear) order, body-fixed coordinates, gravity as a fictitious base acceleration.
//! One forward pass (body velocities v, reference velocities w, accelerations a) serves the
//! recursive Newton–Euler algorithm, the Slotine–Li torque M q̈_r + C q̇_r + G, its regressor and
//! the Coriolis matrix, so every quantity uses the same Christoffel-consistent C with Ṁ − 2C
//! skew-symmetric. Conventions: `docs/conventions.md` at the repository root.

pub mod algorithms;
pub mod control;
pub mod error;
pub mod grouping;
pub mod linalg;
pub mod linear_in_parameters;
pub mod matrix_serde;
pub mod model;
pub mod singular_values;
pub mod spatial;
pub mod stability;
pub mod urdf;
pub mod workspace;

pub use error::DynamicsError;
pub use grouping::ParameterGrouping;
pub use linear_in_parameters::LinearInParameters;
pub use model::{Joint, JointAxis, JointKind, Model, ModelBuilder};
pub use workspace::Workspace;
