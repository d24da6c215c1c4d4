//! Checks of a setup against its planned gait at the run's start, before anything is
//! simulated: a failure guard that could never fire is an error, not a silent "completed".
//!
//! The fall guard fires when the stance hip height crosses `min_hip_height` downward
//! (`rigid_plant`); a hip that starts at or below the limit never crosses it, so the run would
//! report "completed" however low the robot is. A negative limit disables the guard on
//! purpose and is accepted.

use nalgebra::Vector3;

use super::key_error::{KeyError, KeyProblem};
use super::setup::Setup;
use crate::gait::Gait;
use crate::model::body;
use crate::{Biped, NDOF};

/// Checks that the fall guard of `setup` can fire: the stance hip height at t0 (the reference
/// plus the initial error) must lie above `simulation.limits.min_hip_height` (or the limit be
/// negative, which disables the guard).
///
/// # Errors
/// A key error on `simulation.limits.min_hip_height` naming the starting height.
pub fn check_fall_limit(setup: &Setup, gait: &Gait) -> Result<(), KeyError> {
    let limit = setup.simulation.limits.min_hip_height;
    if limit < 0.0 {
        return Ok(());
    }
    let path = "simulation.limits.min_hip_height";
    let invalid = |message: String| KeyError::new(path, KeyProblem::Invalid, message);
    let initial = &setup.simulation.initial;
    let t0 = gait.planned_step_start() + initial.start_phase * gait.period();
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t0, &mut q, &mut qd, &mut qdd)
        .map_err(|e| invalid(format!("reference at t0: {e}")))?;
    for (qi, e) in q.iter_mut().zip(&initial.position_error) {
        *qi += e;
    }
    let mut biped =
        Biped::new(setup.robot, gait.side()).map_err(|e| invalid(format!("robot: {e}")))?;
    let hip = biped
        .point_position(&q, body::TRUNK, &Vector3::zeros())
        .map_err(|e| invalid(format!("hip height at t0: {e}")))?
        .z;
    if hip > limit {
        Ok(())
    } else {
        Err(invalid(format!(
            "the fall guard could never fire: the stance hip starts at {hip:.4} m, not above \
             the limit {limit} m (a negative limit disables the guard)"
        )))
    }
}
