//! Choosing the uncertain parameters β of a robot loaded from a URDF, as a grouping
//! π = π₀ + P β ([`ParameterGrouping`], docs/model.md §1.4), so that the Slotine–Li regressor
//! gives M q̈_r + C q̇_r + G = Y β + f0 (paper eq. (3)). Three kinds of choice:
//!
//! - [`UncertainParameter::Link`]: the ten parameters of one link about its own origin, in its
//!   own frame (the order of [`crate::spatial::Inertia`]); a link merged into a body by a fixed
//!   joint enters through the linear map I_body = X_b→linkᵀ I_link X_b→link (Featherstone
//!   eq. 2.66), so β stays the link's URDF parameters.
//! - [`UncertainParameter::LinkMass`]: the mass of one link at fixed geometry (centre of mass
//!   and inertia scaling with it: I_link = β · I_link⁰ / m⁰, the paper's mass grouping).
//! - [`UncertainParameter::Payload`]: a point mass β at a point of a frame, added to the robot
//!   (nominal value 0: the loaded model carries no payload).
//!
//! Every link not chosen stays in π₀ with its URDF inertia.

use nalgebra::{Matrix3, Vector3};

use super::error::UrdfError;
use super::robot::Robot;
use crate::ParameterGrouping;
use crate::spatial::{Inertia, PARAMS_PER_BODY};

/// The suffixes of a link's ten parameter names, in [`Inertia::to_params`] order.
const PARAMETER_SUFFIXES: [&str; PARAMS_PER_BODY] = [
    "m", "h_x", "h_y", "h_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz",
];

/// One choice of uncertain parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum UncertainParameter {
    /// All ten inertial parameters of the link.
    Link(String),
    /// The link's mass at fixed geometry.
    LinkMass(String),
    /// A point mass at `offset` (m, frame coordinates) from the origin of `frame`.
    Payload {
        /// The frame (link) carrying it.
        frame: String,
        /// Its position in the frame.
        offset: Vector3<f64>,
    },
}

impl UncertainParameter {
    fn describe(&self) -> String {
        match self {
            Self::Link(link) => format!("link '{link}'"),
            Self::LinkMass(link) => format!("mass of link '{link}'"),
            Self::Payload { frame, .. } => format!("payload at frame '{frame}'"),
        }
    }
}

/// The grouping of a choice, with a name and the URDF's (nominal) value for each entry of β.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSelection {
    /// π = π₀ + P β over the robot's bodies.
    pub grouping: ParameterGrouping,
    /// Names of the entries of β, e.g. `forearm_link.m`, `payload@tool0.m`.
    pub names: Vec<String>,
    /// The value of β for which π is the loaded robot's (0 for payloads).
    pub nominal: Vec<f64>,
}

impl Robot {
    /// The grouping for the uncertain parameters `choices` (in that order in β).
    ///
    /// # Errors
    /// [`UrdfError::UnknownName`] for an unknown link or frame; [`UrdfError::BadParameterChoice`]
    /// for a link or frame of the fixed base, the mass of a massless link, or a link chosen twice.
    pub fn select_parameters(
        &self,
        choices: &[UncertainParameter],
    ) -> Result<ParameterSelection, UrdfError> {
        let mut chosen_links = vec![false; self.links.len()];
        let mut directions: Vec<(usize, Inertia)> = Vec::new();
        let mut names = Vec::new();
        let mut nominal = Vec::new();
        for choice in choices {
            let bad = |problem| UrdfError::BadParameterChoice {
                choice: choice.describe(),
                problem,
            };
            let name = match choice {
                UncertainParameter::Link(n) | UncertainParameter::LinkMass(n) => n,
                UncertainParameter::Payload { frame, .. } => frame,
            };
            let k = self
                .links
                .iter()
                .position(|l| &l.name == name)
                .ok_or_else(|| UrdfError::UnknownName {
                    what: "link or frame",
                    name: name.clone(),
                })?;
            let link = &self.links[k];
            let body = link
                .body
                .ok_or_else(|| bad("it is fixed to the base, so it does not enter the dynamics"))?;
            match choice {
                UncertainParameter::Link(_) | UncertainParameter::LinkMass(_) => {
                    if chosen_links[k] {
                        return Err(bad("the link is chosen twice"));
                    }
                    chosen_links[k] = true;
                }
                UncertainParameter::Payload { .. } => {}
            }
            match choice {
                UncertainParameter::Link(_) => {
                    let own = link.inertia.unwrap_or_default().to_params();
                    for (c, suffix) in PARAMETER_SUFFIXES.iter().enumerate() {
                        let mut unit = [0.0; PARAMS_PER_BODY];
                        unit[c] = 1.0;
                        let direction =
                            Inertia::from_params(&unit).expressed_in_parent(&link.placement);
                        directions.push((body, direction));
                        names.push(format!("{}.{suffix}", link.name));
                        nominal.push(own[c]);
                    }
                }
                UncertainParameter::LinkMass(_) => {
                    let mass = link.inertia.map_or(0.0, |i| i.mass);
                    if mass <= 0.0 {
                        return Err(bad("the link has no mass"));
                    }
                    directions.push((body, link.inertia_in_body() * (1.0 / mass)));
                    names.push(format!("{}.m", link.name));
                    nominal.push(mass);
                }
                UncertainParameter::Payload { offset, .. } => {
                    let point = link.placement.inverse_apply_point(offset);
                    directions.push((body, Inertia::from_com(1.0, point, Matrix3::zeros())));
                    names.push(format!("payload@{}.m", link.name));
                    nominal.push(0.0);
                }
            }
        }
        let nbodies = self.model.nbodies();
        let mut grouping = ParameterGrouping::empty(nbodies, directions.len());
        for (param, (body, direction)) in directions.into_iter().enumerate() {
            grouping.add_term(body, param, direction)?;
        }
        let mut known = vec![Inertia::zero(); nbodies];
        for (link, chosen) in self.links.iter().zip(&chosen_links) {
            if let (Some(b), false) = (link.body, *chosen) {
                known[b] += link.inertia_in_body();
            }
        }
        for (b, inertia) in known.into_iter().enumerate() {
            grouping.set_base(b, inertia)?;
        }
        Ok(ParameterSelection {
            grouping,
            names,
            nominal,
        })
    }

    /// The ten parameters of every moving link that has mass (the default choice).
    #[must_use]
    pub fn all_link_parameters(&self) -> Vec<UncertainParameter> {
        self.links
            .iter()
            .filter(|l| l.body.is_some() && l.inertia.is_some())
            .map(|l| UncertainParameter::Link(l.name.clone()))
            .collect()
    }
}
