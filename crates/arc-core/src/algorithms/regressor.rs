//! Slotine–Li regressors. Full: Y_π (n × 10·nb) with M q̈_r + C q̇_r + G = Y_π π
//! (Atkeson, An & Hollerbach 1986 for the classical case; the same linearity of the body force
//! of [`super::recursion`] in the inertia gives the Slotine–Li form). Grouped: Y = Y_π P and
//! f0 = Y_π π₀ for a [`ParameterGrouping`], computed without forming Y_π (one body force per
//! group term, one backward pass over p (+1) columns).

use nalgebra::{DMatrix, DVector};

use super::kinematics::kinematics_unchecked;
use super::recursion::{Reference, body_force, forward_pass};
use super::validate;
use crate::spatial::{Force, Inertia, PARAMS_PER_BODY};
use crate::{DynamicsError, Model, ParameterGrouping, Workspace};

/// Writes the full regressor Y_π (n × 10·nb; columns body-major in the parameter order of
/// [`crate::spatial::Inertia`]) into `y`.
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
    // forward pass: actual and reference velocities, reference accelerations
    kinematics_unchecked(model, ws, q);
    forward_pass(model, ws, qd, Reference::Rates(qd_r), qdd_r, true);
    y.fill(0.0);
    let mut unit = [0.0; PARAMS_PER_BODY];
    for i in 0..model.nbodies() {
        for k in 0..PARAMS_PER_BODY {
            // column k of body i: the body force of the unit parameter, carried to the root
            unit[k] = 1.0;
            let mut f = body_force(&Inertia::from_params(&unit), &ws.v[i], &ws.w[i], &ws.a[i]);
            unit[k] = 0.0;
            let col = PARAMS_PER_BODY * i + k;
            let mut j = i;
            loop {
                y[(j, col)] = model.joints[j].project_force(&f);
                match model.parents[j] {
                    Some(p) => {
                        f = ws.x_up[j].transpose_apply_force(&f);
                        j = p;
                    }
                    None => break,
                }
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
    f0.fill(0.0);
    for i in (0..nb).rev() {
        let joint = &model.joints[i];
        for c in 0..ncols {
            let f = ws.f_cols[i * ncols + c];
            let value = joint.project_force(&f);
            if c < p {
                y[(i, c)] = value;
            } else {
                f0[i] = value;
            }
            if let Some(parent) = model.parents[i] {
                let fp = ws.x_up[i].transpose_apply_force(&f);
                ws.f_cols[parent * ncols + c] += fp;
            }
        }
    }
    Ok(())
}
