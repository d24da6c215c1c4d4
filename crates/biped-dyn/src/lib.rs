//! biped-dyn: the paper's 9-DOF fully actuated 3-D biped (Design C of MODEL.md §1.3, parameters
//! of §1.4) and its hybrid walking simulation. Conventions: `docs/conventions.md`.

mod biped;
pub mod impact;
pub mod model;
mod params;
pub mod relabel;
mod side;
mod urdf;

pub use biped::{Biped, NDOF, NPARAMS};
pub use impact::{ImpactOutcome, ImpactValidity, extended_model, impact_map};
pub use params::{BipedParams, PAPER_MASSES};
pub use relabel::{NDOF_EXTENDED, relabel_positions, relabel_velocities};
pub use side::{MIRROR_SIGNS, Side, mirror};
pub use urdf::to_urdf;
