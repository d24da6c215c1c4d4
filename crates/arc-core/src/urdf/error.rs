//! Typed errors of the URDF import: what is wrong, which link or joint, and where in the file
//! (line and column of the element's start tag, when the text could be scanned).

use std::fmt;

use thiserror::Error;

use crate::DynamicsError;

/// Line and column (both 1-based) of an element's start tag in the URDF text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SourcePosition {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

impl fmt::Display for SourcePosition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// " at line L, column C", or nothing when the position is unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct At(pub Option<SourcePosition>);

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(position) => write!(f, " at {position}"),
            None => Ok(()),
        }
    }
}

/// What went wrong loading a URDF or querying a model loaded from one.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read URDF file {path}: {message}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed XML.
    #[error("{source_name} is not XML{at}: {message}")]
    NotXml {
        /// The file path, or "the URDF text".
        source_name: String,
        /// Where the XML parser stopped.
        at: At,
        /// The XML parser's message.
        message: String,
    },
    /// Well-formed XML that is not a valid URDF (missing attribute, malformed number, …).
    #[error("invalid URDF: {message}")]
    Invalid {
        /// The URDF parser's message.
        message: String,
    },
    /// A joint type that URDF does not define.
    #[error("joint '{joint}'{at}: unknown joint type '{kind}'")]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type attribute.
        kind: String,
        /// Where.
        at: At,
    },
    /// A URDF joint type arc-core cannot represent inside the tree (planar, floating,
    /// spherical); a floating base is requested with `base = floating` instead.
    #[error(
        "joint '{joint}'{at}: joint type '{kind}' is not supported inside the tree (only \
         revolute, continuous, prismatic and fixed joints; a floating base is chosen with \
         base=\"floating\")"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// The type attribute.
        kind: String,
        /// Where.
        at: At,
    },
    /// A mimic joint (a coupled coordinate), which a tree of independent joints cannot hold.
    #[error("joint '{joint}'{at}: mimic joints are not supported (it mimics '{mimicked}')")]
    MimicJoint {
        /// The joint.
        joint: String,
        /// The joint it mimics.
        mimicked: String,
        /// Where.
        at: At,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("joint '{joint}'{at}: its {role} link '{link}' does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link name.
        link: String,
        /// Where.
        at: At,
    },
    /// Two joints have the same child: a closed kinematic loop.
    #[error(
        "link '{link}'{at} is the child of both '{first}' and '{second}': closed loops are not \
         supported"
    )]
    ClosedLoop {
        /// The link with two parents.
        link: String,
        /// The first joint.
        first: String,
        /// The second joint.
        second: String,
        /// Where the link is declared.
        at: At,
    },
    /// The joints form a cycle (no link without a parent, or links unreachable from the root).
    #[error("the joints form a cycle through link '{link}'{at}")]
    Cycle {
        /// A link on the cycle.
        link: String,
        /// Where the link is declared.
        at: At,
    },
    /// More than one link has no parent joint.
    #[error("the URDF has several root links ({links}); a tree has one")]
    SeveralRoots {
        /// The root links, comma-separated.
        links: String,
    },
    /// Two links or two joints share a name.
    #[error("{what} name '{name}'{at} is used twice")]
    DuplicateName {
        /// "link" or "joint".
        what: &'static str,
        /// The name.
        name: String,
        /// Where the first one is declared.
        at: At,
    },
    /// A negative mass, or a zero mass with a non-zero inertia tensor.
    #[error("link '{link}'{at}: mass {mass} is {problem}")]
    BadMass {
        /// The link.
        link: String,
        /// The mass (kg).
        mass: f64,
        /// "negative", "zero with a non-zero inertia tensor" or "not finite".
        problem: &'static str,
        /// Where the link is declared.
        at: At,
    },
    /// The rotational inertia about the centre of mass has a negative principal moment (or is
    /// zero with a positive mass): it is not positive (semi-)definite.
    #[error(
        "link '{link}'{at}: the inertia tensor is not positive definite (smallest principal \
         moment {smallest:e} kg·m²)"
    )]
    InertiaNotPositiveDefinite {
        /// The link.
        link: String,
        /// The smallest eigenvalue.
        smallest: f64,
        /// Where the link is declared.
        at: At,
    },
    /// A moving link carries no mass at all (no `<inertial>` on it, on the links fixed to it
    /// or on anything beyond it), so the mass matrix would be singular.
    #[error(
        "link '{link}'{at} moved by joint '{joint}' has no inertia: neither it nor any link \
         after it has an <inertial> with mass"
    )]
    MissingInertia {
        /// The link.
        link: String,
        /// The joint that moves it.
        joint: String,
        /// Where the link is declared.
        at: At,
    },
    /// A joint axis of zero length or a non-finite origin.
    #[error("joint '{joint}'{at}: {problem}")]
    BadJoint {
        /// The joint.
        joint: String,
        /// What is wrong.
        problem: String,
        /// Where.
        at: At,
    },
    /// A base kind other than "fixed" or "floating".
    #[error("unknown base '{0}' (expected \"fixed\" or \"floating\")")]
    UnknownBase(String),
    /// A link or frame name that the model does not have.
    #[error("no {what} named '{name}'")]
    UnknownName {
        /// "link" or "frame".
        what: &'static str,
        /// The name asked for.
        name: String,
    },
    /// A parameter choice that cannot be made (a link of the fixed base, a massless link, a
    /// link chosen twice).
    #[error("uncertain parameter {choice}: {problem}")]
    BadParameterChoice {
        /// The choice, e.g. "mass of link 'forearm_link'".
        choice: String,
        /// Why it cannot be made.
        problem: &'static str,
    },
    /// The tree was rejected by the model builder.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}
