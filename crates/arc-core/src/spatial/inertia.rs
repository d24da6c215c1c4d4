//! Rigid-body spatial inertia and its ten inertial parameters (Featherstone §2.13, eq. 2.62–2.63).
//!
//! About a frame origin O: I = [Ī_O, [h×]; [h×]ᵀ, m 1] with h = m c (first moment) and
//! Ī_O = Ī_C + m [c×][c×]ᵀ. The parameter vector, in Pinocchio's order, about O in body
//! coordinates:
//!
//! π = [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] (kg, kg·m, kg·m²).
//!
//! I·m is linear in π; [`Inertia::apply_linear_in_params`] returns the 6×10 matrix A(m) with
//! I(π) m = A(m) π, the building block of the regressors.

use std::ops::{Add, AddAssign, Mul};

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::{Force, Motion, Transform, skew};

/// Number of inertial parameters of one rigid body.
pub const PARAMS_PER_BODY: usize = 10;

/// A rigid body's spatial inertia about its frame origin, in body coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    /// Mass m (kg).
    pub mass: f64,
    /// First moment h = m c (kg·m), c the centre of mass in body coordinates.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia Ī_O about the frame origin (kg·m², symmetric 3×3).
    pub rot_inertia: Matrix3<f64>,
}

impl Inertia {
    /// The inertia of a massless body.
    #[must_use]
    pub fn zero() -> Self {
        Self::default()
    }

    /// From mass m, centre of mass c and rotational inertia Ī_C about the centre of mass:
    /// h = m c, Ī_O = Ī_C + m \[c×\]\[c×\]ᵀ.
    #[must_use]
    pub fn from_com(mass: f64, com: Vector3<f64>, inertia_about_com: Matrix3<f64>) -> Self {
        let c = skew(&com);
        Self {
            mass,
            first_moment: com * mass,
            rot_inertia: inertia_about_com + c * c.transpose() * mass,
        }
    }

    /// From the parameter vector π (see the module doc for the order).
    #[must_use]
    pub fn from_params(p: &[f64; PARAMS_PER_BODY]) -> Self {
        Self {
            mass: p[0],
            first_moment: Vector3::new(p[1], p[2], p[3]),
            rot_inertia: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// The parameter vector π (see the module doc for the order).
    #[must_use]
    pub fn to_params(&self) -> [f64; PARAMS_PER_BODY] {
        let h = &self.first_moment;
        let i = &self.rot_inertia;
        [
            self.mass,
            h.x,
            h.y,
            h.z,
            i[(0, 0)],
            i[(0, 1)],
            i[(1, 1)],
            i[(0, 2)],
            i[(1, 2)],
            i[(2, 2)],
        ]
    }

    /// The centre of mass c = h / m, or `None` for a massless body.
    #[must_use]
    pub fn com(&self) -> Option<Vector3<f64>> {
        (self.mass > 0.0).then(|| self.first_moment / self.mass)
    }

    /// I m: (Ī_O ω + h × v; m v − h × ω).
    #[must_use]
    #[inline]
    pub fn apply(&self, m: &Motion) -> Force {
        Force {
            ang: self.rot_inertia * m.ang + self.first_moment.cross(&m.lin),
            lin: m.lin * self.mass - self.first_moment.cross(&m.ang),
        }
    }

    /// Kinetic energy ½ mᵀ I m of a body moving with spatial velocity m.
    #[must_use]
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.apply(m))
    }

    /// A(m) (6×10) with I(π) m = A(m) π, rows in (angular; linear) order.
    #[must_use]
    pub fn apply_linear_in_params(m: &Motion) -> SMatrix<f64, 6, PARAMS_PER_BODY> {
        let (w, v) = (&m.ang, &m.lin);
        let mut a = SMatrix::<f64, 6, PARAMS_PER_BODY>::zeros();
        // angular rows: Ī ω + h × v = Ī ω − [v×] h
        let minus_v = -skew(v);
        a.fixed_view_mut::<3, 3>(0, 1).copy_from(&minus_v);
        a[(0, 4)] = w.x;
        a[(0, 5)] = w.y;
        a[(0, 7)] = w.z;
        a[(1, 5)] = w.x;
        a[(1, 6)] = w.y;
        a[(1, 8)] = w.z;
        a[(2, 7)] = w.x;
        a[(2, 8)] = w.y;
        a[(2, 9)] = w.z;
        // linear rows: m v − h × ω = m v + [ω×] h
        a.fixed_view_mut::<3, 1>(3, 0).copy_from(v);
        a.fixed_view_mut::<3, 3>(3, 1).copy_from(&skew(w));
        a
    }

    /// The same inertia expressed in the coordinates of a parent frame A, given the transform
    /// X from A to this body's frame: I_A = Xᵀ I X (Featherstone eq. 2.66), computed on the
    /// parameters: h_A = Eᵀh + m r, Ī_A = EᵀĪE − m\[r×\]² − \[r×\]\[h'×\] − \[h'×\]\[r×\], h' = Eᵀh.
    #[must_use]
    pub fn expressed_in_parent(&self, x: &Transform) -> Inertia {
        let h_rot = x.rot.tr_mul(&self.first_moment);
        let i_rot = x.rot.transpose() * self.rot_inertia * x.rot;
        let r = skew(&x.trans);
        let hx = skew(&h_rot);
        Inertia {
            mass: self.mass,
            first_moment: h_rot + x.trans * self.mass,
            rot_inertia: i_rot - r * r * self.mass - r * hx - hx * r,
        }
    }

    /// The 6×6 matrix of I in (angular; linear) order (for tests and interoperability).
    #[must_use]
    pub fn to_matrix(&self) -> nalgebra::Matrix6<f64> {
        let mut m = nalgebra::Matrix6::zeros();
        let h = skew(&self.first_moment);
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot_inertia);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&h.transpose());
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        m
    }
}

impl Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, rhs: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + rhs.mass,
            first_moment: self.first_moment + rhs.first_moment,
            rot_inertia: self.rot_inertia + rhs.rot_inertia,
        }
    }
}

impl AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, rhs: Inertia) {
        self.mass += rhs.mass;
        self.first_moment += rhs.first_moment;
        self.rot_inertia += rhs.rot_inertia;
    }
}

impl Mul<f64> for Inertia {
    type Output = Inertia;
    #[inline]
    fn mul(self, s: f64) -> Inertia {
        Inertia {
            mass: self.mass * s,
            first_moment: self.first_moment * s,
            rot_inertia: self.rot_inertia * s,
        }
    }
}
