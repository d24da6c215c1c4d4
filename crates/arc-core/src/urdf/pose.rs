//! URDF poses `<origin xyz rpy>` as Plücker transforms. URDF's rpy is fixed-axis roll, pitch,
//! yaw: the child frame's axes in parent coordinates are R = R_z(y) R_y(p) R_x(r) (the ROS
//! convention). The coordinate transform from parent to child is then E = Rᵀ with the child's
//! origin r = xyz in parent coordinates ([`crate::spatial::Transform`]).

use nalgebra::{Matrix3, Vector3};

use crate::spatial::Transform;

/// R = R_z(yaw) R_y(pitch) R_x(roll): child axes as columns in parent coordinates.
#[must_use]
pub fn rpy_rotation(rpy: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// The transform from the parent frame to the frame placed at `xyz`, `rpy` in it.
#[must_use]
pub fn origin_transform(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
    let rot = if rpy == [0.0; 3] {
        Matrix3::identity()
    } else {
        rpy_rotation(rpy).transpose()
    };
    Transform::new(rot, Vector3::from(xyz))
}

/// Whether every entry of the pose is finite.
#[must_use]
pub(super) fn is_finite(xyz: [f64; 3], rpy: [f64; 3]) -> bool {
    xyz.iter().chain(rpy.iter()).all(|v| v.is_finite())
}
