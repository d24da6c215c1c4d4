//! Robots from URDF files: any tree of revolute, continuous and prismatic joints (fixed joints
//! merged into their parent body, every link kept as a named frame), with a fixed or a floating
//! base, as an arc-core [`crate::Model`] plus the URDF's names, limits and per-link inertias, and
//! the choice of uncertain parameters for the Slotine–Li regressor.
//!
//! Parsing uses urdf-rs; a first pass with quick-xml ([`scan`]) locates every link and joint so
//! that each error ([`UrdfError`]) names the element and its line and column.

mod error;
mod floating;
mod frames;
mod inertial;
mod parameters;
mod pose;
mod regressor;
mod robot;
mod scan;
mod selected_model;
mod tree;

pub use error::{At, SourcePosition, UrdfError};
pub use floating::FLOATING_JOINT_NAMES;
pub use parameters::{ParameterSelection, UncertainParameter};
pub use pose::{origin_transform, rpy_rotation};
pub use regressor::SelectedRegressor;
pub use robot::{BaseKind, JointLimits, JointType, Robot, RobotJoint, RobotLink};
pub use selected_model::SelectedModel;
