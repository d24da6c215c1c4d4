//! The paper's 9-DOF biped and its hybrid walking simulation.
//!
//! Modules:
//! - [`integrator`]: generic ODE integrators (RK4, DOPRI5 with dense output), event location
//!   and the `integrate_until` driver that will run the closed loop's continuous phases.

pub mod integrator;
