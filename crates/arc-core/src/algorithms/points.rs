//! Point and body kinematics in the base (world) frame: position p = r_i + R_i p_local,
//! velocity, and the 3 × n point Jacobian J with ṗ = J q̇ (Featherstone §2.9, §8.1).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::kinematics::kinematics_with_base_unchecked;
use super::recursion::{Reference, forward_pass};
use super::validate;
use crate::{DynamicsError, Model, Workspace};

fn check_body(model: &Model, body: usize) -> Result<(), DynamicsError> {
    if body < model.nbodies() {
        Ok(())
    } else {
        Err(DynamicsError::DimensionMismatch {
            what: "body index",
            expected: format!("< {}", model.nbodies()),
            got: body.to_string(),
        })
    }
}

/// World position (3, m) of the point `local` (body coordinates, m) of `body` at q.
///
/// # Errors
/// Bad q or body index.
pub fn point_position(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    body: usize,
    local: &Vector3<f64>,
) -> Result<Vector3<f64>, DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q)])?;
    check_body(model, body)?;
    kinematics_with_base_unchecked(model, ws, q);
    Ok(ws.x_base[body].inverse_apply_point(local))
}

/// World velocity (3, m/s) of the point `local` of `body` at (q, q̇).
///
/// # Errors
/// Bad q, q̇ or body index.
pub fn point_velocity(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    body: usize,
    local: &Vector3<f64>,
) -> Result<Vector3<f64>, DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q), ("qd", qd)])?;
    check_body(model, body)?;
    kinematics_with_base_unchecked(model, ws, q);
    let zeros = std::mem::take(&mut ws.zeros);
    forward_pass(model, ws, qd, Reference::Actual, zeros.as_slice(), false);
    ws.zeros = zeros;
    let v = &ws.v[body];
    Ok(ws.x_base[body].rot.tr_mul(&(v.lin + v.ang.cross(local))))
}

/// Body orientation R (3 × 3, body → world coordinates) at q.
///
/// # Errors
/// Bad q or body index.
pub fn body_rotation_world(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    body: usize,
) -> Result<Matrix3<f64>, DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q)])?;
    check_body(model, body)?;
    kinematics_with_base_unchecked(model, ws, q);
    Ok(ws.x_base[body].rot.transpose())
}

/// Body angular velocity ω (3, rad/s) in world coordinates at (q, q̇).
///
/// # Errors
/// Bad q, q̇ or body index.
pub fn body_angular_velocity_world(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    body: usize,
) -> Result<Vector3<f64>, DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q), ("qd", qd)])?;
    check_body(model, body)?;
    kinematics_with_base_unchecked(model, ws, q);
    let zeros = std::mem::take(&mut ws.zeros);
    forward_pass(model, ws, qd, Reference::Actual, zeros.as_slice(), false);
    ws.zeros = zeros;
    Ok(ws.x_base[body].rot.tr_mul(&ws.v[body].ang))
}

/// Writes the point Jacobian J (3 × n, world coordinates) of the point `local` of `body` into
/// `jac`: column j is the world velocity of the point for q̇ = e_j (zero off the body's path).
///
/// # Errors
/// Bad q, body index or output shape.
pub fn point_jacobian_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    body: usize,
    local: &Vector3<f64>,
    jac: &mut DMatrix<f64>,
) -> Result<(), DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q)])?;
    check_body(model, body)?;
    validate::output_shape("point jacobian", jac, 3, model.ndof())?;
    kinematics_with_base_unchecked(model, ws, q);
    let p_world = ws.x_base[body].inverse_apply_point(local);
    jac.as_mut_slice().fill(0.0);
    let mut j = Some(body);
    while let Some(k) = j {
        // joint k's motion in world coordinates: X_base[k]⁻¹ S_k, then the point's velocity
        let s = ws.x_base[k].inverse_apply_motion(&model.joints[k].motion(1.0));
        let col = s.lin + s.ang.cross(&p_world);
        jac.fixed_view_mut::<3, 1>(0, k).copy_from(&col);
        j = model.parents[k];
    }
    Ok(())
}
