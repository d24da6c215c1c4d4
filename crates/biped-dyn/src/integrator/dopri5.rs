//! Dormand–Prince 5(4) ("DOPRI5") with FSAL, PI step-size control and dense output.
//!
//! References: Dormand & Prince (1980), *J. Comput. Appl. Math.* 6; Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed.: §II.4 (automatic step-size control,
//! the error norm and the initial step `hinit`), §II.5 (the DOPRI5 tableau, Table 5.2),
//! §II.6 (dense output: the 4th-order continuous extension, coefficients `d` of Hairer's
//! `dopri5.f` / `contd5`), and §IV.2 for the PI (Gustafsson) controller with β = 0.04 as in
//! `dopri5.f`.
//!
//! - Error norm (Hairer eq. II.4.11): err = sqrt(1/n Σ (eᵢ / scᵢ)²) with
//!   scᵢ = atolᵢ + rtol · max(|x₀ᵢ|, |x₁ᵢ|); a step is accepted when err ≤ 1.
//! - New step: h_new = h · min(fac_max, max(fac_min, safety · err^(−α) · err_old^β)),
//!   α = 1/5 − 0.75 β; after a rejection the step is not allowed to grow.
//! - The step-size floor is max(h_min, 16 ε |t|); a proposal below it ends the integration
//!   with [`Failure::StepSizeUnderflow`].
//! - Dense output: x(t_old + θh) = r₁ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ) r₅))), a 4th-order
//!   interpolant (local error O(h⁵), against O(h⁶) for the 5th-order step end point) that
//!   matches x and ẋ at both ends of the step. Valid on the last accepted step only.
//!
//! Storage (allocated once in [`Dopri5::new`], n = dimension): the state, nine stage/scratch
//! vectors and the 5n dense-output coefficients; [`Dopri5::step`] never allocates. The state
//! passed to [`Dopri5::init`] is copied; [`Dopri5::x`] is the integrator's own state.

use super::ode::{OdeSystem, eval_rhs};
use super::{ConfigError, DimensionMismatch, Failure, Stats};

// Tableau (Hairer, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer, dopri5.f).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Absolute tolerance: one value for all components or one per component.
#[derive(Debug, Clone, PartialEq)]
pub enum Atol {
    /// The same absolute tolerance for every component.
    Scalar(f64),
    /// One absolute tolerance per component (length n).
    PerComponent(Vec<f64>),
}

impl Atol {
    /// Checks that every value is finite and ≥ 0 and that a per-component tolerance has
    /// length `n` (the check every method's options share).
    ///
    /// # Errors
    /// [`ConfigError::InvalidOption`] naming `atol`, or a length mismatch.
    pub fn validate(&self, n: usize) -> Result<(), ConfigError> {
        let bad = |value: f64| ConfigError::InvalidOption {
            name: "atol",
            value,
        };
        match self {
            Atol::Scalar(a) => {
                if !(a.is_finite() && *a >= 0.0) {
                    return Err(bad(*a));
                }
            }
            Atol::PerComponent(v) => {
                if v.len() != n {
                    return Err(ConfigError::DimensionMismatch(DimensionMismatch {
                        what: "atol",
                        expected: n,
                        got: v.len(),
                    }));
                }
                if let Some(a) = v.iter().find(|a| !(a.is_finite() && **a >= 0.0)) {
                    return Err(bad(*a));
                }
            }
        }
        Ok(())
    }
}

/// Settings of [`Dopri5`]. `Default` gives rtol = 1e-8, atol = 1e-10 and Hairer's controller
/// constants.
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (> 0; values below 1e-14 are refused as unreachable in f64).
    pub rtol: f64,
    /// Absolute tolerance (every value ≥ 0, and > 0 where a component can pass through 0).
    pub atol: Atol,
    /// Largest step (> 0, may be infinite).
    pub h_max: f64,
    /// Smallest admissible step (≥ 0); below it the integration fails. The effective floor is
    /// max(h_min, 16 ε |t|).
    pub h_min: f64,
    /// First step; `None` uses Hairer's `hinit` heuristic (one extra rhs evaluation).
    pub h_init: Option<f64>,
    /// Safety factor of the controller, in (0, 1). Hairer: 0.9.
    pub safety: f64,
    /// Smallest step ratio h_new/h, in (0, 1). Hairer: 0.2.
    pub fac_min: f64,
    /// Largest step ratio h_new/h, > 1. Hairer: 10.
    pub fac_max: f64,
    /// PI stabilisation exponent β in [0, 0.1]. Hairer: 0.04 (0 = classical I controller).
    pub beta: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: Atol::Scalar(1e-10),
            h_max: f64::INFINITY,
            h_min: 0.0,
            h_init: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }
}

impl Dopri5Options {
    /// Default options with the given relative and (scalar) absolute tolerance.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol: Atol::Scalar(atol),
            ..Self::default()
        }
    }

    /// Check every setting for dimension `n`.
    ///
    /// # Errors
    /// The first invalid setting found.
    pub fn validate(&self, n: usize) -> Result<(), ConfigError> {
        let bad = |name: &'static str, value: f64| Err(ConfigError::InvalidOption { name, value });
        if !(self.rtol.is_finite() && self.rtol >= 1e-14) {
            return bad("rtol", self.rtol);
        }
        self.atol.validate(n)?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", self.h_max);
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0 && self.h_min < self.h_max) {
            return bad("h_min", self.h_min);
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init", h);
            }
        }
        if !(self.safety > 0.0 && self.safety < 1.0) {
            return bad("safety", self.safety);
        }
        if !(self.fac_min > 0.0 && self.fac_min < 1.0) {
            return bad("fac_min", self.fac_min);
        }
        if !(self.fac_max > 1.0 && self.fac_max.is_finite()) {
            return bad("fac_max", self.fac_max);
        }
        if !(0.0..=0.1).contains(&self.beta) {
            return bad("beta", self.beta);
        }
        Ok(())
    }
}

/// Stage and scratch vectors (each length n).
#[derive(Debug, Clone)]
struct Stages {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    k7: Vec<f64>,
    ytmp: Vec<f64>,
    ynew: Vec<f64>,
}

impl Stages {
    fn new(n: usize) -> Self {
        Self {
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            k5: vec![0.0; n],
            k6: vec![0.0; n],
            k7: vec![0.0; n],
            ytmp: vec![0.0; n],
            ynew: vec![0.0; n],
        }
    }

    /// One trial step of size h from (t, y) with k1 = f(t, y): fills k2..k7 and ynew
    /// (k7 = f(t + h, ynew), six evaluations).
    fn attempt<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        stats: &mut Stats,
        t: f64,
        h: f64,
        y: &[f64],
        k1: &[f64],
    ) -> Result<(), Failure<S::Error>> {
        let n = y.len();
        let st = self;
        for i in 0..n {
            st.ytmp[i] = y[i] + h * A21 * k1[i];
        }
        eval_rhs(sys, t + C2 * h, &st.ytmp, &mut st.k2, stats)?;
        for i in 0..n {
            st.ytmp[i] = y[i] + h * (A31 * k1[i] + A32 * st.k2[i]);
        }
        eval_rhs(sys, t + C3 * h, &st.ytmp, &mut st.k3, stats)?;
        for i in 0..n {
            st.ytmp[i] = y[i] + h * (A41 * k1[i] + A42 * st.k2[i] + A43 * st.k3[i]);
        }
        eval_rhs(sys, t + C4 * h, &st.ytmp, &mut st.k4, stats)?;
        for i in 0..n {
            st.ytmp[i] =
                y[i] + h * (A51 * k1[i] + A52 * st.k2[i] + A53 * st.k3[i] + A54 * st.k4[i]);
        }
        eval_rhs(sys, t + C5 * h, &st.ytmp, &mut st.k5, stats)?;
        for i in 0..n {
            st.ytmp[i] = y[i]
                + h * (A61 * k1[i]
                    + A62 * st.k2[i]
                    + A63 * st.k3[i]
                    + A64 * st.k4[i]
                    + A65 * st.k5[i]);
        }
        eval_rhs(sys, t + h, &st.ytmp, &mut st.k6, stats)?;
        for i in 0..n {
            st.ynew[i] = y[i]
                + h * (A71 * k1[i]
                    + A73 * st.k3[i]
                    + A74 * st.k4[i]
                    + A75 * st.k5[i]
                    + A76 * st.k6[i]);
        }
        eval_rhs(sys, t + h, &st.ynew, &mut st.k7, stats)?;
        Ok(())
    }
}

/// The DOPRI5 integrator: state, workspace, controller memory and statistics.
///
/// Usage: [`Dopri5::init`] once per initial value, then [`Dopri5::step`] repeatedly; after
/// each accepted step [`Dopri5::dense`] evaluates the solution anywhere in
/// [[`Dopri5::t_prev`], [`Dopri5::t`]]. The high-level driver
/// [`integrate_until`](super::integrate_until) does this, plus events and sampling.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    n: usize,
    opts: Dopri5Options,
    /// Current state x(t).
    y: Vec<f64>,
    /// f(t, y) (FSAL: the last stage of the previous step).
    k1: Vec<f64>,
    /// f at the start of the last accepted step (kept for [`Dopri5::truncate_last_step`]).
    f_old: Vec<f64>,
    st: Stages,
    /// Dense-output coefficients r₁..r₅, each length n, stored one after the other.
    rcont: Vec<f64>,
    t: f64,
    t_old: f64,
    h_last: f64,
    h: f64,
    fac_old: f64,
    last_rejected: bool,
    initialized: bool,
    stats: Stats,
}

impl Dopri5 {
    /// A DOPRI5 integrator for dimension `n`.
    ///
    /// # Errors
    /// An invalid option (see [`Dopri5Options::validate`]).
    pub fn new(n: usize, opts: Dopri5Options) -> Result<Self, ConfigError> {
        opts.validate(n)?;
        Ok(Self {
            n,
            opts,
            y: vec![0.0; n],
            k1: vec![0.0; n],
            f_old: vec![0.0; n],
            st: Stages::new(n),
            rcont: vec![0.0; 5 * n],
            t: 0.0,
            t_old: 0.0,
            h_last: 0.0,
            h: 0.0,
            fac_old: 1e-4,
            last_rejected: false,
            initialized: false,
            stats: Stats::default(),
        })
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The options in use.
    pub fn options(&self) -> &Dopri5Options {
        &self.opts
    }

    /// Current time (end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state x(t) (length n).
    pub fn x(&self) -> &[f64] {
        &self.y
    }

    /// Start of the last accepted step (equals [`Dopri5::t`] right after `init`).
    pub fn t_prev(&self) -> f64 {
        self.t_old
    }

    /// State at [`Dopri5::t_prev`] (length n).
    pub fn x_prev(&self) -> &[f64] {
        &self.rcont[..self.n]
    }

    /// Derivative f(t, x) at the current point (length n).
    pub fn dx(&self) -> &[f64] {
        &self.k1
    }

    /// The step size the controller proposes next.
    pub fn h_next(&self) -> f64 {
        self.h
    }

    /// Statistics since construction (accepted, rejected, rhs evaluations).
    pub fn stats(&self) -> Stats {
        self.stats
    }

    fn sc(&self, i: usize, a: f64, b: f64) -> f64 {
        let atol = match &self.opts.atol {
            Atol::Scalar(v) => *v,
            Atol::PerComponent(v) => v.get(i).copied().unwrap_or(0.0),
        };
        atol + self.opts.rtol * a.abs().max(b.abs())
    }

    /// Start an integration at (t0, x0) heading towards `t_end` (> t0; used to bound the
    /// first step). Evaluates f(t0, x0) and, without `h_init`, one more rhs for `hinit`.
    ///
    /// # Errors
    /// Length mismatch, non-finite input, a failing or non-finite rhs.
    pub fn init<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
    ) -> Result<(), Failure<S::Error>> {
        if sys.dim() != self.n || x0.len() != self.n {
            return Err(Failure::DimensionMismatch {
                expected: self.n,
                got: if sys.dim() == self.n {
                    x0.len()
                } else {
                    sys.dim()
                },
            });
        }
        if !t0.is_finite() || x0.iter().any(|v| !v.is_finite()) {
            return Err(Failure::NonFiniteState);
        }
        self.initialized = false;
        self.y.copy_from_slice(x0);
        self.t = t0;
        self.t_old = t0;
        self.h_last = 0.0;
        self.fac_old = 1e-4;
        self.last_rejected = false;
        // Degenerate dense output (constant x0) until the first step.
        self.rcont.fill(0.0);
        self.rcont[..self.n].copy_from_slice(x0);
        eval_rhs(sys, t0, x0, &mut self.k1, &mut self.stats)?;
        self.f_old.copy_from_slice(&self.k1);
        let span = (t_end - t0).abs();
        let h_max = self
            .opts
            .h_max
            .min(if span > 0.0 { span } else { f64::INFINITY });
        self.h = match self.opts.h_init {
            Some(h) => h.min(h_max),
            None => self.hinit(sys, h_max)?,
        };
        self.initialized = true;
        Ok(())
    }

    /// Hairer's initial step heuristic (dopri5.f `hinit`, order 5).
    fn hinit<S: OdeSystem>(&mut self, sys: &mut S, h_max: f64) -> Result<f64, Failure<S::Error>> {
        let n = self.n;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..n {
            let sk = self.sc(i, self.y[i], 0.0);
            dnf += (self.k1[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(h_max);
        for i in 0..n {
            self.st.ytmp[i] = self.y[i] + h * self.k1[i];
        }
        eval_rhs(
            sys,
            self.t + h,
            &self.st.ytmp,
            &mut self.st.k2,
            &mut self.stats,
        )?;
        let mut der2 = 0.0;
        for i in 0..n {
            let sk = self.sc(i, self.y[i], 0.0);
            der2 += ((self.st.k2[i] - self.k1[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            1e-6_f64.max(h * 1e-3)
        } else {
            (0.01 / der12).powf(0.2)
        };
        Ok((100.0 * h).min(h1).min(h_max))
    }

    /// Take one accepted step towards `t_bound` (> t), never past it; the last step is
    /// stretched or shortened to land exactly on `t_bound`. Rejected trials are retried with
    /// a smaller step inside this call.
    ///
    /// # Errors
    /// Not initialised ([`Failure::NotInitialized`]), `t_bound` not after t
    /// ([`Failure::BoundNotAhead`]), step-size underflow, a failing or
    /// non-finite rhs, a non-finite new state. On error the integrator keeps the last accepted
    /// state ([`Dopri5::t`], [`Dopri5::x`]).
    pub fn step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t_bound: f64,
    ) -> Result<(), Failure<S::Error>> {
        if !self.initialized {
            return Err(Failure::NotInitialized);
        }
        if sys.dim() != self.n {
            return Err(Failure::DimensionMismatch {
                expected: self.n,
                got: sys.dim(),
            });
        }
        if t_bound.is_nan() || t_bound <= self.t {
            return Err(Failure::BoundNotAhead { t_bound });
        }
        let n = self.n;
        let expo1 = 0.2 - self.opts.beta * 0.75;
        let facc1 = 1.0 / self.opts.fac_min;
        let facc2 = 1.0 / self.opts.fac_max;
        let safe = self.opts.safety;
        loop {
            let floor = self.opts.h_min.max(16.0 * f64::EPSILON * self.t.abs());
            if self.h.is_nan() || self.h < floor || self.h == 0.0 {
                return Err(Failure::StepSizeUnderflow { h: self.h });
            }
            let remaining = t_bound - self.t;
            let (h, last) = if self.t + 1.01 * self.h >= t_bound {
                (remaining, true)
            } else {
                (self.h, false)
            };
            let t = self.t;
            self.st
                .attempt(sys, &mut self.stats, t, h, &self.y, &self.k1)?;
            let mut err = 0.0;
            for i in 0..n {
                let e = h
                    * (E1 * self.k1[i]
                        + E3 * self.st.k3[i]
                        + E4 * self.st.k4[i]
                        + E5 * self.st.k5[i]
                        + E6 * self.st.k6[i]
                        + E7 * self.st.k7[i]);
                let sk = self.sc(i, self.y[i], self.st.ynew[i]);
                err += (e / sk).powi(2);
            }
            let err = (err / n.max(1) as f64).sqrt();
            if !err.is_finite() {
                return Err(Failure::NonFiniteState);
            }
            let fac11 = err.powf(expo1);
            let fac = (fac11 / self.fac_old.powf(self.opts.beta) / safe).clamp(facc2, facc1);
            let mut h_new = h / fac;
            if err <= 1.0 {
                self.fac_old = err.max(1e-4);
                self.stats.accepted += 1;
                h_new = h_new.min(self.opts.h_max);
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.last_rejected = false;
                self.accept(h);
                self.t = if last { t_bound } else { t + h };
                // A step only shortened to hit t_bound keeps the larger earlier proposal,
                // unless the controller asks for an even smaller step.
                self.h = if last && h < self.h && h_new >= h {
                    h_new.max(self.h)
                } else {
                    h_new
                };
                return Ok(());
            }
            self.stats.rejected += 1;
            self.last_rejected = true;
            self.h = h / facc1.min(fac11 / safe);
        }
    }

    /// Fill the dense-output coefficients for the accepted trial of size h and make its end
    /// the current point (buffer swaps, no copies of the state).
    fn accept(&mut self, h: f64) {
        let n = self.n;
        let st = &self.st;
        let (r0, rest) = self.rcont.split_at_mut(n);
        for i in 0..n {
            let y0 = self.y[i];
            let ydiff = st.ynew[i] - y0;
            let bspl = h * self.k1[i] - ydiff;
            r0[i] = y0;
            rest[i] = ydiff;
            rest[n + i] = bspl;
            rest[2 * n + i] = ydiff - h * st.k7[i] - bspl;
            rest[3 * n + i] = h
                * (D1 * self.k1[i]
                    + D3 * st.k3[i]
                    + D4 * st.k4[i]
                    + D5 * st.k5[i]
                    + D6 * st.k6[i]
                    + D7 * st.k7[i]);
        }
        std::mem::swap(&mut self.y, &mut self.st.ynew);
        std::mem::swap(&mut self.f_old, &mut self.k1);
        std::mem::swap(&mut self.k1, &mut self.st.k7);
        self.t_old = self.t;
        self.h_last = h;
    }

    /// Re-evaluates f at the current point into the FSAL slot (one evaluation) after the
    /// system's rhs changed there (a breakpoint, [`OdeSystem::enter_piece`]); the step-size
    /// proposal, the controller's memory and the last step's dense output are kept.
    ///
    /// # Errors
    /// Not initialised, a failing or non-finite rhs.
    pub fn refresh_derivative<S: OdeSystem>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), Failure<S::Error>> {
        if !self.initialized {
            return Err(Failure::NotInitialized);
        }
        eval_rhs(sys, self.t, &self.y, &mut self.k1, &mut self.stats)
    }

    /// Redo the last accepted step so that it ends at `t_e` ∈ [t_prev, t] (e.g. at a
    /// terminal event): one DOPRI5 step from (t_prev, x_prev) of size t_e − t_prev, so the
    /// new state has full step accuracy instead of the dense output's. Six rhs evaluations;
    /// the dense output then covers [t_prev, t_e]. The step-size proposal is kept.
    ///
    /// # Errors
    /// `t_e` outside the last step ([`Failure::OutsideLastStep`]), a failing or non-finite rhs.
    pub fn truncate_last_step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t_e: f64,
    ) -> Result<(), Failure<S::Error>> {
        if !self.initialized {
            return Err(Failure::NotInitialized);
        }
        if !(t_e >= self.t_old && t_e <= self.t) {
            return Err(Failure::OutsideLastStep { t: t_e });
        }
        if t_e == self.t {
            return Ok(());
        }
        let n = self.n;
        let h = t_e - self.t_old;
        let t_old = self.t_old;
        self.st.attempt(
            sys,
            &mut self.stats,
            t_old,
            h,
            &self.rcont[..n],
            &self.f_old,
        )?;
        // Reuse `accept`: it expects y = step start and k1 = f at the step start.
        self.y.copy_from_slice(&self.rcont[..n]);
        self.k1.copy_from_slice(&self.f_old);
        self.t = t_old;
        self.accept(h);
        self.t = t_e;
        Ok(())
    }

    /// Evaluate the dense output of the last accepted step at `t` into `out` (length n).
    /// Exact at both step ends; 4th-order accurate inside. Outside [t_prev, t] it
    /// extrapolates (not recommended).
    ///
    /// # Errors
    /// `out` of the wrong length.
    pub fn dense(&self, t: f64, out: &mut [f64]) -> Result<(), DimensionMismatch> {
        if out.len() != self.n {
            return Err(DimensionMismatch {
                what: "dense output buffer",
                expected: self.n,
                got: out.len(),
            });
        }
        self.dense_unchecked(t, out);
        Ok(())
    }

    /// Dense output without the length check (zips, so it cannot panic).
    pub(crate) fn dense_unchecked(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        if t == self.t {
            for (o, &v) in out.iter_mut().zip(&self.y) {
                *o = v;
            }
            return;
        }
        let th = if self.h_last == 0.0 {
            0.0
        } else {
            (t - self.t_old) / self.h_last
        };
        let th1 = 1.0 - th;
        let r = &self.rcont;
        for (i, o) in out.iter_mut().enumerate().take(n) {
            *o = r[i]
                + th * (r[n + i] + th1 * (r[2 * n + i] + th * (r[3 * n + i] + th1 * r[4 * n + i])));
        }
    }
}
