//! Event location: zero crossings of a scalar guard g(t, x) on the dense output.
//!
//! References: Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.6 ("Event location" /
//! discontinuities via dense output); L. F. Shampine & S. Thompson, "Event location for
//! ordinary differential equations", *Comput. Math. Appl.* 39 (2000); R. P. Brent,
//! *Algorithms for Minimization without Derivatives* (1973), ch. 4 (`zeroin`).
//!
//! After every accepted step [t_a, t_b] each armed event is checked for a sign change of g
//! between t_a and t_b (optionally on `subintervals` equal sub-intervals, evaluated on the
//! interpolant, so that a double crossing inside one step can be caught). The first bracket
//! found is refined with Brent's method to a bracket width ≤ `tol_t`.
//!
//! A crossing is counted on the half-open interval [t_a, t_b): downward means g(t_a) ≥ 0 and
//! g(t_b) < 0, upward g(t_a) ≤ 0 and g(t_b) > 0. A guard that *starts* at exactly 0 and moves
//! in the event direction is therefore reported at t_a — this is what [`Arming`] prevents for
//! guards such as the swing-foot height, which is 0 at the start of every walking step.
//!
//! Accuracy: the root is located on the interpolant, so the event time carries the
//! interpolant error divided by |dg/dt| (DOPRI5: 4th-order dense output, local error O(h⁵);
//! RK4: cubic Hermite, O(h⁴); RADAU5: the collocation polynomial, O(h⁴), at steps that are
//! often far longer), on top of the bracket tolerance. The state at a terminal event
//! is by default recomputed with one step of the main method from the start of the step to
//! the event time (`refine_event_state`), so it has the method's full step accuracy; g at
//! that state may then differ from 0 by the (tiny) interpolation error.
//!
//! Limitations: an odd number of crossings inside one (sub)interval is seen as one, an even
//! number (e.g. a graze) is missed; `AfterAbove`/`AfterBelow` arming is checked at step ends
//! only. Use `subintervals` > 1 or a smaller `h_max` when guards oscillate within a step.

use super::RootError;

/// Which zero crossings of g trigger the event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// g goes from ≥ 0 to < 0 (e.g. foot height reaching the ground moving down).
    Down,
    /// g goes from ≤ 0 to > 0.
    Up,
    /// Either of the above.
    Either,
}

impl Direction {
    /// Whether g going from `ga` (at the interval start) to `gb` is a crossing.
    pub fn crosses(self, ga: f64, gb: f64) -> bool {
        let down = ga >= 0.0 && gb < 0.0;
        let up = ga <= 0.0 && gb > 0.0;
        match self {
            Self::Down => down,
            Self::Up => up,
            Self::Either => down || up,
        }
    }
}

/// When an event starts being watched. Until armed, crossings are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Arming {
    /// Armed from the initial time.
    Always,
    /// Armed from time `t_arm` on (crossings at t ≥ t_arm count).
    AfterTime(f64),
    /// Armed once g > threshold at the start or at the end of an accepted step
    /// (e.g. the swing foot has lifted by `threshold` metres).
    AfterAbove(f64),
    /// Armed once g < threshold at the start or at the end of an accepted step.
    AfterBelow(f64),
}

/// A boxed guard function g(t, x).
pub type GuardFn<'a> = Box<dyn FnMut(f64, &[f64]) -> f64 + 'a>;

/// A guard g(t, x) with its direction, arming rule and whether it stops the integration.
pub struct Event<'a> {
    g: GuardFn<'a>,
    /// Crossing direction (default [`Direction::Down`]).
    pub direction: Direction,
    /// Arming rule (default [`Arming::Always`]).
    pub arming: Arming,
    /// Terminal events stop the integration at the event (default `true`); non-terminal
    /// ones are reported to the observer and integration continues.
    pub terminal: bool,
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("arming", &self.arming)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

impl<'a> Event<'a> {
    /// A terminal, always-armed, downward event with guard `g(t, x)` (x has length n).
    pub fn new(g: impl FnMut(f64, &[f64]) -> f64 + 'a) -> Self {
        Self {
            g: Box::new(g),
            direction: Direction::Down,
            arming: Arming::Always,
            terminal: true,
        }
    }

    /// Set the direction.
    #[must_use]
    pub fn with_direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Set the arming rule.
    #[must_use]
    pub fn with_arming(mut self, arming: Arming) -> Self {
        self.arming = arming;
        self
    }

    /// Set whether the event is terminal.
    #[must_use]
    pub fn with_terminal(mut self, terminal: bool) -> Self {
        self.terminal = terminal;
        self
    }

    /// Evaluate the guard.
    pub fn eval(&mut self, t: f64, x: &[f64]) -> f64 {
        (self.g)(t, x)
    }

    /// Whether the event is armed at (t, g) given the arming rule alone.
    pub(crate) fn arms_at(&self, t: f64, g: f64) -> bool {
        match self.arming {
            Arming::Always => true,
            Arming::AfterTime(ta) => t >= ta,
            Arming::AfterAbove(th) => g > th,
            Arming::AfterBelow(th) => g < th,
        }
    }
}

/// Settings of event location.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventOptions {
    /// Width of the final root bracket in time (> 0), default 1e-12 s.
    pub tol_t: f64,
    /// Number of equal sub-intervals per step on which g is sampled (≥ 1), default 1
    /// (only the step ends). More sub-intervals catch double crossings inside a step.
    pub subintervals: usize,
    /// Iteration limit of the root finder, default 200.
    pub max_iter: usize,
}

impl Default for EventOptions {
    fn default() -> Self {
        Self {
            tol_t: 1e-12,
            subintervals: 1,
            max_iter: 200,
        }
    }
}

/// Brent's method (`zeroin`) for a root of `f` in [a, b], given fa = f(a), fb = f(b) of
/// opposite signs (or one of them zero). Returns a point of the final bracket — the one with
/// the smaller |f| — whose width is ≤ tol + 4 ε |root|; every iterate stays inside the
/// bracket (safeguarded by bisection).
///
/// # Errors
/// No sign change, non-finite f, iteration limit.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    max_iter: usize,
) -> Result<f64, RootError> {
    if !(fa.is_finite() && fb.is_finite() && a.is_finite() && b.is_finite()) {
        return Err(RootError::NonFinite);
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed);
    }
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(RootError::NonFinite);
        }
    }
    Err(RootError::MaxIterations)
}

/// Per-run state of one event.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EventState {
    pub(crate) armed: bool,
    /// g at the start of the current step.
    pub(crate) g_prev: f64,
}

/// Why checking an event failed (mapped to a `Failure` by the driver).
#[derive(Debug, Clone, Copy)]
pub(crate) enum CheckError {
    NonFinite { t: f64 },
    Root(RootError),
}

/// Check one event over the accepted step [ta, tb]. `interp(t, out)` evaluates the step's
/// interpolant, `xb` is the state at tb, `scratch` has length n. Updates the event state
/// (arming, g at tb) and returns the located crossing time, if any.
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_step(
    ev: &mut Event<'_>,
    state: &mut EventState,
    ta: f64,
    tb: f64,
    xb: &[f64],
    interp: &dyn Fn(f64, &mut [f64]),
    scratch: &mut [f64],
    opts: &EventOptions,
    g_evals: &mut u64,
) -> Result<Option<f64>, CheckError> {
    let gb = ev.eval(tb, xb);
    *g_evals += 1;
    if !gb.is_finite() {
        return Err(CheckError::NonFinite { t: tb });
    }
    let (s, gs) = if state.armed {
        (ta, state.g_prev)
    } else if let Arming::AfterTime(t_arm) = ev.arming {
        if t_arm < tb {
            let s = t_arm.max(ta);
            interp(s, scratch);
            let gs = ev.eval(s, scratch);
            *g_evals += 1;
            if !gs.is_finite() {
                return Err(CheckError::NonFinite { t: s });
            }
            state.armed = true;
            (s, gs)
        } else {
            state.g_prev = gb;
            return Ok(None);
        }
    } else {
        state.armed = ev.arms_at(tb, gb);
        state.g_prev = gb;
        return Ok(None);
    };
    state.g_prev = gb;
    let m = opts.subintervals.max(1);
    let (mut tl, mut gl) = (s, gs);
    for j in 1..=m {
        let (tr, gr) = if j == m {
            (tb, gb)
        } else {
            let tr = s + (tb - s) * (j as f64) / (m as f64);
            interp(tr, scratch);
            let gr = ev.eval(tr, scratch);
            *g_evals += 1;
            if !gr.is_finite() {
                return Err(CheckError::NonFinite { t: tr });
            }
            (tr, gr)
        };
        if ev.direction.crosses(gl, gr) {
            let root = brent(
                |t| {
                    interp(t, scratch);
                    *g_evals += 1;
                    ev.eval(t, scratch)
                },
                tl,
                tr,
                gl,
                gr,
                opts.tol_t,
                opts.max_iter,
            )
            .map_err(CheckError::Root)?;
            return Ok(Some(root));
        }
        (tl, gl) = (tr, gr);
    }
    Ok(None)
}
