//! The immutable description of a kinematic tree: parents, joints, tree transforms, inertias.

mod builder;
mod joint;
mod tree;
mod up_structure;

pub use builder::{ModelBuilder, STANDARD_GRAVITY};
pub use joint::{Joint, JointAxis, JointKind};
pub use tree::Model;
pub(crate) use up_structure::{UpStructure, elementary_times};
