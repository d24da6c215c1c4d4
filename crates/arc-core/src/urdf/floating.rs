//! A floating base as six single-DOF joints ahead of the tree: three prismatic joints along the
//! world x, y, z axes, then revolute joints about z (yaw ψ), the new y (pitch θ) and the new x
//! (roll φ), so the root link's position is p = (x, y, z) and its orientation
//! R = R_z(ψ) R_y(θ) R_x(φ) (the URDF rpy convention). The five intermediate bodies are
//! massless; the root link is the sixth body.
//!
//! Relation to Pinocchio's free-flyer (q = [p; quaternion of R], v = [Rᵀ ṗ; ω], ω the body
//! angular velocity): v = J(q) q̇ with J = diag(Rᵀ, E(φ, θ)), E = [R_xᵀ R_yᵀ e_z, R_xᵀ e_y, e_x]
//! acting on (ψ̇, θ̇, φ̇). Under this point transformation the Lagrangian is the same, so
//! M_ours = Jᵀ M_ff J and G_ours = Jᵀ G_ff; the Euler angles are singular at θ = ±π/2, where
//! J loses rank (a limitation of any three-angle chart, not of the dynamics).

use crate::model::{Joint, JointAxis};

use super::robot::{JointLimits, JointType, RobotJoint};

/// The six coordinates' joint names, in q order.
pub const FLOATING_JOINT_NAMES: [&str; 6] = [
    "floating_base_x",
    "floating_base_y",
    "floating_base_z",
    "floating_base_yaw",
    "floating_base_pitch",
    "floating_base_roll",
];

/// The six bodies of the floating base: (body name, joint), root last (named `root_name`),
/// each the child of the previous one with an identity tree transform.
pub(crate) fn floating_bodies(root_name: &str) -> Vec<(String, Joint, RobotJoint)> {
    let joints = [
        Joint::prismatic(JointAxis::X),
        Joint::prismatic(JointAxis::Y),
        Joint::prismatic(JointAxis::Z),
        Joint::revolute(JointAxis::Z),
        Joint::revolute(JointAxis::Y),
        Joint::revolute(JointAxis::X),
    ];
    joints
        .into_iter()
        .zip(FLOATING_JOINT_NAMES)
        .enumerate()
        .map(|(k, (joint, name))| {
            let body_name = if k == 5 { root_name } else { name };
            let kind = if k < 3 {
                JointType::Prismatic
            } else {
                JointType::Continuous
            };
            let info = RobotJoint {
                name: name.to_owned(),
                kind,
                limits: JointLimits::none(),
            };
            (body_name.to_owned(), joint, info)
        })
        .collect()
}
