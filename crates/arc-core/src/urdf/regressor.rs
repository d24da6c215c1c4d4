//! The Slotine–Li regressor of a [`ParameterSelection`] through the full regressor:
//! Y = Y_π P and f0 = Y_π π₀ (docs/model.md §1.4), with Y_π (n × 10·nb) from
//! [`full_regressor_into`] (body blocks, one structured product per body–ancestor pair) and the
//! sparse P applied column by column: Y[:, c] = Σ_{terms t of c} Y_π[:, body_t] · π(D_t), over
//! the non-zero entries of P and π₀ only (listed once, when the regressor is built).
//!
//! For choices of whole links this is several times cheaper than carrying p + 1 body-force
//! columns through the backward pass ([`crate::algorithms::grouped_regressor_into`], which it
//! equals up to rounding): the full regressor's cost does not grow with p, and P adds
//! 10 · n multiply–adds per term.

use nalgebra::{DMatrix, DVector};

use super::parameters::ParameterSelection;
use crate::algorithms::full_regressor_into;
use crate::spatial::{Inertia, PARAMS_PER_BODY};
use crate::{DynamicsError, Model, Workspace};

/// A selection's regressor with its scratch Y_π.
#[derive(Clone, Debug)]
pub struct SelectedRegressor {
    /// The non-zero entries of P and π₀ as (column of Y or `None` for f0, column of Y_π,
    /// weight), in the order of the grouping's terms (zero weights dropped once, here).
    entries: Vec<(Option<usize>, usize, f64)>,
    nparams: usize,
    y_full: DMatrix<f64>,
}

impl SelectedRegressor {
    /// The regressor of `selection` on `model`.
    #[must_use]
    pub fn new(model: &Model, selection: &ParameterSelection) -> Self {
        let grouping = &selection.grouping;
        let mut terms: Vec<_> = grouping
            .terms()
            .iter()
            .map(|t| (Some(t.param), t.body, t.direction.to_params()))
            .collect();
        for (body, base) in grouping.base().iter().enumerate() {
            if *base != Inertia::zero() {
                terms.push((None, body, base.to_params()));
            }
        }
        let entries = terms
            .into_iter()
            .flat_map(|(column, body, params)| {
                params
                    .into_iter()
                    .enumerate()
                    .filter(|(_, w)| *w != 0.0)
                    .map(move |(k, w)| (column, PARAMS_PER_BODY * body + k, w))
            })
            .collect();
        Self {
            entries,
            nparams: grouping.nparams(),
            y_full: DMatrix::zeros(model.ndof(), PARAMS_PER_BODY * model.nbodies()),
        }
    }

    /// p, the number of columns of Y.
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.nparams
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
        let n = model.ndof();
        if y.shape() != (n, self.nparams) || f0.len() != n {
            return Err(DynamicsError::DimensionMismatch {
                what: "regressor outputs (Y, f0)",
                expected: format!("({n}x{}, {n})", self.nparams),
                got: format!("({}x{}, {})", y.nrows(), y.ncols(), f0.len()),
            });
        }
        full_regressor_into(model, ws, q, qd, qd_r, qdd_r, &mut self.y_full)?;
        y.fill(0.0);
        f0.fill(0.0);
        let full = self.y_full.as_slice();
        for &(column, source, weight) in &self.entries {
            let out = match column {
                Some(c) => &mut y.as_mut_slice()[c * n..(c + 1) * n],
                None => f0.as_mut_slice(),
            };
            for (o, v) in out.iter_mut().zip(&full[source * n..(source + 1) * n]) {
                *o += weight * v;
            }
        }
        Ok(())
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
        let (n, p) = (model.ndof(), self.nparams);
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
        let mut y = DMatrix::zeros(n, p);
        let mut f0 = DVector::zeros(n);
        for r in 0..rows {
            let s = r * n..(r + 1) * n;
            self.regressor_into(
                model,
                ws,
                &q[s.clone()],
                &qd[s.clone()],
                &qd_r[s.clone()],
                &qdd_r[s.clone()],
                &mut y,
                &mut f0,
            )?;
            let block = &mut y_out[r * n * p..(r + 1) * n * p];
            for (i, row) in block.chunks_exact_mut(p.max(1)).enumerate().take(n) {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = y[(i, c)];
                }
            }
            f0_out[s].copy_from_slice(f0.as_slice());
        }
        Ok(())
    }
}
