//! The Slotine–Li regressor of a [`ParameterSelection`]: Y = Y_π P and f0 = Y_π π₀
//! (docs/model.md §1.4), evaluated by [`projected_regressor_into`] (Y column-major) or
//! [`projected_regressor_rows_into`] (row-major, also the batch's layout) over the non-zero entries of
//! P and π₀ (listed once, when the regressor is built) without forming Y_π: one motion transform
//! and one structured row per body–ancestor pair, whatever p is. It equals
//! [`crate::algorithms::full_regressor_into`] followed by P, and
//! [`crate::algorithms::grouped_regressor_into`] (which carries p + 1 body-force columns through
//! the backward pass), up to rounding.

use nalgebra::{DMatrix, DVector};

use super::parameters::ParameterSelection;
use crate::algorithms::{RegressorPlan, projected_regressor_into, projected_regressor_rows_into};
use crate::{DynamicsError, Model, Workspace};

/// A selection's regressor: the non-zero structure of its P and π₀.
#[derive(Clone, Debug)]
pub struct SelectedRegressor {
    plan: RegressorPlan,
}

impl SelectedRegressor {
    /// The regressor of `selection` on `model`.
    #[must_use]
    pub fn new(model: &Model, selection: &ParameterSelection) -> Self {
        Self {
            plan: RegressorPlan::new(model, &selection.grouping),
        }
    }

    /// p, the number of columns of Y.
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.plan.nparams()
    }

    /// Writes Y (n × p) and f0 (n) with M q̈_r + C(q, q̇) q̇_r + G = Y β + f0.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs or
    /// outputs, or a model other than the one this regressor was built for.
    #[allow(
        clippy::too_many_arguments,
        reason = "the four state vectors of the Slotine–Li regressor and two outputs"
    )]
    pub fn regressor_into(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        projected_regressor_into(model, ws, &self.plan, q, qd, qd_r, qdd_r, y, f0)
    }

    /// [`Self::regressor_into`] with Y written row-major into `y_rows` (n · p values, the
    /// layout of a C-order (n, p) array) and f0 into `f0` (n values).
    ///
    /// # Errors
    /// As [`Self::regressor_into`].
    #[allow(
        clippy::too_many_arguments,
        reason = "the four state vectors of the Slotine–Li regressor and two outputs"
    )]
    pub fn regressor_rows_into(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y_rows: &mut [f64],
        f0: &mut [f64],
    ) -> Result<(), DynamicsError> {
        projected_regressor_rows_into(model, ws, &self.plan, q, qd, qd_r, qdd_r, y_rows, f0)
    }

    /// Y (N × n × p, row-major) and f0 (N × n) for each row of (q, q̇, q̇_r, q̈_r) (N × n).
    ///
    /// # Errors
    /// Bad shapes or non-finite inputs.
    #[allow(
        clippy::too_many_arguments,
        reason = "the four state batches of the Slotine–Li regressor and two outputs"
    )]
    pub fn regressor_batch(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y_out: &mut [f64],
        f0_out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let (n, p) = (model.ndof(), self.plan.nparams());
        let rows = q.len() / n.max(1);
        let inputs = [("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)];
        for (what, values) in inputs {
            if values.len() != rows * n {
                return Err(DynamicsError::DimensionMismatch {
                    what,
                    expected: format!("{rows}x{n}"),
                    got: format!("{} values", values.len()),
                });
            }
        }
        if y_out.len() != rows * n * p || f0_out.len() != rows * n {
            return Err(DynamicsError::DimensionMismatch {
                what: "batch outputs (Y, f0)",
                expected: format!("({} values, {} values)", rows * n * p, rows * n),
                got: format!("({} values, {} values)", y_out.len(), f0_out.len()),
            });
        }
        for r in 0..rows {
            let s = r * n..(r + 1) * n;
            self.regressor_rows_into(
                model,
                ws,
                &q[s.clone()],
                &qd[s.clone()],
                &qd_r[s.clone()],
                &qdd_r[s.clone()],
                &mut y_out[r * n * p..(r + 1) * n * p],
                &mut f0_out[s],
            )?;
        }
        Ok(())
    }
}
