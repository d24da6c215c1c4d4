//! Motion vectors (twists, spatial accelerations): m = (ω; v_O), Featherstone §2.2–2.9.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::Vector3;

use super::Force;

/// A spatial motion vector (angular part ω; linear part v_O at the frame origin O), in the
/// coordinates of whatever frame the owner states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part ω (rad/s, or rad/s² for an acceleration).
    pub ang: Vector3<f64>,
    /// Linear part: velocity of the body-fixed point at the frame origin (m/s, or m/s²).
    pub lin: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    #[must_use]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A motion from its angular and linear parts.
    #[must_use]
    pub fn new(ang: Vector3<f64>, lin: Vector3<f64>) -> Self {
        Self { ang, lin }
    }

    /// Spatial cross product with a motion, m × m' = (ω × ω'; ω × v' + v × ω') (Featherstone eq. 2.31).
    #[must_use]
    #[inline]
    pub fn cross_motion(&self, other: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(&other.ang),
            lin: self.ang.cross(&other.lin) + self.lin.cross(&other.ang),
        }
    }

    /// Spatial cross product with a force, m ×* f = (ω × n + v × f; ω × f) (Featherstone eq. 2.32).
    #[must_use]
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }

    /// Power m · f = ω · n + v · f.
    #[must_use]
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// The six coordinates in (angular; linear) order.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z,
        ]
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, rhs: Motion) -> Motion {
        Motion {
            ang: self.ang + rhs.ang,
            lin: self.lin + rhs.lin,
        }
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, rhs: Motion) {
        self.ang += rhs.ang;
        self.lin += rhs.lin;
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, rhs: Motion) -> Motion {
        Motion {
            ang: self.ang - rhs.ang,
            lin: self.lin - rhs.lin,
        }
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion {
            ang: -self.ang,
            lin: -self.lin,
        }
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }
}
