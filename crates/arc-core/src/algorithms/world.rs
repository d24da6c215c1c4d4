//! Base-frame (world) kinematics shared by the Coriolis matrix and the full regressor: joint
//! motion subspaces s_i = X_base[i]⁻¹ S_i and body velocities v_i = v_parent + s_i q̇_i, both
//! in base coordinates, where a velocity propagates to a child without any transform
//! (Featherstone §2.9; Echeandia & Wensing 2021 §III). Needs X_base from the kinematics pass.

use crate::{Model, Workspace};

/// Fills `ws.s_world` from `ws.x_base`.
pub(crate) fn motion_subspaces(model: &Model, ws: &mut Workspace) {
    for i in 0..model.nbodies() {
        motion_subspace(model, ws, i);
    }
}

/// Fills `ws.s_world[i]` from `ws.x_base[i]`.
#[inline]
pub(crate) fn motion_subspace(model: &Model, ws: &mut Workspace, i: usize) {
    ws.s_world[i] = ws.x_base[i].inverse_apply_motion(&model.joints[i].motion(1.0));
}

/// Fills `ws.v_world` from `ws.s_world` and the rates q̇.
pub(crate) fn velocities(model: &Model, ws: &mut Workspace, qd: &[f64]) {
    for i in 0..model.nbodies() {
        let own = ws.s_world[i] * qd[i];
        ws.v_world[i] = match model.parents[i] {
            Some(p) => ws.v_world[p] + own,
            None => own,
        };
    }
}
