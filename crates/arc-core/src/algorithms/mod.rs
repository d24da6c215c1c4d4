//! The recursive algorithms on a [`crate::Model`] with a [`crate::Workspace`]. Each public
//! function validates its inputs (lengths, finiteness), overwrites its output, and has an
//! allocating convenience twin where that is useful.

mod batch;
mod body_regressor;
mod coriolis;
mod energy;
mod forward_dynamics;
mod frame_jacobian;
mod kinematics;
mod mass_matrix;
mod points;
mod projected_regressor;
mod recursion;
mod regressor;
mod rnea;
mod slotine_li;
mod validate;
mod world;

pub use batch::{
    coriolis_matrix_batch, forward_dynamics_batch, gravity_batch, inverse_dynamics_batch,
    mass_matrix_batch,
};
pub use coriolis::coriolis_matrix_into;
pub use energy::{kinetic_energy, potential_energy};
pub use forward_dynamics::forward_dynamics_into;
pub use frame_jacobian::frame_jacobian_into;
pub use kinematics::update_kinematics;
pub use mass_matrix::mass_matrix_into;
pub use points::{
    body_angular_velocity_world, body_rotation_world, point_jacobian_into, point_position,
    point_velocity,
};
pub use projected_regressor::{
    RegressorPlan, projected_regressor_into, projected_regressor_rows_into,
};
pub use regressor::{full_regressor_into, grouped_regressor_into};
pub use rnea::{gravity_into, rnea, rnea_into};
pub use slotine_li::slotine_li_into;
