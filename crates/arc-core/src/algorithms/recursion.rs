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
        let x_up = &ws.x_up[i];
        let (v_p, w_p, a_p) = match model.parents[i] {
            Some(p) => (ws.v[p], ws.w[p], ws.a[p]),
            None => (Motion::zero(), Motion::zero(), a_base),
        };
        let v = x_up.apply_motion(&v_p) + joint.motion(qd[i]);
        let (w, s_qdr) = match reference {
            Reference::Actual => (v, joint.motion(qd[i])),
            Reference::Rates(qd_r) => {
                let s_qdr = joint.motion(qd_r[i]);
                (x_up.apply_motion(&w_p) + s_qdr, s_qdr)
            }
        };
        ws.v[i] = v;
        ws.w[i] = w;
        ws.a[i] = x_up.apply_motion(&a_p) + joint.motion(qdd_r[i]) + v.cross_motion(&s_qdr);
    }
}

/// f = I a + ½ [v ×* (I w) − I (v × w) + w ×* (I v)] (see the module doc).
#[inline]
pub(crate) fn body_force(inertia: &Inertia, v: &Motion, w: &Motion, a: &Motion) -> Force {
    let iw = inertia.apply(w);
    let iv = inertia.apply(v);
    let ivw = inertia.apply(&v.cross_motion(w));
    inertia.apply(a) + (v.cross_force(&iw) - ivw + w.cross_force(&iv)) * 0.5
}

/// f = I a + v ×* (I v), the Newton–Euler force (w = v).
#[inline]
pub(crate) fn newton_euler_force(inertia: &Inertia, v: &Motion, a: &Motion) -> Force {
    inertia.apply(a) + v.cross_force(&inertia.apply(v))
}

/// Backward pass over `ws.f`: τ_i = S_iᵀ f_i, f_parent += X_upᵀ f_i. Consumes `ws.f`.
pub(crate) fn backward_pass(model: &Model, ws: &mut Workspace, tau: &mut [f64]) {
    for i in (0..model.nbodies()).rev() {
        tau[i] = model.joints[i].project_force(&ws.f[i]);
        if let Some(p) = model.parents[i] {
            let fp = ws.x_up[i].transpose_apply_force(&ws.f[i]);
            ws.f[p] += fp;
        }
    }
}
