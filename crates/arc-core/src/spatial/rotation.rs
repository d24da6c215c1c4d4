//! Elementary coordinate rotations (Featherstone §2.8, eq. 2.22–2.24) and the skew operator.
//!
//! `rot_x(θ)` is the coordinate transform E from a frame A to a frame B rotated by θ about A's
//! x axis: E = R_x(θ)ᵀ, where R_x(θ) is the usual active rotation (B's axes expressed in A).

use nalgebra::{Matrix3, Vector3};

/// E = R_x(θ)ᵀ, the coordinate transform into a frame rotated by θ about x.
#[must_use]
#[inline]
pub fn rot_x(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// E = R_y(θ)ᵀ, the coordinate transform into a frame rotated by θ about y.
#[must_use]
#[inline]
pub fn rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// E = R_z(θ)ᵀ, the coordinate transform into a frame rotated by θ about z.
#[must_use]
#[inline]
pub fn rot_z(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The skew-symmetric matrix [v×] with [v×] u = v × u.
#[must_use]
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}
