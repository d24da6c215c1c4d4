//! The joint points of the biped in the world frame, for stick figures and animations
//! (docs/conventions.md "The biped": origin at the stance ankle, z up). Forward kinematics
//! only, through [`Biped::point_position`].

use arc_core::DynamicsError;
use nalgebra::Vector3;

use crate::Biped;
use crate::model::body;

/// Number of skeleton points.
pub const NPOINTS: usize = 8;

/// The skeleton points, in the order [`skeleton`] returns them.
pub const POINT_NAMES: [&str; NPOINTS] = [
    "stance_ankle",
    "stance_knee",
    "stance_hip",
    "pelvis",
    "trunk_top",
    "swing_hip",
    "swing_knee",
    "swing_foot",
];

/// Pairs of [`POINT_NAMES`] indices joined by a segment in a stick figure: stance shank and
/// thigh, the pelvis bar (stance hip → pelvis centre → swing hip), the trunk, swing thigh and
/// shank.
pub const SEGMENTS: [(usize, usize); 7] = [(0, 1), (1, 2), (2, 3), (3, 5), (3, 4), (5, 6), (6, 7)];

/// World positions (m) of the [`POINT_NAMES`] for configuration `q` (9, rad) of `biped`
/// (stance side and geometry of the biped; the stance ankle is the origin).
///
/// # Errors
/// Wrong length or non-finite `q`.
pub fn skeleton(biped: &mut Biped, q: &[f64]) -> Result<[Vector3<f64>; NPOINTS], DynamicsError> {
    let p = *biped.params();
    let s = biped.side().sign();
    let (l1, l2, l3, w) = (
        p.lower_limb_length,
        p.upper_limb_length,
        p.trunk_length,
        p.hip_width,
    );
    let points = [
        (body::STANCE_SHANK, Vector3::zeros()),
        (body::STANCE_SHANK, Vector3::new(0.0, 0.0, l1)),
        (body::STANCE_THIGH, Vector3::new(0.0, 0.0, l2)),
        (body::TRUNK, Vector3::new(0.0, -s * 0.5 * w, 0.0)),
        (body::TRUNK, Vector3::new(0.0, -s * 0.5 * w, l3)),
        (body::TRUNK, Vector3::new(0.0, -s * w, 0.0)),
        (body::SWING_THIGH, Vector3::new(0.0, 0.0, -l2)),
        (body::SWING_SHANK, Vector3::new(0.0, 0.0, -l1)),
    ];
    let mut out = [Vector3::zeros(); NPOINTS];
    for (o, (b, local)) in out.iter_mut().zip(points.iter()) {
        *o = biped.point_position(q, *b, local)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BipedParams, NDOF, Side};

    #[test]
    fn standing_straight_and_foot_matches() {
        for side in [Side::Left, Side::Right] {
            let p = BipedParams::paper();
            let mut b = Biped::new(p, side).unwrap();
            let pts = skeleton(&mut b, &[0.0; NDOF]).unwrap();
            let leg = p.leg_length();
            assert!((pts[2].z - leg).abs() < 1e-14);
            assert!((pts[4].z - leg - p.trunk_length).abs() < 1e-14);
            assert!((pts[5].y + side.sign() * p.hip_width).abs() < 1e-14);
            assert!(pts[7].z.abs() < 1e-14);
            let q = [0.1, -0.05, 0.2, 0.3, -0.2, 0.05, 0.02, -0.4, 0.5];
            let pts = skeleton(&mut b, &q).unwrap();
            let foot = b.swing_foot_position(&q).unwrap();
            assert!((pts[7] - foot).norm() < 1e-14);
            // segment lengths are the link lengths
            assert!(((pts[1] - pts[0]).norm() - p.lower_limb_length).abs() < 1e-12);
            assert!(((pts[6] - pts[5]).norm() - p.upper_limb_length).abs() < 1e-12);
        }
    }
}
