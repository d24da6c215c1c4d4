//! The Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric, column by column from the kernel of
//! [`super::slotine_li_into`], which is linear in (q̇_r, q̈_r): column k is its torque for
//! q̇_r = e_k, q̈_r = 0, without gravity. So C q̇_r from this matrix equals the recursion's
//! C q̇_r exactly.
//!
//! With q̇_r = e_k only the subtree of body k moves in the reference: w_i = ⁱX_k S_k and
//! a_i = ⁱX_k (v_k × S_k) for i in subtree(k), zero elsewhere; body forces
//! f_i = I a_i + ½[v_i ×* (I w_i) − I (v_i × w_i) + w_i ×* (I v_i)] are then carried to the root.
//! The actual velocities v are computed once for all columns: O(n · depth) work in all.

use nalgebra::DMatrix;

use super::kinematics::kinematics_unchecked;
use super::recursion::{Reference, body_force, forward_pass};
use super::validate;
use crate::spatial::Force;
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
    // actual velocities v once: forward pass with q̇_r = q̇ and no acceleration
    kinematics_unchecked(model, ws, q);
    let zeros = std::mem::take(&mut ws.zeros);
    forward_pass(model, ws, qd, Reference::Actual, zeros.as_slice(), false);
    ws.zeros = zeros;
    for k in 0..n {
        // forward pass over subtree(k): reference velocity and acceleration of q̇_r = e_k
        for i in 0..n {
            ws.f[i] = Force::zero();
        }
        for i in k..n {
            let member = i == k || model.parents[i].is_some_and(|p| p >= k && ws.in_subtree[p]);
            ws.in_subtree[i] = member;
            if !member {
                continue;
            }
            let (w, a) = if i == k {
                let s = model.joints[k].motion(1.0);
                (s, ws.v[k].cross_motion(&s))
            } else {
                let p = model.parents[i].unwrap_or(k);
                (
                    ws.x_up[i].apply_motion(&ws.w[p]),
                    ws.x_up[i].apply_motion(&ws.a[p]),
                )
            };
            ws.w[i] = w;
            ws.a[i] = a;
            ws.f[i] = body_force(&model.inertias[i], &ws.v[i], &w, &a);
        }
        // backward pass: forces to joint torques, column k
        let col = &mut c.as_mut_slice()[k * n..(k + 1) * n];
        for i in (0..n).rev() {
            col[i] = model.joints[i].project_force(&ws.f[i]);
            if let Some(p) = model.parents[i] {
                let fp = ws.x_up[i].transpose_apply_force(&ws.f[i]);
                ws.f[p] += fp;
            }
        }
    }
    Ok(())
}
