//! A tracking experiment on a URDF robot as plain data (serde, every key with a default), read
//! from a value tree with key-path errors and validated against the robot it drives.
//!
//! | key | default | meaning |
//! |---|---|---|
//! | `controller` | `"arc"` | `"arc"` (eq. (18)), `"ac"`, `"rc"`, `"io_pd"` (docs/model.md §4.4) |
//! | `uncertain` | a payload at the last link | the entries of β, each `{kind, link, offset, true_value, min, max, initial}` |
//! | `gains` | the paper's scalars | [`TrackingGains`] |
//! | `reference` | sum of sines | [`TrackingReference`] |
//! | `duration`, `record_period` | 10 s, 0.01 s | simulated time, spacing of the recorded rows |
//! | `initial_error` | 0.05 rad | q(0) − q_d(0) on every joint (q̇(0) = q̇_d(0)) |
//! | `integrator`, `timing` | DOPRI5 1e-8/1e-10, continuous | as in the walking setup |
//!
//! Defaults of an entry of β: a payload has nominal mass 0 (the URDF has none), box [0, 5] kg,
//! true mass 2 kg, initial estimate 0; a link mass m⁰ has box [0.5 m⁰, 2 m⁰], true 1.3 m⁰,
//! initial m⁰. The true value and the initial estimate must lie in the box.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::simulation::key_error::{KeyError, check_range};
use crate::simulation::paper::{ADAPTIVE_K_XI, PAPER_SCALAR_GAINS, PD_GAINS};
use crate::simulation::setup_tree::from_serde;
use crate::simulation::{ControlTiming, IntegratorChoice};

/// Which law drives the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TrackingCase {
    /// The adaptive robust law (Case 4).
    Arc,
    /// Adaptive control (Case 2).
    Ac,
    /// Robust control (Case 3).
    Rc,
    /// Computed torque with PD feedback on the nominal model (Case 1).
    IoPd,
}

impl TrackingCase {
    /// Its key in a setup (`"arc"`, …).
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Self::Arc => "arc",
            Self::Ac => "ac",
            Self::Rc => "rc",
            Self::IoPd => "io_pd",
        }
    }
}

/// What kind of parameter an entry of β is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum UncertainKind {
    /// A point mass (kg) at `offset` in the frame of `link`.
    Payload,
    /// The mass (kg) of `link` at fixed geometry.
    Mass,
}

/// One entry of β with its true value, box and initial estimate (kg).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UncertainEntry {
    /// Payload or link mass.
    pub kind: UncertainKind,
    /// The link (frame); default: the last link of the tree (its tip, depth-first), or for a
    /// mass the last link that has one.
    #[serde(default)]
    pub link: Option<String>,
    /// Payload position in the link frame (m); ignored for a mass.
    #[serde(default)]
    pub offset: [f64; 3],
    /// The plant's value.
    #[serde(default)]
    pub true_value: Option<f64>,
    /// Lower corner of the box β_min.
    #[serde(default)]
    pub min: Option<f64>,
    /// Upper corner of the box β_max.
    #[serde(default)]
    pub max: Option<f64>,
    /// The controller's initial estimate β̂(0) (the nominal model of IO-PD and RC).
    #[serde(default)]
    pub initial: Option<f64>,
}

impl UncertainEntry {
    /// A payload at the tip with every default.
    #[must_use]
    pub fn payload_at_tip() -> Self {
        Self {
            kind: UncertainKind::Payload,
            link: None,
            offset: [0.0; 3],
            true_value: None,
            min: None,
            max: None,
            initial: None,
        }
    }
}

/// The scalar gains; matrices are these times I (defaults: the paper's, docs/model.md §4.2,
/// and the baselines' of §4.4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingGains {
    /// K_ξ of ARC and RC.
    pub k_xi: f64,
    /// K_ξ of AC.
    pub ac_k_xi: f64,
    /// K_s of eq. (12).
    pub k_s: f64,
    /// B_c of the compensator (A_c = 0, C_c = I).
    pub b_c: f64,
    /// D_c of the compensator.
    pub d_c: f64,
    /// φ of eq. (12).
    pub phi: f64,
    /// ε1 of eq. (12).
    pub eps1: f64,
    /// ε2 of eq. (12).
    pub eps2: f64,
    /// Γ of eq. (14).
    pub gamma: f64,
    /// ε_β of the projection (each entry).
    pub eps_beta: f64,
    /// h_f, the assumed bound on ‖f̃‖ (N·m).
    pub h_f: f64,
    /// K_p of IO-PD.
    pub kp: f64,
    /// K_d of IO-PD.
    pub kd: f64,
}

impl Default for TrackingGains {
    fn default() -> Self {
        let g = PAPER_SCALAR_GAINS;
        Self {
            k_xi: g.k_xi,
            ac_k_xi: ADAPTIVE_K_XI,
            k_s: g.k_s,
            b_c: g.b_c,
            d_c: g.d_c,
            phi: g.phi,
            eps1: g.eps1,
            eps2: g.eps2,
            gamma: g.gamma,
            eps_beta: g.eps_beta,
            h_f: g.h_f,
            kp: PD_GAINS.0,
            kd: PD_GAINS.1,
        }
    }
}

/// The joint trajectory q_d(t).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrackingReference {
    /// q_d,i = c_i + A_i (0.7 sin(ω t + φ_i) + 0.3 sin(2 ω t + 2 φ_i)), ω = 2π/period,
    /// φ_i = 0.9 i, A_i = min(amplitude, limit_fraction · distance from c_i to its nearer limit).
    Sines {
        /// Largest amplitude A (rad or m).
        #[serde(default = "default_amplitude")]
        amplitude: f64,
        /// Period of the slower sine (s).
        #[serde(default = "default_period")]
        period: f64,
        /// Fraction of the room to the joint limits the motion may use, in (0, 1].
        #[serde(default = "default_limit_fraction")]
        limit_fraction: f64,
        /// Centre c (n); default the middle of each joint's range (0 without limits).
        #[serde(default)]
        center: Option<Vec<f64>>,
    },
    /// Given samples, interpolated by quintic Hermite polynomials (q, q̇, q̈ matched at every
    /// sample); t[0] = 0, strictly increasing, and the last time ≥ the duration.
    Samples {
        /// Times (s).
        t: Vec<f64>,
        /// q_d at each time (rows of n).
        q: Vec<Vec<f64>>,
        /// q̇_d at each time.
        qd: Vec<Vec<f64>>,
        /// q̈_d at each time.
        qdd: Vec<Vec<f64>>,
    },
}

fn default_amplitude() -> f64 {
    0.4
}
fn default_period() -> f64 {
    4.0
}
fn default_limit_fraction() -> f64 {
    0.8
}

impl Default for TrackingReference {
    fn default() -> Self {
        Self::Sines {
            amplitude: default_amplitude(),
            period: default_period(),
            limit_fraction: default_limit_fraction(),
            center: None,
        }
    }
}

/// A whole tracking experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingSetup {
    /// The law.
    pub controller: TrackingCase,
    /// The uncertain parameters β, in order.
    pub uncertain: Vec<UncertainEntry>,
    /// The gains.
    pub gains: TrackingGains,
    /// The desired joint trajectory.
    pub reference: TrackingReference,
    /// Simulated time (s).
    pub duration: f64,
    /// Spacing of the recorded rows (s); in sampled mode rounded to a whole number of periods.
    pub record_period: f64,
    /// q(0) − q_d(0) on every joint (rad or m).
    pub initial_error: f64,
    /// The integrator.
    pub integrator: IntegratorChoice,
    /// Continuous or sampled control.
    pub timing: ControlTiming,
}

impl Default for TrackingSetup {
    fn default() -> Self {
        Self {
            controller: TrackingCase::Arc,
            uncertain: vec![UncertainEntry::payload_at_tip()],
            gains: TrackingGains::default(),
            reference: TrackingReference::default(),
            duration: 10.0,
            record_period: 0.01,
            initial_error: 0.05,
            integrator: IntegratorChoice::default(),
            timing: ControlTiming::Continuous,
        }
    }
}

const POSITIVE: &str = "a positive number";

impl TrackingSetup {
    /// Reads a setup from a value tree (missing keys take their defaults) and checks the
    /// robot-independent ranges ([`Self::validate`]).
    ///
    /// # Errors
    /// A [`KeyError`] naming the key path of an unknown key, a wrong type or a bad value.
    pub fn from_value(tree: Value) -> Result<Self, KeyError> {
        let setup: Self = serde_path_to_error::deserialize(tree).map_err(from_serde)?;
        setup.validate()?;
        Ok(setup)
    }

    /// The setup as a value tree (every key explicit).
    #[must_use]
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("a tracking setup serializes to a JSON tree")
    }

    /// The JSON schema of a setup tree.
    #[must_use]
    pub fn schema() -> Value {
        serde_json::to_value(schemars::schema_for!(TrackingSetup))
            .expect("a JSON schema serializes")
    }

    /// Checks every range that does not depend on the robot.
    ///
    /// # Errors
    /// A [`KeyError`] naming the first bad key.
    pub fn validate(&self) -> Result<(), KeyError> {
        let g = &self.gains;
        for (key, v) in [
            ("k_xi", g.k_xi),
            ("ac_k_xi", g.ac_k_xi),
            ("k_s", g.k_s),
            ("b_c", g.b_c),
            ("d_c", g.d_c),
            ("phi", g.phi),
            ("eps1", g.eps1),
            ("eps2", g.eps2),
            ("gamma", g.gamma),
            ("eps_beta", g.eps_beta),
            ("kp", g.kp),
            ("kd", g.kd),
        ] {
            check_range(&format!("gains.{key}"), v, v > 0.0, POSITIVE)?;
        }
        check_range("gains.h_f", g.h_f, g.h_f >= 0.0, "a non-negative number")?;
        let d = self.duration;
        check_range("duration", d, d > 0.0, POSITIVE)?;
        let r = self.record_period;
        check_range("record_period", r, r > 0.0, POSITIVE)?;
        let e = self.initial_error;
        check_range("initial_error", e, true, "a finite number")?;
        match self.integrator {
            IntegratorChoice::Dopri5 { rtol, atol } | IntegratorChoice::Radau5 { rtol, atol } => {
                check_range("integrator.rtol", rtol, rtol > 0.0, POSITIVE)?;
                check_range("integrator.atol", atol, atol > 0.0, POSITIVE)?;
            }
            IntegratorChoice::Rk4 { dt } => check_range("integrator.dt", dt, dt > 0.0, POSITIVE)?,
        }
        if let ControlTiming::Sampled {
            period,
            computation_delay,
            prediction_scale,
            ..
        } = self.timing
        {
            check_range("timing.control_period", period, period > 0.0, POSITIVE)?;
            let k = prediction_scale;
            check_range("timing.prediction_scale", k, k > 0.0, POSITIVE)?;
            if computation_delay {
                return Err(KeyError::new(
                    "timing.computation_delay",
                    crate::simulation::KeyProblem::Invalid,
                    "tracking has no computation delay: expected false, got true",
                ));
            }
        }
        if self.uncertain.is_empty() && self.controller != TrackingCase::IoPd {
            return Err(KeyError::new(
                "uncertain",
                crate::simulation::KeyProblem::Invalid,
                "expected at least one uncertain parameter for an adaptive or robust law, got none",
            ));
        }
        for (i, entry) in self.uncertain.iter().enumerate() {
            for (j, v) in entry.offset.iter().enumerate() {
                check_range(
                    &format!("uncertain[{i}].offset[{j}]"),
                    *v,
                    true,
                    "a finite number",
                )?;
            }
            for (key, v) in [
                ("true_value", entry.true_value),
                ("min", entry.min),
                ("max", entry.max),
                ("initial", entry.initial),
            ] {
                if let Some(v) = v {
                    check_range(&format!("uncertain[{i}].{key}"), v, true, "a finite number")?;
                }
            }
        }
        match &self.reference {
            TrackingReference::Sines {
                amplitude,
                period,
                limit_fraction,
                center,
            } => {
                let a = *amplitude;
                check_range("reference.amplitude", a, a >= 0.0, "a non-negative number")?;
                check_range("reference.period", *period, *period > 0.0, POSITIVE)?;
                let f = *limit_fraction;
                check_range(
                    "reference.limit_fraction",
                    f,
                    f > 0.0 && f <= 1.0,
                    "in (0, 1]",
                )?;
                if let Some(c) = center {
                    for (j, v) in c.iter().enumerate() {
                        check_range(&format!("reference.center[{j}]"), *v, true, "finite")?;
                    }
                }
            }
            TrackingReference::Samples { t, .. } => {
                let last = t.last().copied().unwrap_or(f64::NAN);
                check_range(
                    "reference.t",
                    last,
                    t.len() >= 2 && last >= self.duration,
                    "at least two times, the last one not before the duration",
                )?;
            }
        }
        Ok(())
    }
}
