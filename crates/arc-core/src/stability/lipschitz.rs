//! Finite-difference Lipschitz estimates of any map f: ℝᵐ → ℝᵏ.
//!
//! For a C¹ map on a convex set the Lipschitz constant (Euclidean norms) in an input block is
//! sup ‖∂f/∂x_block‖₂. [`estimate_lipschitz`] evaluates the Jacobian by central differences
//! (per-coordinate steps h_j, truncation O(h²)) at each sampled point and reports, for every
//! input block, the spectral norm of the Jacobian block at each point with its spread
//! (min, max, mean, median). The maximum over the samples is an *estimate* of the constant
//! over the sampled region, not a bound: a certificate built from it is numerical.

use std::fmt::Display;
use std::ops::Range;

use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::Serialize;

use super::StabilityError;

/// Spread statistics of a sampled quantity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Spread {
    /// Number of samples.
    pub n: usize,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
}

impl Spread {
    /// Statistics of `values` (NaN entries are ignored; all-NaN or empty gives NaNs, n = 0).
    #[must_use]
    pub fn of(values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
        if v.is_empty() {
            return Self {
                n: 0,
                min: f64::NAN,
                max: f64::NAN,
                mean: f64::NAN,
                median: f64::NAN,
            };
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Self {
            n,
            min: v[0],
            max: v[n - 1],
            mean: v.iter().sum::<f64>() / n as f64,
            median,
        }
    }

    /// max / min (≥ 1), the relative spread.
    #[must_use]
    pub fn ratio(&self) -> f64 {
        self.max / self.min
    }
}

/// The central-difference Jacobian of `f` at `x` with per-coordinate steps `h` (k × m).
///
/// # Errors
/// [`StabilityError::Evaluation`] (sample 0) when `f` fails or returns outputs of different
/// lengths; [`StabilityError::Setting`] when `h` has the wrong length or a non-positive step.
pub fn jacobian_central<F, E>(
    f: &mut F,
    x: &[f64],
    h: &[f64],
) -> Result<DMatrix<f64>, StabilityError>
where
    F: FnMut(&[f64]) -> Result<Vec<f64>, E>,
    E: Display,
{
    if h.len() != x.len() || h.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return Err(StabilityError::Setting {
            what: "finite-difference steps",
            reason: format!("need {} positive steps, got {:?}", x.len(), h),
        });
    }
    let eval = |f: &mut F, p: &[f64]| {
        f(p).map_err(|e| StabilityError::Evaluation {
            sample: 0,
            message: e.to_string(),
        })
    };
    let mut p = x.to_vec();
    let mut jac: Option<DMatrix<f64>> = None;
    for j in 0..x.len() {
        p[j] = x[j] + h[j];
        let fp = eval(f, &p)?;
        p[j] = x[j] - h[j];
        let fm = eval(f, &p)?;
        p[j] = x[j];
        if fp.len() != fm.len() {
            return Err(StabilityError::Evaluation {
                sample: 0,
                message: "output length changed".into(),
            });
        }
        let jm = jac.get_or_insert_with(|| DMatrix::zeros(fp.len(), x.len()));
        if jm.nrows() != fp.len() {
            return Err(StabilityError::Evaluation {
                sample: 0,
                message: "output length changed".into(),
            });
        }
        for i in 0..fp.len() {
            jm[(i, j)] = (fp[i] - fm[i]) / (2.0 * h[j]);
        }
    }
    jac.ok_or_else(|| StabilityError::Setting {
        what: "input",
        reason: "empty input".into(),
    })
}

/// ‖diag(w_out) J[rows, cols] diag(w_in)⁻¹‖₂: the spectral norm of a Jacobian block in weighted
/// coordinates (y′ = w_out ⊙ y, x′ = w_in ⊙ x). Pass all-ones weights for the plain norm.
/// NaN when the block has a non-finite entry (the SVD iteration runs with a limit).
#[must_use]
pub fn weighted_block_norm(
    j: &DMatrix<f64>,
    rows: Range<usize>,
    cols: Range<usize>,
    w_out: &[f64],
    w_in: &[f64],
) -> f64 {
    let mut b = j
        .view((rows.start, cols.start), (rows.len(), cols.len()))
        .into_owned();
    for r in 0..rows.len() {
        for c in 0..cols.len() {
            b[(r, c)] *= w_out[r] / w_in[c];
        }
    }
    if b.is_empty() {
        return 0.0;
    }
    crate::singular_values::singular_value_range(&b).map_or(f64::NAN, |(_, hi)| hi)
}

/// The Lipschitz estimate of one input block.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockEstimate {
    /// The block's name.
    pub name: String,
    /// Its input coordinates.
    pub cols: Range<usize>,
    /// ‖∂f/∂x_block‖₂ at each sample.
    pub values: Vec<f64>,
    /// Their spread; `spread.max` is the estimate.
    pub spread: Spread,
}

/// Jacobians at the samples and the per-block estimates.
#[derive(Clone, Debug, PartialEq)]
pub struct LipschitzEstimate {
    /// The Jacobian (k × m) at each sample.
    pub jacobians: Vec<DMatrix<f64>>,
    /// One estimate per requested block.
    pub blocks: Vec<BlockEstimate>,
}

impl LipschitzEstimate {
    /// The estimate (max over samples) of the block named `name`.
    #[must_use]
    pub fn constant(&self, name: &str) -> Option<f64> {
        self.blocks
            .iter()
            .find(|b| b.name == name)
            .map(|b| b.spread.max)
    }
}

/// Finite-difference Jacobians of `f` at every point of `points` (steps `h`) and the spectral
/// norms of the input blocks `blocks` = [(name, column range)].
///
/// # Errors
/// As [`jacobian_central`], with the failing sample index.
pub fn estimate_lipschitz<F, E>(
    mut f: F,
    points: &[Vec<f64>],
    h: &[f64],
    blocks: &[(&str, Range<usize>)],
) -> Result<LipschitzEstimate, StabilityError>
where
    F: FnMut(&[f64]) -> Result<Vec<f64>, E>,
    E: Display,
{
    let mut jacobians = Vec::with_capacity(points.len());
    for (i, x) in points.iter().enumerate() {
        let j = jacobian_central(&mut f, x, h).map_err(|e| match e {
            StabilityError::Evaluation { message, .. } => {
                StabilityError::Evaluation { sample: i, message }
            }
            other => other,
        })?;
        jacobians.push(j);
    }
    let blocks = blocks
        .iter()
        .map(|(name, cols)| {
            let values: Vec<f64> = jacobians
                .iter()
                .map(|j| {
                    let ones_out = vec![1.0; j.nrows()];
                    let ones_in = vec![1.0; cols.len()];
                    weighted_block_norm(j, 0..j.nrows(), cols.clone(), &ones_out, &ones_in)
                })
                .collect();
            BlockEstimate {
                name: (*name).to_string(),
                cols: cols.clone(),
                spread: Spread::of(&values),
                values,
            }
        })
        .collect();
    Ok(LipschitzEstimate { jacobians, blocks })
}
