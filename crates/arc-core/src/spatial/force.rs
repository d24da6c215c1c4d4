//! Force vectors (wrenches, momenta): f = (n_O; f), Featherstone §2.7.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::Vector3;

/// A spatial force vector (moment n_O about the frame origin O; linear force f), in the
/// coordinates of whatever frame the owner states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin (N·m).
    pub ang: Vector3<f64>,
    /// Linear force (N).
    pub lin: Vector3<f64>,
}

impl Force {
    /// The zero force.
    #[must_use]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A force from its moment and linear parts.
    #[must_use]
    pub fn new(ang: Vector3<f64>, lin: Vector3<f64>) -> Self {
        Self { ang, lin }
    }

    /// The six coordinates in (moment; force) order.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z,
        ]
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, rhs: Force) -> Force {
        Force {
            ang: self.ang + rhs.ang,
            lin: self.lin + rhs.lin,
        }
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, rhs: Force) {
        self.ang += rhs.ang;
        self.lin += rhs.lin;
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, rhs: Force) -> Force {
        Force {
            ang: self.ang - rhs.ang,
            lin: self.lin - rhs.lin,
        }
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force {
            ang: -self.ang,
            lin: -self.lin,
        }
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }
}
