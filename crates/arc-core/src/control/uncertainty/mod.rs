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

    /// The first time after t where the term jumps in t (an integrator breakpoint); `None`
    /// (the default) for a term continuous in t.
    fn next_switch(&self, _t: f64) -> Option<f64> {
        None
    }

    /// Holds the term's piece that starts at `start` (a switch, or the start of an
    /// integration) at every time up to and including its end, so that an integrator
    /// stepping onto the switches sees a term smooth over each step; `None` returns to the
    /// function of t. The default (a term continuous in t) has nothing to hold.
    fn enter_piece(&mut self, _start: Option<f64>) {}
}

/// The index k of t on the grid t_k = k·period (the floating-point products):
/// t_k ≤ t < t_{k+1}, i.e. ⌊t/period⌋ corrected by one where the division rounds across a
/// grid point (t_43 = 43·0.1 = 4.3, but 4.3/0.1 = 42.99999999999999); saturating beyond
/// the i64 range.
#[must_use]
pub fn grid_index(t: f64, period: f64) -> i64 {
    let k = (t / period).floor() as i64;
    if k.saturating_add(1) as f64 * period <= t {
        k.saturating_add(1)
    } else if k as f64 * period > t {
        k.saturating_sub(1)
    } else {
        k
    }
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
