//! From URDF text to a [`Robot`]: parse (urdf-rs), check the joints, find the root, walk the
//! tree depth-first (children in the order their joints appear in the file), merge every link
//! behind a fixed joint into its parent's body (placement X_body→link = X_origin · X_body→parent,
//! inertia summed in body coordinates, Featherstone eq. 2.66) and give each moving joint a body
//! with tree transform X_tree = X_origin · X_body→parent (the joint frame is the child link's
//! frame, the axis is in that frame).

use std::collections::HashMap;

use nalgebra::Vector3;

use super::error::{At, UrdfError};
use super::floating::floating_bodies;
use super::inertial::link_inertia;
use super::pose::{is_finite, origin_transform};
use super::robot::{BaseKind, JointLimits, JointType, Robot, RobotJoint, RobotLink};
use super::scan::{SourceIndex, scan};
use crate::model::{Joint, JointAxis, ModelBuilder};
use crate::spatial::{Inertia, Transform};

/// The joint types URDF defines (urdf-rs also reads `spherical`).
const KNOWN_JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// A body before its inertia is known.
struct BodySpec {
    name: String,
    parent: Option<usize>,
    joint: Joint,
    x_tree: Transform,
}

impl Robot {
    /// Loads a URDF from a file path or from the XML text itself (text is recognised by its
    /// first non-blank character being `<`).
    ///
    /// # Errors
    /// [`UrdfError::Io`] for an unreadable file, otherwise as [`Robot::from_urdf_str`].
    pub fn from_urdf(path_or_xml: &str, base: BaseKind) -> Result<Robot, UrdfError> {
        if path_or_xml.trim_start().starts_with('<') {
            return Self::load(path_or_xml, "the URDF text", base);
        }
        let text = std::fs::read(path_or_xml).map_err(|err| UrdfError::Io {
            path: path_or_xml.to_owned(),
            message: err.to_string(),
        })?;
        let text = String::from_utf8(text).map_err(|err| UrdfError::NotXml {
            source_name: path_or_xml.to_owned(),
            at: At(None),
            message: format!("not UTF-8 text ({err})"),
        })?;
        Self::load(&text, path_or_xml, base)
    }

    /// Loads a URDF from its XML text.
    ///
    /// # Errors
    /// [`UrdfError`] naming the element and its position for text that is not XML, an unknown
    /// or unsupported joint type, a mimic joint, a missing link, a closed loop or cycle, a bad
    /// mass or inertia, a moving link without inertia.
    pub fn from_urdf_str(xml: &str, base: BaseKind) -> Result<Robot, UrdfError> {
        Self::load(xml, "the URDF text", base)
    }

    fn load(text: &str, source_name: &str, base: BaseKind) -> Result<Robot, UrdfError> {
        let index = scan(text, source_name)?;
        check_joint_types(&index)?;
        let urdf = urdf_rs::read_from_string(text).map_err(|err| UrdfError::Invalid {
            message: err.to_string(),
        })?;
        build(&urdf, &index, base)
    }
}

/// Unknown types, then mimic joints, then types arc-core cannot hold, in file order.
fn check_joint_types(index: &SourceIndex) -> Result<(), UrdfError> {
    let mut joints: Vec<_> = index.joints.iter().collect();
    joints.sort_by_key(|(_, j)| j.at.map(|p| (p.line, p.column)));
    for (name, j) in joints {
        let at = At(j.at);
        if !KNOWN_JOINT_TYPES.contains(&j.kind.as_str()) {
            return Err(UrdfError::UnknownJointType {
                joint: name.clone(),
                kind: j.kind.clone(),
                at,
            });
        }
        if let Some(mimicked) = &j.mimicked {
            return Err(UrdfError::MimicJoint {
                joint: name.clone(),
                mimicked: mimicked.clone(),
                at,
            });
        }
        if matches!(j.kind.as_str(), "floating" | "planar" | "spherical") {
            return Err(UrdfError::UnsupportedJoint {
                joint: name.clone(),
                kind: j.kind.clone(),
                at,
            });
        }
    }
    Ok(())
}

/// Link index by name, with duplicate names rejected.
fn link_indices<'a>(
    urdf: &'a urdf_rs::Robot,
    index: &SourceIndex,
) -> Result<HashMap<&'a str, usize>, UrdfError> {
    let mut by_name = HashMap::new();
    for (k, link) in urdf.links.iter().enumerate() {
        if by_name.insert(link.name.as_str(), k).is_some() {
            return Err(UrdfError::DuplicateName {
                what: "link",
                name: link.name.clone(),
                at: index.link_at(&link.name),
            });
        }
    }
    let mut joint_names = std::collections::HashSet::new();
    for joint in &urdf.joints {
        if !joint_names.insert(joint.name.as_str()) {
            return Err(UrdfError::DuplicateName {
                what: "joint",
                name: joint.name.clone(),
                at: index.joint_at(&joint.name),
            });
        }
    }
    Ok(by_name)
}

/// For every link, the joint whose child it is (at most one), checking that both ends exist.
fn parent_joints(
    urdf: &urdf_rs::Robot,
    links: &HashMap<&str, usize>,
    index: &SourceIndex,
) -> Result<Vec<Option<usize>>, UrdfError> {
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    for (j, joint) in urdf.joints.iter().enumerate() {
        let at = index.joint_at(&joint.name);
        for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !links.contains_key(link.as_str()) {
                return Err(UrdfError::MissingLink {
                    joint: joint.name.clone(),
                    role,
                    link: link.clone(),
                    at,
                });
            }
        }
        let child = links[joint.child.link.as_str()];
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::ClosedLoop {
                link: joint.child.link.clone(),
                first: urdf.joints[first].name.clone(),
                second: joint.name.clone(),
                at: index.link_at(&joint.child.link),
            });
        }
        parent_joint[child] = Some(j);
    }
    Ok(parent_joint)
}

/// The root link and the links depth-first from it, each with the joint it hangs from.
fn depth_first_order(
    urdf: &urdf_rs::Robot,
    links: &HashMap<&str, usize>,
    parent_joint: &[Option<usize>],
    index: &SourceIndex,
) -> Result<Vec<(usize, Option<usize>)>, UrdfError> {
    let roots: Vec<usize> = (0..urdf.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            let name = urdf
                .links
                .first()
                .map_or_else(String::new, |l| l.name.clone());
            return Err(UrdfError::Cycle {
                at: index.link_at(&name),
                link: name,
            });
        }
        several => {
            let names: Vec<&str> = several
                .iter()
                .map(|&l| urdf.links[l].name.as_str())
                .collect();
            return Err(UrdfError::SeveralRoots {
                links: names.join(", "),
            });
        }
    };
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    for (j, joint) in urdf.joints.iter().enumerate() {
        children[links[joint.parent.link.as_str()]].push(j);
    }
    let mut order = Vec::with_capacity(urdf.links.len());
    let mut stack = vec![(root, None)];
    while let Some((link, joint)) = stack.pop() {
        order.push((link, joint));
        for &j in children[link].iter().rev() {
            stack.push((links[urdf.joints[j].child.link.as_str()], Some(j)));
        }
    }
    if order.len() < urdf.links.len() {
        let mut seen = vec![false; urdf.links.len()];
        for &(l, _) in &order {
            seen[l] = true;
        }
        let l = seen.iter().position(|s| !s).unwrap_or(0);
        let name = urdf.links[l].name.clone();
        return Err(UrdfError::Cycle {
            at: index.link_at(&name),
            link: name,
        });
    }
    Ok(order)
}

/// The joint's single-DOF model and URDF facts, or `None` for a fixed joint.
fn moving_joint(
    joint: &urdf_rs::Joint,
    index: &SourceIndex,
) -> Result<Option<(Joint, RobotJoint)>, UrdfError> {
    let at = index.joint_at(&joint.name);
    let kind = match joint.joint_type {
        urdf_rs::JointType::Fixed => return Ok(None),
        urdf_rs::JointType::Revolute => JointType::Revolute,
        urdf_rs::JointType::Continuous => JointType::Continuous,
        urdf_rs::JointType::Prismatic => JointType::Prismatic,
        _ => {
            return Err(UrdfError::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
                at,
            });
        }
    };
    let axis = JointAxis::new(Vector3::from(*joint.axis.xyz)).map_err(|_| UrdfError::BadJoint {
        joint: joint.name.clone(),
        problem: format!("axis {:?} has no direction", *joint.axis.xyz),
        at,
    })?;
    let limits = match kind {
        JointType::Continuous => JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            ..limits_of(&joint.limit)
        },
        _ => limits_of(&joint.limit),
    };
    let model_joint = match kind {
        JointType::Prismatic => Joint::prismatic(axis),
        _ => Joint::revolute(axis),
    };
    let info = RobotJoint {
        name: joint.name.clone(),
        kind,
        limits,
    };
    Ok(Some((model_joint, info)))
}

/// URDF limits, with an unset (zero) effort or velocity read as "no limit".
fn limits_of(limit: &urdf_rs::JointLimit) -> JointLimits {
    let unlimited_if_zero = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
    JointLimits {
        lower: limit.lower,
        upper: limit.upper,
        effort: unlimited_if_zero(limit.effort),
        velocity: unlimited_if_zero(limit.velocity),
    }
}

fn build(urdf: &urdf_rs::Robot, index: &SourceIndex, base: BaseKind) -> Result<Robot, UrdfError> {
    let links_by_name = link_indices(urdf, index)?;
    let parent_joint = parent_joints(urdf, &links_by_name, index)?;
    let order = depth_first_order(urdf, &links_by_name, &parent_joint, index)?;

    let mut bodies: Vec<BodySpec> = Vec::new();
    let mut joints: Vec<RobotJoint> = Vec::new();
    let mut body_of: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut placement: Vec<Transform> = vec![Transform::identity(); urdf.links.len()];
    let mut robot_links: Vec<RobotLink> = Vec::with_capacity(urdf.links.len());
    let mut moving_link_of_body: Vec<(usize, String)> = Vec::new();
    for &(l, joint) in &order {
        let link = &urdf.links[l];
        let inertia = link_inertia(link, index.link_at(&link.name))?;
        match joint {
            None => {
                if base == BaseKind::Floating {
                    for (name, joint, info) in floating_bodies(&link.name) {
                        bodies.push(BodySpec {
                            name,
                            parent: bodies.len().checked_sub(1),
                            joint,
                            x_tree: Transform::identity(),
                        });
                        moving_link_of_body.push((l, info.name.clone()));
                        joints.push(info);
                    }
                    body_of[l] = Some(bodies.len() - 1);
                }
            }
            Some(j) => {
                let urdf_joint = &urdf.joints[j];
                let at = index.joint_at(&urdf_joint.name);
                let (xyz, rpy) = (*urdf_joint.origin.xyz, *urdf_joint.origin.rpy);
                if !is_finite(xyz, rpy) {
                    return Err(UrdfError::BadJoint {
                        joint: urdf_joint.name.clone(),
                        problem: "its origin is not finite".into(),
                        at,
                    });
                }
                let parent = links_by_name[urdf_joint.parent.link.as_str()];
                let from_body = origin_transform(xyz, rpy) * placement[parent];
                match moving_joint(urdf_joint, index)? {
                    None => {
                        body_of[l] = body_of[parent];
                        placement[l] = from_body;
                    }
                    Some((model_joint, info)) => {
                        bodies.push(BodySpec {
                            name: link.name.clone(),
                            parent: body_of[parent],
                            joint: model_joint,
                            x_tree: from_body,
                        });
                        body_of[l] = Some(bodies.len() - 1);
                        moving_link_of_body.push((l, info.name.clone()));
                        joints.push(info);
                    }
                }
            }
        }
        robot_links.push(RobotLink {
            name: link.name.clone(),
            body: body_of[l],
            placement: placement[l],
            inertia,
        });
    }

    let mut inertias = vec![Inertia::zero(); bodies.len()];
    for link in &robot_links {
        if let Some(b) = link.body {
            inertias[b] += link.inertia_in_body();
        }
    }
    check_every_body_carries_mass(&bodies, &inertias, &moving_link_of_body, urdf, index)?;

    let mut builder = ModelBuilder::new();
    for (spec, inertia) in bodies.iter().zip(inertias) {
        builder.add_body(&spec.name, spec.parent, spec.joint, spec.x_tree, inertia);
    }
    if bodies.is_empty() {
        return Err(UrdfError::Invalid {
            message: "the robot has no moving joint".into(),
        });
    }
    Ok(Robot {
        name: urdf.name.clone(),
        model: builder.build()?,
        base,
        joints,
        links: robot_links,
    })
}

/// Every body's subtree (itself and the bodies after it) must have mass, else M is singular.
fn check_every_body_carries_mass(
    bodies: &[BodySpec],
    inertias: &[Inertia],
    moving_link_of_body: &[(usize, String)],
    urdf: &urdf_rs::Robot,
    index: &SourceIndex,
) -> Result<(), UrdfError> {
    let mut subtree_mass: Vec<f64> = inertias.iter().map(|i| i.mass).collect();
    for b in (0..bodies.len()).rev() {
        if let Some(p) = bodies[b].parent {
            subtree_mass[p] += subtree_mass[b];
        }
    }
    match subtree_mass.iter().position(|&m| m <= 0.0) {
        None => Ok(()),
        Some(b) => {
            let (l, joint) = &moving_link_of_body[b];
            let link = urdf.links[*l].name.clone();
            Err(UrdfError::MissingInertia {
                at: index.link_at(&link),
                link,
                joint: joint.clone(),
            })
        }
    }
}
