//! Placements and Jacobians of the named frames (the links) of a [`Robot`]: a link fixed in body
//! b at X_b→link has the world placement X_world→link = X_b→link · X_world→b; a link of the fixed
//! base has a constant one and a zero Jacobian.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::error::UrdfError;
use super::robot::Robot;
use crate::Workspace;
use crate::algorithms::{frame_jacobian_into, update_kinematics};
use crate::spatial::Transform;

impl Robot {
    /// The frame's orientation R (3 × 3, frame axes as columns in world coordinates) and origin
    /// p (3, m, world coordinates) at q.
    ///
    /// # Errors
    /// [`UrdfError::UnknownName`] for an unknown frame, [`UrdfError::Dynamics`] for a bad q.
    pub fn frame_placement(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        frame: &str,
    ) -> Result<(Matrix3<f64>, Vector3<f64>), UrdfError> {
        let link = self.link(frame)?;
        update_kinematics(&self.model, ws, q)?;
        let world_to_link = match link.body {
            Some(b) => link.placement * ws.base_transforms()[b],
            None => link.placement,
        };
        Ok(placement_of(&world_to_link))
    }

    /// Writes the frame's Jacobian (6 × n, rows (ω; ṗ) in world coordinates at the frame
    /// origin, [`frame_jacobian_into`]) into `jac`.
    ///
    /// # Errors
    /// [`UrdfError::UnknownName`] for an unknown frame, [`UrdfError::Dynamics`] for a bad q or
    /// output shape.
    pub fn frame_jacobian_into(
        &self,
        ws: &mut Workspace,
        q: &[f64],
        frame: &str,
        jac: &mut DMatrix<f64>,
    ) -> Result<(), UrdfError> {
        let link = self.link(frame)?;
        match link.body {
            Some(b) => frame_jacobian_into(&self.model, ws, q, b, &link.placement.trans, jac)?,
            None => {
                update_kinematics(&self.model, ws, q)?;
                if jac.shape() != (6, self.ndof()) {
                    return Err(crate::DynamicsError::DimensionMismatch {
                        what: "frame jacobian",
                        expected: format!("6x{}", self.ndof()),
                        got: format!("{}x{}", jac.nrows(), jac.ncols()),
                    }
                    .into());
                }
                jac.fill(0.0);
            }
        }
        Ok(())
    }
}

/// (R, p) of the frame reached by `x` from the world: R = Eᵀ, p = r.
fn placement_of(x: &Transform) -> (Matrix3<f64>, Vector3<f64>) {
    (x.rot.transpose(), x.trans)
}
