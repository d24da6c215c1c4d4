//! The ODE system interface ẋ = f(t, x) used by every integrator in this module.

use std::convert::Infallible;
use std::ops::Range;

use super::{Failure, Stats};

/// An ODE system ẋ = f(t, x) of fixed dimension n.
///
/// The right-hand side may fail (a model error in the closed loop, e.g. a singular mass
/// matrix); the failure is reported through the associated [`OdeSystem::Error`] type and ends
/// the integration with [`Failure::Rhs`], carrying the time and the last accepted state.
/// Systems that cannot fail use [`std::convert::Infallible`].
pub trait OdeSystem {
    /// The model's error type.
    type Error: std::error::Error + Send + Sync + 'static;

    /// The state dimension n. Must stay constant during an integration.
    fn dim(&self) -> usize;

    /// Evaluate dx = f(t, x). `x` and `dx` both have length [`OdeSystem::dim`]; `dx` is
    /// overwritten completely (its content on entry is unspecified).
    ///
    /// # Errors
    /// A model failure at (t, x).
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error>;

    /// The first breakpoint after `t`: a time where f jumps in t (a held sample changes), so
    /// that the adaptive drivers step onto it rather than across it (None: no breakpoint
    /// ahead, the default). Must be > `t`.
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }

    /// Makes the rhs evaluate the piece of f that starts at `t` (a breakpoint, or the start
    /// of an integration) until the next call, at every time of that piece including its
    /// end: f is then smooth over each step. `None` returns to f as a function of t alone
    /// (the default does nothing).
    fn enter_piece(&mut self, _start: Option<f64>) {}

    /// The columns of the Jacobian ∂f/∂x (a range of state components) through which it
    /// changes fast along a solution: a stiff integrator may refresh these columns alone
    /// between full Jacobians (RADAU5 does, falling back to a full Jacobian when its Newton
    /// iteration fails). Default: every column (no such structure).
    fn fast_jacobian_columns(&self) -> Range<usize> {
        0..self.dim()
    }

    /// Called by the drivers with every accepted step [t₀, t₁]: the state x₁ at its end and
    /// the step's interpolant `dense` (valid on the step, only during this call), after the
    /// step's samples and events and before the next piece is entered; a step cut short by a
    /// terminal event is reported up to the event. Lets a system follow quantities of its own
    /// along the solution (the closed loop's torque peaks). Default: nothing.
    fn accepted_step(&mut self, _t0: f64, _t1: f64, _x1: &[f64], _dense: &dyn Fn(f64, &mut [f64])) {
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    type Error = S::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        (**self).rhs(t, x, dx)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (**self).next_breakpoint(t)
    }
    fn enter_piece(&mut self, start: Option<f64>) {
        (**self).enter_piece(start);
    }

    fn fast_jacobian_columns(&self) -> Range<usize> {
        (**self).fast_jacobian_columns()
    }
    fn accepted_step(&mut self, t0: f64, t1: f64, x1: &[f64], dense: &dyn Fn(f64, &mut [f64])) {
        (**self).accepted_step(t0, t1, x1, dense);
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for Box<S> {
    type Error = S::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        (**self).rhs(t, x, dx)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (**self).next_breakpoint(t)
    }
    fn enter_piece(&mut self, start: Option<f64>) {
        (**self).enter_piece(start);
    }

    fn fast_jacobian_columns(&self) -> Range<usize> {
        (**self).fast_jacobian_columns()
    }
    fn accepted_step(&mut self, t0: f64, t1: f64, x1: &[f64], dense: &dyn Fn(f64, &mut [f64])) {
        (**self).accepted_step(t0, t1, x1, dense);
    }
}

/// An infallible system built from a closure `f(t, x, dx)` (tests, examples, small models).
#[derive(Debug, Clone)]
pub struct FnOde<F> {
    dim: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnOde<F> {
    /// A system of dimension `dim` with right-hand side `f(t, x, dx)` (overwrite `dx`).
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnOde<F> {
    type Error = Infallible;
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Infallible> {
        (self.f)(t, x, dx);
        Ok(())
    }
}

/// Evaluate the right-hand side, count the evaluation and check that the derivative is finite.
pub(crate) fn eval_rhs<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    x: &[f64],
    dx: &mut [f64],
    stats: &mut Stats,
) -> Result<(), Failure<S::Error>> {
    stats.rhs_evals += 1;
    sys.rhs(t, x, dx)
        .map_err(|source| Failure::Rhs { t_eval: t, source })?;
    if dx.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Failure::NonFiniteDerivative { t_eval: t })
    }
}
