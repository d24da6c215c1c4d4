//! A robot loaded from a URDF with a choice of uncertain parameters, as the controller's model:
//! [`LinearInParameters`] with M q̈_r + C(q, q̇) q̇_r + G = f0 + Y β (paper eq. (3)), Y and f0 from
//! [`SelectedRegressor`] (Y = Y_π P, f0 = Y_π π₀, docs/model.md §1.4). It owns its model, its
//! workspace and its regressor's scratch, so each controller (and each thread) has its own.

use nalgebra::{DMatrix, DVector};

use super::parameters::ParameterSelection;
use super::regressor::SelectedRegressor;
use crate::{DynamicsError, LinearInParameters, Model, Workspace};

/// The controller's view of a URDF robot: its model and the regressor of a selection.
#[derive(Clone, Debug)]
pub struct SelectedModel {
    model: Model,
    ws: Workspace,
    regressor: SelectedRegressor,
}

impl SelectedModel {
    /// The model `model` (the loaded robot's, whose inertias the selection's π₀ replaces) with
    /// the parameters of `selection`.
    #[must_use]
    pub fn new(model: &Model, selection: &ParameterSelection) -> Self {
        Self {
            ws: Workspace::new(model),
            regressor: SelectedRegressor::new(model, selection),
            model: model.clone(),
        }
    }
}

impl LinearInParameters for SelectedModel {
    fn ndof(&self) -> usize {
        self.model.ndof()
    }

    fn nparams(&self) -> usize {
        self.regressor.nparams()
    }

    fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        self.regressor
            .regressor_into(&self.model, &mut self.ws, q, qd, qd_r, qdd_r, y, f0)
    }
}
