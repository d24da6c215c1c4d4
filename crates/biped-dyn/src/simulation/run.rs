//! [`simulate`]: biped-dyn's rigid plant walked by the hybrid loop (`hybrid_loop`), and the
//! checks of a run's settings that hold for every plant.

use arc_core::control::Controller;
use thiserror::Error;

use super::closed_loop::Plant;
use super::config::SimulationConfig;
use super::estimated_impact_map::EstimatedImpactMap;
use super::hybrid_loop::run_hybrid;
use super::key_error::KeyError;
use super::outcome::SimulationResult;
use super::rigid_plant::RigidPlant;
use crate::gait::Gait;

/// A configuration that cannot be run (an input error, raised before anything is simulated).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationSetupError {
    /// A setting is out of range (its message names the key path,
    /// e.g. `simulation.integrator.rtol`).
    #[error(transparent)]
    Setting(#[from] KeyError),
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

/// Checks every setting of a run before anything is simulated (the checks are those of
/// [`SimulationConfig::validate`], which name the key path).
pub(crate) fn validate(config: &SimulationConfig) -> Result<(), SimulationSetupError> {
    Ok(config.validate()?)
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
    reset: &mut EstimatedImpactMap,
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
