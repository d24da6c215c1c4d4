//! Plücker coordinate transforms X = [E 0; −E[r×] E] (Featherstone §2.8, eq. 2.24–2.28).

use std::ops::Mul;

use nalgebra::{Matrix3, Vector3};

use super::{Force, Motion};

/// The coordinate transform from a frame A to a frame B: `rot` = E maps A-coordinates of a free
/// vector to B-coordinates, `trans` = r is the position of B's origin expressed in A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// E (3×3): B-coordinates = E · A-coordinates.
    pub rot: Matrix3<f64>,
    /// r (3, m): origin of B in A-coordinates.
    pub trans: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Self::identity()
    }
}

impl Transform {
    /// The identity transform.
    #[must_use]
    pub fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }

    /// A transform from E and r.
    #[must_use]
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Self { rot, trans }
    }

    /// A pure translation: B's origin at r in A, axes parallel.
    #[must_use]
    pub fn translation(trans: Vector3<f64>) -> Self {
        Self {
            rot: Matrix3::identity(),
            trans,
        }
    }

    /// A pure rotation with coordinate transform E.
    #[must_use]
    pub fn rotation(rot: Matrix3<f64>) -> Self {
        Self {
            rot,
            trans: Vector3::zeros(),
        }
    }

    /// X m: ω_B = E ω_A, v_B = E (v_A − r × ω_A).
    #[must_use]
    #[inline]
    pub fn apply_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.rot * m.ang,
            lin: self.rot * (m.lin - self.trans.cross(&m.ang)),
        }
    }

    /// X⁻¹ m (B-coordinates to A-coordinates): ω_A = Eᵀ ω_B, v_A = Eᵀ v_B + r × Eᵀ ω_B.
    #[must_use]
    #[inline]
    pub fn inverse_apply_motion(&self, m: &Motion) -> Motion {
        let ang = self.rot.tr_mul(&m.ang);
        Motion {
            ang,
            lin: self.rot.tr_mul(&m.lin) + self.trans.cross(&ang),
        }
    }

    /// X* f (A-coordinates to B-coordinates): n_B = E (n_A − r × f_A), f_B = E f_A.
    #[must_use]
    #[inline]
    pub fn apply_force(&self, f: &Force) -> Force {
        Force {
            ang: self.rot * (f.ang - self.trans.cross(&f.lin)),
            lin: self.rot * f.lin,
        }
    }

    /// Xᵀ f (B-coordinates back to A-coordinates): n_A = Eᵀ n_B + r × Eᵀ f_B, f_A = Eᵀ f_B.
    #[must_use]
    #[inline]
    pub fn transpose_apply_force(&self, f: &Force) -> Force {
        let lin = self.rot.tr_mul(&f.lin);
        Force {
            ang: self.rot.tr_mul(&f.ang) + self.trans.cross(&lin),
            lin,
        }
    }

    /// The inverse transform (B to A): E' = Eᵀ, r' = −E r.
    #[must_use]
    pub fn inverse(&self) -> Transform {
        Transform {
            rot: self.rot.transpose(),
            trans: -(self.rot * self.trans),
        }
    }

    /// A point given in A-coordinates, expressed in B-coordinates: p_B = E (p_A − r).
    #[must_use]
    #[inline]
    pub fn apply_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * (p - self.trans)
    }

    /// A point given in B-coordinates, expressed in A-coordinates: p_A = r + Eᵀ p_B.
    #[must_use]
    #[inline]
    pub fn inverse_apply_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.trans + self.rot.tr_mul(p)
    }

    /// The 6×6 matrix of X acting on (angular; linear) motion coordinates (for tests and
    /// interoperability; the algorithms never form it).
    #[must_use]
    pub fn to_matrix(&self) -> nalgebra::Matrix6<f64> {
        let mut x = nalgebra::Matrix6::zeros();
        let lower = -self.rot * super::skew(&self.trans);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower);
        x
    }
}

/// Composition: `x_bc * x_ab` is the transform from A to C.
impl Mul for Transform {
    type Output = Transform;
    #[inline]
    fn mul(self, x_ab: Transform) -> Transform {
        Transform {
            rot: self.rot * x_ab.rot,
            trans: x_ab.trans + x_ab.rot.tr_mul(&self.trans),
        }
    }
}
