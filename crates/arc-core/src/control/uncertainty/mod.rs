//! Plant-side uncertainty: the unmodeled term f̃(t, q, q̇) of the dynamics
//! M q̈ + C q̇ + G + f̃(t, q, q̇) = B_u u (paper eq. (1); docs/model.md §1.1, §4.3), and sensor noise.
//!
//! f̃ is a property of the simulated plant, never seen by the controllers; the robust gain
//! h_s = ‖Y‖_F β_M + h_f assumes ‖f̃‖ ≤ h_f. Each term reports an a-priori
//! [`UnmodeledTerm::norm_bound`] and [`Measured`] records the norm actually seen in a run so
//! it can be compared with h_f.
//!
//! One idea per file: [`BaselineUnmodeled`] (docs/model.md §4.3 baseline),
//! [`SquareWave`] (the robustness-test term), [`SmoothFriction`] (Coulomb + viscous),
//! [`SumOfTerms`], [`Measured`], [`SensorNoise`] (deterministic, hash-based).

mod baseline;
mod friction;
mod measured;
mod noise;
mod quantization;
mod square_wave;
mod sum;

pub use baseline::BaselineUnmodeled;
pub use friction::SmoothFriction;
pub use measured::{Measured, NormReport};
pub use noise::{SensorNoise, hashed_standard_normal};
pub use quantization::Quantization;
pub use square_wave::SquareWave;
pub use sum::SumOfTerms;

use crate::control::ControlError;
use crate::control::checks::{check_input, check_slice};

/// An unmodeled generalized force f̃(t, q, q̇) (n), entering the plant as
/// M q̈ + C q̇ + G + f̃ = u.
pub trait UnmodeledTerm: Send {
    /// Number of joints n.
    fn ndof(&self) -> usize;

    /// Writes f̃(t, q, q̇) (n) into `out` (overwriting it). `q`, `qd` have length n.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when a slice has the wrong length or a non-finite entry.
    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError>;

    /// An a-priori bound on sup ‖f̃‖₂ over all (t, q, q̇), or `None` when the term is
    /// unbounded (e.g. viscous friction).
    fn norm_bound(&self) -> Option<f64>;
}

/// Euclidean norm of a slice.
#[must_use]
pub fn euclidean_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The usual argument checks of [`UnmodeledTerm::eval`].
pub(crate) fn check_eval_args(
    n: usize,
    t: f64,
    q: &[f64],
    qd: &[f64],
    out: &[f64],
) -> Result<(), ControlError> {
    check_input("t", &[t], 1)?;
    check_input("q", q, n)?;
    check_input("qd", qd, n)?;
    check_slice("out", out, n)
}

/// Checks a per-joint setting vector: length n and every entry finite and ≥ 0 (or > 0 when
/// `strict`).
pub(crate) fn check_setting(
    what: &'static str,
    v: &[f64],
    n: usize,
    strict: bool,
) -> Result<(), ControlError> {
    if v.len() != n {
        return Err(ControlError::setting(
            what,
            format!("expected {n} entries, got {}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        let ok = x.is_finite() && if strict { *x > 0.0 } else { *x >= 0.0 };
        if !ok {
            let req = if strict { "> 0" } else { ">= 0" };
            return Err(ControlError::setting(
                what,
                format!("entry {i} must be finite and {req}, got {x}"),
            ));
        }
    }
    Ok(())
}
