//! The tracking closed loop as ODEs, x = [q (n); q̇ (n); x_ctrl]:
//!
//!   q_d, q̇_d, q̈_d = reference(t)
//!   u, ẋ_ctrl = controller(t, q, q̇, reference, x_ctrl)        (continuous control)
//!   M(q; β) q̈ + C(q, q̇; β) q̇ + G(q; β) = u                   (paper eq. (1), B_u = I)
//!
//! with the plant's true β (its own model, never the controller's). [`HeldTorquePlant`] is the
//! plant alone under a torque held constant (sampled control, zero-order hold).

use crate::cancel::CancelToken;
use arc_core::algorithms::forward_dynamics_into;
use arc_core::control::{ControlError, Controller, ReferenceSample};
use arc_core::{DynamicsError, Model, Workspace};
use thiserror::Error;

use super::reference::JointReference;
use crate::integrator::OdeSystem;

/// Why the right-hand side could not be evaluated.
#[derive(Debug, Error)]
pub enum TrackingLoopError {
    /// The controller failed.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// The plant dynamics failed (non-finite state, singular M).
    #[error("plant: {0}")]
    Dynamics(#[from] DynamicsError),
    /// The run was cancelled ([`crate::cancel`]).
    #[error("cancelled")]
    Cancelled,
}

/// The reference at one time, owned (n each).
#[derive(Clone, Debug)]
pub struct ReferenceBuffer {
    /// q_d.
    pub q: Vec<f64>,
    /// q̇_d.
    pub qd: Vec<f64>,
    /// q̈_d.
    pub qdd: Vec<f64>,
}

impl ReferenceBuffer {
    /// Zeros for n joints.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// Samples `reference` at t.
    pub fn load(&mut self, reference: &JointReference, t: f64) {
        reference.sample(t, &mut self.q, &mut self.qd, &mut self.qdd);
    }

    /// The borrowed form the controller takes.
    #[must_use]
    pub fn view(&self) -> ReferenceSample<'_> {
        ReferenceSample {
            q: &self.q,
            qd: &self.qd,
            qdd: &self.qdd,
        }
    }
}

/// Continuous control: the plant, the controller and its state integrated together.
pub struct TrackingLoop<'a> {
    plant: &'a Model,
    ws: Workspace,
    controller: &'a mut dyn Controller,
    reference: &'a JointReference,
    buffer: ReferenceBuffer,
    u: Vec<f64>,
    cancel: Option<CancelToken>,
}

impl<'a> TrackingLoop<'a> {
    /// The loop of `controller` on `plant` along `reference`.
    pub fn new(
        plant: &'a Model,
        controller: &'a mut dyn Controller,
        reference: &'a JointReference,
    ) -> Self {
        let n = plant.ndof();
        Self {
            ws: Workspace::new(plant),
            plant,
            controller,
            reference,
            buffer: ReferenceBuffer::new(n),
            u: vec![0.0; n],
            cancel: None,
        }
    }

    /// Stops the loop once `cancel` is cancelled (the right-hand side checks it).
    #[must_use]
    pub fn with_cancel(mut self, cancel: CancelToken) -> Self {
        self.cancel = Some(cancel);
        self
    }
}

impl OdeSystem for TrackingLoop<'_> {
    type Error = TrackingLoopError;

    fn dim(&self) -> usize {
        2 * self.plant.ndof() + self.controller.state_len()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), TrackingLoopError> {
        let n = self.plant.ndof();
        let (q, rest) = x.split_at(n);
        let (qd, state) = rest.split_at(n);
        let (dq, drest) = dx.split_at_mut(n);
        let (dqd, dstate) = drest.split_at_mut(n);
        if self.cancel.is_some_and(|c| c.is_cancelled()) {
            return Err(TrackingLoopError::Cancelled);
        }
        self.buffer.load(self.reference, t);
        self.controller
            .torque(t, q, qd, &self.buffer.view(), state, &mut self.u, dstate)?;
        dq.copy_from_slice(qd);
        forward_dynamics_into(self.plant, &mut self.ws, q, qd, &self.u, dqd)?;
        Ok(())
    }
}

/// Sampled control: the plant alone, x = [q; q̇], under the torque `u` held over a period.
pub struct HeldTorquePlant<'a> {
    plant: &'a Model,
    ws: Workspace,
    /// The held torque (n).
    pub u: Vec<f64>,
}

impl<'a> HeldTorquePlant<'a> {
    /// The plant with u = 0.
    pub fn new(plant: &'a Model) -> Self {
        Self {
            ws: Workspace::new(plant),
            u: vec![0.0; plant.ndof()],
            plant,
        }
    }
}

impl OdeSystem for HeldTorquePlant<'_> {
    type Error = DynamicsError;

    fn dim(&self) -> usize {
        2 * self.plant.ndof()
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        let n = self.plant.ndof();
        let (q, qd) = x.split_at(n);
        let (dq, dqd) = dx.split_at_mut(n);
        dq.copy_from_slice(qd);
        forward_dynamics_into(self.plant, &mut self.ws, q, qd, &self.u, dqd)
    }
}
