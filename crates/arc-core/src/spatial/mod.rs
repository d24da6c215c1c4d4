//! Spatial (6-D) vector algebra after Featherstone, *Rigid Body Dynamics Algorithms* (2008),
//! ch. 2: motion and force vectors as distinct types in (angular; linear) order, Plücker
//! transforms and rigid-body spatial inertias with their 10-parameter vector.

mod body_coriolis;
mod force;
mod inertia;
mod motion;
mod rotation;
mod transform;

pub(crate) use body_coriolis::BodyCoriolis;
pub use force::Force;
pub use inertia::{Inertia, PARAMS_PER_BODY};
pub use motion::Motion;
pub use rotation::{rot_x, rot_y, rot_z, skew};
pub use transform::Transform;
