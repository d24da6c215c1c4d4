//! Stance side and the left/right mirror map (docs/conventions.md "Left/right mirror").
//!
//! Reflecting y → −y maps a left-stance configuration to a right-stance one: yaw and roll
//! angles change sign, pitch and knee angles do not, D = diag(−1, −1, 1, 1, 1, −1, −1, 1, 1).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::NDOF;

/// Which leg is the stance leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The left leg is on the ground (stance hip at +w/2 of the pelvis centre).
    Left,
    /// The right leg is on the ground (stance hip at −w/2).
    Right,
}

/// Signs of D, the mirror map on joint coordinates, in q order.
pub const MIRROR_SIGNS: [f64; NDOF] = [-1.0, -1.0, 1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0];

impl Side {
    /// s = +1 for left, −1 for right: the stance hip sits at y = s·w/2 of the pelvis centre.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    #[must_use]
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// Lower-case name, "left" or "right".
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// Parses "left" or "right".
    #[must_use]
    pub fn from_name(name: &str) -> Option<Side> {
        match name {
            "left" => Some(Side::Left),
            "right" => Some(Side::Right),
            _ => None,
        }
    }
}

/// Mirrors joint coordinates (or rates, or torques): D q.
#[must_use]
pub fn mirror(q: &[f64; NDOF]) -> [f64; NDOF] {
    std::array::from_fn(|i| MIRROR_SIGNS[i] * q[i])
}
