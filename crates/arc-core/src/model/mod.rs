//! The immutable description of a kinematic tree: parents, joints, tree transforms, inertias.

mod builder;
mod joint;
mod tree;

pub use builder::{ModelBuilder, STANDARD_GRAVITY};
pub use joint::{Joint, JointAxis, JointKind};
pub use tree::Model;
