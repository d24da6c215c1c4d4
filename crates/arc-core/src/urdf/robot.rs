//! A robot loaded from a URDF: the arc-core [`Model`] (one body per moving joint) and what the
//! URDF says beyond it: the joints' names, kinds and limits in q order, and every link as a named
//! frame fixed in a body (links joined by fixed joints are merged into one body; each keeps its
//! own frame and its own inertia, which the parameter choices of [`super::parameters`] use).

use std::str::FromStr;

use crate::Model;
use crate::spatial::{Inertia, Transform};

use super::error::UrdfError;

/// How the root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// The root link is the world frame (an arm on a table).
    Fixed,
    /// The root link moves freely: six coordinates ahead of the tree, q = [x, y, z, ψ, θ, φ, …]
    /// (see [`super::floating`]).
    Floating,
}

impl FromStr for BaseKind {
    type Err = UrdfError;

    fn from_str(s: &str) -> Result<Self, UrdfError> {
        match s {
            "fixed" => Ok(Self::Fixed),
            "floating" => Ok(Self::Floating),
            other => Err(UrdfError::UnknownBase(other.to_owned())),
        }
    }
}

/// The URDF type of a moving joint (continuous: a revolute joint without position limits).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Revolute with limits.
    Revolute,
    /// Revolute without position limits.
    Continuous,
    /// Prismatic.
    Prismatic,
}

/// Joint limits as the URDF gives them (rad or m, N·m or N, rad/s or m/s); ±∞ where the URDF
/// sets none (continuous joints, the floating base).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Effort limit (∞: none).
    pub effort: f64,
    /// Velocity limit (∞: none).
    pub velocity: f64,
}

impl JointLimits {
    /// No limits at all.
    #[must_use]
    pub fn none() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
        }
    }
}

/// One degree of freedom: the joint that moves body i is entry i.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotJoint {
    /// The URDF joint name (the floating base's coordinates are `floating_base_x`, …).
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointType,
    /// Its limits.
    pub limits: JointLimits,
}

/// A URDF link: a frame fixed in a body.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotLink {
    /// The URDF link name (also the frame's name).
    pub name: String,
    /// The body it is fixed to, `None` for the fixed base (the world).
    pub body: Option<usize>,
    /// From the body frame (or the world) to the link frame.
    pub placement: Transform,
    /// The link's own inertia about its origin in link coordinates (`None`: massless).
    pub inertia: Option<Inertia>,
}

impl RobotLink {
    /// The link's inertia expressed in its body's frame (zero when massless).
    #[must_use]
    pub fn inertia_in_body(&self) -> Inertia {
        self.inertia
            .map_or_else(Inertia::zero, |i| i.expressed_in_parent(&self.placement))
    }
}

/// A robot loaded from a URDF.
#[derive(Clone, Debug)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) model: Model,
    pub(crate) base: BaseKind,
    pub(crate) joints: Vec<RobotJoint>,
    pub(crate) links: Vec<RobotLink>,
}

impl Robot {
    /// The URDF robot name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The dynamics model (body i is moved by joint i).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Fixed or floating base.
    #[must_use]
    pub fn base(&self) -> BaseKind {
        self.base
    }

    /// Number of degrees of freedom n.
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.model.ndof()
    }

    /// The joints in q order.
    #[must_use]
    pub fn joints(&self) -> &[RobotJoint] {
        &self.joints
    }

    /// The links (the named frames), root first, depth-first in the URDF's joint order.
    #[must_use]
    pub fn links(&self) -> &[RobotLink] {
        &self.links
    }

    /// The link (frame) called `name`.
    ///
    /// # Errors
    /// [`UrdfError::UnknownName`] when there is none.
    pub fn link(&self, name: &str) -> Result<&RobotLink, UrdfError> {
        self.links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| UrdfError::UnknownName {
                what: "link or frame",
                name: name.to_owned(),
            })
    }
}
