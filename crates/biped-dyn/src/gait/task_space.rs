//! The nominal task-space step of docs/model.md §3.2, for stance side σ (= +1 left, −1 right) and
//! phase s ∈ [0, 1]. All positions are in the world frame with the origin at the stance ankle
//! (docs/conventions.md), in m; W = step width (default the hip width w), L = step length.
//!
//! - pelvis centre: x_p(s) = −L/2 + L s (constant forward speed L/T_s),
//!   y_p(s) = −σ W/2 + σ a sin(π s) (lateral sway of amplitude a toward the stance foot; zero at
//!   both ends and with a lateral speed that is continuous across the leg swap),
//!   z_p = H (pelvis height);
//! - pelvis orientation: identity (trunk upright, yaw 0);
//! - swing tip: x(s) = −L + 2L h(s) with the minimum-jerk profile h = 10s³ − 15s⁴ + 6s⁵ (zero
//!   horizontal speed at lift-off and touchdown), y = −σ W (under the opposite hip),
//!   z(s) = c₂s² + c₃s³ + c₄s⁴ + c₅s⁵ with z(0) = z′(0) = 0, z(½) = h_c (clearance, peak),
//!   z′(½) = 0, z(1) = 0 and z′(1) = v_td T_s (touchdown vertical speed v_td < 0:
//!   transversality of the guard crossing).
//!
//! Construction also samples z(s) on (0, 1) and rejects a profile that dips below the ground
//! (a defensive check: for h_c > 0 and v_td < 0 the quintic was found non-negative over a
//! sweep h_c ∈ [0.001, 0.04] m, v_td ∈ [−2, −0.05] m/s).
//!
//! The end pose of a left step relabeled to right stance is exactly the start pose of a right
//! step (pelvis −L/2 behind the new stance ankle, old stance foot −L behind): the nominal gait is
//! periodic up to the mirror map.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::GaitError;
use crate::{BipedParams, Side};

/// The nominal gait's parameters (SI units; defaults docs/model.md §3.2). In a setup they share the
/// `gait` section with [`crate::gait::GaitOptions`] (flattened), which denies unknown keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct NominalGaitSpec {
    /// T_s, duration of one step, s. Default 0.40.
    pub step_period: f64,
    /// L, step length (stance ankle to the next stance ankle, along x), m. Default 0.20
    /// (walking speed L/T_s = 0.5 m/s).
    pub step_length: f64,
    /// W, lateral distance between the feet, m. `None` (default): the hip width w (feet under
    /// the hips).
    pub step_width: Option<f64>,
    /// H, pelvis-centre height above the ground, m. Default 0.46 (knees slightly bent).
    pub pelvis_height: f64,
    /// a, peak lateral pelvis sway toward the stance foot (at mid-step), m. Default 0.01.
    pub pelvis_sway: f64,
    /// h_c, peak swing-tip height at mid-step, m. Default 0.04.
    pub swing_clearance: f64,
    /// v_td, desired vertical swing-tip speed at touchdown, m/s, negative. Default −0.15
    /// (docs/model.md: −0.1 … −0.2).
    pub touchdown_vertical_speed: f64,
}

impl Default for NominalGaitSpec {
    fn default() -> Self {
        Self {
            step_period: 0.40,
            step_length: 0.20,
            step_width: None,
            pelvis_height: 0.46,
            pelvis_sway: 0.01,
            swing_clearance: 0.04,
            touchdown_vertical_speed: -0.15,
        }
    }
}

fn invalid(what: &'static str, requirement: &'static str, value: f64) -> GaitError {
    GaitError::InvalidSpec {
        what,
        requirement,
        value,
    }
}

impl NominalGaitSpec {
    /// Checks every value's range (reachability by the legs is checked by the IK).
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] naming the first offending value.
    pub fn validate(&self, params: &BipedParams) -> Result<(), GaitError> {
        if !(self.step_period.is_finite() && self.step_period > 0.0) {
            return Err(invalid(
                "step_period",
                "positive and finite (s)",
                self.step_period,
            ));
        }
        if !(self.step_length.is_finite() && self.step_length >= 0.0) {
            return Err(invalid(
                "step_length",
                "non-negative and finite (m)",
                self.step_length,
            ));
        }
        let width = self.width(params);
        if !(width.is_finite() && width >= 0.0) {
            return Err(invalid("step_width", "non-negative and finite (m)", width));
        }
        if !(self.pelvis_height.is_finite() && self.pelvis_height > 0.0) {
            return Err(invalid(
                "pelvis_height",
                "positive and finite (m)",
                self.pelvis_height,
            ));
        }
        if !(self.pelvis_sway.is_finite() && self.pelvis_sway.abs() <= 0.5 * width) {
            return Err(invalid(
                "pelvis_sway",
                "finite with |sway| <= step_width/2 (m)",
                self.pelvis_sway,
            ));
        }
        if !(self.swing_clearance.is_finite() && self.swing_clearance > 0.0) {
            return Err(invalid(
                "swing_clearance",
                "positive and finite (m)",
                self.swing_clearance,
            ));
        }
        if !(self.touchdown_vertical_speed.is_finite() && self.touchdown_vertical_speed < 0.0) {
            return Err(invalid(
                "touchdown_vertical_speed",
                "negative and finite (m/s)",
                self.touchdown_vertical_speed,
            ));
        }
        Ok(())
    }

    /// The step width W actually used (m): `step_width` or the hip width.
    #[must_use]
    pub fn width(&self, params: &BipedParams) -> f64 {
        self.step_width.unwrap_or(params.hip_width)
    }
}

/// A task-space pose: pelvis centre (world, m), pelvis orientation (pelvis → world rotation),
/// swing tip (world, m); world origin at the stance ankle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskPose {
    /// Pelvis centre, world frame (3, m).
    pub pelvis: Vector3<f64>,
    /// Pelvis (= trunk frame) orientation R (3 × 3, pelvis coordinates → world coordinates).
    pub pelvis_rotation: Matrix3<f64>,
    /// Swing shank tip, world frame (3, m).
    pub swing_tip: Vector3<f64>,
}

/// Rates of a task pose with respect to the phase s (multiply by 1/T_s for time rates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskRate {
    /// d(pelvis)/ds, world frame (3, m).
    pub pelvis: Vector3<f64>,
    /// Pelvis angular rate per unit s, world frame (3, rad).
    pub pelvis_angular: Vector3<f64>,
    /// d(swing tip)/ds, world frame (3, m).
    pub swing_tip: Vector3<f64>,
}

/// The nominal task-space gait of a validated spec (see the module doc for the formulas).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalTaskGait {
    spec: NominalGaitSpec,
    width: f64,
    /// [c₂, c₃, c₄, c₅] of the swing-height quintic.
    z_coeffs: [f64; 4],
}

impl NominalTaskGait {
    /// Validates `spec` for the robot `params` and builds the swing-height quintic.
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] for a bad value, or when the swing-height profile dips below
    /// the ground inside the step (clearance too small for the touchdown speed).
    pub fn new(spec: NominalGaitSpec, params: &BipedParams) -> Result<Self, GaitError> {
        spec.validate(params)?;
        let d = spec.touchdown_vertical_speed * spec.step_period;
        let a = Matrix4::new(
            0.25, 0.125, 0.0625, 0.03125, // z(1/2)
            1.0, 0.75, 0.5, 0.3125, // z'(1/2)
            1.0, 1.0, 1.0, 1.0, // z(1)
            2.0, 3.0, 4.0, 5.0, // z'(1)
        );
        let rhs = Vector4::new(spec.swing_clearance, 0.0, 0.0, d);
        let c = a.lu().solve(&rhs).ok_or(GaitError::InvalidSpec {
            what: "swing height quintic",
            requirement: "solvable (internal)",
            value: d,
        })?;
        let gait = Self {
            spec,
            width: spec.width(params),
            z_coeffs: [c[0], c[1], c[2], c[3]],
        };
        for j in 1..1000 {
            let s = j as f64 / 1000.0;
            let z = gait.swing_height(s);
            if z < 0.0 {
                return Err(invalid(
                    "swing_clearance (task-space height profile dips below ground)",
                    "large enough for the touchdown speed",
                    spec.swing_clearance,
                ));
            }
        }
        Ok(gait)
    }

    /// The spec.
    #[must_use]
    pub fn spec(&self) -> &NominalGaitSpec {
        &self.spec
    }

    /// Step width W (m).
    #[must_use]
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Task-space swing-tip height z(s) (m).
    #[must_use]
    pub fn swing_height(&self, s: f64) -> f64 {
        let [c2, c3, c4, c5] = self.z_coeffs;
        s * s * (c2 + s * (c3 + s * (c4 + s * c5)))
    }

    fn swing_height_rate(&self, s: f64) -> f64 {
        let [c2, c3, c4, c5] = self.z_coeffs;
        s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))
    }

    /// The task pose at phase s for stance side `side`.
    #[must_use]
    pub fn pose(&self, side: Side, s: f64) -> TaskPose {
        let sg = side.sign();
        let (l, w) = (self.spec.step_length, self.width);
        let h = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        TaskPose {
            pelvis: Vector3::new(
                -0.5 * l + l * s,
                -sg * 0.5 * w + sg * self.spec.pelvis_sway * (std::f64::consts::PI * s).sin(),
                self.spec.pelvis_height,
            ),
            pelvis_rotation: Matrix3::identity(),
            swing_tip: Vector3::new(-l + 2.0 * l * h, -sg * w, self.swing_height(s)),
        }
    }

    /// d(pose)/ds at phase s for stance side `side`.
    #[must_use]
    pub fn rate(&self, side: Side, s: f64) -> TaskRate {
        let sg = side.sign();
        let l = self.spec.step_length;
        let pi = std::f64::consts::PI;
        let dh = 30.0 * s * s * (1.0 - s) * (1.0 - s);
        TaskRate {
            pelvis: Vector3::new(l, sg * self.spec.pelvis_sway * pi * (pi * s).cos(), 0.0),
            pelvis_angular: Vector3::zeros(),
            swing_tip: Vector3::new(2.0 * l * dh, 0.0, self.swing_height_rate(s)),
        }
    }
}
