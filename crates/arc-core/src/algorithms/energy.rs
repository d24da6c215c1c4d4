//! Kinetic energy ½ Σ v_iᵀ I_i v_i = ½ q̇ᵀ M q̇ and potential energy −g · Σ m_i c_i (world).

use super::kinematics::kinematics_with_base_unchecked;
use super::recursion::{Reference, forward_pass};
use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// Kinetic energy (J) at (q, q̇).
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
pub fn kinetic_energy(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> Result<f64, DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd)])?;
    kinematics_with_base_unchecked(model, ws, q);
    let zeros = std::mem::take(&mut ws.zeros);
    forward_pass(model, ws, qd, Reference::Actual, zeros.as_slice(), false);
    ws.zeros = zeros;
    Ok((0..model.nbodies())
        .map(|i| model.inertias[i].kinetic_energy(&ws.v[i]))
        .sum())
}

/// Potential energy (J) at q, zero at base height: −g · Σ_i (m_i r_i + R_i h_i).
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
pub fn potential_energy(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<f64, DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q)])?;
    kinematics_with_base_unchecked(model, ws, q);
    let mut first_moment = nalgebra::Vector3::zeros();
    for i in 0..model.nbodies() {
        let x = &ws.x_base[i];
        let inertia = &model.inertias[i];
        first_moment += x.trans * inertia.mass + x.rot.tr_mul(&inertia.first_moment);
    }
    Ok(-model.gravity.dot(&first_moment))
}
