//! Position kinematics: X_up[i] = X_J(q_i) X_tree[i] and X_base[i] = X_up[i] X_base[parent(i)]
//! (Featherstone §4.4, Table 4.2 "jcalc").

use super::validate;
use crate::{DynamicsError, Model, Workspace};

/// Fills the workspace's X_up and X_base for configuration q (n).
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] / [`DynamicsError::NonFinite`] for a bad q or workspace.
pub fn update_kinematics(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
) -> Result<(), DynamicsError> {
    validate::workspace(ws.nbodies, model.nbodies())?;
    validate::vectors(model.ndof(), &[("q", q)])?;
    kinematics_with_base_unchecked(model, ws, q);
    Ok(())
}

/// X_up only, without input checks (callers have validated q): all the dynamics needs.
pub(crate) fn kinematics_unchecked(model: &Model, ws: &mut Workspace, q: &[f64]) {
    for i in 0..model.nbodies() {
        ws.x_up[i] =
            model.joints[i].transform_after(q[i], &model.x_tree[i], model.tree_is_translation[i]);
    }
}

/// X_up and X_base, without input checks: what point and energy queries need.
pub(crate) fn kinematics_with_base_unchecked(model: &Model, ws: &mut Workspace, q: &[f64]) {
    kinematics_unchecked(model, ws, q);
    for i in 0..model.nbodies() {
        ws.x_base[i] = match model.parents[i] {
            Some(p) => ws.x_up[i] * ws.x_base[p],
            None => ws.x_up[i],
        };
    }
}
