//! Radau IIA of order 5 ("RADAU5") with simplified Newton iteration, Jacobian reuse, step-size
//! control and the collocation polynomial as dense output: an L-stable implicit method for
//! stiff systems.
//!
//! Reference: Hairer & Wanner, *Solving Ordinary Differential Equations II* (2nd ed., Springer
//! 1996), §IV.5 (the three-stage Radau IIA method, c = ((4 − √6)/10, (4 + √6)/10, 1)), §IV.8
//! (implementation: the transformation T⁻¹A⁻¹T = diag(γ, α ± iβ) that splits the 3n×3n Newton
//! system into one real and one complex n×n system; the Newton starting values from the last
//! collocation polynomial; the convergence rate θ and the stopping criterion; the error
//! estimate (IV.8.19)–(IV.8.20) with its extra evaluation after a rejection; the
//! predictive (Gustafsson) step-size controller), and the constants of Hairer's `radau5.f`.
//!
//! One step of size h from (t, y) solves, for the stage increments Z = (z₁, z₂, z₃),
//! Z = h (A ⊗ I) F(Z), F(Z)ᵢ = f(t + cᵢh, y + zᵢ), y_new = y + z₃ (stiffly accurate),
//! by the simplified Newton iteration with the Jacobian J at some earlier point:
//!   (γ/h · I − J) Δw₁ = …,   ((α + iβ)/h · I − J) (Δw₂ + iΔw₃) = …   (W = (T⁻¹ ⊗ I) Z).
//! The Jacobian comes from [`FdJacobian`] (n evaluations) and is kept while the iteration
//! contracts fast (θ ≤ `jacobian_reuse_theta`). When it is not, only the system's fast
//! columns ([`OdeSystem::fast_jacobian_columns`], e.g. 9 of the closed loop's 31) are
//! evaluated anew at the next step start; the whole Jacobian is evaluated at the start and
//! when the Newton iteration fails with a Jacobian that is not entirely current (first
//! the fast columns, then everything: simplified Newton converges to the same stages with
//! any Jacobian that lets it converge, so this changes only its speed; the error estimate's
//! filter (γ/h · I − J)⁻¹ uses the same J, as in radau5.f with a reused Jacobian). The two
//! LU factorisations (partial pivoting, [`RealLu`], [`ComplexLu`]) are redone whenever h
//! changes, except that a step-size change by a factor in [1, 1.2] with a reusable Jacobian
//! is not taken, so that nothing is refactorised.
//!
//! - Error norm: err = ‖(γ/h · I − J)⁻¹ (f(t, y) + (e₁z₁ + e₂z₂ + e₃z₃)/h)‖ (RMS, scaled by
//!   scᵢ = atolᵢ′ + rtol′ |yᵢ|), accepted when err < 1. As in `radau5.f` the user's tolerances
//!   are mapped to rtol′ = 0.1 rtol^(2/3), atol′ = rtol′ · atol/rtol, so that rtol means
//!   about the same accuracy as for DOPRI5.
//! - Dense output: the collocation polynomial u(t_old + θh) of degree 3 through y(t_old) and
//!   the three stage values (stage order 3: local error O(h⁴) inside the step, exact at both
//!   ends). Valid on the last accepted step.
//! - Failures: a step-size proposal below max(h_min, 16 ε |t|) ends the integration with
//!   [`Failure::StepSizeUnderflow`] — this is how a diverging Newton iteration or a singular
//!   iteration matrix that persists under step reduction is reported.
//!
//! Storage: vectors, the n×n Jacobian and the storage of both factorisations are allocated
//! once in [`Radau5::new`]; the step does not allocate.

#![allow(
    clippy::excessive_precision,
    reason = "the transformation matrices are radau5.f's 20-digit constants, as printed there"
)]

use nalgebra::DMatrix;

use super::dense_lu::{ComplexLu, RealLu};

use super::dopri5::Atol;
use super::jacobian::FdJacobian;
use super::ode::{OdeSystem, eval_rhs};
use super::{ConfigError, DimensionMismatch, Failure, Stats};

const SQ6: f64 = 2.449_489_742_783_178;
const C1: f64 = (4.0 - SQ6) / 10.0;
const C2: f64 = (4.0 + SQ6) / 10.0;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
// Error-estimate weights (radau5.f DD1..DD3).
const DD1: f64 = -(13.0 + 7.0 * SQ6) / 3.0;
const DD2: f64 = (-13.0 + 7.0 * SQ6) / 3.0;
const DD3: f64 = -1.0 / 3.0;
// T and T⁻¹ (radau5.f; T32 = 1, T33 = 0).
const T11: f64 = 9.123_239_487_089_294_279_2e-2;
const T12: f64 = -0.141_255_295_020_954_208_43;
const T13: f64 = -3.002_919_410_514_742_449_2e-2;
const T21: f64 = 0.241_717_932_707_107_018_96;
const T22: f64 = 0.204_129_352_293_799_931_99;
const T23: f64 = 0.382_942_112_757_261_937_79;
const T31: f64 = 0.966_048_182_615_092_936_19;
const TI11: f64 = 4.325_579_890_063_155_351_0;
const TI12: f64 = 0.339_199_251_815_809_869_54;
const TI13: f64 = 0.541_770_539_935_874_871_19;
const TI21: f64 = -4.178_718_591_551_904_727_3;
const TI22: f64 = -0.327_682_820_761_062_387_08;
const TI23: f64 = 0.476_623_554_500_550_451_96;
const TI31: f64 = -0.502_872_634_945_786_875_95;
const TI32: f64 = 2.571_926_949_855_605_429_2;
const TI33: f64 = -0.596_039_204_828_224_924_97;

/// The eigenvalues of A⁻¹: γ (real) and α ± iβ (radau5.f U1, ALPH, BETA).
fn eigenvalues() -> (f64, f64, f64) {
    let c81 = 81.0_f64.cbrt();
    let c9 = 9.0_f64.cbrt();
    let u1 = (6.0 + c81 - c9) / 30.0;
    let alph = (12.0 - c81 + c9) / 60.0;
    let beta = (c81 + c9) * 3.0_f64.sqrt() / 60.0;
    let cno = alph * alph + beta * beta;
    (1.0 / u1, alph / cno, beta / cno)
}

/// Settings of [`Radau5`]. `Default` gives rtol = 1e-8, atol = 1e-10 and the constants of
/// `radau5.f`, except the three Newton settings tuned on the closed loop (see below).
#[derive(Debug, Clone, PartialEq)]
pub struct Radau5Options {
    /// Relative tolerance (in [1e-14, 1)).
    pub rtol: f64,
    /// Absolute tolerance (every value ≥ 0, and > 0 where a component can pass through 0).
    pub atol: Atol,
    /// Largest step (> 0, may be infinite).
    pub h_max: f64,
    /// Smallest admissible step (≥ 0); the effective floor is max(h_min, 16 ε |t|).
    pub h_min: f64,
    /// First step (> 0). Hairer: 1e-6 (the controller grows it by up to 8× per step).
    pub h_init: f64,
    /// Safety factor of the controller, in (0, 1). Hairer: 0.9.
    pub safety: f64,
    /// Smallest step ratio h_new/h, in (0, 1). Hairer: 0.2.
    pub fac_min: f64,
    /// Largest step ratio h_new/h, > 1. Hairer: 8.
    pub fac_max: f64,
    /// Newton iterations per step before the step is retried with h/2 (≥ 1). Default 10
    /// (Hairer: 7); it also relaxes the early "too slow" test, which on the ARC closed loop
    /// rejected one step in four (docs/work-precision.md).
    pub max_newton: u32,
    /// Keep the Jacobian for the next step when the last iteration's contraction rate θ is at
    /// most this (in (0, 1)). Default 0.1, Hairer's value for expensive Jacobians (his
    /// default is 0.001): a finite-difference Jacobian costs n rhs evaluations.
    pub jacobian_reuse_theta: f64,
    /// Use the predictive (Gustafsson) step-size controller (default true), else the classic
    /// one.
    pub predictive: bool,
    /// Stopping tolerance of the Newton iteration on the scaled increment, in (0, 1): the
    /// iteration stops when its estimated remaining error is below this fraction of the local
    /// error tolerance. Default `Some(0.03)` (3 %), the largest value radau5.f uses (its
    /// default max(10 ε / rtol′, min(0.03, √rtol′)), 6.8e-4 at rtol 1e-8, is what `None`
    /// gives): on the ARC closed loop it saves a third of the Newton iterations with the same
    /// accuracy against the tight reference (docs/work-precision.md).
    pub newton_tol: Option<f64>,
}

impl Default for Radau5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: Atol::Scalar(1e-10),
            h_max: f64::INFINITY,
            h_min: 0.0,
            h_init: 1e-6,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 8.0,
            max_newton: 10,
            jacobian_reuse_theta: 0.1,
            predictive: true,
            newton_tol: Some(0.03),
        }
    }
}

impl Radau5Options {
    /// Default options with the given relative and (scalar) absolute tolerance.
    #[must_use]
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
        if !(self.rtol >= 1e-14 && self.rtol < 1.0) {
            return bad("rtol", self.rtol);
        }
        self.atol.validate(n)?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", self.h_max);
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0 && self.h_min < self.h_max) {
            return bad("h_min", self.h_min);
        }
        if !(self.h_init.is_finite() && self.h_init > 0.0) {
            return bad("h_init", self.h_init);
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
        if self.max_newton == 0 {
            return bad("max_newton", 0.0);
        }
        if !(self.jacobian_reuse_theta > 0.0 && self.jacobian_reuse_theta < 1.0) {
            return bad("jacobian_reuse_theta", self.jacobian_reuse_theta);
        }
        if let Some(tol) = self.newton_tol {
            if !(tol > 0.0 && tol < 1.0) {
                return bad("newton_tol", tol);
            }
        }
        Ok(())
    }
}

/// How much of the Jacobian is evaluated at the current point, or wanted there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Freshness {
    /// Nothing (the Jacobian is from an earlier point, or not wanted anew).
    Stale,
    /// The system's fast columns.
    Fast,
    /// Every column.
    Full,
}

impl Freshness {
    /// What to evaluate after a Newton failure with this much evaluated at the point: the
    /// next level (nothing more once the whole Jacobian is current).
    fn next(self) -> Self {
        match self {
            Self::Stale => Self::Fast,
            Self::Fast => Self::Full,
            Self::Full => Self::Stale,
        }
    }
}

/// How a Newton iteration ended.
enum Newton {
    /// Converged after this many iterations.
    Converged(u32),
    /// Too slow or diverging: retry with h · factor.
    Retry(f64),
}

/// The Radau IIA(5) integrator: state, Jacobian, factorisations, Newton memory, statistics.
///
/// Usage as for [`Dopri5`](super::Dopri5): [`Radau5::init`], then [`Radau5::step`]; after each
/// accepted step [`Radau5::dense`] evaluates the collocation polynomial anywhere in
/// [[`Radau5::t_prev`], [`Radau5::t`]]. The driver [`integrate_until`](super::integrate_until)
/// does this, plus events and sampling.
#[derive(Debug, Clone)]
pub struct Radau5 {
    n: usize,
    opts: Radau5Options,
    /// Transformed tolerances rtol′, atol′ (per component).
    rtol: f64,
    atol: Vec<f64>,
    /// Newton stopping tolerance (radau5.f FNEWT).
    fnewt: f64,
    gamma: f64,
    alpha: f64,
    beta: f64,
    t: f64,
    y: Vec<f64>,
    /// f(t, y).
    f_y: Vec<f64>,
    t_prev: f64,
    y_prev: Vec<f64>,
    f_prev: Vec<f64>,
    /// Collocation polynomial of the last accepted step [t_prev, t] (radau5.f CONT):
    /// u(t + s h_last) = c₀ + s (c₁ + (s − c₂ + 1)(c₂ + (s − c₁ + 1) c₃)), s ∈ [−1, 0].
    cont: [Vec<f64>; 4],
    h_last: f64,
    /// Proposed next step.
    h: f64,
    jac: DMatrix<f64>,
    /// How much of the Jacobian was evaluated at the current (t, y).
    jac_fresh: Freshness,
    /// How much of it the next attempt wants evaluated at (t, y).
    jac_wanted: Freshness,
    fd: FdJacobian,
    /// A full Jacobian was evaluated since `init` (the fast columns alone can then refresh it).
    has_full_jacobian: bool,
    /// The step size the iteration matrices are factorised for (None: not usable).
    factored_h: Option<f64>,
    /// γ/h · I − J.
    lu_real: RealLu,
    /// (α + iβ)/h · I − J.
    lu_complex: ComplexLu,
    /// Stage increments z₁..z₃ and their transforms w₁..w₃ = T⁻¹ z.
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    /// Scratch: a state.
    tmp: Vec<f64>,
    scal: Vec<f64>,
    faccon: f64,
    theta: f64,
    first: bool,
    last_rejected: bool,
    h_acc: f64,
    err_acc: f64,
    initialized: bool,
    stats: Stats,
}

impl Radau5 {
    /// A Radau IIA(5) integrator for dimension `n`.
    ///
    /// # Errors
    /// An invalid option (see [`Radau5Options::validate`]).
    pub fn new(n: usize, opts: Radau5Options) -> Result<Self, ConfigError> {
        opts.validate(n)?;
        let rtol = 0.1 * opts.rtol.powf(2.0 / 3.0);
        let ratio = rtol / opts.rtol;
        let atol = match &opts.atol {
            Atol::Scalar(a) => vec![a * ratio; n],
            Atol::PerComponent(v) => v.iter().map(|a| a * ratio).collect(),
        };
        let fnewt = opts
            .newton_tol
            .unwrap_or_else(|| (10.0 * f64::EPSILON / rtol).max(0.03_f64.min(rtol.sqrt())));
        let (gamma, alpha, beta) = eigenvalues();
        let v = || vec![0.0; n];
        Ok(Self {
            n,
            h: opts.h_init,
            opts,
            rtol,
            atol,
            fnewt,
            gamma,
            alpha,
            beta,
            t: 0.0,
            y: v(),
            f_y: v(),
            t_prev: 0.0,
            y_prev: v(),
            f_prev: v(),
            cont: [v(), v(), v(), v()],
            h_last: 0.0,
            jac: DMatrix::zeros(n, n),
            jac_fresh: Freshness::Stale,
            jac_wanted: Freshness::Full,
            fd: FdJacobian::new(n),
            has_full_jacobian: false,
            factored_h: None,
            lu_real: RealLu::new(n),
            lu_complex: ComplexLu::new(n),
            z: [v(), v(), v()],
            w: [v(), v(), v()],
            tmp: v(),
            scal: v(),
            faccon: 1.0,
            theta: 0.0,
            first: true,
            last_rejected: false,
            h_acc: 0.0,
            err_acc: 0.0,
            initialized: false,
            stats: Stats::default(),
        })
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The options in use.
    pub fn options(&self) -> &Radau5Options {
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

    /// Start of the last accepted step (equals [`Radau5::t`] right after `init`).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// State at [`Radau5::t_prev`] (length n).
    pub fn x_prev(&self) -> &[f64] {
        &self.y_prev
    }

    /// The step size the controller proposes next.
    pub fn h_next(&self) -> f64 {
        self.h
    }

    /// Statistics since construction.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    fn update_scale(&mut self) {
        for ((s, a), y) in self.scal.iter_mut().zip(&self.atol).zip(&self.y) {
            *s = a + self.rtol * y.abs();
        }
    }

    /// Start an integration at (t0, x0). Evaluates f(t0, x0); the first step is
    /// `h_init` (bounded by `h_max` and t_end − t0).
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
        self.t = t0;
        self.t_prev = t0;
        self.y.copy_from_slice(x0);
        self.y_prev.copy_from_slice(x0);
        // Degenerate dense output (constant x0) until the first step.
        self.cont[0].copy_from_slice(x0);
        for c in &mut self.cont[1..] {
            c.fill(0.0);
        }
        self.h_last = 0.0;
        eval_rhs(sys, t0, x0, &mut self.f_y, &mut self.stats)?;
        self.f_prev.copy_from_slice(&self.f_y);
        let span = t_end - t0;
        let h_max = self
            .opts
            .h_max
            .min(if span > 0.0 { span } else { f64::INFINITY });
        self.h = self.opts.h_init.min(h_max);
        self.jac_fresh = Freshness::Stale;
        self.jac_wanted = Freshness::Full;
        self.has_full_jacobian = false;
        self.factored_h = None;
        self.faccon = 1.0;
        self.theta = 0.0;
        self.first = true;
        self.last_rejected = false;
        self.update_scale();
        self.initialized = true;
        Ok(())
    }

    /// Evaluate the Jacobian at the current (t, y) as `jac_wanted` asks: every column, or
    /// only the system's fast columns ([`OdeSystem::fast_jacobian_columns`]) when a full
    /// Jacobian has been evaluated before. Invalidates the factorisations.
    fn refresh_jacobian<S: OdeSystem>(&mut self, sys: &mut S) -> Result<(), Failure<S::Error>> {
        let fast = sys.fast_jacobian_columns();
        let (t, y, f) = (self.t, &self.y, &self.f_y);
        let partial =
            self.jac_wanted == Freshness::Fast && self.has_full_jacobian && fast.len() < self.n;
        if partial {
            self.fd
                .compute_columns(sys, t, y, f, fast, &mut self.jac, &mut self.stats)?;
            self.jac_fresh = Freshness::Fast;
        } else {
            self.fd
                .compute(sys, t, y, f, &mut self.jac, &mut self.stats)?;
            self.jac_fresh = Freshness::Full;
            self.has_full_jacobian = true;
        }
        self.factored_h = None;
        Ok(())
    }

    /// Factorise γ/h · I − J and (α + iβ)/h · I − J in place. Returns false if either is
    /// singular.
    fn factorise(&mut self, h: f64) -> bool {
        self.stats.lu_decomps += 1;
        let (g, a, b) = (self.gamma / h, self.alpha / h, self.beta / h);
        let ok = self.lu_real.factor_shifted(&self.jac, g)
            && self.lu_complex.factor_shifted(&self.jac, a, b);
        self.factored_h = ok.then_some(h);
        ok
    }

    /// The collocation polynomial of the last accepted step at `t_q` minus `base` into `out`.
    fn poly_minus(&self, t_q: f64, base: &[f64], out: &mut [f64]) {
        let s = if self.h_last == 0.0 {
            0.0
        } else {
            (t_q - self.t_cont_end()) / self.h_last
        };
        let [c0, c1, c2, c3] = &self.cont;
        for i in 0..self.n {
            out[i] = c0[i] + s * (c1[i] + (s - C2M1) * (c2[i] + (s - C1M1) * c3[i])) - base[i];
        }
    }

    /// End of the step the collocation polynomial belongs to.
    fn t_cont_end(&self) -> f64 {
        self.t_prev + self.h_last
    }

    /// Newton starting values at (t, y) for step h: the last collocation polynomial at the
    /// stage times (zero before the first step).
    fn starting_values(&mut self, h: f64) {
        let mut z = std::mem::take(&mut self.z);
        for (zi, c) in z.iter_mut().zip([C1, C2, 1.0]) {
            if self.first {
                zi.fill(0.0);
            } else {
                self.poly_minus(self.t + c * h, &self.y, zi);
            }
        }
        self.z = z;
        let [z1, z2, z3] = &self.z;
        let [w1, w2, w3] = &mut self.w;
        for i in 0..self.n {
            w1[i] = TI11 * z1[i] + TI12 * z2[i] + TI13 * z3[i];
            w2[i] = TI21 * z1[i] + TI22 * z2[i] + TI23 * z3[i];
            w3[i] = TI31 * z1[i] + TI32 * z2[i] + TI33 * z3[i];
        }
    }

    /// The simplified Newton iteration for the stages of a step of size h from (t, y).
    fn newton<S: OdeSystem>(&mut self, sys: &mut S, h: f64) -> Result<Newton, Failure<S::Error>> {
        let n = self.n;
        let nit = self.opts.max_newton;
        let (g, a, b) = (self.gamma / h, self.alpha / h, self.beta / h);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = self.opts.jacobian_reuse_theta;
        let mut newt = 0_u32;
        let (mut dyno_old, mut thq_old) = (0.0, 0.0);
        loop {
            if newt >= nit {
                return Ok(Newton::Retry(0.5));
            }
            // F(Z) into z (the stage values are no longer needed once transformed)
            for k in 0..3 {
                let c = [C1, C2, 1.0][k];
                for i in 0..n {
                    self.tmp[i] = self.y[i] + self.z[k][i];
                }
                eval_rhs(
                    sys,
                    self.t + c * h,
                    &self.tmp,
                    &mut self.z[k],
                    &mut self.stats,
                )?;
            }
            {
                let [z1, z2, z3] = &mut self.z;
                let [w1, w2, w3] = &self.w;
                for i in 0..n {
                    let (f1, f2, f3) = (z1[i], z2[i], z3[i]);
                    z1[i] = TI11 * f1 + TI12 * f2 + TI13 * f3 - g * w1[i];
                    let r2 = TI21 * f1 + TI22 * f2 + TI23 * f3;
                    let r3 = TI31 * f1 + TI32 * f2 + TI33 * f3;
                    z2[i] = r2 - a * w2[i] + b * w3[i];
                    z3[i] = r3 - a * w3[i] - b * w2[i];
                }
            }
            self.solve_real(0);
            self.solve_complex();
            newt += 1;
            let mut sum = 0.0;
            for k in 0..3 {
                for i in 0..n {
                    sum += (self.z[k][i] / self.scal[i]).powi(2);
                }
            }
            let dyno = (sum / (3 * n).max(1) as f64).sqrt();
            if !dyno.is_finite() {
                return Ok(Newton::Retry(0.5));
            }
            if newt > 1 && newt < nit {
                let thq = dyno / dyno_old;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thq_old).sqrt()
                };
                thq_old = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let left = f64::from(nit - 1 - newt);
                    let dyth = self.faccon * dyno * self.theta.powf(left) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        return Ok(Newton::Retry(0.8 * qnewt.powf(-1.0 / (4.0 + left))));
                    }
                } else {
                    return Ok(Newton::Retry(0.5));
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            {
                let [z1, z2, z3] = &mut self.z;
                let [w1, w2, w3] = &mut self.w;
                for i in 0..n {
                    w1[i] += z1[i];
                    w2[i] += z2[i];
                    w3[i] += z3[i];
                    z1[i] = T11 * w1[i] + T12 * w2[i] + T13 * w3[i];
                    z2[i] = T21 * w1[i] + T22 * w2[i] + T23 * w3[i];
                    z3[i] = T31 * w1[i] + w2[i];
                }
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(Newton::Converged(newt));
            }
        }
    }

    /// Solve (γ/h · I − J) v = v in place for v = z[k].
    fn solve_real(&mut self, k: usize) {
        self.stats.linear_solves += 1;
        self.lu_real.solve_in_place(&mut self.z[k]);
    }

    /// Solve ((α + iβ)/h · I − J)(v₂ + i v₃) = v₂ + i v₃ in place for z[1], z[2].
    fn solve_complex(&mut self) {
        self.stats.linear_solves += 1;
        let [_, z2, z3] = &mut self.z;
        self.lu_complex.solve_in_place(z2, z3);
    }

    /// The scaled RMS of the error estimate of the converged step (radau5.f ESTRAD); may
    /// evaluate f once more (first step or after a rejection), see below.
    fn error_estimate<S: OdeSystem>(&mut self, sys: &mut S, h: f64) -> f64 {
        let n = self.n;
        let (e1, e2, e3) = (DD1 / h, DD2 / h, DD3 / h);
        // w[0] holds the combination Σ eₖ zₖ (w is rebuilt from z for the next step anyway)
        {
            let [z1, z2, z3] = &self.z;
            let comb = &mut self.w[0];
            for i in 0..n {
                comb[i] = e1 * z1[i] + e2 * z2[i] + e3 * z3[i];
            }
        }
        let mut est = std::mem::take(&mut self.tmp);
        for i in 0..n {
            est[i] = self.f_y[i] + self.w[0][i];
        }
        let norm = |this: &mut Self, est: &mut Vec<f64>| {
            this.stats.linear_solves += 1;
            this.lu_real.solve_in_place(est);
            let s: f64 = est
                .iter()
                .zip(&this.scal)
                .map(|(e, sc)| (e / sc).powi(2))
                .sum();
            (s / n.max(1) as f64).sqrt().max(1e-10)
        };
        let mut err = norm(self, &mut est);
        if err >= 1.0 && (self.first || self.last_rejected) {
            // Second estimate from f at the perturbed state y + est (HW IV.8.20). The state is
            // not a solution point: if f fails there, the first estimate (≥ 1) stands and the
            // step is rejected.
            for i in 0..n {
                est[i] += self.y[i];
            }
            let mut fp = std::mem::take(&mut self.w[1]);
            if eval_rhs(sys, self.t, &est, &mut fp, &mut self.stats).is_ok() {
                for i in 0..n {
                    est[i] = fp[i] + self.w[0][i];
                }
                err = norm(self, &mut est);
            }
            self.w[1] = fp;
        }
        self.tmp = est;
        err
    }

    /// Take one accepted step towards `t_bound` (> t), never past it; the last step is
    /// stretched or shortened to land exactly on `t_bound`. Rejected trials (error test,
    /// slow or diverging Newton iteration, singular iteration matrix) are retried with a
    /// smaller step inside this call.
    ///
    /// # Errors
    /// Not initialised, `t_bound` not after t, step-size underflow, a failing or non-finite
    /// rhs. On error the integrator keeps the last accepted state.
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
        let nit = f64::from(self.opts.max_newton);
        let safe = self.opts.safety;
        // h_old/h_new limits of radau5.f: FACL = 1/fac_min, FACR = 1/fac_max
        let (facl, facr) = (1.0 / self.opts.fac_min, 1.0 / self.opts.fac_max);
        loop {
            let floor = self.opts.h_min.max(16.0 * f64::EPSILON * self.t.abs());
            if self.h.is_nan() || self.h < floor || self.h == 0.0 {
                return Err(Failure::StepSizeUnderflow { h: self.h });
            }
            let (h, last) = if self.t + 1.01 * self.h >= t_bound {
                (t_bound - self.t, true)
            } else {
                (self.h, false)
            };
            if self.jac_wanted > self.jac_fresh {
                self.refresh_jacobian(sys)?;
            }
            if self.factored_h != Some(h) && !self.factorise(h) {
                self.stats.rejected += 1;
                self.last_rejected = true;
                self.h = 0.5 * h;
                continue;
            }
            self.starting_values(h);
            let newt = match self.newton(sys, h)? {
                Newton::Converged(k) => f64::from(k),
                Newton::Retry(factor) => {
                    self.stats.rejected += 1;
                    self.last_rejected = true;
                    self.h = h * factor;
                    self.jac_wanted = self.jac_fresh.next();
                    continue;
                }
            };
            let err = self.error_estimate(sys, h);
            if !err.is_finite() {
                return Err(Failure::NonFiniteState);
            }
            let fac = safe.min(safe * (1.0 + 2.0 * nit) / (newt + 2.0 * nit));
            let mut quot = (err.powf(0.25) / fac).clamp(facr, facl);
            let mut h_new = h / quot;
            if err < 1.0 {
                if self.opts.predictive {
                    if !self.first {
                        let facgus =
                            (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / safe;
                        quot = quot.max(facgus.clamp(facr, facl));
                        h_new = h / quot;
                    }
                    self.h_acc = h;
                    self.err_acc = err.max(1e-2);
                }
                self.accept(sys, h, if last { t_bound } else { self.t + h })?;
                self.stats.accepted += 1;
                h_new = h_new.min(self.opts.h_max);
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.last_rejected = false;
                self.first = false;
                self.jac_fresh = Freshness::Stale;
                let reusable = self.theta <= self.opts.jacobian_reuse_theta;
                let qt = h_new / h;
                let proposal = if reusable && (1.0..=1.2).contains(&qt) {
                    h
                } else {
                    h_new
                };
                // A step only shortened to hit t_bound keeps the larger earlier proposal.
                self.h = if last && h < self.h && proposal >= h {
                    proposal.max(self.h)
                } else {
                    proposal
                };
                self.jac_wanted = if reusable {
                    Freshness::Stale
                } else {
                    Freshness::Fast
                };
                return Ok(());
            }
            self.stats.rejected += 1;
            self.last_rejected = true;
            self.h = if self.first { 0.1 * h } else { h_new };
            self.jac_wanted = self.jac_fresh.max(Freshness::Fast);
        }
    }

    /// Make the converged step of size h the current point at `t_new`: y ← y + z₃, the new
    /// collocation polynomial, f(t_new, y) (one evaluation) and the error scale.
    fn accept<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        h: f64,
        t_new: f64,
    ) -> Result<(), Failure<S::Error>> {
        let n = self.n;
        // The new state and f there, computed before anything is overwritten so that a
        // failing evaluation leaves the last accepted point intact.
        for i in 0..n {
            self.tmp[i] = self.y[i] + self.z[2][i];
        }
        let mut f_new = std::mem::take(&mut self.f_prev);
        let r = eval_rhs(sys, t_new, &self.tmp, &mut f_new, &mut self.stats);
        if let Err(e) = r {
            self.f_prev = f_new;
            return Err(e);
        }
        std::mem::swap(&mut self.y_prev, &mut self.y);
        self.y.copy_from_slice(&self.tmp);
        self.f_prev = std::mem::replace(&mut self.f_y, f_new);
        let [z1, z2, z3] = &self.z;
        let [c0, c1, c2, c3] = &mut self.cont;
        for i in 0..n {
            c0[i] = self.y[i];
            c1[i] = (z2[i] - z3[i]) / C2M1;
            let ak = (z1[i] - z2[i]) / C1MC2;
            let acont3 = (ak - z1[i] / C1) / C2;
            c2[i] = (ak - c1[i]) / C1M1;
            c3[i] = c2[i] - acont3;
        }
        self.t_prev = self.t;
        self.t = t_new;
        self.h_last = h;
        self.update_scale();
        Ok(())
    }

    /// Re-evaluates f at the current point (one evaluation) after the system's rhs changed
    /// there (a breakpoint, [`OdeSystem::enter_piece`]); the step-size proposal, the
    /// Jacobian and its factorisations, and the last step's dense output are kept.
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
        eval_rhs(sys, self.t, &self.y, &mut self.f_y, &mut self.stats)
    }

    /// Redo the last accepted step so that it ends at `t_e` ∈ [t_prev, t] (e.g. at a terminal
    /// event), with full step accuracy instead of the dense output's: the integration restarts
    /// from (t_prev, x_prev) with the last step size as proposal, so that normally one step
    /// of size t_e − t_prev (Newton started from the old collocation polynomial) lands on
    /// t_e; rejections there are handled as in [`Radau5::step`].
    ///
    /// # Errors
    /// `t_e` outside the last step ([`Failure::OutsideLastStep`]), the failures of
    /// [`Radau5::step`].
    pub fn truncate_last_step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t_e: f64,
    ) -> Result<(), Failure<S::Error>> {
        if !self.initialized {
            return Err(Failure::NotInitialized);
        }
        if !(t_e >= self.t_prev && t_e <= self.t) {
            return Err(Failure::OutsideLastStep { t: t_e });
        }
        if t_e == self.t {
            return Ok(());
        }
        if t_e == self.t_prev {
            // a zero-length step: the start of the last step is the answer
            self.t = self.t_prev;
            self.y.copy_from_slice(&self.y_prev);
            self.f_y.copy_from_slice(&self.f_prev);
            return Ok(());
        }
        let t_restart = self.t_prev;
        // back to the start of the last step; the collocation polynomial stays (it covers
        // the new stage times, so the Newton iteration starts from it)
        let (t_end_old, h_last) = (self.t, self.h_last);
        self.t = t_restart;
        std::mem::swap(&mut self.y, &mut self.y_prev);
        std::mem::swap(&mut self.f_y, &mut self.f_prev);
        // keep the polynomial's time reference: it ended at t_end_old
        self.t_prev = t_end_old - h_last;
        self.h = h_last;
        self.jac_fresh = Freshness::Stale;
        self.last_rejected = false;
        self.update_scale();
        while self.t < t_e {
            self.step(sys, t_e)?;
        }
        Ok(())
    }

    /// Evaluate the dense output (collocation polynomial) of the last accepted step at `t`
    /// into `out` (length n). Exact at both step ends.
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
        if t == self.t {
            for (o, &v) in out.iter_mut().zip(&self.y) {
                *o = v;
            }
            return;
        }
        let s = if self.h_last == 0.0 {
            0.0
        } else {
            (t - self.t_cont_end()) / self.h_last
        };
        let [c0, c1, c2, c3] = &self.cont;
        for (i, o) in out.iter_mut().enumerate().take(self.n) {
            *o = c0[i] + s * (c1[i] + (s - C2M1) * (c2[i] + (s - C1M1) * c3[i]));
        }
    }
}
