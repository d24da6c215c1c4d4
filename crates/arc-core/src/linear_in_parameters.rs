//! The controller's view of a robot: dynamics linear in a parameter vector β.
//!
//! M(q; β) q̈_r + C(q, q̇; β) q̇_r + G(q; β) = f0(q, q̇, q̇_r, q̈_r) + Y(q, q̇, q̇_r, q̈_r) β
//! (Slotine & Li 1987; paper eq. (3), with docs/model.md §6.3 erratum 3: the arguments are q̇_r,
//! q̈_r, never q̈). C is the Christoffel-consistent Coriolis matrix (Ṁ − 2C skew-symmetric).

use nalgebra::{DMatrix, DVector};

use crate::DynamicsError;

/// A model whose inverse dynamics are affine in `nparams()` parameters.
pub trait LinearInParameters {
    /// Number of degrees of freedom n (length of q, q̇, q̇_r, q̈_r and of the torque).
    fn ndof(&self) -> usize;

    /// Number of parameters p (length of β).
    fn nparams(&self) -> usize;

    /// Number of discrete modes of a hybrid model (e.g. 2 stance sides of a biped); 1 for a
    /// plain model.
    fn nmodes(&self) -> usize {
        1
    }

    /// Switches the discrete mode (0-based) whose dynamics [`Self::regressor_into`] evaluates.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] when `mode` ≥ [`Self::nmodes`].
    fn set_mode(&mut self, mode: usize) -> Result<(), DynamicsError> {
        if mode < self.nmodes() {
            Ok(())
        } else {
            Err(DynamicsError::InvalidParameter {
                what: "model mode".into(),
                requirement: "below the number of modes",
                value: mode as f64,
            })
        }
    }

    /// Evaluates the regressor Y (n × p) and the known part f0 (n) so that
    /// M q̈_r + C(q, q̇) q̇_r + G = f0 + Y β.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] when an input or output has the wrong length,
    /// [`DynamicsError::NonFinite`] when an input holds NaN or ±∞.
    fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError>;
}
