//! A complete experiment as plain data: the true robot, the gait, the controller case and its
//! gains, the unmodeled terms and sensor noise, and the simulation settings. [`Setup::run`]
//! builds every object from it and simulates, so a setup can be stored, varied in a sweep and
//! rerun exactly. [`Setup::paper`] is the paper's Section V (MODEL.md §4.2–§4.4).

use arc_core::DynamicsError;
use arc_core::control::uncertainty::{
    BaselineUnmodeled, SensorNoise, SmoothFriction, SquareWave, SumOfTerms, UnmodeledTerm,
};
use arc_core::control::{
    AdaptiveControl, AdaptiveRobustControl, ArcGains, ControlError, Controller, IoPd,
    RobustControl, TorqueSaturation,
};
use nalgebra::DMatrix;
use thiserror::Error;

use super::closed_loop::Plant;
use super::config::SimulationConfig;
use super::outcome::SimulationResult;
use super::reset::ImpactReset;
use super::run::{SimulationSetupError, simulate};
use crate::gait::{Gait, GaitError, GaitOptions, NominalGaitSpec};
use crate::{BipedParams, NDOF, Side, StanceModel};

/// The compared controllers (MODEL.md §4.4), plus the exact-model reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerCase {
    /// Case 1: input-output linearization + PD on the nominal (wrong) model β̂(0).
    IoPd,
    /// Case 2: adaptive control, no projection, no robust term.
    Adaptive,
    /// Case 3: robust control with the estimate frozen at β̂(0).
    Robust,
    /// Case 4: adaptive robust control (the paper's law).
    Arc,
    /// Computed torque + PD with the plant's true masses (not in the paper: shows that plant
    /// and gait walk).
    ComputedTorque,
}

impl ControllerCase {
    /// Short name ("io_pd", "ac", "rc", "arc", "computed_torque").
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
        [
            Self::IoPd,
            Self::Adaptive,
            Self::Robust,
            Self::Arc,
            Self::ComputedTorque,
        ]
        .into_iter()
        .find(|c| c.name() == name)
    }
}

/// A controller case with its gains.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSpec {
    /// Which law.
    pub case: ControllerCase,
    /// Compensator, sliding, robust and adaptation gains, bounds and β̂(0) (MODEL.md §4.2).
    pub gains: ArcGains,
    /// PD gains of Case 1 and of computed torque (K_p, K_d scalars; poles −10, −10 for 100, 20).
    pub kp: f64,
    /// Derivative gain.
    pub kd: f64,
    /// Optional per-joint torque limit |u_i| ≤ u_max (N·m).
    pub torque_limit: Option<f64>,
}

impl ControllerSpec {
    /// The paper's gains for `case`; Case 2 uses K_ξ = 60 I (MODEL.md §4.4).
    #[must_use]
    pub fn paper(case: ControllerCase) -> Self {
        let gains = ArcGains::paper();
        let gains = if case == ControllerCase::Adaptive {
            gains.with_k_xi(60.0)
        } else {
            gains
        };
        Self {
            case,
            gains,
            kp: 100.0,
            kd: 20.0,
            torque_limit: None,
        }
    }
}

/// The plant's unmodeled term f̃ (MODEL.md §4.3), a sum of the enabled parts.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct UnmodeledSpec {
    /// The baseline f̃_i = 5 sin(2πt + i) + 4 tanh(q̇_i/0.1) (‖f̃‖ ≤ 27 < h_f).
    pub baseline: bool,
    /// The robustness-test square wave d_i(t) = A (−1)^⌊t/P⌋: (A, P).
    pub square_wave: Option<(f64, f64)>,
    /// Smoothed Coulomb + viscous joint friction F_c tanh(q̇/v_s) + b q̇: (F_c, v_s, b).
    pub friction: Option<(f64, f64, f64)>,
}

/// Deterministic sensor noise on the controller's measurements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseSpec {
    /// Seed of the hash-based generator.
    pub seed: u64,
    /// Hold period of each noise sample (s).
    pub period: f64,
    /// Standard deviation on q (rad).
    pub sigma_q: f64,
    /// Standard deviation on q̇ (rad/s).
    pub sigma_qd: f64,
}

/// Everything about one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The true robot (geometry and masses β).
    pub plant: BipedParams,
    /// The nominal task-space gait.
    pub gait: NominalGaitSpec,
    /// Planning options (Bezier degree, phase range, guard arming, mass floor).
    pub gait_options: GaitOptions,
    /// Stance side of step 1.
    pub first_side: Side,
    /// The controller.
    pub controller: ControllerSpec,
    /// The plant's unmodeled term.
    pub unmodeled: UnmodeledSpec,
    /// Sensor noise (None: exact measurements).
    pub noise: Option<NoiseSpec>,
    /// Steps, integrator, timing, limits, initial error.
    pub simulation: SimulationConfig,
}

/// Why a setup could not be built (input errors, raised before simulating).
#[derive(Debug, Error)]
pub enum SetupError {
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
    /// The paper's Section V for `case`: true masses [0.4, 0.8, 4.8] kg, the gains of
    /// MODEL.md §4.2, the baseline f̃, 3 steps from 0.2 rad / 0.3 rad/s initial errors.
    #[must_use]
    pub fn paper(case: ControllerCase) -> Self {
        Self {
            plant: BipedParams::paper(),
            gait: NominalGaitSpec::default(),
            gait_options: GaitOptions::default(),
            first_side: Side::Left,
            controller: ControllerSpec::paper(case),
            unmodeled: UnmodeledSpec {
                baseline: true,
                ..UnmodeledSpec::default()
            },
            noise: None,
            simulation: SimulationConfig::default(),
        }
    }

    /// The masses the planner starts from: β̂(0), or the true masses for computed torque.
    #[must_use]
    pub fn initial_estimate(&self) -> [f64; 3] {
        match self.controller.case {
            ControllerCase::ComputedTorque => self.plant.masses,
            _ => {
                let b = &self.controller.gains.beta_hat0;
                if b.len() == 3 {
                    [b[0], b[1], b[2]]
                } else {
                    self.plant.masses
                }
            }
        }
    }

    /// The planned reference gait (step 1 started).
    ///
    /// # Errors
    /// Invalid gait spec or a planning failure.
    pub fn build_gait(&self) -> Result<Gait, SetupError> {
        let mut reset = ImpactReset::new(self.plant);
        Ok(Gait::new(
            self.plant,
            self.gait,
            self.gait_options,
            self.first_side,
            self.initial_estimate(),
            &mut reset,
        )?)
    }

    /// The controller object.
    ///
    /// # Errors
    /// Invalid gains.
    pub fn build_controller(&self) -> Result<Box<dyn Controller>, SetupError> {
        let model = StanceModel::new(self.plant, self.first_side)?;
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
            ControllerCase::ComputedTorque => Box::new(pd(&self.plant.masses)?),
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
                Some(SensorNoise::new(n.seed, n.period, &sigma)?)
            }
        })
    }

    /// The plant with its unmodeled term and noise.
    ///
    /// # Errors
    /// Invalid robot parameters or uncertainty settings.
    pub fn build_plant(&self) -> Result<Plant, SetupError> {
        Ok(Plant::new(
            self.plant,
            self.build_unmodeled()?,
            self.build_noise()?,
        )?)
    }

    /// Checks every input that can be checked without planning the gait: robot, gait spec,
    /// gains and uncertainty settings, simulation settings.
    ///
    /// # Errors
    /// The first invalid input.
    pub fn validate(&self) -> Result<(), SetupError> {
        self.plant.validate()?;
        self.gait.validate(&self.plant)?;
        self.build_controller()?;
        self.build_plant()?;
        super::run::validate(&self.simulation)?;
        Ok(())
    }

    /// Builds everything and simulates.
    ///
    /// # Errors
    /// [`SetupError`] for invalid inputs; a physical failure is the result's outcome instead.
    pub fn run(&self) -> Result<SimulationResult, SetupError> {
        let mut plant = self.build_plant()?;
        let mut controller = self.build_controller()?;
        let mut gait = self.build_gait()?;
        let mut reset = ImpactReset::new(self.plant);
        Ok(simulate(
            &mut plant,
            controller.as_mut(),
            &mut gait,
            &mut reset,
            &self.simulation,
        )?)
    }
}
