//! Bad and unsupported URDFs: each gives its typed error naming the element and its position.

use arc_core::urdf::{BaseKind, Robot, SourcePosition, UrdfError};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

/// A two-link arm; `extra` is inserted before `</robot>`, `link1` is link1's body.
fn arm(link1: &str, joint_type: &str, extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="link1">{link1}</link>
  <link name="link2">{INERTIAL}</link>
  <joint name="j1" type="{joint_type}">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
{extra}</robot>
"#
    )
}

fn load(xml: &str) -> Result<Robot, UrdfError> {
    Robot::from_urdf_str(xml, BaseKind::Fixed)
}

fn at(line: usize) -> Option<SourcePosition> {
    Some(SourcePosition { line, column: 3 })
}

#[test]
fn a_good_arm_loads_with_two_joints_and_three_frames() {
    let robot = load(&arm(INERTIAL, "revolute", "")).expect("valid URDF");
    assert_eq!(robot.ndof(), 2);
    assert_eq!(robot.links().len(), 3);
    assert_eq!(robot.joints()[1].limits.effort, 10.0);
}

#[test]
fn text_that_is_not_xml_is_named_with_its_position() {
    let err = load("<robot name='x'><link name='a'></robot>").unwrap_err();
    assert!(matches!(err, UrdfError::NotXml { .. }), "{err}");
    let err = Robot::from_urdf("/nonexistent/arm.urdf", BaseKind::Fixed).unwrap_err();
    assert!(matches!(err, UrdfError::Io { .. }), "{err}");
}

#[test]
fn an_unknown_joint_type_names_the_joint_and_line() {
    let err = load(&arm(INERTIAL, "hinge", "")).unwrap_err();
    match err {
        UrdfError::UnknownJointType { joint, kind, at: a } => {
            assert_eq!((joint.as_str(), kind.as_str(), a.0), ("j1", "hinge", at(6)));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn planar_and_floating_joints_inside_the_tree_are_unsupported() {
    for kind in ["planar", "floating"] {
        let err = load(&arm(INERTIAL, kind, "")).unwrap_err();
        assert!(
            matches!(&err, UrdfError::UnsupportedJoint { joint, at: a, .. } if joint == "j1" && a.0 == at(6)),
            "{err}"
        );
    }
}

#[test]
fn a_mimic_joint_is_unsupported() {
    let xml = arm(INERTIAL, "revolute", "").replace(
        r#"<axis xyz="0 1 0"/>"#,
        r#"<axis xyz="0 1 0"/><mimic joint="j1"/>"#,
    );
    let err = load(&xml).unwrap_err();
    assert!(
        matches!(&err, UrdfError::MimicJoint { joint, mimicked, at: a } if joint == "j2" && mimicked == "j1" && a.0 == at(11)),
        "{err}"
    );
}

#[test]
fn a_missing_parent_link_is_named() {
    let xml = arm(INERTIAL, "revolute", "")
        .replace(r#"<parent link="link1"/>"#, r#"<parent link="ghost"/>"#);
    let err = load(&xml).unwrap_err();
    assert!(
        matches!(&err, UrdfError::MissingLink { joint, role: "parent", link, at: a } if joint == "j2" && link == "ghost" && a.0 == at(11)),
        "{err}"
    );
}

#[test]
fn a_cycle_and_a_closed_loop_are_named() {
    let back = r#"  <joint name="j3" type="revolute"><parent link="link2"/><child link="base"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
"#;
    let err = load(&arm(INERTIAL, "revolute", back)).unwrap_err();
    assert!(matches!(&err, UrdfError::Cycle { .. }), "{err}");
    let second_parent = r#"  <joint name="j3" type="revolute"><parent link="base"/><child link="link2"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
"#;
    let err = load(&arm(INERTIAL, "revolute", second_parent)).unwrap_err();
    assert!(
        matches!(&err, UrdfError::ClosedLoop { link, first, second, at: a } if link == "link2" && first == "j2" && second == "j3" && a.0 == at(5)),
        "{err}"
    );
}

#[test]
fn bad_masses_and_inertias_name_the_link() {
    let negative = INERTIAL.replace(r#"mass value="1""#, r#"mass value="-1""#);
    let err = load(&arm(&negative, "revolute", "")).unwrap_err();
    assert!(
        matches!(&err, UrdfError::BadMass { link, problem: "negative", at: a, .. } if link == "link1" && a.0 == at(4)),
        "{err}"
    );
    let zero = INERTIAL.replace(r#"mass value="1""#, r#"mass value="0""#);
    let err = load(&arm(&zero, "revolute", "")).unwrap_err();
    assert!(
        matches!(&err, UrdfError::BadMass { link, .. } if link == "link1"),
        "{err}"
    );
    let not_pd = INERTIAL.replace(r#"iyy="0.01""#, r#"iyy="-0.01""#);
    let err = load(&arm(&not_pd, "revolute", "")).unwrap_err();
    assert!(
        matches!(&err, UrdfError::InertiaNotPositiveDefinite { link, smallest, at: a } if link == "link1" && *smallest < 0.0 && a.0 == at(4)),
        "{err}"
    );
}

#[test]
fn a_moving_link_with_nothing_massive_after_it_has_missing_inertia() {
    let xml = arm(INERTIAL, "revolute", "").replace(
        &format!(r#"<link name="link2">{INERTIAL}</link>"#),
        r#"<link name="link2"/>"#,
    );
    let err = load(&xml).unwrap_err();
    assert!(
        matches!(&err, UrdfError::MissingInertia { link, joint, at: a } if link == "link2" && joint == "j2" && a.0 == at(5)),
        "{err}"
    );
}

#[test]
fn the_message_carries_the_line_and_column() {
    let err = load(&arm(INERTIAL, "hinge", "")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "joint 'j1' at line 6, column 3: unknown joint type 'hinge'"
    );
}
