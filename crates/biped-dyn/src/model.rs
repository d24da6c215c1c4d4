//! The biped as an `arc_core::Model` (Design C, docs/model.md §1.3; docs/conventions.md "The
//! biped"): a serial chain rooted at the stance ankle point, one body per joint, with massless
//! virtual links for the compound ankle and hip joints.
//!
//! | body | joint | axis (joint frame) | tree offset (parent frame) | inertia |
//! |---|---|---|---|---|
//! | 0 stance_ankle_yaw_link | q1 | +z | 0 | none |
//! | 1 stance_ankle_roll_link | q2 | +x | 0 | none |
//! | 2 stance_shank | q3 | +y | 0 | m1, cylinder, CoM (0, 0, l1/2) |
//! | 3 stance_thigh | q4 | −y | (0, 0, l1) | m2, cylinder, CoM (0, 0, l2/2) |
//! | 4 stance_hip_pitch_link | q5 | −y | (0, 0, l2) | none |
//! | 5 trunk | q6 | −x | 0 | mT, box, CoM (0, −s w/2, h_T) |
//! | 6 swing_hip_roll_link | q7 | +x | (0, −s w, 0) | none |
//! | 7 swing_thigh | q8 | +y | 0 | m2, cylinder, CoM (0, 0, −l2/2) |
//! | 8 swing_shank | q9 | +y | (0, 0, −l2) | m1, cylinder, CoM (0, 0, −l1/2) |
//!
//! The trunk frame sits at the stance hip with the pelvis orientation; the pelvis centre is at
//! (0, −s w/2, 0) in it (s = +1 for a left stance leg). The swing foot is the swing shank tip,
//! (0, 0, −l1) in body 8.

use arc_core::spatial::{Inertia, Transform};
use arc_core::{DynamicsError, Joint, JointAxis, Model, ModelBuilder, ParameterGrouping};
use nalgebra::{Matrix3, Vector3};

use crate::{BipedParams, Side};

/// Body (and joint) indices, in q order.
pub mod body {
    /// Virtual link moved by the stance ankle yaw q1.
    pub const STANCE_ANKLE_YAW: usize = 0;
    /// Virtual link moved by the stance ankle roll q2.
    pub const STANCE_ANKLE_ROLL: usize = 1;
    /// Stance shank, moved by the stance ankle pitch q3.
    pub const STANCE_SHANK: usize = 2;
    /// Stance thigh, moved by the stance knee q4.
    pub const STANCE_THIGH: usize = 3;
    /// Virtual link moved by the stance hip pitch q5.
    pub const STANCE_HIP_PITCH: usize = 4;
    /// Trunk (with the massless pelvis bar), moved by the stance hip roll q6.
    pub const TRUNK: usize = 5;
    /// Virtual link moved by the swing hip roll q7.
    pub const SWING_HIP_ROLL: usize = 6;
    /// Swing thigh, moved by the swing hip pitch q8.
    pub const SWING_THIGH: usize = 7;
    /// Swing shank, moved by the swing knee q9.
    pub const SWING_SHANK: usize = 8;
}

/// Body names, in body order (URDF link names too).
pub const BODY_NAMES: [&str; 9] = [
    "stance_ankle_yaw_link",
    "stance_ankle_roll_link",
    "stance_shank",
    "stance_thigh",
    "stance_hip_pitch_link",
    "trunk",
    "swing_hip_roll_link",
    "swing_thigh",
    "swing_shank",
];

/// Joint names, in q order.
pub const JOINT_NAMES: [&str; 9] = [
    "stance_ankle_yaw",
    "stance_ankle_roll",
    "stance_ankle_pitch",
    "stance_knee",
    "stance_hip_pitch",
    "stance_hip_roll",
    "swing_hip_roll",
    "swing_hip_pitch",
    "swing_knee",
];

/// β group of each body (0: lower limbs m1, 1: upper limbs m2, 2: trunk mT; `None`: massless).
pub const BODY_GROUPS: [Option<usize>; 9] = [
    None,
    None,
    Some(0),
    Some(1),
    None,
    Some(2),
    None,
    Some(1),
    Some(0),
];

/// One body of the chain, as the URDF writer and the model builder both need it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ChainBody {
    pub(crate) joint: Joint,
    pub(crate) offset: Vector3<f64>,
    pub(crate) mass: f64,
    pub(crate) com: Vector3<f64>,
    pub(crate) inertia_about_com: Matrix3<f64>,
}

/// Inertia about the CoM of a uniform solid cylinder along z (mass m, length l, radius r).
fn cylinder(m: f64, l: f64, r: f64) -> Matrix3<f64> {
    let transverse = m * (3.0 * r * r + l * l) / 12.0;
    Matrix3::from_diagonal(&Vector3::new(transverse, transverse, 0.5 * m * r * r))
}

/// Inertia about the CoM of a uniform box with edges (x, y, z).
fn cuboid(m: f64, x: f64, y: f64, z: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(
        &(Vector3::new(
            m * (y * y + z * z),
            m * (x * x + z * z),
            m * (x * x + y * y),
        ) / 12.0),
    )
}

/// The nine bodies of the chain for a stance side (see the module table).
pub(crate) fn chain(p: &BipedParams, side: Side) -> [ChainBody; 9] {
    let s = side.sign();
    let (l1, l2, w) = (p.lower_limb_length, p.upper_limb_length, p.hip_width);
    let [m1, m2, mt] = p.masses;
    let virtual_link = |axis: JointAxis, offset: Vector3<f64>| ChainBody {
        joint: Joint::revolute(axis),
        offset,
        mass: 0.0,
        com: Vector3::zeros(),
        inertia_about_com: Matrix3::zeros(),
    };
    let limb =
        |axis: JointAxis, offset: Vector3<f64>, m: f64, length: f64, radius: f64, com_z: f64| {
            ChainBody {
                joint: Joint::revolute(axis),
                offset,
                mass: m,
                com: Vector3::new(0.0, 0.0, com_z),
                inertia_about_com: cylinder(m, length, radius),
            }
        };
    [
        virtual_link(JointAxis::Z, Vector3::zeros()),
        virtual_link(JointAxis::X, Vector3::zeros()),
        limb(
            JointAxis::Y,
            Vector3::zeros(),
            m1,
            l1,
            p.lower_limb_radius,
            0.5 * l1,
        ),
        limb(
            JointAxis::NEG_Y,
            Vector3::new(0.0, 0.0, l1),
            m2,
            l2,
            p.upper_limb_radius,
            0.5 * l2,
        ),
        virtual_link(JointAxis::NEG_Y, Vector3::new(0.0, 0.0, l2)),
        ChainBody {
            joint: Joint::revolute(JointAxis::NEG_X),
            offset: Vector3::zeros(),
            mass: mt,
            com: Vector3::new(0.0, -s * 0.5 * w, p.trunk_com_height),
            inertia_about_com: cuboid(mt, p.trunk_depth, p.trunk_width, p.trunk_length),
        },
        virtual_link(JointAxis::X, Vector3::new(0.0, -s * w, 0.0)),
        limb(
            JointAxis::Y,
            Vector3::zeros(),
            m2,
            l2,
            p.upper_limb_radius,
            -0.5 * l2,
        ),
        limb(
            JointAxis::Y,
            Vector3::new(0.0, 0.0, -l2),
            m1,
            l1,
            p.lower_limb_radius,
            -0.5 * l1,
        ),
    ]
}

/// Builds the model and its β grouping for a stance side.
///
/// # Errors
/// [`DynamicsError::InvalidParameter`] when `params` fails [`BipedParams::validate`].
pub fn build_model(
    params: &BipedParams,
    side: Side,
) -> Result<(Model, ParameterGrouping), DynamicsError> {
    params.validate()?;
    let mut builder = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -params.gravity));
    for (i, b) in chain(params, side).iter().enumerate() {
        let parent = i.checked_sub(1);
        let inertia = Inertia::from_com(b.mass, b.com, b.inertia_about_com);
        builder.add_body(
            BODY_NAMES[i],
            parent,
            b.joint,
            Transform::translation(b.offset),
            inertia,
        );
    }
    let model = builder.build()?;
    let grouping = ParameterGrouping::by_mass(&model, &BODY_GROUPS, 3)?;
    Ok((model, grouping))
}

/// The swing foot point (swing shank tip) in swing-shank coordinates: (0, 0, −l1).
#[must_use]
pub fn swing_foot_local(params: &BipedParams) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -params.lower_limb_length)
}
