//! [`simulate`]: biped-dyn's rigid plant walked by the hybrid loop (`hybrid_loop`), and the
//! checks of a run's settings that hold for every plant.

use arc_core::control::Controller;
use thiserror::Error;

use super::closed_loop::Plant;
use super::config::{ControlTiming, SimulationConfig};
use super::hybrid_loop::run_hybrid;
use super::outcome::SimulationResult;
use super::reset::ImpactReset;
use super::rigid_plant::RigidPlant;
use crate::gait::Gait;

/// A configuration that cannot be run (an input error, raised before anything is simulated).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationSetupError {
    /// A setting is out of range.
    #[error("invalid simulation setting {what} = {value}: {requirement}")]
    InvalidSetting {
        /// The setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The requirement.
        requirement: &'static str,
    },
    /// The controller is not for 9 joints.
    #[error("controller has {0} joints, the biped 9")]
    ControllerSize(usize),
    /// A setting the chosen plant cannot honour.
    #[error("{key}: {reason}")]
    Unsupported {
        /// The setting's key path, e.g. "simulation.integrator".
        key: &'static str,
        /// Why the plant cannot honour it and what it accepts.
        reason: String,
    },
}

fn check_setting(
    what: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<(), SimulationSetupError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SimulationSetupError::InvalidSetting {
            what,
            value,
            requirement,
        })
    }
}

pub(crate) fn validate(config: &SimulationConfig) -> Result<(), SimulationSetupError> {
    check_setting(
        "steps",
        config.steps as f64,
        config.steps >= 1,
        "at least 1",
    )?;
    check_setting(
        "record_period",
        config.record_period,
        config.record_period > 0.0,
        "positive (s)",
    )?;
    let s0 = config.initial.start_phase;
    check_setting(
        "initial.start_phase",
        s0,
        (0.0..1.0).contains(&s0),
        "in [0, 1)",
    )?;
    for v in config
        .initial
        .position_error
        .iter()
        .chain(&config.initial.velocity_error)
    {
        check_setting("initial error", *v, true, "finite")?;
    }
    match config.integrator {
        super::IntegratorChoice::Dopri5 { rtol, atol } => {
            check_setting("rtol", rtol, rtol > 0.0, "positive")?;
            check_setting("atol", atol, atol > 0.0, "positive")?;
        }
        super::IntegratorChoice::Rk4 { dt } => check_setting("dt", dt, dt > 0.0, "positive (s)")?,
    }
    if let ControlTiming::Sampled { period } = config.timing {
        check_setting("control period", period, period > 0.0, "positive (s)")?;
    }
    let l = &config.limits;
    check_setting(
        "min_hip_height",
        l.min_hip_height,
        true,
        "finite (m; a negative height never trips the fall guard)",
    )?;
    check_setting(
        "scuff_depth",
        l.scuff_depth,
        l.scuff_depth > 0.0,
        "positive (m)",
    )?;
    check_setting(
        "min_step_fraction",
        l.min_step_fraction,
        (0.0..1.0).contains(&l.min_step_fraction),
        "in [0, 1)",
    )?;
    Ok(())
}

/// Runs the closed loop of `plant`, `controller` and `gait` for `config.steps` steps.
///
/// `gait` must be freshly started (step 1, `Gait::new`); `controller` is used from its
/// initial state. The run never panics or raises on a physical failure: it returns a
/// [`SimulationResult`] whose `outcome` says how it ended.
///
/// # Errors
/// [`SimulationSetupError`] for an invalid configuration or a controller of the wrong size.
pub fn simulate(
    plant: &mut Plant,
    controller: &mut dyn Controller,
    gait: &mut Gait,
    reset: &mut ImpactReset,
    config: &SimulationConfig,
) -> Result<SimulationResult, SimulationSetupError> {
    run_hybrid(
        &mut RigidPlant::new(plant),
        controller,
        gait,
        reset,
        config,
        &mut (),
    )
}
