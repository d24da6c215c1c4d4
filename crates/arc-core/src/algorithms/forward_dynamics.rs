//! Forward dynamics q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q)) by CRBA, RNEA bias and a Cholesky solve
//! (Featherstone §6.1–6.3).

use super::kinematics::kinematics_unchecked;
use super::mass_matrix::mass_matrix_after_kinematics;
use super::rnea::rnea_after_kinematics;
use super::validate;
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::{DynamicsError, Model, Workspace};

/// Writes q̈ (n) into `qdd`.
///
/// # Errors
/// Bad inputs as for [`super::rnea_into`]; [`DynamicsError::NotPositiveDefinite`] when M(q)
/// is singular (e.g. a massless end body).
pub fn forward_dynamics_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd), ("tau", tau)])?;
    validate::output_len("qdd", qdd.len(), n)?;
    // bias = C q̇ + G (RNEA with q̈ = 0), then M from the same kinematics pass
    kinematics_unchecked(model, ws, q);
    let mut bias = std::mem::take(&mut ws.bias);
    let zeros = std::mem::take(&mut ws.zeros);
    rnea_after_kinematics(model, ws, qd, zeros.as_slice(), true, bias.as_mut_slice());
    ws.zeros = zeros;
    let mut mass = std::mem::take(&mut ws.mass);
    mass_matrix_after_kinematics(model, ws, &mut mass);
    let factor = cholesky_in_place("mass matrix", &mut mass);
    if factor.is_ok() {
        for i in 0..n {
            bias[i] = tau[i] - bias[i];
        }
        cholesky_solve_in_place(&mass, &mut bias);
        qdd.copy_from_slice(bias.as_slice());
    }
    ws.bias = bias;
    ws.mass = mass;
    factor
}
