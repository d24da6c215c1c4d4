//! Errors of the stability tools.

use thiserror::Error;

/// Why a stability computation could not be done.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StabilityError {
    /// A matrix has the wrong shape.
    #[error("{what}: expected {expected}, got {got}")]
    Dimension {
        /// Which matrix.
        what: &'static str,
        /// Expected shape.
        expected: String,
        /// Actual shape.
        got: String,
    },
    /// A non-finite entry.
    #[error("{what} contains a non-finite entry")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A is not Hurwitz (condition C5 fails).
    #[error(
        "A is not Hurwitz: largest eigenvalue real part {abscissa:e} (condition C5; NaN: the \
         Schur iteration did not converge and the Lyapunov criterion failed)"
    )]
    NotHurwitz {
        /// max Re λ(A) (≥ 0), or NaN when the Schur iteration did not converge within its
        /// limit and the Lyapunov criterion decided.
        abscissa: f64,
    },
    /// A matrix that must be symmetric is not.
    #[error("{what} is not symmetric (asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// max |X − Xᵀ| relative to max |X|.
        asymmetry: f64,
    },
    /// A matrix that must be positive definite is not.
    #[error("{what} is not positive definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The linear system of the Lyapunov equation is singular or the residual is too large.
    #[error("Lyapunov solve failed: {reason}")]
    Solve {
        /// Details.
        reason: String,
    },
    /// The function whose Lipschitz constant is estimated failed.
    #[error("function evaluation failed at sample {sample}: {message}")]
    Evaluation {
        /// Sample index.
        sample: usize,
        /// The function's message.
        message: String,
    },
    /// Invalid settings.
    #[error("invalid setting {what}: {reason}")]
    Setting {
        /// Which setting.
        what: &'static str,
        /// Why.
        reason: String,
    },
}
