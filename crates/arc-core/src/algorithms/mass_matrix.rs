//! The joint-space inertia matrix M(q) by the composite-rigid-body algorithm
//! (Featherstone §6.2, Table 6.2).

use nalgebra::DMatrix;

use super::kinematics::kinematics_unchecked;
use super::validate;
use crate::spatial::Force;
use crate::{DynamicsError, Model, Workspace};

/// Writes M(q) (n × n, symmetric, both triangles filled) into `m`.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
pub fn mass_matrix_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    m: &mut DMatrix<f64>,
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q)])?;
    validate::output_shape("mass matrix", m, n, n)?;
    kinematics_unchecked(model, ws, q);
    mass_matrix_after_kinematics(model, ws, m);
    Ok(())
}

/// CRBA reusing the workspace's kinematics pass.
pub(crate) fn mass_matrix_after_kinematics(
    model: &Model,
    ws: &mut Workspace,
    m: &mut DMatrix<f64>,
) {
    let nb = model.nbodies();
    ws.ic.copy_from_slice(&model.inertias);
    // composite inertias, leaves to root: Ic_p += X_upᵀ Ic_i X_up
    for i in (0..nb).rev() {
        if let Some(p) = model.parents[i] {
            let ic_in_parent = ws.ic[i].expressed_in_parent(&ws.x_up[i]);
            ws.ic[p] += ic_in_parent;
        }
    }
    m.as_mut_slice().fill(0.0);
    for i in 0..nb {
        // F = Ic_i S_i; M_ii = S_iᵀ F; then walk to the root: F = X_upᵀ F, M_ij = S_jᵀ F
        let mut f: Force = ws.ic[i].apply(&model.joints[i].motion(1.0));
        m[(i, i)] = model.joints[i].project_force(&f);
        let mut j = i;
        while let Some(p) = model.parents[j] {
            f = ws.x_up[j].transpose_apply_force(&f);
            j = p;
            let mij = model.joints[j].project_force(&f);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
    }
}
