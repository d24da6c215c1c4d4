//! The Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric, by composite body Coriolis factors
//! in base coordinates (Echeandia & Wensing 2021, Alg. 1; Pinocchio's `computeCoriolisMatrix`).
//!
//! Column k of C is the torque of the recursion of [`super::slotine_li_into`] (linear in q̇_r)
//! for q̇_r = e_k, q̈_r = 0 and no gravity. In base coordinates that reference motion gives
//! every body i of subtree(k) the reference velocity s_k (joint k's motion subspace) and the
//! reference acceleration a_k = v_k × s_k, so its body force is f_i = I_i a_k + B_i s_k with
//! B_i = B(I_i, v_i) the body Coriolis factor ([`crate::spatial`]), and zero outside subtree(k).
//! With the subtree sums Ic_j = Σ_{i ∈ sub(j)} I_i and Bc_j = Σ_{i ∈ sub(j)} B_i (all in base
//! coordinates, so summed without transforms), C[j, k] = s_j · Σ_{i ∈ sub(j) ∩ sub(k)} f_i is
//!
//! - j an ancestor of k or j = k: C[j, k] = s_j · F_k, F_k = Ic_k a_k + Bc_k s_k;
//! - j a descendant of k:  C[j, k] = s_j · (Ic_j a_k + Bc_j s_k) = a_k · (Ic_j s_j) + s_k · (Bc_jᵀ s_j);
//! - otherwise 0.
//!
//! So C q̇_r from this matrix equals the recursion's C q̇_r, and the work is O(n) transforms
//! plus one dot product per related pair. Massless bodies add nothing to Ic and Bc.

use nalgebra::DMatrix;

use super::kinematics::kinematics_with_base_unchecked;
use super::{validate, world};
use crate::spatial::{BodyCoriolis, Inertia};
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
    kinematics_with_base_unchecked(model, ws, q);
    world::motion_subspaces(model, ws);
    world::velocities(model, ws, qd);
    // body inertias and Coriolis factors in base coordinates
    for i in 0..n {
        if model.massless[i] {
            ws.ic_world[i] = Inertia::zero();
            ws.bc_world[i] = BodyCoriolis::default();
        } else {
            let inertia = model.inertias[i].expressed_in_parent(&ws.x_base[i]);
            ws.ic_world[i] = inertia;
            ws.bc_world[i] = BodyCoriolis::new(&inertia, &ws.v_world[i]);
        }
    }
    // subtree sums, leaves to root
    for i in (0..n).rev() {
        if let Some(p) = model.parents[i] {
            let (ic, bc) = (ws.ic_world[i], ws.bc_world[i]);
            ws.ic_world[p] += ic;
            ws.bc_world[p] += bc;
        }
    }
    // per body: a_k, F_k = Ic_k a_k + Bc_k s_k, Ic_k s_k, Bc_kᵀ s_k
    for k in 0..n {
        let s = &ws.s_world[k];
        let a = ws.v_world[k].cross_motion(s);
        let (ic, bc) = (&ws.ic_world[k], &ws.bc_world[k]);
        ws.a_world[k] = a;
        ws.column_force[k] = ic.apply(&a) + bc.apply(s);
        ws.ic_s[k] = ic.apply(s);
        ws.bct_s[k] = bc.transpose_apply(s);
    }
    // fill: for every k and each ancestor-or-self j of k, C[j, k] and (j ≠ k) C[k, j]
    let c = c.as_mut_slice();
    c.fill(0.0);
    for k in 0..n {
        let mut j = k;
        loop {
            // column-major: C[j, k] at k n + j
            c[k * n + j] = ws.s_world[j].dot(&ws.column_force[k]);
            if j != k {
                c[j * n + k] = ws.a_world[j].dot(&ws.ic_s[k]) + ws.s_world[j].dot(&ws.bct_s[k]);
            }
            match model.parents[j] {
                Some(p) => j = p,
                None => break,
            }
        }
    }
    Ok(())
}
