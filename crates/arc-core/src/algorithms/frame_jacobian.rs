//! The 6 × n Jacobian of a frame fixed in a body, in world coordinates at the frame's origin:
//! rows (ω; ṗ) = J q̇ with ω the frame's angular velocity and ṗ its origin's velocity (the
//! (angular; linear) order of arc-core's spatial vectors; Pinocchio's LOCAL_WORLD_ALIGNED
//! Jacobian with its two row blocks swapped). Column k, for joint k on the body's path to the
//! root, is (s_k,ang; s_k,lin + s_k,ang × p) with s_k joint k's motion subspace in world
//! coordinates (Featherstone §2.9, §8.1); other columns are zero.

use nalgebra::{DMatrix, Vector3};

use super::kinematics::kinematics_with_base_unchecked;
use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// Writes the frame Jacobian (6 × n) of the point `local` (body coordinates, m) of `body` into
/// `jac`.
///
/// # Errors
/// Bad q, body index or output shape.
pub fn frame_jacobian_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    body: usize,
    local: &Vector3<f64>,
    jac: &mut DMatrix<f64>,
) -> Result<(), DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q)])?;
    if body >= model.nbodies() {
        return Err(DynamicsError::DimensionMismatch {
            what: "body index",
            expected: format!("< {}", model.nbodies()),
            got: body.to_string(),
        });
    }
    validate::output_shape("frame jacobian", jac, 6, model.ndof())?;
    kinematics_with_base_unchecked(model, ws, q);
    let p_world = ws.x_base[body].inverse_apply_point(local);
    jac.as_mut_slice().fill(0.0);
    let mut j = Some(body);
    while let Some(k) = j {
        let s = ws.x_base[k].inverse_apply_motion(&model.joints[k].motion(1.0));
        let linear = s.lin + s.ang.cross(&p_world);
        jac.fixed_view_mut::<3, 1>(0, k).copy_from(&s.ang);
        jac.fixed_view_mut::<3, 1>(3, k).copy_from(&linear);
        j = model.parents[k];
    }
    Ok(())
}
