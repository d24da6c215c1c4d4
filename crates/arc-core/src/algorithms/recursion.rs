//! The one Newton–Euler kernel shared by RNEA, the Slotine–Li torque, the regressors and the
//! Coriolis matrix (Featherstone §5.3; Niemeyer & Slotine 1991; Echeandia & Wensing 2021).
//!
//! Forward pass, for body i with parent p (a_base = −g, v_base = w_base = 0):
//!   v_i = X_up v_p + S_i q̇_i                    (actual velocity)
//!   w_i = X_up w_p + S_i q̇_r,i                  (reference velocity)
//!   a_i = X_up a_p + S_i q̈_r,i + v_i × S_i q̇_r,i
//! Body force (linear in the inertia I_i):
//!   f_i = I a_i + ½ [v ×* (I w) − I (v × w) + w ×* (I v)]
//! which with w = v is the Newton–Euler force I a + v ×* I v. Summed through the backward pass
//! τ_j = S_jᵀ Σ_{i ∈ subtree(j)} ʲX_iᵀ f_i, it gives M q̈_r + C(q, q̇) q̇_r + G with the
//! Christoffel-consistent C (Ṁ − 2C skew-symmetric).

use crate::spatial::{Force, Inertia, Motion};
use crate::{Model, Workspace};

/// What the forward pass uses as reference velocity and base acceleration.
#[derive(Clone, Copy)]
pub(crate) enum Reference<'a> {
    /// w = v (RNEA: q̇_r = q̇).
    Actual,
    /// w from these reference rates q̇_r.
    Rates(&'a [f64]),
}

/// Forward pass: fills v, w (unless `Reference::Actual`), a. Needs the kinematics pass first.
pub(crate) fn forward_pass(
    model: &Model,
    ws: &mut Workspace,
    qd: &[f64],
    reference: Reference<'_>,
    qdd_r: &[f64],
    with_gravity: bool,
) {
    let a_base = if with_gravity {
        Motion::new(nalgebra::Vector3::zeros(), -model.gravity)
    } else {
        Motion::zero()
    };
    for i in 0..model.nbodies() {
        let joint = &model.joints[i];
        let (x_up, up) = (&ws.x_up[i], model.up_structure[i]);
        let parent = model.parents[i];
        let (v, a) = match parent {
            Some(p) => (
                up.apply_motion(x_up, &ws.v[p]),
                up.apply_motion(x_up, &ws.a[p]),
            ),
            None => (Motion::zero(), up.apply_motion(x_up, &a_base)),
        };
        let v = joint.add_motion(v, qd[i]);
        let qd_r_i = match reference {
            Reference::Actual => qd[i],
            Reference::Rates(qd_r) => {
                let w = match parent {
                    Some(p) => up.apply_motion(x_up, &ws.w[p]),
                    None => Motion::zero(),
                };
                ws.w[i] = joint.add_motion(w, qd_r[i]);
                qd_r[i]
            }
        };
        ws.v[i] = v;
        ws.a[i] = joint.add_motion(a, qdd_r[i]) + joint.velocity_cross_motion(&v, qd_r_i);
    }
}

/// f = I a + ½ [v ×* (I w) − I (v × w) + w ×* (I v)] (see the module doc), evaluated as
/// I (a − ½ v × w) + ½ [v ×* (I w) + w ×* (I v)] (three inertia products instead of four).
#[inline]
pub(crate) fn body_force(inertia: &Inertia, v: &Motion, w: &Motion, a: &Motion) -> Force {
    let iw = inertia.apply(w);
    let iv = inertia.apply(v);
    let a_ref = *a - v.cross_motion(w) * 0.5;
    inertia.apply(&a_ref) + (v.cross_force(&iw) + w.cross_force(&iv)) * 0.5
}

/// f = I a + v ×* (I v), the Newton–Euler force (w = v).
#[inline]
pub(crate) fn newton_euler_force(inertia: &Inertia, v: &Motion, a: &Motion) -> Force {
    inertia.apply(a) + v.cross_force(&inertia.apply(v))
}

/// Body forces of the recursion into `ws.f`: f = `force`(I, i) for bodies with mass, zero for
/// massless ones (their inertia is exactly zero, so every term vanishes).
pub(crate) fn body_forces(
    model: &Model,
    ws: &mut Workspace,
    force: impl Fn(&Inertia, &Workspace, usize) -> Force,
) {
    for i in 0..model.nbodies() {
        ws.f[i] = if model.massless[i] {
            Force::zero()
        } else {
            force(&model.inertias[i], ws, i)
        };
    }
}

/// Backward pass over `ws.f`: τ_i = S_iᵀ f_i, f_parent += X_upᵀ f_i. Consumes `ws.f`.
pub(crate) fn backward_pass(model: &Model, ws: &mut Workspace, tau: &mut [f64]) {
    for i in (0..model.nbodies()).rev() {
        tau[i] = model.joints[i].project_force(&ws.f[i]);
        if let Some(p) = model.parents[i] {
            let fp = model.up_structure[i].transpose_apply_force(&ws.x_up[i], &ws.f[i]);
            ws.f[p] += fp;
        }
    }
}
