//! The Slotine–Li torque M(q) q̈_r + C(q, q̇) q̇_r + G(q) without forming M or C
//! (Slotine & Li 1987; recursive form of Niemeyer & Slotine 1991), with the same
//! Christoffel-consistent C that [`super::coriolis_matrix_into`] returns (paper eq. (3)).

use super::kinematics::kinematics_unchecked;
use super::recursion::{Reference, backward_pass, body_force, body_forces, forward_pass};
use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// τ = M q̈_r + C(q, q̇) q̇_r + G, written into `tau` (n).
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
#[allow(
    clippy::too_many_arguments,
    reason = "the four state vectors of the Slotine–Li torque"
)]
pub fn slotine_li_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    tau: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)])?;
    validate::output_len("tau", tau.len(), n)?;
    slotine_li_unchecked(model, ws, q, qd, qd_r, qdd_r, true, tau);
    Ok(())
}

/// The Slotine–Li torque without input checks; `with_gravity = false` drops G.
#[allow(clippy::too_many_arguments, reason = "internal kernel entry")]
pub(crate) fn slotine_li_unchecked(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    with_gravity: bool,
    tau: &mut [f64],
) {
    kinematics_unchecked(model, ws, q);
    slotine_li_after_kinematics(model, ws, qd, qd_r, qdd_r, with_gravity, tau);
}

/// The Slotine–Li torque reusing the workspace's kinematics pass.
pub(crate) fn slotine_li_after_kinematics(
    model: &Model,
    ws: &mut Workspace,
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    with_gravity: bool,
    tau: &mut [f64],
) {
    // forward pass: actual and reference velocities, reference accelerations
    forward_pass(model, ws, qd, Reference::Rates(qd_r), qdd_r, with_gravity);
    // body forces: f = I a + ½[v ×* (I w) − I (v × w) + w ×* (I v)]
    body_forces(model, ws, |inertia, ws, i| {
        body_force(inertia, &ws.v[i], &ws.w[i], &ws.a[i])
    });
    // backward pass: forces to joint torques
    backward_pass(model, ws, tau);
}
