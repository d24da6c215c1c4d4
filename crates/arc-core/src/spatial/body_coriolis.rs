//! The body Coriolis factor B(I, v) of a rigid body moving with spatial velocity v: the 6×6
//! matrix with B w = ½[v ×* (I w) − I (v × w) + w ×* (I v)] (the velocity-product part of the
//! body force of [`crate::algorithms`]), i.e.
//!
//! B = ½[crf(v) I − I crm(v) + crfbar(I v)]
//!
//! with crm(v) = [[ω×, 0], [u×, ω×]], crf(v) = −crm(v)ᵀ and crfbar(f) w = w ×* f
//! (Echeandia & Wensing 2021, eq. 15; Pinocchio's `computeCoriolisMatrix`). Its Ṁ-consistency:
//! summed over a subtree and projected on the joint motions it gives the Christoffel C.
//!
//! For a rigid-body inertia I = [[Ī, h×], [−h×, m 1]] and v = (ω; u) the right block column of
//! B vanishes (the linear part of w does not enter), and with (n; g) = I v:
//!
//! B = [[T, 0], [−g×, 0]],  T = ½([ω×] Ī − Ī [ω×] − [n×] − h uᵀ − u hᵀ) + (u · h) 1,
//!
//! using [u×][h×] + [h×][u×] = h uᵀ + u hᵀ − 2 (u · h) 1. Both blocks are linear in (I, v) for
//! a fixed frame, so factors of bodies expressed in one frame add up to the composite factor of
//! a subtree. Stored as the 3×3 block T and the linear momentum g.

use std::ops::AddAssign;

use nalgebra::{Matrix3, Vector3};

use super::{Force, Inertia, Motion, skew};

/// B(I, v) of one body or the sum over a subtree, all in one frame's coordinates (see the
/// module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BodyCoriolis {
    /// T, the upper-left block (maps the angular part of w to a moment).
    upper_left: Matrix3<f64>,
    /// g = m u − h × ω, the linear momentum; the lower-left block is −[g×].
    momentum: Vector3<f64>,
}

impl BodyCoriolis {
    /// B(I, v) for inertia I and velocity v in the same coordinates.
    #[must_use]
    pub(crate) fn new(inertia: &Inertia, v: &Motion) -> Self {
        let (omega, u) = (&v.ang, &v.lin);
        let h = &inertia.first_moment;
        let momentum = inertia.apply(v);
        // Ī symmetric: [ω×] Ī − Ī [ω×] = A + Aᵀ with A = [ω×] Ī, so
        // T = ½ (A' + A'ᵀ − [n×]) + (u · h) 1 with A' = A − h uᵀ
        let a_prime = skew(omega) * inertia.rot_inertia - h * u.transpose();
        let upper_left = (a_prime + a_prime.transpose() - skew(&momentum.ang)) * 0.5
            + Matrix3::from_diagonal_element(u.dot(h));
        Self {
            upper_left,
            momentum: momentum.lin,
        }
    }

    /// B s = (T s_ω; s_ω × g).
    #[must_use]
    #[inline]
    pub(crate) fn apply(&self, s: &Motion) -> Force {
        Force::new(self.upper_left * s.ang, s.ang.cross(&self.momentum))
    }

    /// Bᵀ s = (Tᵀ s_ω + g × s_v; 0), so that r · (Bᵀ s) = s · (B r) for any motion r.
    #[must_use]
    #[inline]
    pub(crate) fn transpose_apply(&self, s: &Motion) -> Force {
        Force::new(
            self.upper_left.tr_mul(&s.ang) + self.momentum.cross(&s.lin),
            Vector3::zeros(),
        )
    }
}

impl AddAssign for BodyCoriolis {
    #[inline]
    fn add_assign(&mut self, rhs: BodyCoriolis) {
        self.upper_left += rhs.upper_left;
        self.momentum += rhs.momentum;
    }
}
