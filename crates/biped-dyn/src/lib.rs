//! biped-dyn: the paper's 9-DOF fully actuated 3-D biped (Design C of MODEL.md §1.3, parameters
//! of §1.4) and its hybrid walking simulation. Conventions: `docs/conventions.md`.

mod biped;
pub mod gait;
pub mod model;
mod params;
mod side;
mod urdf;

pub use biped::{Biped, NDOF, NPARAMS};
pub use params::{BipedParams, PAPER_MASSES};
pub use side::{MIRROR_SIGNS, Side, mirror};
pub use urdf::to_urdf;
