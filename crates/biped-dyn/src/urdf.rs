//! A URDF of the same robot, for any other tool (Pinocchio, MuJoCo, rapier): root link
//! `stance_foot` at the stance ankle point, the nine revolute joints in q order with the axes of
//! the model table, the five massive links with their inertias about the CoM, and a fixed frame
//! `swing_foot` at the swing shank tip. Massless virtual links carry no `<inertial>`.

use std::fmt::Write;

use crate::model::{BODY_NAMES, JOINT_NAMES, chain};
use crate::{BipedParams, Side};

fn xyz(v: &nalgebra::Vector3<f64>) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// The URDF text of the biped with `params` standing on `side`.
#[must_use]
pub fn to_urdf(params: &BipedParams, side: Side) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- arcbiped 9-DOF biped (Design C), {} stance; joint order = q order -->",
        side.name()
    );
    let _ = writeln!(s, "<robot name=\"arcbiped_{}_stance\">", side.name());
    let _ = writeln!(s, "  <link name=\"stance_foot\"/>");
    let mut parent = "stance_foot";
    for (i, b) in chain(params, side).iter().enumerate() {
        let axis = b.joint.axis.vector();
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"revolute\">", JOINT_NAMES[i]);
        let _ = writeln!(s, "    <parent link=\"{parent}\"/>");
        let _ = writeln!(s, "    <child link=\"{}\"/>", BODY_NAMES[i]);
        let _ = writeln!(s, "    <origin xyz=\"{}\" rpy=\"0 0 0\"/>", xyz(&b.offset));
        let _ = writeln!(s, "    <axis xyz=\"{}\"/>", xyz(&axis));
        let _ = writeln!(
            s,
            "    <limit lower=\"-6.283185307179586\" upper=\"6.283185307179586\" effort=\"1000\" velocity=\"100\"/>"
        );
        let _ = writeln!(s, "  </joint>");
        if b.mass > 0.0 {
            let i_c = &b.inertia_about_com;
            let _ = writeln!(s, "  <link name=\"{}\">", BODY_NAMES[i]);
            let _ = writeln!(s, "    <inertial>");
            let _ = writeln!(s, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", xyz(&b.com));
            let _ = writeln!(s, "      <mass value=\"{}\"/>", b.mass);
            let _ = writeln!(
                s,
                "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
                i_c[(0, 0)],
                i_c[(0, 1)],
                i_c[(0, 2)],
                i_c[(1, 1)],
                i_c[(1, 2)],
                i_c[(2, 2)]
            );
            let _ = writeln!(s, "    </inertial>");
            let _ = writeln!(s, "  </link>");
        } else {
            let _ = writeln!(s, "  <link name=\"{}\"/>", BODY_NAMES[i]);
        }
        parent = BODY_NAMES[i];
    }
    let _ = writeln!(s, "  <joint name=\"swing_foot_fixed\" type=\"fixed\">");
    let _ = writeln!(s, "    <parent link=\"swing_shank\"/>");
    let _ = writeln!(s, "    <child link=\"swing_foot\"/>");
    let _ = writeln!(
        s,
        "    <origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/>",
        -params.lower_limb_length
    );
    let _ = writeln!(s, "  </joint>");
    let _ = writeln!(s, "  <link name=\"swing_foot\"/>");
    let _ = writeln!(s, "</robot>");
    s
}
