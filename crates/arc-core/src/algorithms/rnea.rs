//! Recursive Newton–Euler inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q)
//! (Featherstone §5.3, Table 5.1), and gravity G(q) = RNEA(q, 0, 0).

use nalgebra::DVector;

use super::kinematics::kinematics_unchecked;
use super::recursion::{Reference, backward_pass, body_forces, forward_pass, newton_euler_force};
use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// Inverse dynamics τ = M q̈ + C q̇ + G, written into `tau` (n). Gravity is a base
/// acceleration of −g.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
pub fn rnea_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd), ("qdd", qdd)])?;
    validate::output_len("tau", tau.len(), n)?;
    rnea_unchecked(model, ws, q, qd, qdd, true, tau);
    Ok(())
}

/// Allocating form of [`rnea_into`].
///
/// # Errors
/// As [`rnea_into`].
pub fn rnea(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<DVector<f64>, DynamicsError> {
    let mut tau = DVector::zeros(model.ndof());
    rnea_into(model, ws, q, qd, qdd, tau.as_mut_slice())?;
    Ok(tau)
}

/// Gravity torque G(q), written into `g` (n).
///
/// # Errors
/// As [`rnea_into`].
pub fn gravity_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    g: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q)])?;
    validate::output_len("gravity", g.len(), n)?;
    let zeros = std::mem::take(&mut ws.zeros);
    rnea_unchecked(model, ws, q, zeros.as_slice(), zeros.as_slice(), true, g);
    ws.zeros = zeros;
    Ok(())
}

/// RNEA without input checks.
pub(crate) fn rnea_unchecked(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    with_gravity: bool,
    tau: &mut [f64],
) {
    kinematics_unchecked(model, ws, q);
    rnea_after_kinematics(model, ws, qd, qdd, with_gravity, tau);
}

/// RNEA reusing the workspace's kinematics pass.
pub(crate) fn rnea_after_kinematics(
    model: &Model,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: &[f64],
    with_gravity: bool,
    tau: &mut [f64],
) {
    // forward pass: velocities and accelerations
    forward_pass(model, ws, qd, Reference::Actual, qdd, with_gravity);
    // body forces: f = I a + v ×* I v
    body_forces(model, ws, |inertia, ws, i| {
        newton_euler_force(inertia, &ws.v[i], &ws.a[i])
    });
    // backward pass: forces to joint torques
    backward_pass(model, ws, tau);
}
