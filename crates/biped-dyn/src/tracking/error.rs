//! Why a tracking experiment could not be set up.

use arc_core::DynamicsError;
use arc_core::control::ControlError;
use arc_core::urdf::UrdfError;
use thiserror::Error;

use crate::integrator::ConfigError;
use crate::simulation::KeyError;

/// A tracking setup that does not fit its robot, or an invalid input.
#[derive(Debug, Error)]
pub enum TrackingError {
    /// A key of the setup (path and problem).
    #[error(transparent)]
    Key(#[from] KeyError),
    /// A link or frame that the robot does not have, or a bad parameter choice.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// The gains do not build a controller.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The plant's parameters are not physical (e.g. a negative true mass).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The integrator rejected its options.
    #[error("integrator: {0}")]
    Integrator(#[from] ConfigError),
    /// Tracking drives fixed-base robots only.
    #[error("tracking needs a fixed-base robot; this one has a floating base")]
    FloatingBase,
}
