//! Slotine–Li regressors. Full: Y_π (n × 10·nb) with M q̈_r + C q̇_r + G = Y_π π
//! (Atkeson, An & Hollerbach 1986 for the classical case; the same linearity of the body force
//! of [`super::recursion`] in the inertia gives the Slotine–Li form). Grouped: Y = Y_π P and
//! f0 = Y_π π₀ for a [`ParameterGrouping`], computed without forming Y_π (one body force per
//! group term, one backward pass over p (+1) columns). The full regressor uses the body blocks
//! of [`super::body_regressor`] and world-frame joint motions ([`super::world`]).

use nalgebra::{DMatrix, DVector};

use super::body_regressor::BodyRegressor;
use super::kinematics::{kinematics_unchecked, kinematics_with_base_unchecked};
use super::recursion::{Reference, body_force, forward_pass};
use super::{validate, world};
use crate::spatial::{Force, PARAMS_PER_BODY};
use crate::{DynamicsError, Model, ParameterGrouping, Workspace};

/// Writes the full regressor Y_π (n × 10·nb; columns body-major in the parameter order of
/// [`crate::spatial::Inertia`]) into `y`.
///
/// Body i's force is K_i π_i (K_i: the body force as a linear map of the ten parameters, body
/// coordinates), and joint j on the path from i to the root transmits it as the torque
/// s_j · X_base,iᵀ K_i π_i, with s_j joint j's motion subspace in base coordinates. So the row
/// block is Y(j, 10i .. 10i+10) = (X_base,i s_j)ᵀ K_i for every ancestor-or-self j of i (zero
/// elsewhere): one motion transform and one structured 6×10 product per related pair, no force
/// carried up the tree.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs.
#[allow(
    clippy::too_many_arguments,
    reason = "the four state vectors of the Slotine–Li regressor"
)]
pub fn full_regressor_into(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    y: &mut DMatrix<f64>,
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    validate::workspace(ws.nbodies, n)?;
    validate::vectors(n, &[("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)])?;
    validate::output_shape("regressor", y, n, PARAMS_PER_BODY * model.nbodies())?;
    // forward pass: actual and reference velocities, reference accelerations; world subspaces
    kinematics_with_base_unchecked(model, ws, q);
    forward_pass(model, ws, qd, Reference::Rates(qd_r), qdd_r, true);
    world::motion_subspaces(model, ws);
    let y = y.as_mut_slice();
    y.fill(0.0);
    for i in 0..model.nbodies() {
        let k = BodyRegressor::new(&ws.v[i], &ws.w[i], &ws.a[i]);
        let block = &mut y[PARAMS_PER_BODY * i * n..PARAMS_PER_BODY * (i + 1) * n];
        let mut j = i;
        loop {
            // joint j's motion subspace in body i's coordinates, then its row of K_i
            let s = ws.x_base[i].apply_motion(&ws.s_world[j]);
            for (column, value) in block.chunks_exact_mut(n).zip(k.row(&s)) {
                column[j] = value;
            }
            match model.parents[j] {
                Some(p) => j = p,
                None => break,
            }
        }
    }
    Ok(())
}

/// Writes Y (n × p) and f0 (n) of `grouping` into `y` and `f0`:
/// M q̈_r + C(q, q̇) q̇_r + G = f0 + Y β.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs or a
/// grouping built for another tree.
#[allow(
    clippy::too_many_arguments,
    reason = "the four state vectors of the Slotine–Li regressor"
)]
pub fn grouped_regressor_into(
    model: &Model,
    ws: &mut Workspace,
    grouping: &ParameterGrouping,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    y: &mut DMatrix<f64>,
    f0: &mut DVector<f64>,
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    let p = grouping.nparams();
    validate::workspace(ws.nbodies, n)?;
    validate::output_len("grouping bodies", grouping.nbodies(), n)?;
    validate::vectors(n, &[("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)])?;
    validate::output_shape("regressor", y, n, p)?;
    validate::output_len("f0", f0.len(), n)?;
    // forward pass: actual and reference velocities, reference accelerations
    kinematics_unchecked(model, ws, q);
    forward_pass(model, ws, qd, Reference::Rates(qd_r), qdd_r, true);
    // column forces: f_{i,c} = Σ_terms body_force(D), column p (if any) for π₀
    let ncols = p + usize::from(grouping.has_base());
    let nb = model.nbodies();
    if ws.f_cols.len() != nb * ncols {
        ws.f_cols.resize(nb * ncols, Force::zero());
    }
    ws.f_cols.fill(Force::zero());
    for t in grouping.terms() {
        let i = t.body;
        ws.f_cols[i * ncols + t.param] += body_force(&t.direction, &ws.v[i], &ws.w[i], &ws.a[i]);
    }
    if grouping.has_base() {
        for (i, base) in grouping.base().iter().enumerate() {
            ws.f_cols[i * ncols + p] = body_force(base, &ws.v[i], &ws.w[i], &ws.a[i]);
        }
    }
    // backward pass over all columns: Y_ic = S_iᵀ f_ic, f_parent,c += X_upᵀ f_ic
    f0.as_mut_slice().fill(0.0);
    let y = y.as_mut_slice();
    for i in (0..nb).rev() {
        let joint = &model.joints[i];
        // the parent's columns lie before body i's (parent < i)
        let (earlier, own) = ws.f_cols.split_at_mut(i * ncols);
        let own = &own[..ncols];
        for (c, f) in own.iter().enumerate() {
            let value = joint.project_force(f);
            if c < p {
                y[c * n + i] = value;
            } else {
                f0[i] = value;
            }
        }
        if let Some(parent) = model.parents[i] {
            let x_up = &ws.x_up[i];
            let parent_cols = &mut earlier[parent * ncols..(parent + 1) * ncols];
            for (acc, f) in parent_cols.iter_mut().zip(own) {
                *acc += x_up.transpose_apply_force(f);
            }
        }
    }
    Ok(())
}
