//! The controller's model of the hybrid biped: the regressor of whichever leg is in stance.
//! Mode 0 is a left stance leg, mode 1 a right one; the simulator switches the mode at each
//! impact through `Controller::set_mode`. Y does not depend on the masses (f0 ≡ 0), so one
//! geometry serves every estimate β̂.

use arc_core::{DynamicsError, LinearInParameters};
use nalgebra::{DMatrix, DVector};

use crate::{Biped, BipedParams, NDOF, NPARAMS, Side};

/// The mode index of a stance side (0 left, 1 right).
#[must_use]
pub fn mode_of(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// Both stance sides' dynamics, with the active one selected by the mode.
#[derive(Clone, Debug)]
pub struct StanceModel {
    sides: [Biped; 2],
    mode: usize,
}

impl StanceModel {
    /// The model for `params` (its masses are irrelevant to Y), starting on `side`.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] for invalid parameters.
    pub fn new(params: BipedParams, side: Side) -> Result<Self, DynamicsError> {
        Ok(Self {
            sides: [
                Biped::new(params, Side::Left)?,
                Biped::new(params, Side::Right)?,
            ],
            mode: mode_of(side),
        })
    }

    /// The active stance side.
    #[must_use]
    pub fn side(&self) -> Side {
        if self.mode == 0 {
            Side::Left
        } else {
            Side::Right
        }
    }
}

impl LinearInParameters for StanceModel {
    fn ndof(&self) -> usize {
        NDOF
    }

    fn nparams(&self) -> usize {
        NPARAMS
    }

    fn nmodes(&self) -> usize {
        2
    }

    fn set_mode(&mut self, mode: usize) -> Result<(), DynamicsError> {
        if mode < 2 {
            self.mode = mode;
            Ok(())
        } else {
            Err(DynamicsError::InvalidParameter {
                what: "stance mode (0 left, 1 right)".into(),
                requirement: "0 or 1",
                value: mode as f64,
            })
        }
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
        self.sides[self.mode].regressor_into(q, qd, qd_r, qdd_r, y, f0)
    }
}
