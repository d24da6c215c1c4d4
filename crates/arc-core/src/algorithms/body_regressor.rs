//! The body force of [`super::recursion`] as a linear map of the inertial parameters: the 6×10
//! matrix K(v, w, a) with f(π) = I(π) a + ½[v ×* (I(π) w) − I(π) (v × w) + w ×* (I(π) v)] = K π,
//! parameters in the order of [`crate::spatial::Inertia`], evaluated from its sparse structure
//! instead of ten dense body forces (the Slotine–Li analogue of Atkeson, An & Hollerbach 1986).
//!
//! Write v = (ω_v; u_v), w = (ω_w; u_w), a = (α; u_a) and ω' = α − ½ ω_v × ω_w (the angular
//! part of a − ½ v × w). Expanding I(π) = [[Ī, h×], [−h×, m 1]] block by block and using
//! x × (y × z) = y (x · z) − z (x · y):
//!
//! - mass m:           K col = (0; β),  β = u_a + ω_w × u_v;
//! - first moment h:    K block = [[−β×], [ω'× + ½(ω_w ω_vᵀ + ω_v ω_wᵀ) − (ω_v · ω_w) 1]];
//! - rotational inertia Ī (unit symmetric E):
//!   K col = (E ω' + ½[ω_v × (E ω_w) + ω_w × (E ω_v)]; 0).
//!
//! With w = v these are the classical Newton–Euler blocks (β = u_a + ω × u, ω'× + [ω×]²).

use nalgebra::{Matrix3, Vector3};

use crate::spatial::{Motion, PARAMS_PER_BODY, skew};

/// K(v, w, a) by its non-zero blocks (see the module doc).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyRegressor {
    /// β: the mass column is (0; β), the first-moment angular block −[β×].
    beta: Vector3<f64>,
    /// The first-moment linear block ω'× + ½(ω_w ω_vᵀ + ω_v ω_wᵀ) − (ω_v · ω_w) 1.
    first_moment_lin: Matrix3<f64>,
    /// Angular parts of the six rotational-inertia columns (their linear parts are zero).
    rot_inertia_ang: [Vector3<f64>; 6],
}

impl BodyRegressor {
    /// K for body velocity v, reference velocity w and reference acceleration a (body
    /// coordinates).
    #[must_use]
    pub(crate) fn new(v: &Motion, w: &Motion, a: &Motion) -> Self {
        let (omega_v, omega_w) = (&v.ang, &w.ang);
        let omega_ref = a.ang - omega_v.cross(omega_w) * 0.5;
        // U = ½(ω_w ω_vᵀ + ω_v ω_wᵀ), symmetric; its column b is u_b = ½(ω_v ω_w,b + ω_w ω_v,b)
        let u = (omega_w * omega_v.transpose() + omega_v * omega_w.transpose()) * 0.5;
        let first_moment_lin =
            skew(&omega_ref) + u - Matrix3::from_diagonal_element(omega_v.dot(omega_w));
        // E = e_a e_bᵀ + e_b e_aᵀ (a ≠ b) or e_a e_aᵀ: column z(a, b) + z(b, a) or z(a, a) with
        // z(a, b) = e_a ω'_b + ½[(ω_v × e_a) ω_w,b + (ω_w × e_a) ω_v,b] = u_b × e_a + ω'_b e_a
        let (u0, u1, u2) = (u.column(0), u.column(1), u.column(2));
        let z0 = |ub: &Vector3<f64>, wb: f64| Vector3::new(wb, ub.z, -ub.y);
        let z1 = |ub: &Vector3<f64>, wb: f64| Vector3::new(-ub.z, wb, ub.x);
        let z2 = |ub: &Vector3<f64>, wb: f64| Vector3::new(ub.y, -ub.x, wb);
        let (u0, u1, u2) = (u0.into_owned(), u1.into_owned(), u2.into_owned());
        let w = &omega_ref;
        let rot_inertia_ang = [
            z0(&u0, w.x),
            z0(&u1, w.y) + z1(&u0, w.x),
            z1(&u1, w.y),
            z0(&u2, w.z) + z2(&u0, w.x),
            z1(&u2, w.z) + z2(&u1, w.y),
            z2(&u2, w.z),
        ];
        Self {
            beta: a.lin + omega_w.cross(&v.lin),
            first_moment_lin,
            rot_inertia_ang,
        }
    }

    /// The row mᵀ K: the generalised force of each unit parameter along the motion m (body
    /// coordinates), i.e. (β · m_v; β × m_ω + L_hᵀ m_v; m_ω · K_Ī).
    #[must_use]
    #[inline]
    pub(crate) fn row(&self, m: &Motion) -> [f64; PARAMS_PER_BODY] {
        let h = self.beta.cross(&m.ang) + self.first_moment_lin.tr_mul(&m.lin);
        let r = &self.rot_inertia_ang;
        [
            self.beta.dot(&m.lin),
            h.x,
            h.y,
            h.z,
            m.ang.dot(&r[0]),
            m.ang.dot(&r[1]),
            m.ang.dot(&r[2]),
            m.ang.dot(&r[3]),
            m.ang.dot(&r[4]),
            m.ang.dot(&r[5]),
        ]
    }
}
