//! A complete experiment as plain data: the true robot, the gait, the controller case and its
//! gains, the unmodeled terms and sensor noise, and the simulation settings. [`Setup::run`]
//! builds every object from it and simulates, so a setup can be stored, varied in a sweep and
//! rerun exactly. [`Setup::paper`] (module [`super::paper`]) is the paper's Section V.
//!
//! These types are the one definition of a setup: their serde form (field names, nesting,
//! enums tagged by `case`, `method`, `mode`) is the TOML / Python dict schema, read by
//! [`super::setup_tree::read_setup`]; their doc comments are the schema's documentation
//! ([`super::setup_tree::setup_schema`]); [`Setup::validate`] names the key path of a bad value.

use arc_core::DynamicsError;
use arc_core::control::uncertainty::{
    BaselineUnmodeled, Quantization, SensorNoise, SmoothFriction, SquareWave, SumOfTerms,
    UnmodeledTerm,
};
use arc_core::control::{
    AdaptiveControl, AdaptiveRobustControl, ArcGains, ControlError, Controller, IoPd,
    RobustControl, TorqueSaturation,
};
use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::closed_loop::Plant;
use super::config::SimulationConfig;
use super::estimated_impact_map::EstimatedImpactMap;
use super::key_error::{KeyError, KeyProblem, check_range};
use super::outcome::SimulationResult;
use super::run::{SimulationSetupError, simulate};
use super::setup_bounds::check_setup_ranges;
use super::start_check::check_fall_limit;
use crate::cancel::CancelToken;
use crate::gait::{Gait, GaitError, GaitOptions, NominalGaitSpec};
use crate::{BipedParams, NDOF, NPARAMS, Side, StanceModel};

/// The compared controllers (docs/model.md §4.4), plus the exact-model reference. The serde
/// names are the short names of [`Self::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
pub enum ControllerCase {
    /// Case 1: input-output linearization + PD on the nominal (wrong) model β̂(0).
    #[serde(rename = "io_pd")]
    IoPd,
    /// Case 2: adaptive control, no projection, no robust term.
    #[serde(rename = "ac")]
    Adaptive,
    /// Case 3: robust control with the estimate frozen at β̂(0).
    #[serde(rename = "rc")]
    Robust,
    /// Case 4: adaptive robust control (the paper's law).
    #[serde(rename = "arc")]
    Arc,
    /// Computed torque + PD with the plant's true masses (not in the paper: shows that plant
    /// and gait walk).
    #[serde(rename = "computed_torque")]
    ComputedTorque,
}

impl ControllerCase {
    /// Every case, in the order of the paper (Cases 1–4) and then the exact-model reference.
    pub const ALL: [ControllerCase; 5] = [
        Self::IoPd,
        Self::Adaptive,
        Self::Robust,
        Self::Arc,
        Self::ComputedTorque,
    ];

    /// Short name ("io_pd", "ac", "rc", "arc", "computed_torque"), equal to the serde name
    /// (checked by a test).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ControllerCase::IoPd => "io_pd",
            ControllerCase::Adaptive => "ac",
            ControllerCase::Robust => "rc",
            ControllerCase::Arc => "arc",
            ControllerCase::ComputedTorque => "computed_torque",
        }
    }

    /// Parses a short name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// A controller case with its gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Which law.
    pub case: ControllerCase,
    /// Compensator, sliding, robust and adaptation gains, bounds and β̂(0) (docs/model.md §4.2).
    pub gains: ArcGains,
    /// K_p of Case 1 and of computed torque (scalar · I, 1/s²; poles −10, −10 for 100, 20).
    pub kp: f64,
    /// K_d of Case 1 and of computed torque (scalar · I, 1/s).
    pub kd: f64,
    /// Optional per-joint torque limit |u_i| ≤ u_max (N·m).
    pub torque_limit: Option<f64>,
}

/// The plant's unmodeled term f̃ (docs/model.md §4.3), a sum of the enabled parts (the setup's
/// `uncertainty` section).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UnmodeledSpec {
    /// The baseline f̃_i = 5 sin(2πt + i) + 4 tanh(q̇_i/0.1) (‖f̃‖ ≤ 27 < h_f).
    pub baseline: bool,
    /// The robustness-test square wave d_i(t) = A (−1)^⌊t/P⌋ on every joint: [A N·m, P s];
    /// None: off.
    pub square_wave: Option<(f64, f64)>,
    /// Smoothed Coulomb + viscous joint friction F_c tanh(q̇/v_s) + b q̇:
    /// [F_c N·m, v_s rad/s, b N·m·s/rad]; None: off.
    pub friction: Option<(f64, f64, f64)>,
}

/// Deterministic sensor noise on the controller's measurements (a missing key takes the
/// [`Default`] value: seed 0, period 1 ms, no noise).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseSpec {
    /// Seed of the hash-based generator.
    pub seed: u64,
    /// Hold period of each noise sample (s).
    pub period: f64,
    /// Standard deviation on q (rad).
    pub sigma_q: f64,
    /// Standard deviation on q̇ (rad/s).
    pub sigma_qd: f64,
    /// Encoder resolution on q (rad), applied after the noise; 0: not quantized.
    pub q_resolution: f64,
    /// Resolution of the measured q̇ (rad/s), applied after the noise; 0: not quantized.
    pub qd_resolution: f64,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        Self {
            seed: 0,
            period: 1e-3,
            sigma_q: 0.0,
            sigma_qd: 0.0,
            q_resolution: 0.0,
            qd_resolution: 0.0,
        }
    }
}

/// The setup's `gait` section: the nominal gait, the stance side of step 1 and the planning
/// options, in one table. serde cannot deny unknown keys across nested flattened structs;
/// [`super::setup_tree::read_setup`] rejects them (it checks every key against the default
/// tree before deserializing).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct GaitSetup {
    /// The nominal task-space gait.
    #[serde(flatten)]
    pub spec: NominalGaitSpec,
    /// Stance leg of step 1.
    pub first_side: Side,
    /// Planning options (Bezier degree, phase range, guard arming, mass floor).
    #[serde(flatten)]
    pub options: GaitOptions,
}

/// Everything about one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// The true robot (geometry and masses β).
    pub robot: BipedParams,
    /// The nominal gait, the first stance side and the planning options.
    pub gait: GaitSetup,
    /// The controller.
    pub controller: ControllerSpec,
    /// The plant's unmodeled term.
    #[serde(rename = "uncertainty")]
    pub unmodeled: UnmodeledSpec,
    /// Sensor noise (None: exact measurements).
    pub noise: Option<NoiseSpec>,
    /// Steps, integrator, timing, limits, initial error.
    pub simulation: SimulationConfig,
}

/// Why a setup could not be built (input errors, raised before simulating).
#[derive(Debug, Error)]
pub enum SetupError {
    /// A key of the setup: unknown, wrong type or shape, out of range.
    #[error(transparent)]
    Key(#[from] KeyError),
    /// Robot parameters.
    #[error("robot: {0}")]
    Robot(#[from] DynamicsError),
    /// Gait spec or planning.
    #[error("gait: {0}")]
    Gait(#[from] GaitError),
    /// Gains or uncertainty settings.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// Simulation settings.
    #[error("simulation: {0}")]
    Simulation(#[from] SimulationSetupError),
}

impl Setup {
    /// The masses the planner starts from: β̂(0), or the true masses for computed torque.
    ///
    /// # Errors
    /// β̂(0) does not have one entry per parameter (3).
    pub fn initial_estimate(&self) -> Result<[f64; NPARAMS], KeyError> {
        if self.controller.case == ControllerCase::ComputedTorque {
            return Ok(self.robot.masses);
        }
        let b = self.controller.gains.beta_hat0.as_slice();
        b.try_into().map_err(|_| {
            KeyError::new(
                "controller.gains.beta_hat0",
                KeyProblem::Shape,
                format!("expected {NPARAMS} values, got {}", b.len()),
            )
        })
    }

    /// The planned reference gait (step 1 started), checked against the fall limit
    /// ([`super::start_check`]).
    ///
    /// # Errors
    /// Invalid gait spec, a planning failure, or a fall guard that could never fire.
    pub fn build_gait(&self) -> Result<Gait, SetupError> {
        let mut reset = EstimatedImpactMap::new(self.robot);
        let gait = Gait::new(
            self.robot,
            self.gait.spec,
            self.gait.options,
            self.gait.first_side,
            self.initial_estimate()?,
            &mut reset,
        )?;
        check_fall_limit(self, &gait)?;
        Ok(gait)
    }

    /// The controller object.
    ///
    /// # Errors
    /// Invalid gains.
    pub fn build_controller(&self) -> Result<Box<dyn Controller>, SetupError> {
        let model = StanceModel::new(self.robot, self.gait.first_side)?;
        let spec = &self.controller;
        let gains = &spec.gains;
        let pd = |beta: &[f64]| {
            IoPd::new(
                model.clone(),
                DMatrix::identity(NDOF, NDOF) * spec.kp,
                DMatrix::identity(NDOF, NDOF) * spec.kd,
                nalgebra::DVector::from_column_slice(beta),
            )
        };
        let law: Box<dyn Controller> = match spec.case {
            ControllerCase::IoPd => Box::new(pd(gains.beta_hat0.as_slice())?),
            ControllerCase::ComputedTorque => Box::new(pd(&self.robot.masses)?),
            ControllerCase::Adaptive => Box::new(AdaptiveControl::new(model, gains)?),
            ControllerCase::Robust => Box::new(RobustControl::new(model, gains)?),
            ControllerCase::Arc => Box::new(AdaptiveRobustControl::new(model, gains)?),
        };
        Ok(match spec.torque_limit {
            None => law,
            Some(limit) => Box::new(TorqueSaturation::new(law, &[limit; NDOF])?),
        })
    }

    /// The plant's unmodeled term f̃ (None when no part is enabled), for every plant.
    ///
    /// # Errors
    /// Invalid uncertainty settings.
    pub fn build_unmodeled(&self) -> Result<Option<Box<dyn UnmodeledTerm>>, SetupError> {
        let u = &self.unmodeled;
        let mut terms: Vec<Box<dyn UnmodeledTerm>> = Vec::new();
        if u.baseline {
            terms.push(Box::new(BaselineUnmodeled::paper(NDOF)));
        }
        if let Some((amplitude, period)) = u.square_wave {
            terms.push(Box::new(SquareWave::new(&[amplitude; NDOF], period)?));
        }
        if let Some((coulomb, scale, viscous)) = u.friction {
            terms.push(Box::new(SmoothFriction::uniform(
                NDOF, coulomb, scale, viscous,
            )?));
        }
        Ok(match terms.len() {
            0 => None,
            _ => Some(Box::new(SumOfTerms::new(NDOF, terms)?)),
        })
    }

    /// The sensor noise on the controller's measurements (18 channels: q then q̇), for every
    /// plant.
    ///
    /// # Errors
    /// Invalid noise settings.
    pub fn build_noise(&self) -> Result<Option<SensorNoise>, SetupError> {
        Ok(match self.noise {
            None => None,
            Some(n) => {
                let mut sigma = [n.sigma_q; 2 * NDOF];
                sigma[NDOF..].fill(n.sigma_qd);
                let noise = SensorNoise::new(n.seed, n.period, &sigma)?;
                if n.q_resolution > 0.0 || n.qd_resolution > 0.0 {
                    let mut resolution = [n.q_resolution; 2 * NDOF];
                    resolution[NDOF..].fill(n.qd_resolution);
                    Some(noise.with_quantization(Quantization::new(&resolution)?)?)
                } else {
                    Some(noise)
                }
            }
        })
    }

    /// The plant with its unmodeled term and noise.
    ///
    /// # Errors
    /// Invalid robot parameters or uncertainty settings.
    pub fn build_plant(&self) -> Result<Plant, SetupError> {
        Ok(Plant::new(
            self.robot,
            self.build_unmodeled()?,
            self.build_noise()?,
        )?)
    }

    /// Checks every input that can be checked without planning the gait: robot, gait spec
    /// and options, gains and uncertainty settings, simulation settings. Every error names
    /// the key path of the offending value (`controller.gains.phi: …`); a check that
    /// concerns several keys (A_z Hurwitz) names their section.
    ///
    /// # Errors
    /// [`SetupError::Key`] for the first invalid input.
    pub fn validate(&self) -> Result<(), SetupError> {
        let invalid = |path: &str, e: &dyn std::fmt::Display| {
            KeyError::new(path, KeyProblem::Invalid, e.to_string())
        };
        self.robot.validate().map_err(|e| invalid("robot", &e))?;
        let gait_key = |e: GaitError| match e {
            GaitError::InvalidSpec {
                what,
                requirement,
                value,
            } => KeyError::range(format!("gait.{what}"), requirement, value),
            other => invalid("gait", &other),
        };
        self.gait.spec.validate(&self.robot).map_err(gait_key)?;
        self.gait.options.validate().map_err(gait_key)?;
        self.validate_controller()?;
        self.validate_uncertainty()?;
        self.build_unmodeled()
            .map_err(|e| invalid("uncertainty", &e))?;
        if let Some(n) = &self.noise {
            const NON_NEGATIVE: &str = "a non-negative number";
            check_range(
                "noise.period",
                n.period,
                n.period > 0.0,
                "a positive number",
            )?;
            check_range("noise.sigma_q", n.sigma_q, n.sigma_q >= 0.0, NON_NEGATIVE)?;
            check_range(
                "noise.sigma_qd",
                n.sigma_qd,
                n.sigma_qd >= 0.0,
                NON_NEGATIVE,
            )?;
            for (key, r) in [
                ("noise.q_resolution", n.q_resolution),
                ("noise.qd_resolution", n.qd_resolution),
            ] {
                check_range(key, r, r >= 0.0, NON_NEGATIVE)?;
            }
        }
        self.build_noise().map_err(|e| invalid("noise", &e))?;
        self.simulation.validate()?;
        check_setup_ranges(self)?;
        Ok(())
    }

    fn validate_controller(&self) -> Result<(), KeyError> {
        let spec = &self.controller;
        let g = &spec.gains;
        for (key, rows, cols, want) in [
            ("a_c", g.a_c.nrows(), g.a_c.ncols(), NDOF),
            ("b_c", g.b_c.nrows(), g.b_c.ncols(), NDOF),
            ("c_c", g.c_c.nrows(), g.c_c.ncols(), NDOF),
            ("d_c", g.d_c.nrows(), g.d_c.ncols(), NDOF),
            ("k_xi", g.k_xi.nrows(), g.k_xi.ncols(), NDOF),
            ("k_s", g.k_s.nrows(), g.k_s.ncols(), NDOF),
            ("gamma", g.gamma.nrows(), g.gamma.ncols(), NPARAMS),
        ] {
            if (rows, cols) != (want, want) {
                return Err(KeyError::new(
                    format!("controller.gains.{key}"),
                    KeyProblem::Shape,
                    format!("expected a {want}x{want} matrix, got {rows}x{cols}"),
                ));
            }
        }
        for (key, len) in [
            ("beta_min", g.beta_min.len()),
            ("beta_max", g.beta_max.len()),
            ("eps_beta", g.eps_beta.len()),
            ("beta_hat0", g.beta_hat0.len()),
        ] {
            if len != NPARAMS {
                return Err(KeyError::new(
                    format!("controller.gains.{key}"),
                    KeyProblem::Shape,
                    format!("expected {NPARAMS} values, got {len}"),
                ));
            }
        }
        check_range("controller.kp", spec.kp, spec.kp > 0.0, "a positive number")?;
        check_range("controller.kd", spec.kd, spec.kd > 0.0, "a positive number")?;
        if let Some(limit) = spec.torque_limit {
            let path = "controller.torque_limit";
            check_range(path, limit, limit > 0.0, "a positive number (N·m)")?;
        }
        let gain_error = |e: ControlError| match e {
            ControlError::InvalidGain { what, reason } => {
                let key = what.to_lowercase();
                let is_field = serde_json::to_value(g)
                    .ok()
                    .and_then(|v| v.get(&key).cloned())
                    .is_some();
                if is_field {
                    KeyError::new(
                        format!("controller.gains.{key}"),
                        KeyProblem::Invalid,
                        reason,
                    )
                } else {
                    KeyError::new(
                        "controller.gains",
                        KeyProblem::Invalid,
                        format!("{what}: {reason}"),
                    )
                }
            }
            other => KeyError::new("controller", KeyProblem::Invalid, other.to_string()),
        };
        g.validate().map_err(gain_error)?;
        self.build_controller().map(|_| ()).map_err(|e| match e {
            SetupError::Control(c) => gain_error(c),
            other => KeyError::new("controller", KeyProblem::Invalid, other.to_string()),
        })
    }

    fn validate_uncertainty(&self) -> Result<(), KeyError> {
        let u = &self.unmodeled;
        if let Some((amplitude, period)) = u.square_wave {
            let path = "uncertainty.square_wave";
            let ok = amplitude >= 0.0;
            check_range(
                &format!("{path}[0]"),
                amplitude,
                ok,
                "a non-negative number",
            )?;
            check_range(
                &format!("{path}[1]"),
                period,
                period > 0.0,
                "a positive number",
            )?;
        }
        if let Some((coulomb, scale, viscous)) = u.friction {
            const NON_NEGATIVE: &str = "a non-negative number";
            let path = "uncertainty.friction";
            check_range(&format!("{path}[0]"), coulomb, coulomb >= 0.0, NON_NEGATIVE)?;
            check_range(
                &format!("{path}[1]"),
                scale,
                scale > 0.0,
                "a positive number",
            )?;
            check_range(&format!("{path}[2]"), viscous, viscous >= 0.0, NON_NEGATIVE)?;
        }
        Ok(())
    }

    /// Builds everything and simulates.
    ///
    /// # Errors
    /// [`SetupError`] for invalid inputs; a physical failure is the result's outcome instead.
    pub fn run(&self) -> Result<SimulationResult, SetupError> {
        self.run_cancellable(CancelToken::now())
    }

    /// [`Self::run`], stopped when `cancel` is cancelled: the outcome is then
    /// `FailureKind::Cancelled` (at once if it already was).
    ///
    /// # Errors
    /// As [`Self::run`].
    pub fn run_cancellable(&self, cancel: CancelToken) -> Result<SimulationResult, SetupError> {
        if cancel.is_cancelled() {
            let integrator = self.simulation.integrator.describe();
            return Ok(SimulationResult::cancelled_before_start(integrator));
        }
        let mut plant = self.build_plant()?;
        plant.set_cancel(cancel);
        let mut controller = self.build_controller()?;
        let mut gait = self.build_gait()?;
        let mut reset = EstimatedImpactMap::new(self.robot);
        Ok(simulate(
            &mut plant,
            controller.as_mut(),
            &mut gait,
            &mut reset,
            &self.simulation,
        )?)
    }
}
