//! The dynamic compensator of docs/model.md §4.1, ẋ_c = A_c x_c + B_c e, advanced exactly over
//! one sample period h of a sampled controller, with e held at its sampled value (zero-order
//! hold on the controller's input):
//!
//!   x_c(t_k + h) = Φ x_c(t_k) + Γ_c e_k,   Φ = e^{A_c h},   Γ_c = ∫₀ʰ e^{A_c s} ds B_c,
//!
//! both read off one matrix exponential of the block matrix
//! exp([[A_c, B_c], [0, 0]] h) = [[Φ, Γ_c], [0, I]] (Van Loan's construction), which needs no
//! inverse of A_c (the paper's A_c = 0 gives Φ = I, Γ_c = h B_c). This replaces the forward
//! Euler step x_c + h ẋ_c of the explicit zero-order hold.

use nalgebra::{DMatrix, DVector};

use crate::control::{Compensator, ControlError};

/// Φ and Γ_c of one period h (module doc), precomputed once per period.
#[derive(Clone, Debug)]
pub struct CompensatorStep {
    /// h (s).
    period: f64,
    /// Φ = e^{A_c h} (n × n).
    phi: DMatrix<f64>,
    /// Γ_c = ∫₀ʰ e^{A_c s} ds B_c (n × n).
    gamma: DMatrix<f64>,
}

impl CompensatorStep {
    /// The exact step of `comp` over `period` h > 0.
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] when h is not finite and positive or the exponential
    /// is not finite.
    pub fn new(comp: &Compensator, period: f64) -> Result<Self, ControlError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ControlError::setting(
                "control period",
                format!("expected a positive number of seconds, got {period}"),
            ));
        }
        let n = comp.ndof();
        let mut block = DMatrix::zeros(2 * n, 2 * n);
        block
            .view_mut((0, 0), (n, n))
            .copy_from(&(comp.a_c() * period));
        block
            .view_mut((0, n), (n, n))
            .copy_from(&(comp.b_c() * period));
        let e = block.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::setting(
                "control period",
                format!("exp(A_c h) is not finite for h = {period}"),
            ));
        }
        Ok(Self {
            period,
            phi: e.view((0, 0), (n, n)).into_owned(),
            gamma: e.view((0, n), (n, n)).into_owned(),
        })
    }

    /// h (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Φ = e^{A_c h} (n × n).
    #[must_use]
    pub fn phi(&self) -> &DMatrix<f64> {
        &self.phi
    }

    /// Γ_c (n × n).
    #[must_use]
    pub fn gamma(&self) -> &DMatrix<f64> {
        &self.gamma
    }

    /// x_c(t_k + h) = Φ x_c + Γ_c e into `out` (n each).
    pub fn advance(&self, x_c: &DVector<f64>, e: &DVector<f64>, out: &mut DVector<f64>) {
        out.gemv(1.0, &self.phi, x_c, 0.0);
        out.gemv(1.0, &self.gamma, e, 1.0);
    }
}
