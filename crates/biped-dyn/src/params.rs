//! The biped's physical parameters (docs/model.md §1.4, design decisions [D] consistent with the
//! paper's true masses β = [0.4, 0.8, 4.8] kg). Every inertia is that of a uniform solid at
//! fixed geometry, so it scales with its body's mass and the dynamics are linear in β with
//! f0 ≡ 0.

use arc_core::DynamicsError;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Geometry, masses and gravity of the 9-DOF biped (SI units).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BipedParams {
    /// l1, lower limb (ankle → knee), m. docs/model.md §1.4: 0.25.
    pub lower_limb_length: f64,
    /// l2, upper limb (knee → hip), m. docs/model.md §1.4: 0.25.
    pub upper_limb_length: f64,
    /// l3, trunk (pelvis centre → top), m. docs/model.md §1.4: 0.40.
    pub trunk_length: f64,
    /// w, distance between the hip joint centres, m. docs/model.md §1.4: 0.15.
    pub hip_width: f64,
    /// β = [m1 lower limb, m2 upper limb, mT trunk], kg (per leg for m1, m2). Paper: [0.4, 0.8, 4.8].
    pub masses: [f64; 3],
    /// Radius of the lower-limb solid cylinder, m. docs/model.md §1.4: 0.02.
    pub lower_limb_radius: f64,
    /// Radius of the upper-limb solid cylinder, m. docs/model.md §1.4: 0.025.
    pub upper_limb_radius: f64,
    /// Trunk box depth (x), m. docs/model.md §1.4: 0.10.
    pub trunk_depth: f64,
    /// Trunk box width (y), m. docs/model.md §1.4: 0.15.
    pub trunk_width: f64,
    /// Height of the trunk's centre of mass above the pelvis centre, m. docs/model.md §1.4: 0.20.
    pub trunk_com_height: f64,
    /// Gravitational acceleration, m/s². docs/model.md §1.4: 9.81.
    pub gravity: f64,
}

/// The paper's true masses [m1, m2, mT] (kg).
pub const PAPER_MASSES: [f64; 3] = [0.4, 0.8, 4.8];

impl Default for BipedParams {
    fn default() -> Self {
        Self::paper()
    }
}

impl BipedParams {
    /// docs/model.md §1.4 with the paper's true masses.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            lower_limb_length: 0.25,
            upper_limb_length: 0.25,
            trunk_length: 0.40,
            hip_width: 0.15,
            masses: PAPER_MASSES,
            lower_limb_radius: 0.02,
            upper_limb_radius: 0.025,
            trunk_depth: 0.10,
            trunk_width: 0.15,
            trunk_com_height: 0.20,
            gravity: 9.81,
        }
    }

    /// The same robot with other masses [m1, m2, mT].
    #[must_use]
    pub fn with_masses(mut self, masses: [f64; 3]) -> Self {
        self.masses = masses;
        self
    }

    /// Leg length l1 + l2 (m).
    #[must_use]
    pub fn leg_length(&self) -> f64 {
        self.lower_limb_length + self.upper_limb_length
    }

    /// Total mass 2(m1 + m2) + mT (kg).
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        2.0 * (self.masses[0] + self.masses[1]) + self.masses[2]
    }

    /// Checks that every length, radius and mass is positive and finite and g ≥ 0.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] naming the first offending parameter.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let positive = [
            ("lower_limb_length (l1)", self.lower_limb_length),
            ("upper_limb_length (l2)", self.upper_limb_length),
            ("trunk_length (l3)", self.trunk_length),
            ("hip_width (w)", self.hip_width),
            ("lower limb mass m1", self.masses[0]),
            ("upper limb mass m2", self.masses[1]),
            ("trunk mass mT", self.masses[2]),
            ("lower_limb_radius", self.lower_limb_radius),
            ("upper_limb_radius", self.upper_limb_radius),
            ("trunk_depth", self.trunk_depth),
            ("trunk_width", self.trunk_width),
        ];
        for (what, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(DynamicsError::InvalidParameter {
                    what: what.into(),
                    requirement: "positive and finite",
                    value,
                });
            }
        }
        for (what, value) in [
            ("trunk_com_height", self.trunk_com_height),
            ("gravity", self.gravity),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DynamicsError::InvalidParameter {
                    what: what.into(),
                    requirement: "non-negative and finite",
                    value,
                });
            }
        }
        Ok(())
    }
}
