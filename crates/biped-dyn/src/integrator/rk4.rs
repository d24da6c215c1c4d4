//! Classic fixed-step fourth-order Runge–Kutta (RK4) and its cubic Hermite interpolant.
//!
//! Reference: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! §II.1 (the "classical" method, Kutta 1901), and §II.6 (Hermite interpolation as a dense
//! output for any method: the cubic through x₀, x₁ with slopes f₀, f₁ is O(h⁴) accurate, i.e.
//! one order below RK4's local error O(h⁵)).
//!
//! [`Rk4`] owns its stage vectors (length n each), allocated once in [`Rk4::new`]; the step
//! functions never allocate. All slices passed in must have length n; a mismatch is reported
//! as [`Failure::DimensionMismatch`], never a panic.

use super::ode::{OdeSystem, eval_rhs};
use super::{Failure, Stats};

/// Workspace of the classic RK4 method for systems of dimension n.
#[derive(Debug, Clone)]
pub struct Rk4 {
    n: usize,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    stats: Stats,
}

impl Rk4 {
    /// A workspace for dimension `n` (five vectors of length n).
    pub fn new(n: usize) -> Self {
        Self {
            n,
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
            stats: Stats::default(),
        }
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Right-hand-side evaluations (and steps) counted since construction.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    fn check<E: std::error::Error>(&self, sys_dim: usize, len: usize) -> Result<(), Failure<E>> {
        if sys_dim != self.n {
            return Err(Failure::DimensionMismatch {
                expected: self.n,
                got: sys_dim,
            });
        }
        if len != self.n {
            return Err(Failure::DimensionMismatch {
                expected: self.n,
                got: len,
            });
        }
        Ok(())
    }

    /// One RK4 step of size `h` from (t, x); `x` (length n) is overwritten by x(t + h).
    /// Four right-hand-side evaluations.
    ///
    /// # Errors
    /// Length mismatch, a failing or non-finite right-hand side (`x` is then unchanged).
    pub fn step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        x: &mut [f64],
    ) -> Result<(), Failure<S::Error>> {
        self.check(sys.dim(), x.len())?;
        let mut k1 = std::mem::take(&mut self.k1);
        let r = eval_rhs(sys, t, x, &mut k1, &mut self.stats)
            .and_then(|()| self.stages(sys, t, h, x, &k1));
        self.k1 = k1;
        r?;
        x.copy_from_slice(&self.tmp);
        Ok(())
    }

    /// One RK4 step of size `h` from (t, x) given the slope `k1` = f(t, x) (FSAL-style reuse
    /// when the caller also evaluates f at the step end). Writes x(t + h) to `x_new`.
    /// Three right-hand-side evaluations. `x`, `k1`, `x_new` have length n.
    ///
    /// # Errors
    /// Length mismatch, a failing or non-finite right-hand side.
    pub fn step_into<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        x: &[f64],
        k1: &[f64],
        x_new: &mut [f64],
    ) -> Result<(), Failure<S::Error>> {
        self.check(sys.dim(), x.len())?;
        self.check(sys.dim(), k1.len())?;
        self.check(sys.dim(), x_new.len())?;
        self.stages(sys, t, h, x, k1)?;
        x_new.copy_from_slice(&self.tmp);
        Ok(())
    }

    /// Stages 2–4; the result x(t+h) is left in `self.tmp`.
    fn stages<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        x: &[f64],
        k1: &[f64],
    ) -> Result<(), Failure<S::Error>> {
        let hh = 0.5 * h;
        for ((y, &xi), &a) in self.tmp.iter_mut().zip(x).zip(k1) {
            *y = xi + hh * a;
        }
        eval_rhs(sys, t + hh, &self.tmp, &mut self.k2, &mut self.stats)?;
        for ((y, &xi), &a) in self.tmp.iter_mut().zip(x).zip(&self.k2) {
            *y = xi + hh * a;
        }
        eval_rhs(sys, t + hh, &self.tmp, &mut self.k3, &mut self.stats)?;
        for ((y, &xi), &a) in self.tmp.iter_mut().zip(x).zip(&self.k3) {
            *y = xi + h * a;
        }
        eval_rhs(sys, t + h, &self.tmp, &mut self.k4, &mut self.stats)?;
        let h6 = h / 6.0;
        for i in 0..self.n {
            self.tmp[i] = x[i] + h6 * (k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        self.stats.accepted += 1;
        Ok(())
    }
}

/// A cubic Hermite segment on [t0, t0 + h] through (x0, f0) and (x1, f1) (slices of length n).
#[derive(Debug, Clone, Copy)]
pub struct Hermite<'a> {
    /// Segment start time.
    pub t0: f64,
    /// Segment length (may be zero: the segment then returns x0).
    pub h: f64,
    /// State at t0.
    pub x0: &'a [f64],
    /// Derivative at t0.
    pub f0: &'a [f64],
    /// State at t0 + h.
    pub x1: &'a [f64],
    /// Derivative at t0 + h.
    pub f1: &'a [f64],
}

impl Hermite<'_> {
    /// Evaluate the cubic at `t`, written to `out` component-wise (extra components of longer
    /// slices are ignored, so no length can make this panic).
    ///
    /// With θ = (t − t0)/h: x(θ) = (2θ³−3θ²+1) x0 + (θ³−2θ²+θ) h f0 + (−2θ³+3θ²) x1
    /// + (θ³−θ²) h f1.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let h = self.h;
        let th = if h == 0.0 { 0.0 } else { (t - self.t0) / h };
        let th2 = th * th;
        let th3 = th2 * th;
        let h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
        let h10 = (th3 - 2.0 * th2 + th) * h;
        let h01 = -2.0 * th3 + 3.0 * th2;
        let h11 = (th3 - th2) * h;
        for ((((o, &a), &da), &b), &db) in out
            .iter_mut()
            .zip(self.x0)
            .zip(self.f0)
            .zip(self.x1)
            .zip(self.f1)
        {
            *o = h00 * a + h10 * da + h01 * b + h11 * db;
        }
    }
}
