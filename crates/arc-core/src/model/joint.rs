//! Single-DOF joints: revolute and prismatic, about or along a unit axis of the joint frame
//! (Featherstone §4.4, Table 4.1). Motion subspace S = (a; 0) for revolute, (0; a) for prismatic.

use nalgebra::{Matrix3, Vector3};

use super::elementary_times;
use crate::DynamicsError;
use crate::spatial::{Force, Motion, Transform, rot_x, rot_y, rot_z};

/// A joint axis: a unit vector in the joint frame. Coordinate axes (±x, ±y, ±z) take fast paths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointAxis {
    /// ±e_index (index 0, 1, 2 for x, y, z; sign ±1).
    Coordinate {
        /// 0 for x, 1 for y, 2 for z.
        index: usize,
        /// +1 or −1.
        sign: f64,
    },
    /// Any other unit vector.
    General(Vector3<f64>),
}

impl JointAxis {
    /// +x.
    pub const X: JointAxis = JointAxis::Coordinate {
        index: 0,
        sign: 1.0,
    };
    /// +y.
    pub const Y: JointAxis = JointAxis::Coordinate {
        index: 1,
        sign: 1.0,
    };
    /// +z.
    pub const Z: JointAxis = JointAxis::Coordinate {
        index: 2,
        sign: 1.0,
    };
    /// −x.
    pub const NEG_X: JointAxis = JointAxis::Coordinate {
        index: 0,
        sign: -1.0,
    };
    /// −y.
    pub const NEG_Y: JointAxis = JointAxis::Coordinate {
        index: 1,
        sign: -1.0,
    };
    /// −z.
    pub const NEG_Z: JointAxis = JointAxis::Coordinate {
        index: 2,
        sign: -1.0,
    };

    /// An axis along `v`, normalised; recognised as a coordinate axis when it is one.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] when `v` is zero or not finite.
    pub fn new(v: Vector3<f64>) -> Result<Self, DynamicsError> {
        let norm = v.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(DynamicsError::InvalidParameter {
                what: "joint axis norm".into(),
                requirement: "positive and finite",
                value: norm,
            });
        }
        let u = v / norm;
        for index in 0..3 {
            if (u[index].abs() - 1.0).abs() < 1e-15 {
                return Ok(JointAxis::Coordinate {
                    index,
                    sign: u[index].signum(),
                });
            }
        }
        Ok(JointAxis::General(u))
    }

    /// The unit vector.
    #[must_use]
    pub fn vector(&self) -> Vector3<f64> {
        match *self {
            JointAxis::Coordinate { index, sign } => {
                let mut v = Vector3::zeros();
                v[index] = sign;
                v
            }
            JointAxis::General(v) => v,
        }
    }

    /// a · u.
    #[inline]
    fn dot(&self, u: &Vector3<f64>) -> f64 {
        match *self {
            JointAxis::Coordinate { index, sign } => sign * u[index],
            JointAxis::General(v) => v.dot(u),
        }
    }

    /// Coordinate transform E = R(a, θ)ᵀ into the frame rotated by θ about the axis.
    #[must_use]
    #[inline]
    pub fn rotation(&self, theta: f64) -> Matrix3<f64> {
        match *self {
            JointAxis::Coordinate { index, sign } => {
                let t = sign * theta;
                match index {
                    0 => rot_x(t),
                    1 => rot_y(t),
                    _ => rot_z(t),
                }
            }
            JointAxis::General(a) => {
                // Rodrigues: R = c I + s [a×] + (1 − c) a aᵀ, and E = Rᵀ.
                let (s, c) = theta.sin_cos();
                let r = Matrix3::identity() * c
                    + crate::spatial::skew(&a) * s
                    + a * a.transpose() * (1.0 - c);
                r.transpose()
            }
        }
    }
}

/// Revolute or prismatic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis; q in rad.
    Revolute,
    /// Translation along the axis; q in m.
    Prismatic,
}

/// A single-DOF joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The axis in the joint frame.
    pub axis: JointAxis,
}

impl Joint {
    /// A revolute joint about `axis`.
    #[must_use]
    pub fn revolute(axis: JointAxis) -> Self {
        Self {
            kind: JointKind::Revolute,
            axis,
        }
    }

    /// A prismatic joint along `axis`.
    #[must_use]
    pub fn prismatic(axis: JointAxis) -> Self {
        Self {
            kind: JointKind::Prismatic,
            axis,
        }
    }

    /// The joint transform X_J(q) from the joint frame to the body frame.
    #[must_use]
    #[inline]
    pub fn transform(&self, q: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => Transform::rotation(self.axis.rotation(q)),
            JointKind::Prismatic => Transform::translation(self.axis.vector() * q),
        }
    }

    /// X_up = X_J(q) · X_tree without the full product: a revolute joint keeps the tree
    /// translation and composes rotations (skipped when the tree transform has none); a
    /// prismatic joint keeps the tree rotation and shifts the origin by Eᵀ a q.
    #[must_use]
    #[inline]
    pub fn transform_after(
        &self,
        q: f64,
        x_tree: &Transform,
        tree_is_translation: bool,
    ) -> Transform {
        match self.kind {
            JointKind::Revolute => {
                let rot = match (self.axis, tree_is_translation) {
                    (_, true) => self.axis.rotation(q),
                    (JointAxis::Coordinate { index, sign }, false) => {
                        let (s, c) = (sign * q).sin_cos();
                        elementary_times(index, s, c, &x_tree.rot)
                    }
                    (JointAxis::General(_), false) => self.axis.rotation(q) * x_tree.rot,
                };
                Transform {
                    rot,
                    trans: x_tree.trans,
                }
            }
            JointKind::Prismatic => Transform {
                rot: x_tree.rot,
                trans: x_tree.trans + x_tree.rot.tr_mul(&(self.axis.vector() * q)),
            },
        }
    }

    /// S q̇: the joint's motion for rate `rate`, in body coordinates.
    #[must_use]
    #[inline]
    pub fn motion(&self, rate: f64) -> Motion {
        let a = self.axis.vector() * rate;
        match self.kind {
            JointKind::Revolute => Motion::new(a, Vector3::zeros()),
            JointKind::Prismatic => Motion::new(Vector3::zeros(), a),
        }
    }

    /// m + S q̇ for rate `rate` (one coordinate changed for a coordinate axis).
    #[must_use]
    #[inline]
    pub(crate) fn add_motion(&self, m: Motion, rate: f64) -> Motion {
        let mut out = m;
        let part = match self.kind {
            JointKind::Revolute => &mut out.ang,
            JointKind::Prismatic => &mut out.lin,
        };
        match self.axis {
            JointAxis::Coordinate { index, sign } => match index {
                0 => part.x += sign * rate,
                1 => part.y += sign * rate,
                _ => part.z += sign * rate,
            },
            JointAxis::General(a) => *part += a * rate,
        }
        out
    }

    /// v × (S q̇) for rate `rate` (Featherstone eq. 2.31): (ω × u; v_O × u) for a revolute
    /// joint and (0; ω × u) for a prismatic one, u = a q̇; for a coordinate axis each cross
    /// product with u is two products.
    #[must_use]
    #[inline]
    pub(crate) fn velocity_cross_motion(&self, v: &Motion, rate: f64) -> Motion {
        let cross = |x: &Vector3<f64>| match self.axis {
            JointAxis::Coordinate { index, sign } => cross_coordinate(x, index, sign * rate),
            JointAxis::General(a) => x.cross(&(a * rate)),
        };
        match self.kind {
            JointKind::Revolute => Motion::new(cross(&v.ang), cross(&v.lin)),
            JointKind::Prismatic => Motion::new(Vector3::zeros(), cross(&v.ang)),
        }
    }

    /// Sᵀ f: the generalised force the joint transmits for body force f.
    #[must_use]
    #[inline]
    pub fn project_force(&self, f: &Force) -> f64 {
        match self.kind {
            JointKind::Revolute => self.axis.dot(&f.ang),
            JointKind::Prismatic => self.axis.dot(&f.lin),
        }
    }
}

/// x × (t e_index).
#[inline]
fn cross_coordinate(x: &Vector3<f64>, index: usize, t: f64) -> Vector3<f64> {
    match index {
        0 => Vector3::new(0.0, x.z * t, -(x.y * t)),
        1 => Vector3::new(-(x.z * t), 0.0, x.x * t),
        _ => Vector3::new(x.y * t, -(x.x * t), 0.0),
    }
}
