//! Generic ODE integrators for the closed loop's continuous phases, with event location.
//!
//! - [`ode`]: the system interface ẋ = f(t, x) ([`OdeSystem`], with a typed model error).
//! - [`rk4`]: classic fixed-step RK4 ([`Rk4`]) and cubic Hermite interpolation ([`Hermite`]).
//! - [`dopri5`]: Dormand–Prince 5(4) with FSAL, PI step-size control, step-size floor,
//!   statistics and 4th-order dense output ([`Dopri5`]).
//! - [`radau5`]: Radau IIA of order 5 for stiff systems (simplified Newton with a reused
//!   finite-difference Jacobian, predictive step-size control, the collocation polynomial as
//!   dense output) ([`Radau5`]); [`jacobian`]: the forward-difference Jacobian
//!   ([`FdJacobian`]), whole or only the system's fast columns; [`dense_lu`]: the LU
//!   factorisation of its iteration matrices in preallocated storage.
//! - [`event`]: guards g(t, x) with direction and arming rules, located by Brent's method on
//!   the interpolant ([`Event`], [`brent`]).
//! - [`integrate_until`] / [`integrate_until_observed`]: the driver. It integrates from
//!   (t0, x0) to t_end and returns an [`Outcome`] — reached t_end, a terminal event (index,
//!   t, x) or a failure (step-size underflow, non-finite state or derivative, rhs error),
//!   each with the time and the state — never a panic. An [`Observer`] receives samples at
//!   requested times (through the dense output), non-terminal events and accepted steps.
//!   Breakpoints: a system whose f jumps in t (a held sample) names the jumps
//!   ([`OdeSystem::next_breakpoint`]); the adaptive methods step onto each one, continue
//!   from it without re-initialising (only f there is evaluated again) and evaluate every
//!   piece with its own rhs up to its end ([`OdeSystem::enter_piece`]), so no step straddles
//!   a jump ([`IntegrateOptions::breakpoints`]).
//!
//! References: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.,
//! Springer 1993), §II.1 (RK4), §II.4 (step-size control), §II.5 (DOPRI5), §II.6 (dense
//! output, event location); Shampine & Thompson (2000) for event location; Brent (1973).
//!
//! Stiffness (docs/model.md §4.3): the ARC closed loop has local rates up to ~1e6 s⁻¹ in the
//! boundary layer of the robust term. RK4 and DOPRI5 are explicit; their stability
//! interval limits h·|λ| to ≈ 2.8 (RK4) / ≈ 3.3 (DOPRI5). DOPRI5 adapts h to that limit on its
//! own (with extra rejected steps); a fixed RK4 step above it is silently wrong or blows up.
//! Radau IIA(5) is L-stable, so its step is set by accuracy alone (Hairer & Wanner,
//! *Solving ODEs II*, §IV.5, §IV.8). See docs/work-precision.md.
//!
//! Conventions: forward integration only (t_end ≥ t0); every slice has length n = `dim()`;
//! length mismatches and invalid options are typed errors ([`ConfigError`], [`Failure`]).
//! Workspaces are allocated when an integrator (or a driver call) is set up; the step loop
//! does not allocate (except in the user's observer). The outcome's state vector is
//! allocated once at return.

pub mod dense_lu;
pub mod dopri5;
pub mod event;
pub mod jacobian;
pub mod ode;
pub mod radau5;
pub mod rk4;
pub mod step_polynomial;

pub use dopri5::{Atol, Dopri5, Dopri5Options};
pub use event::{Arming, Direction, Event, EventOptions, brent};
pub use jacobian::{FdJacobian, fd_jacobian};
pub use ode::{FnOde, OdeSystem};
pub use radau5::{Radau5, Radau5Options};
pub use rk4::{Hermite, Rk4};
pub use step_polynomial::StepPolynomial;

use event::{CheckError, EventState, check_step};

/// Counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts (always 0 for RK4).
    pub rejected: u64,
    /// Right-hand-side evaluations (all stages, initial step heuristic and event refinement).
    pub rhs_evals: u64,
    /// Evaluations of event functions.
    pub event_evals: u64,
    /// Jacobian evaluations (Radau5): full ones (n rhs evaluations each) and refreshes of the
    /// system's fast columns (one evaluation per column), all counted in `rhs_evals`.
    pub jac_evals: u64,
    /// Factorisations of the iteration matrices (Radau5: one real and one complex n×n LU
    /// each).
    pub lu_decomps: u64,
    /// Solves with a factorised iteration matrix (real n×n or complex n×n, one each).
    pub linear_solves: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, other: Self) {
        self.accepted += other.accepted;
        self.rejected += other.rejected;
        self.rhs_evals += other.rhs_evals;
        self.event_evals += other.event_evals;
        self.jac_evals += other.jac_evals;
        self.lu_decomps += other.lu_decomps;
        self.linear_solves += other.linear_solves;
    }
}

/// A slice of the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{what} has length {got}, expected {expected}")]
pub struct DimensionMismatch {
    /// Which argument.
    pub what: &'static str,
    /// The system dimension n.
    pub expected: usize,
    /// The length passed.
    pub got: usize,
}

/// Invalid input detected before integrating.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// An option outside its admissible range.
    #[error("invalid option {name} = {value}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Value given.
        value: f64,
    },
    /// A slice of the wrong length.
    #[error(transparent)]
    DimensionMismatch(#[from] DimensionMismatch),
    /// Non-finite times or t_end < t0 (only forward integration is supported).
    #[error("invalid time span [{t0}, {t_end}] (need finite t0 ≤ t_end)")]
    InvalidTimeSpan {
        /// Initial time.
        t0: f64,
        /// Final time.
        t_end: f64,
    },
    /// The initial state contains NaN or ±∞.
    #[error("initial state is not finite")]
    NonFiniteInitialState,
    /// Sample times not finite, not sorted or outside [t0, t_end], or a bad period.
    #[error("invalid sampling: {0}")]
    InvalidSampling(&'static str),
}

/// Why a root search failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RootError {
    /// f(a) and f(b) have the same sign.
    #[error("no sign change in the bracket")]
    NotBracketed,
    /// f returned NaN or ±∞.
    #[error("non-finite function value")]
    NonFinite,
    /// The iteration limit was reached.
    #[error("iteration limit reached")]
    MaxIterations,
}

/// Why an integration stopped early. `E` is the system's error type.
#[derive(Debug, thiserror::Error)]
pub enum Failure<E: std::error::Error + 'static> {
    /// The step-size controller asked for a step below max(h_min, 16 ε |t|) (e.g. a
    /// finite-time blow-up or an extremely stiff phase).
    #[error("step size {h:e} fell below the admissible minimum")]
    StepSizeUnderflow {
        /// The rejected proposal.
        h: f64,
    },
    /// The state (or the error estimate) became NaN or ±∞.
    #[error("the state became non-finite")]
    NonFiniteState,
    /// The right-hand side returned NaN or ±∞.
    #[error("the right-hand side returned a non-finite derivative at t = {t_eval}")]
    NonFiniteDerivative {
        /// Time of the failing evaluation (a stage time, ≥ the reported state's time).
        t_eval: f64,
    },
    /// The right-hand side reported a model error.
    #[error("the right-hand side failed at t = {t_eval}")]
    Rhs {
        /// Time of the failing evaluation.
        t_eval: f64,
        /// The model's error.
        #[source]
        source: E,
    },
    /// An event function returned NaN or ±∞.
    #[error("event {index} returned a non-finite value at t = {t}")]
    NonFiniteEvent {
        /// Event index.
        index: usize,
        /// Time of the evaluation.
        t: f64,
    },
    /// Root finding for an event failed.
    #[error("locating event {index} failed: {reason}")]
    EventLocation {
        /// Event index.
        index: usize,
        /// Root-finder failure.
        reason: RootError,
    },
    /// The step limit of [`IntegrateOptions::max_steps`] was reached.
    #[error("step limit {0} reached")]
    MaxSteps(u64),
    /// A slice or the system has the wrong dimension.
    #[error("dimension mismatch: expected {expected}, got {got}")]
    DimensionMismatch {
        /// The integrator's dimension.
        expected: usize,
        /// The dimension found.
        got: usize,
    },
    /// A stepper was used before `init`.
    #[error("integrator used before init")]
    NotInitialized,
    /// A step was requested towards a bound that is not after the current time.
    #[error("step bound {t_bound} is not after the current time")]
    BoundNotAhead {
        /// The bound given.
        t_bound: f64,
    },
    /// A time outside the last accepted step was requested.
    #[error("time {t} lies outside the last accepted step")]
    OutsideLastStep {
        /// The requested time.
        t: f64,
    },
}

/// How an integration ended. Every variant carries the time and the state there.
#[derive(Debug)]
pub enum Outcome<E: std::error::Error + 'static> {
    /// Reached t_end.
    Reached {
        /// = t_end.
        t: f64,
        /// x(t_end).
        x: Vec<f64>,
    },
    /// A terminal event fired (the earliest one if several fired in the same step).
    Event {
        /// Index into the `events` slice.
        index: usize,
        /// Located event time.
        t: f64,
        /// State at the event (re-stepped with the main method if
        /// [`IntegrateOptions::refine_event_state`], else from the interpolant).
        x: Vec<f64>,
    },
    /// The integration failed; (t, x) is the last accepted (finite) point.
    Failed {
        /// Time of the last accepted state.
        t: f64,
        /// Last accepted state.
        x: Vec<f64>,
        /// What went wrong.
        failure: Failure<E>,
    },
}

impl<E: std::error::Error + 'static> Outcome<E> {
    /// The time where the integration stopped.
    pub fn t(&self) -> f64 {
        match self {
            Self::Reached { t, .. } | Self::Event { t, .. } | Self::Failed { t, .. } => *t,
        }
    }

    /// The state where the integration stopped.
    pub fn x(&self) -> &[f64] {
        match self {
            Self::Reached { x, .. } | Self::Event { x, .. } | Self::Failed { x, .. } => x,
        }
    }
}

/// The result of a driver call: outcome plus statistics.
#[derive(Debug)]
pub struct Run<E: std::error::Error + 'static> {
    /// How the integration ended.
    pub outcome: Outcome<E>,
    /// Counters of the whole call.
    pub stats: Stats,
}

/// The integration method.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// Classic RK4 with the fixed step `dt` (> 0); steps sit on the grid t0 + k·dt, the last
    /// one is shortened to end exactly at t_end. Events use cubic Hermite interpolation.
    Rk4 {
        /// Step size.
        dt: f64,
    },
    /// Adaptive DOPRI5.
    Dopri5(Dopri5Options),
    /// Adaptive Radau IIA(5) for stiff systems. Events use the collocation polynomial.
    Radau5(Radau5Options),
}

/// Output times at which the observer's [`Observer::sample`] is called.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Sampling {
    /// No samples.
    #[default]
    None,
    /// t0 + k·period for k = 0, 1, … up to t_end (or the terminal event); period > 0.
    Every(f64),
    /// The given times (finite, non-decreasing, inside [t0, t_end]).
    At(Vec<f64>),
}

/// Settings of the driver.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegrateOptions {
    /// Method and its settings (default DOPRI5 with rtol 1e-8, atol 1e-10).
    pub method: Method,
    /// Event location settings.
    pub events: EventOptions,
    /// Recompute the state at a terminal event with one step of the main method from the
    /// start of the step (default `true`; else the interpolant's value is returned).
    pub refine_event_state: bool,
    /// Output sampling (default none).
    pub sampling: Sampling,
    /// Limit on accepted steps (default 100 000 000).
    pub max_steps: u64,
    /// Step onto the system's breakpoints ([`OdeSystem::next_breakpoint`]) and integrate
    /// each piece with the rhs of that piece ([`OdeSystem::enter_piece`]), so that no
    /// adaptive step straddles a jump of f in t (default `true`; RK4 keeps its fixed grid
    /// and ignores them).
    pub breakpoints: bool,
}

impl Default for IntegrateOptions {
    fn default() -> Self {
        Self {
            method: Method::Dopri5(Dopri5Options::default()),
            events: EventOptions::default(),
            refine_event_state: true,
            sampling: Sampling::None,
            max_steps: 100_000_000,
            breakpoints: true,
        }
    }
}

impl IntegrateOptions {
    /// Default options with the given method.
    pub fn new(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }
}

/// Receives the trajectory during [`integrate_until_observed`]. All methods default to
/// doing nothing; `x` has length n.
pub trait Observer {
    /// A requested sample time (see [`Sampling`]), state from the dense output.
    fn sample(&mut self, _t: f64, _x: &[f64]) {}
    /// A non-terminal event at t (state from the interpolant).
    fn event(&mut self, _index: usize, _t: f64, _x: &[f64]) {}
    /// The initial point and every accepted step end.
    fn step(&mut self, _t: f64, _x: &[f64]) {}
}

impl Observer for () {}

/// An observer that stores the samples (row-major, n values per sample) and the non-terminal
/// events.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recorder {
    /// Sample times.
    pub t: Vec<f64>,
    /// Sampled states, `t.len()` rows of n values.
    pub x: Vec<f64>,
    /// Non-terminal events (index, time).
    pub events: Vec<(usize, f64)>,
}

impl Observer for Recorder {
    fn sample(&mut self, t: f64, x: &[f64]) {
        self.t.push(t);
        self.x.extend_from_slice(x);
    }
    fn event(&mut self, index: usize, t: f64, _x: &[f64]) {
        self.events.push((index, t));
    }
}

/// What the driver needs from a method (crate-private glue).
trait Stepper {
    fn init<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<(), Failure<S::Error>>;
    fn step<S: OdeSystem>(&mut self, sys: &mut S, t_bound: f64) -> Result<(), Failure<S::Error>>;
    fn truncate<S: OdeSystem>(&mut self, sys: &mut S, t_e: f64) -> Result<(), Failure<S::Error>>;
    /// Whether the method steps onto breakpoints (adaptive methods; RK4 keeps its grid).
    const STEPS_ONTO_BREAKPOINTS: bool;
    /// f at the current point again, after the rhs changed there (a breakpoint).
    fn refresh<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), Failure<S::Error>>;
    fn t(&self) -> f64;
    fn x(&self) -> &[f64];
    fn t_prev(&self) -> f64;
    fn x_prev(&self) -> &[f64];
    fn interp(&self, t: f64, out: &mut [f64]);
    fn stats(&self) -> Stats;
}

impl Stepper for Dopri5 {
    const STEPS_ONTO_BREAKPOINTS: bool = true;
    fn refresh<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), Failure<S::Error>> {
        self.refresh_derivative(sys)
    }
    fn init<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<(), Failure<S::Error>> {
        Dopri5::init(self, sys, t0, x0, t_end)
    }
    fn step<S: OdeSystem>(&mut self, sys: &mut S, t_bound: f64) -> Result<(), Failure<S::Error>> {
        Dopri5::step(self, sys, t_bound)
    }
    fn truncate<S: OdeSystem>(&mut self, sys: &mut S, t_e: f64) -> Result<(), Failure<S::Error>> {
        self.truncate_last_step(sys, t_e)
    }
    fn t(&self) -> f64 {
        Dopri5::t(self)
    }
    fn x(&self) -> &[f64] {
        Dopri5::x(self)
    }
    fn t_prev(&self) -> f64 {
        Dopri5::t_prev(self)
    }
    fn x_prev(&self) -> &[f64] {
        Dopri5::x_prev(self)
    }
    fn interp(&self, t: f64, out: &mut [f64]) {
        self.dense_unchecked(t, out);
    }
    fn stats(&self) -> Stats {
        Dopri5::stats(self)
    }
}

impl Stepper for Radau5 {
    const STEPS_ONTO_BREAKPOINTS: bool = true;
    fn refresh<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), Failure<S::Error>> {
        self.refresh_derivative(sys)
    }
    fn init<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<(), Failure<S::Error>> {
        Radau5::init(self, sys, t0, x0, t_end)
    }
    fn step<S: OdeSystem>(&mut self, sys: &mut S, t_bound: f64) -> Result<(), Failure<S::Error>> {
        Radau5::step(self, sys, t_bound)
    }
    fn truncate<S: OdeSystem>(&mut self, sys: &mut S, t_e: f64) -> Result<(), Failure<S::Error>> {
        self.truncate_last_step(sys, t_e)
    }
    fn t(&self) -> f64 {
        Radau5::t(self)
    }
    fn x(&self) -> &[f64] {
        Radau5::x(self)
    }
    fn t_prev(&self) -> f64 {
        Radau5::t_prev(self)
    }
    fn x_prev(&self) -> &[f64] {
        Radau5::x_prev(self)
    }
    fn interp(&self, t: f64, out: &mut [f64]) {
        self.dense_unchecked(t, out);
    }
    fn stats(&self) -> Stats {
        Radau5::stats(self)
    }
}

/// RK4 on a fixed grid, keeping both ends of the last step for Hermite interpolation.
/// Each step costs 4 rhs evaluations: 3 stages plus f at the new point (reused as the next
/// step's first stage and as the interpolant's end slope).
#[derive(Debug, Clone)]
struct Rk4Stepper {
    rk: Rk4,
    dt: f64,
    t_origin: f64,
    k: u64,
    t: f64,
    t_prev: f64,
    x0: Vec<f64>,
    f0: Vec<f64>,
    x1: Vec<f64>,
    f1: Vec<f64>,
    stats: Stats,
}

impl Rk4Stepper {
    fn new(n: usize, dt: f64) -> Self {
        Self {
            rk: Rk4::new(n),
            dt,
            t_origin: 0.0,
            k: 0,
            t: 0.0,
            t_prev: 0.0,
            x0: vec![0.0; n],
            f0: vec![0.0; n],
            x1: vec![0.0; n],
            f1: vec![0.0; n],
            stats: Stats::default(),
        }
    }

    /// One step of size h from (t_prev, x0, f0) into (x1, f1).
    fn advance<S: OdeSystem>(&mut self, sys: &mut S, h: f64) -> Result<(), Failure<S::Error>> {
        self.rk
            .step_into(sys, self.t_prev, h, &self.x0, &self.f0, &mut self.x1)?;
        ode::eval_rhs(
            sys,
            self.t_prev + h,
            &self.x1,
            &mut self.f1,
            &mut self.stats,
        )
    }
}

impl Stepper for Rk4Stepper {
    const STEPS_ONTO_BREAKPOINTS: bool = false;
    fn refresh<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), Failure<S::Error>> {
        ode::eval_rhs(sys, self.t, &self.x1, &mut self.f1, &mut self.stats)
    }
    fn init<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        _t_end: f64,
    ) -> Result<(), Failure<S::Error>> {
        if sys.dim() != self.rk.dim() || x0.len() != self.rk.dim() {
            return Err(Failure::DimensionMismatch {
                expected: self.rk.dim(),
                got: x0.len(),
            });
        }
        self.t_origin = t0;
        self.k = 0;
        self.t = t0;
        self.t_prev = t0;
        self.x1.copy_from_slice(x0);
        self.x0.copy_from_slice(x0);
        ode::eval_rhs(sys, t0, x0, &mut self.f1, &mut self.stats)?;
        self.f0.copy_from_slice(&self.f1);
        Ok(())
    }

    fn step<S: OdeSystem>(&mut self, sys: &mut S, t_bound: f64) -> Result<(), Failure<S::Error>> {
        let mut t_next = self.t_origin + (self.k + 1) as f64 * self.dt;
        if t_next > t_bound - 1e-8 * self.dt {
            t_next = t_bound;
        }
        let (t_prev_saved, t_saved) = (self.t_prev, self.t);
        std::mem::swap(&mut self.x0, &mut self.x1);
        std::mem::swap(&mut self.f0, &mut self.f1);
        self.t_prev = self.t;
        if let Err(e) = self.advance(sys, t_next - self.t) {
            // Restore the last accepted point.
            std::mem::swap(&mut self.x0, &mut self.x1);
            std::mem::swap(&mut self.f0, &mut self.f1);
            self.t_prev = t_prev_saved;
            self.t = t_saved;
            return Err(e);
        }
        self.t = t_next;
        self.k += 1;
        Ok(())
    }

    fn truncate<S: OdeSystem>(&mut self, sys: &mut S, t_e: f64) -> Result<(), Failure<S::Error>> {
        if !(t_e >= self.t_prev && t_e <= self.t) {
            return Err(Failure::OutsideLastStep { t: t_e });
        }
        if t_e == self.t {
            return Ok(());
        }
        self.advance(sys, t_e - self.t_prev)?;
        self.t = t_e;
        Ok(())
    }

    fn t(&self) -> f64 {
        self.t
    }
    fn x(&self) -> &[f64] {
        &self.x1
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn x_prev(&self) -> &[f64] {
        &self.x0
    }
    fn interp(&self, t: f64, out: &mut [f64]) {
        Hermite {
            t0: self.t_prev,
            h: self.t - self.t_prev,
            x0: &self.x0,
            f0: &self.f0,
            x1: &self.x1,
            f1: &self.f1,
        }
        .eval(t, out);
    }
    fn stats(&self) -> Stats {
        let r = self.rk.stats();
        Stats {
            accepted: self.k,
            rejected: 0,
            rhs_evals: r.rhs_evals + self.stats.rhs_evals,
            ..Stats::default()
        }
    }
}

/// Integrate ẋ = f(t, x) from (t0, x0) to t_end, watching `events`; see
/// [`integrate_until_observed`].
///
/// # Errors
/// Invalid input ([`ConfigError`]); run-time failures are an [`Outcome::Failed`] instead.
pub fn integrate_until<S: OdeSystem>(
    system: &mut S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    events: &mut [Event<'_>],
    options: &IntegrateOptions,
) -> Result<Run<S::Error>, ConfigError> {
    integrate_until_observed(system, t0, x0, t_end, events, options, &mut ())
}

/// Integrate ẋ = f(t, x) from (t0, x0) to t_end (≥ t0), watching `events`, reporting to
/// `observer`.
///
/// After each accepted step every armed event is checked on the step's interpolant; the
/// earliest terminal crossing stops the integration there ([`Outcome::Event`]). Non-terminal
/// crossings, samples and step ends reach the observer in time order. Failures are returned
/// as [`Outcome::Failed`] with the last accepted point; nothing panics on user input.
///
/// Allocation: the method's workspace, one scratch vector and the event bookkeeping are
/// allocated once per call; the step loop itself does not allocate.
///
/// # Errors
/// Invalid input: options, time span, dimensions, non-finite x0, sampling.
pub fn integrate_until_observed<S: OdeSystem, O: Observer + ?Sized>(
    system: &mut S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    events: &mut [Event<'_>],
    options: &IntegrateOptions,
    observer: &mut O,
) -> Result<Run<S::Error>, ConfigError> {
    let n = system.dim();
    if x0.len() != n {
        return Err(DimensionMismatch {
            what: "x0",
            expected: n,
            got: x0.len(),
        }
        .into());
    }
    if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
        return Err(ConfigError::InvalidTimeSpan { t0, t_end });
    }
    if x0.iter().any(|v| !v.is_finite()) {
        return Err(ConfigError::NonFiniteInitialState);
    }
    let ev = &options.events;
    if !(ev.tol_t.is_finite() && ev.tol_t > 0.0) {
        return Err(ConfigError::InvalidOption {
            name: "events.tol_t",
            value: ev.tol_t,
        });
    }
    if ev.subintervals == 0 {
        return Err(ConfigError::InvalidOption {
            name: "events.subintervals",
            value: 0.0,
        });
    }
    match &options.sampling {
        Sampling::None => {}
        Sampling::Every(p) => {
            if !(p.is_finite() && *p > 0.0) {
                return Err(ConfigError::InvalidSampling(
                    "period must be finite and > 0",
                ));
            }
        }
        Sampling::At(ts) => {
            if ts
                .iter()
                .any(|t| !(t.is_finite() && *t >= t0 && *t <= t_end))
            {
                return Err(ConfigError::InvalidSampling(
                    "sample times must be finite and inside [t0, t_end]",
                ));
            }
            if ts.windows(2).any(|w| w[1] < w[0]) {
                return Err(ConfigError::InvalidSampling("sample times must be sorted"));
            }
        }
    }
    let run = match &options.method {
        Method::Rk4 { dt } => {
            if !(dt.is_finite() && *dt > 0.0) {
                return Err(ConfigError::InvalidOption {
                    name: "dt",
                    value: *dt,
                });
            }
            let mut st = Rk4Stepper::new(n, *dt);
            drive(&mut st, system, t0, x0, t_end, events, options, observer)
        }
        Method::Dopri5(o) => {
            let mut st = Dopri5::new(n, o.clone())?;
            drive(&mut st, system, t0, x0, t_end, events, options, observer)
        }
        Method::Radau5(o) => {
            let mut st = Radau5::new(n, o.clone())?;
            drive(&mut st, system, t0, x0, t_end, events, options, observer)
        }
    };
    // back to f(t, x) as a function of t alone (the caller may evaluate it afterwards)
    system.enter_piece(None);
    Ok(run)
}

/// Sample times in order.
struct Samples<'a> {
    sampling: &'a Sampling,
    t0: f64,
    t_end: f64,
    next: usize,
}

impl Samples<'_> {
    /// The next pending sample time, if any (grid points beyond t_end by round-off are
    /// clamped to t_end).
    fn peek(&self) -> Option<f64> {
        match self.sampling {
            Sampling::None => None,
            Sampling::Every(p) => {
                let t = self.t0 + self.next as f64 * p;
                let slack = 4.0 * f64::EPSILON * self.t_end.abs().max(1.0);
                if t <= self.t_end + slack {
                    Some(t.min(self.t_end))
                } else {
                    None
                }
            }
            Sampling::At(ts) => ts.get(self.next).copied(),
        }
    }

    /// Emit every pending sample with time ≤ `t_upto` from the interpolant.
    fn emit_upto<St: Stepper, O: Observer + ?Sized>(
        &mut self,
        t_upto: f64,
        st: &St,
        scratch: &mut [f64],
        observer: &mut O,
    ) {
        while let Some(ts) = self.peek() {
            if ts > t_upto {
                break;
            }
            st.interp(ts, scratch);
            observer.sample(ts, scratch);
            self.next += 1;
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn drive<St: Stepper, S: OdeSystem, O: Observer + ?Sized>(
    st: &mut St,
    sys: &mut S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    events: &mut [Event<'_>],
    options: &IntegrateOptions,
    observer: &mut O,
) -> Run<S::Error> {
    let n = x0.len();
    let mut g_evals = 0_u64;
    let finish = |st: &St, g_evals: u64, outcome: Outcome<S::Error>| {
        let mut stats = st.stats();
        stats.event_evals = g_evals;
        Run { outcome, stats }
    };
    let failed_at_start = |failure| Outcome::Failed {
        t: t0,
        x: x0.to_vec(),
        failure,
    };
    let pieces = options.breakpoints && St::STEPS_ONTO_BREAKPOINTS;
    // the end of the current piece: the next breakpoint before t_end, else t_end
    let piece_end = |sys: &S, t: f64| {
        sys.next_breakpoint(t)
            .filter(|b| *b > t && *b < t_end)
            .unwrap_or(t_end)
    };
    let mut bound = t_end;
    if pieces {
        sys.enter_piece(Some(t0));
        bound = piece_end(sys, t0);
    }
    if let Err(f) = st.init(sys, t0, x0, t_end) {
        return finish(st, g_evals, failed_at_start(f));
    }
    // Event bookkeeping, allocated once.
    let mut states: Vec<EventState> = Vec::with_capacity(events.len());
    for (index, e) in events.iter_mut().enumerate() {
        let g0 = e.eval(t0, x0);
        g_evals += 1;
        if !g0.is_finite() {
            let failure = Failure::NonFiniteEvent { index, t: t0 };
            return finish(st, g_evals, failed_at_start(failure));
        }
        states.push(EventState {
            armed: e.arms_at(t0, g0),
            g_prev: g0,
        });
    }
    let mut roots: Vec<(f64, usize)> = Vec::with_capacity(events.len());
    let mut scratch = vec![0.0; n];
    let mut samples = Samples {
        sampling: &options.sampling,
        t0,
        t_end,
        next: 0,
    };
    observer.step(t0, x0);
    samples.emit_upto(t0, st, &mut scratch, observer);
    let fail = |st: &St, failure| Outcome::Failed {
        t: st.t(),
        x: st.x().to_vec(),
        failure,
    };
    let mut steps = 0_u64;
    while st.t() < t_end {
        if steps >= options.max_steps {
            let o = fail(st, Failure::MaxSteps(steps));
            return finish(st, g_evals, o);
        }
        if let Err(f) = st.step(sys, bound) {
            let o = fail(st, f);
            return finish(st, g_evals, o);
        }
        steps += 1;
        if st.x().iter().any(|v| !v.is_finite()) {
            let o = Outcome::Failed {
                t: st.t_prev(),
                x: st.x_prev().to_vec(),
                failure: Failure::NonFiniteState,
            };
            return finish(st, g_evals, o);
        }
        let (ta, tb) = (st.t_prev(), st.t());
        roots.clear();
        {
            let interp = |t: f64, out: &mut [f64]| st.interp(t, out);
            for (index, (e, s)) in events.iter_mut().zip(states.iter_mut()).enumerate() {
                match check_step(
                    e,
                    s,
                    ta,
                    tb,
                    st.x(),
                    &interp,
                    &mut scratch,
                    &options.events,
                    &mut g_evals,
                ) {
                    Ok(Some(tr)) => roots.push((tr, index)),
                    Ok(None) => {}
                    Err(err) => {
                        let failure = match err {
                            CheckError::NonFinite { t } => Failure::NonFiniteEvent { index, t },
                            CheckError::Root(reason) => Failure::EventLocation { index, reason },
                        };
                        let o = fail(st, failure);
                        return finish(st, g_evals, o);
                    }
                }
            }
        }
        roots.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(tr, index) in &roots {
            samples.emit_upto(tr, st, &mut scratch, observer);
            if events[index].terminal {
                let outcome = if options.refine_event_state {
                    match st.truncate(sys, tr) {
                        Ok(()) => {
                            sys.accepted_step(st.t_prev(), tr, st.x(), &|t, out| {
                                st.interp(t, out);
                            });
                            Outcome::Event {
                                index,
                                t: tr,
                                x: st.x().to_vec(),
                            }
                        }
                        Err(f) => Outcome::Failed {
                            t: st.t_prev(),
                            x: st.x_prev().to_vec(),
                            failure: f,
                        },
                    }
                } else {
                    st.interp(tr, &mut scratch);
                    sys.accepted_step(ta, tr, &scratch, &|t, out| st.interp(t, out));
                    Outcome::Event {
                        index,
                        t: tr,
                        x: scratch.clone(),
                    }
                };
                return finish(st, g_evals, outcome);
            }
            st.interp(tr, &mut scratch);
            observer.event(index, tr, &scratch);
        }
        samples.emit_upto(tb, st, &mut scratch, observer);
        sys.accepted_step(ta, tb, st.x(), &|t, out| st.interp(t, out));
        observer.step(tb, st.x());
        if pieces && tb >= bound && bound < t_end {
            // on a breakpoint: the next piece's rhs from here, the method's state kept
            sys.enter_piece(Some(tb));
            if let Err(f) = st.refresh(sys) {
                let o = fail(st, f);
                return finish(st, g_evals, o);
            }
            bound = piece_end(sys, tb);
        }
    }
    let o = Outcome::Reached {
        t: st.t(),
        x: st.x().to_vec(),
    };
    finish(st, g_evals, o)
}
