//! The Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric: column k is the Slotine–Li torque
//! with q̇_r = e_k, q̈_r = 0 and no gravity (the kernel of [`super::slotine_li_into`] is linear
//! in (q̇_r, q̈_r)), so C q̇_r from this matrix equals the recursion's C q̇_r exactly.

use nalgebra::DMatrix;

use super::kinematics::kinematics_unchecked;
use super::slotine_li::slotine_li_after_kinematics;
use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// Writes C(q, q̇) (n × n) into `c`.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
pub fn coriolis_matrix_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    c: &mut DMatrix<f64>,
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd)])?;
    validate::output_shape("coriolis matrix", c, n, n)?;
    kinematics_unchecked(model, ws, q);
    let mut unit = std::mem::take(&mut ws.rate);
    let zeros = std::mem::take(&mut ws.zeros);
    unit.fill(0.0);
    for k in 0..n {
        unit[k] = 1.0;
        slotine_li_after_kinematics(
            model,
            ws,
            qd,
            unit.as_slice(),
            zeros.as_slice(),
            false,
            &mut c.as_mut_slice()[k * n..(k + 1) * n],
        );
        unit[k] = 0.0;
    }
    ws.rate = unit;
    ws.zeros = zeros;
    Ok(())
}
