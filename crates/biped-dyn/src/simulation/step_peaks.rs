//! The largest value of quantities that are not part of the state (|u_i| of the applied torque,
//! ‖f̃‖ of the unmodeled term) over a continuous phase, located on the integrator's dense output
//! and not only read at its step ends, so that a per-step peak does not depend on the step grid.
//!
//! Given C nonnegative channels g_c(t, x(t)) at the step ends t₀ < t₁ < … < t_m and each step's
//! polynomial x(t) ([`StepPolynomial`]), a step [t_j, t_{j+1}] is searched for channel c when its
//! end values plus a curvature margin reach the channel's best end value:
//!   max(g_c(t_j), g_c(t_{j+1})) + |δ²_j| h_j² ≥ max_k g_c(t_k),
//! with δ²_j the largest second divided difference of g_c over the two triples of step ends that
//! contain the step (≈ g''/2; a parabola with that leading coefficient rises by |δ²| h²/4 above
//! its chord: the margin is four times that). A step too short to have triples (a phase of one
//! step) is always searched. A searched step is first evaluated at θ = ¼, ½, ¾ (once for all
//! channels); a channel whose largest node value is interior, or at an end with the parabola
//! through that end and its two neighbouring nodes peaking before the next node, is maximised
//! by Brent's method on the node interval around it, to a bracket of 10⁻⁴ of the step (a peak
//! error of order g''·(10⁻⁴ h)²/4, below the integration error).
//!
//! [`StepPeaks`] takes the steps as the integrator accepts them (the channels at each step end
//! evaluated by the caller) and keeps a step's polynomial only while its bound still reaches the
//! running maximum of the end values: that maximum only grows, so a step dropped then would not
//! be searched at the end either. Memory: a few polynomials (5 n values each) whatever the
//! number of steps, instead of one per accepted step.
//!
//! Cost: 3 evaluations of the channels per searched step, and about 10 more per channel with
//! an interior maximum; usually a few steps per phase are searched (those next to the largest
//! end values).

use super::super::integrator::StepPolynomial;

/// Golden ratio conjugate (√5 − 1)/2.
const INV_PHI: f64 = 0.618_033_988_749_894_9;
/// The bracket at which the golden-section search stops, relative to the step.
const BRACKET: f64 = 1e-4;

/// The maximum of `f` on [a, b], with f(a), f(b) known, by Brent's method (golden-section
/// steps safeguarding successive parabolic interpolation; Brent, *Algorithms for Minimization
/// without Derivatives*, 1973, ch. 5), stopped when the bracket is below `BRACKET`·(b − a).
fn brent_max<E>(
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    f: &mut impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    const GOLD: f64 = 1.0 - INV_PHI;
    let tol = BRACKET * (b - a) / 2.0;
    let (mut lo, mut hi) = (a, b);
    // x: best point so far, w: second best, v: the previous w (Brent's notation, minimising −f)
    let mut x = lo + GOLD * (hi - lo);
    let mut fx = -f(x)?;
    let (mut w, mut fw, mut v, mut fv) = (x, fx, x, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let mut best = fa.max(fb).max(-fx);
    loop {
        let mid = 0.5 * (lo + hi);
        if (x - mid).abs() <= 2.0 * tol - 0.5 * (hi - lo) {
            return Ok(best);
        }
        let mut golden = true;
        if e.abs() > tol {
            // parabola through (x, fx), (w, fw), (v, fv)
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - lo < 2.0 * tol || hi - u < 2.0 * tol {
                    d = if mid >= x { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= mid { lo - x } else { hi - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = -f(u)?;
        best = best.max(-fu);
        if fu <= fx {
            if u >= x {
                lo = x;
            } else {
                hi = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
}

/// A step end: its time and the channels there.
#[derive(Clone, Copy, Debug)]
struct End<const C: usize> {
    t: f64,
    g: [f64; C],
}

/// An accepted step: its polynomial, the channels at its ends and its curvature margins.
#[derive(Clone, Debug)]
struct Step<const C: usize> {
    poly: StepPolynomial,
    left: [f64; C],
    right: [f64; C],
    /// Per channel |δ²| h², or ∞ while (or if) the step has no triple of ends.
    margin: [f64; C],
    /// Index of its left end among the phase's step ends.
    index: usize,
}

impl<const C: usize> Step<C> {
    /// Whether channel c of this step can peak at or above `best` (module doc).
    fn reaches(&self, c: usize, best: f64) -> bool {
        let h = self.poly.t1() - self.poly.t0();
        h > 0.0 && self.margin[c] > 0.0 && self.left[c].max(self.right[c]) + self.margin[c] >= best
    }
}

/// The second divided difference |g[t_a, t_{a+1}, t_{a+2}]| of each channel.
fn divided<const C: usize>(e: [&End<C>; 3]) -> [f64; C] {
    std::array::from_fn(|c| {
        let d1 = (e[1].g[c] - e[0].g[c]) / (e[1].t - e[0].t);
        let d2 = (e[2].g[c] - e[1].g[c]) / (e[2].t - e[1].t);
        ((d2 - d1) / (e[2].t - e[0].t)).abs()
    })
}

/// The per-channel maxima over a phase's accepted steps, taken step by step (module doc):
/// [`StepPeaks::start`] at the phase start, [`StepPeaks::push`] at every accepted step,
/// [`StepPeaks::finish`] at the end. Buffers are kept from phase to phase.
#[derive(Clone, Debug)]
pub struct StepPeaks<const C: usize> {
    /// The last (up to) four step ends: those the curvature of the newest steps needs.
    ends: Vec<End<C>>,
    /// Index of `ends[0]` among the phase's step ends.
    first_end: usize,
    /// The newest step, whose margin still waits for the end after the next.
    pending: Option<Step<C>>,
    /// Steps that may still be searched, in order.
    candidates: Vec<Step<C>>,
    /// The largest end value of each channel so far.
    best_end: [f64; C],
    /// Polynomials to reuse.
    spare: Vec<StepPolynomial>,
    /// Candidate count at which the candidates are next pruned.
    prune_at: usize,
}

impl<const C: usize> Default for StepPeaks<C> {
    fn default() -> Self {
        Self {
            ends: Vec::new(),
            first_end: 0,
            pending: None,
            candidates: Vec::new(),
            best_end: [0.0; C],
            spare: Vec::new(),
            prune_at: 16,
        }
    }
}

impl<const C: usize> StepPeaks<C> {
    /// Starts a phase at t₀ with the channels `g0` there, dropping the previous phase.
    pub fn start(&mut self, t0: f64, g0: [f64; C]) {
        for step in self
            .pending
            .take()
            .into_iter()
            .chain(self.candidates.drain(..))
        {
            self.spare.push(step.poly);
        }
        self.ends.clear();
        self.ends.push(End { t: t0, g: g0 });
        self.first_end = 0;
        self.best_end = g0;
        self.prune_at = 16;
    }

    /// The accepted step [t₀, t₁] with interpolant `dense` (dimension n) and the channels `g1`
    /// at its end. A step pushed before [`StepPeaks::start`] is ignored.
    pub fn push(
        &mut self,
        t0: f64,
        t1: f64,
        n: usize,
        dense: &dyn Fn(f64, &mut [f64]),
        g1: [f64; C],
    ) {
        let Some(left) = self.ends.last().map(|e| e.g) else {
            return;
        };
        let mut poly = self.spare.pop().unwrap_or_default();
        poly.capture(t0, t1, n, dense);
        let index = self.first_end + self.ends.len() - 1;
        self.ends.push(End { t: t1, g: g1 });
        for (b, v) in self.best_end.iter_mut().zip(g1) {
            *b = b.max(v);
        }
        // a step j is final once end j + 2 is known: the step before this one is
        let newest = Step {
            poly,
            left,
            right: g1,
            margin: [f64::INFINITY; C],
            index,
        };
        if let Some(step) = self.pending.replace(newest) {
            self.settle(step);
        }
        if self.ends.len() > 4 {
            let extra = self.ends.len() - 4;
            self.ends.drain(..extra);
            self.first_end += extra;
        }
    }

    /// A jump of the channels at the last step end t (a breakpoint of the rhs: the unmodeled
    /// term switched), `g` their value just after it: the steps before keep the ends before
    /// the jump for their margins, the next step starts from `g`.
    pub fn jump(&mut self, t: f64, g: [f64; C]) {
        let Some(last) = self.ends.last() else {
            return;
        };
        if last.t != t {
            return;
        }
        if let Some(step) = self.pending.take() {
            self.settle(step);
        }
        self.first_end += self.ends.len();
        self.ends.clear();
        self.ends.push(End { t, g });
        for (b, v) in self.best_end.iter_mut().zip(g) {
            *b = b.max(v);
        }
    }

    /// Sets the step's margins from the triples of ends around it that are known, then keeps
    /// it as a candidate if one of its channels reaches the best end value.
    fn settle(&mut self, mut step: Step<C>) {
        let j = step.index;
        let last = self.first_end + self.ends.len() - 1;
        let h = step.poly.t1() - step.poly.t0();
        // the triples (a, a + 1, a + 2) with a ∈ {j − 1, j} that are known
        let triples: [Option<[f64; C]>; 2] = std::array::from_fn(|i| {
            let a = (j + i).checked_sub(1)?;
            (a >= self.first_end && a + 2 <= last).then(|| {
                let k = a - self.first_end;
                divided([&self.ends[k], &self.ends[k + 1], &self.ends[k + 2]])
            })
        });
        // no finite divided difference: the channel may peak anywhere, the margin is infinite
        step.margin = std::array::from_fn(|c| {
            triples
                .iter()
                .flatten()
                .map(|d| d[c])
                .filter(|d| d.is_finite())
                .reduce(f64::max)
                .map_or(f64::INFINITY, |d| d * h * h)
        });
        if (0..C).any(|c| step.reaches(c, self.best_end[c])) {
            self.candidates.push(step);
        } else {
            self.spare.push(step.poly);
        }
        if self.candidates.len() >= self.prune_at {
            let best = self.best_end;
            let mut kept = Vec::with_capacity(self.candidates.len());
            for step in self.candidates.drain(..) {
                if (0..C).any(|c| step.reaches(c, best[c])) {
                    kept.push(step);
                } else {
                    self.spare.push(step.poly);
                }
            }
            self.candidates = kept;
            self.prune_at = (2 * self.candidates.len()).max(16);
        }
    }

    /// Polynomials held: pending and candidate steps.
    #[must_use]
    pub fn held(&self) -> usize {
        usize::from(self.pending.is_some()) + self.candidates.len()
    }

    /// Per channel, the maximum over the phase's steps; `x`: scratch of the state's dimension,
    /// `g(t, x)` evaluates the C channels inside the steps searched.
    ///
    /// # Errors
    /// The first error of `g`.
    pub fn finish<E>(
        &mut self,
        x: &mut [f64],
        mut g: impl FnMut(f64, &[f64]) -> Result<[f64; C], E>,
    ) -> Result<[f64; C], E> {
        if let Some(step) = self.pending.take() {
            self.settle(step);
        }
        let mut best = self.best_end;
        for step in &self.candidates {
            let searched: Vec<usize> = (0..C).filter(|&c| step.reaches(c, best[c])).collect();
            if searched.is_empty() {
                continue;
            }
            let poly = &step.poly;
            let (t0, h) = (poly.t0(), poly.t1() - poly.t0());
            // the channels at the five nodes θ = 0, ¼, ½, ¾, 1 (the ends known)
            let mut nodes = [step.left, step.left, step.left, step.left, step.right];
            for (k, row) in nodes.iter_mut().enumerate().take(4).skip(1) {
                let t = t0 + 0.25 * k as f64 * h;
                poly.eval(t, x);
                *row = g(t, x)?;
            }
            for c in searched {
                let v: [f64; 5] = std::array::from_fn(|k| nodes[k][c]);
                best[c] = best[c].max(v[1]).max(v[2]).max(v[3]);
                let Some((lo, hi)) = bracket(&v) else {
                    continue;
                };
                let (a, b) = (t0 + 0.25 * lo as f64 * h, t0 + 0.25 * hi as f64 * h);
                let mut channel = |t: f64| -> Result<f64, E> {
                    poly.eval(t, x);
                    Ok(g(t, x)?[c])
                };
                let peak = brent_max((a, v[lo]), (b, v[hi]), &mut channel)?;
                best[c] = best[c].max(peak);
            }
        }
        Ok(best)
    }
}

/// The node interval [lo, hi] (indices of the five nodes) that brackets the maximum of a
/// channel with node values `v`: around the largest interior node; next to the largest end
/// when the parabola through it and its two neighbours peaks between it and the next node;
/// None when the maximum is that end (the channel falls away from it).
fn bracket(v: &[f64; 5]) -> Option<(usize, usize)> {
    let k = (0..5).fold(0, |m, i| if v[i] > v[m] { i } else { m });
    match k {
        1..=3 => Some((k - 1, k + 1)),
        _ => {
            // the end k and the nodes 1 and 2 steps inwards, at unit spacing s = 0, 1, 2
            let (inner, next) = if k == 0 { (1, 2) } else { (3, 2) };
            let (p0, p1, p2) = (v[k], v[inner], v[next]);
            let curv = p0 - 2.0 * p1 + p2;
            // vertex of the parabola at s* = (3 p0 − 4 p1 + p2) / (2 curv), a maximum if curv < 0
            let s = (3.0 * p0 - 4.0 * p1 + p2) / (2.0 * curv);
            (curv < 0.0 && s > 0.0 && s < 1.0).then_some(if k == 0 { (0, 1) } else { (3, 4) })
        }
    }
}

#[cfg(test)]
mod tests {
    use std::convert::Infallible;

    use super::*;

    /// The identity x(t) = t as a step's interpolant (one state).
    fn identity(s: f64, out: &mut [f64]) {
        out[0] = s;
    }

    /// Steps at the times `t` of x(t) = t through [`StepPeaks`], the channels given as functions
    /// of t: (located peaks, largest end values, evaluations inside the steps, most polynomials
    /// held at once).
    fn run_at<const C: usize>(
        t: &[f64],
        g: impl Fn(f64) -> [f64; C],
    ) -> ([f64; C], [f64; C], usize, usize) {
        let mut peaks = StepPeaks::default();
        peaks.start(t[0], g(t[0]));
        let mut held = 0;
        for w in t.windows(2) {
            peaks.push(w[0], w[1], 1, &identity, g(w[1]));
            held = held.max(peaks.held());
        }
        let mut sampled = [0.0_f64; C];
        for row in t.iter().map(|&s| g(s)) {
            for (s, v) in sampled.iter_mut().zip(row) {
                *s = s.max(v);
            }
        }
        let mut evals = 0;
        let located = peaks
            .finish(&mut [0.0], |_, x| {
                evals += 1;
                Ok::<_, Infallible>(g(x[0]))
            })
            .unwrap();
        (located, sampled, evals, held)
    }

    /// [`run_at`] on steps of `h` over [0, t_end].
    fn run<const C: usize>(
        h: f64,
        t_end: f64,
        g: impl Fn(f64) -> [f64; C],
    ) -> ([f64; C], [f64; C], usize, usize) {
        let steps = (t_end / h).round() as usize;
        let t: Vec<f64> = (0..=steps).map(|k| k as f64 * h).collect();
        run_at(&t, g)
    }

    #[test]
    fn a_peak_between_step_ends_is_found_to_integration_accuracy() {
        // one peak of height 1 at t = 0.3123 and three of height 0.7, all off the grid of h = 0.05
        let g = |t: f64| {
            [
                1.0 / (1.0 + 50.0 * (t - 0.3123).powi(2)),
                0.7 * (9.0 * t + 0.4).sin().abs(),
            ]
        };
        let (peaks, sampled, evals, _) = run(0.05, 1.0, g);
        assert!(
            sampled[0] < 1.0 - 5e-4,
            "the grid misses the peak: {sampled:?}"
        );
        // g'' ≤ 100 and a bracket of 1e-5 h = 5e-7: a peak error of order 100 · (2.5e-7)²
        assert!((peaks[0] - 1.0).abs() < 1e-10, "{peaks:?}");
        assert!((peaks[1] - 0.7).abs() < 1e-10, "{peaks:?}");
        // only the steps near the peaks are searched (those within the curvature margin: about
        // 3 for the first channel and 8 for the second, with its three equal peaks), not all 40
        assert!(evals < 12 * 25, "{evals} evaluations");
    }

    #[test]
    fn a_monotone_channel_keeps_its_end_value_and_costs_nothing() {
        let (peaks, sampled, evals, held) = run(0.01, 1.0, |t: f64| [t * t]);
        assert_eq!(peaks, sampled);
        assert!(evals <= 50, "{evals}");
        assert!(held <= 3, "{held} polynomials held");
    }

    #[test]
    fn many_steps_hold_few_polynomials_and_every_peak_is_found() {
        // 100 000 uneven steps over 20 oscillations of two channels whose peaks fall between
        // step ends; the peaks grow slowly, so the best end value keeps rising
        let t: Vec<f64> = (0..=100_000)
            .map(|k| {
                let s = f64::from(k) / 100_000.0;
                s + 0.3e-5 * (7.0 * s * std::f64::consts::TAU).sin()
            })
            .collect();
        let g = |s: f64| {
            let wave = (20.0 * std::f64::consts::TAU * s + 0.1).sin();
            [
                (1.0 + 0.1 * s) * wave.abs(),
                (1.0 - 0.2 * s) * wave.max(0.0).powi(2),
            ]
        };
        let (peaks, sampled, _, held) = run_at(&t, g);
        // the exact maxima, by ternary search near the last peak of |wave| before s = 1 for
        // channel 0 and the first peak of wave for channel 1 (20·2πs + 0.1 = π/2 + kπ)
        let near = |k: f64| (k + 0.5 - 0.1 / std::f64::consts::PI) / 40.0;
        let peak_near = |c: usize, s0: f64| {
            let (mut lo, mut hi) = (s0 - 1e-3, s0 + 1e-3);
            while hi - lo > 1e-14 {
                let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if g(a)[c] < g(b)[c] {
                    lo = a;
                } else {
                    hi = b;
                }
            }
            g(0.5 * (lo + hi))[c]
        };
        let exact = [peak_near(0, near(39.0)), peak_near(1, near(0.0))];
        for c in 0..2 {
            assert!(peaks[c] >= sampled[c]);
            assert!((peaks[c] - exact[c]).abs() < 1e-11, "{peaks:?} {exact:?}");
        }
        assert!(held < 64, "{held} polynomials held for 100 000 steps");
    }

    #[test]
    fn a_peak_between_a_step_end_and_the_first_node_is_bracketed() {
        // peaks at t = 0.02, inside [0, ¼] of the one step [0, 1]: the end node is the largest
        let v = |t: f64| 1.0 - (t - 0.02).powi(2);
        assert_eq!(bracket(&[0.0, 0.25, 0.5, 0.75, 1.0].map(v)), Some((0, 1)));
        // falling away from the end: no bracket
        let w = |t: f64| 1.0 - t * t;
        assert_eq!(bracket(&[0.0, 0.25, 0.5, 0.75, 1.0].map(w)), None);
        let (peaks, ..) = run_at(&[0.0, 1.0], |t| [v(t)]);
        assert!((peaks[0] - 1.0).abs() < 1e-10, "{peaks:?}");
    }

    #[test]
    fn a_step_cut_short_by_an_event_is_searched_up_to_its_end() {
        // g = x(1.6 − x): largest at x = 0.8, inside the last step, cut short at 0.9
        let (peaks, sampled, ..) = run_at(&[0.0, 0.5, 0.9], |t| [t * (1.6 - t)]);
        assert!(sampled[0] < 0.64 - 1e-3);
        assert!((peaks[0] - 0.64).abs() < 1e-10, "{peaks:?}");
    }

    #[test]
    fn a_jump_counts_both_sides_and_no_margin_spans_it() {
        // g = t on [0, 1], then 3 − t on [1, 2]: the largest value is just after the jump
        let mut peaks = StepPeaks::<1>::default();
        peaks.start(0.0, [0.0]);
        for k in 0..10 {
            let (a, b) = (f64::from(k) * 0.1, f64::from(k + 1) * 0.1);
            peaks.push(a, b, 1, &identity, [b]);
        }
        peaks.jump(1.0, [2.0]);
        // a jump anywhere but at the last step end is ignored
        peaks.jump(0.5, [9.0]);
        for k in 10..20 {
            let (a, b) = (f64::from(k) * 0.1, f64::from(k + 1) * 0.1);
            peaks.push(a, b, 1, &identity, [3.0 - b]);
        }
        let mut evals = 0;
        let best = peaks
            .finish(&mut [0.0], |t, _| {
                evals += 1;
                Ok::<_, Infallible>([if t <= 1.0 { t } else { 3.0 - t }])
            })
            .unwrap();
        assert_eq!(best, [2.0]);
        // both pieces are straight lines: no step has a curvature margin, none is searched
        assert_eq!(evals, 0);
    }

    #[test]
    fn steps_before_the_start_are_ignored_and_a_new_phase_forgets_the_last() {
        let mut peaks = StepPeaks::<1>::default();
        peaks.push(0.0, 1.0, 1, &identity, [5.0]);
        assert_eq!(peaks.held(), 0);
        peaks.start(0.0, [0.0]);
        peaks.push(0.0, 1.0, 1, &identity, [1.0]);
        peaks.start(1.0, [0.5]);
        peaks.push(1.0, 2.0, 1, &identity, [0.25]);
        let best = peaks
            .finish(&mut [0.0], |t, _| {
                Ok::<_, Infallible>([0.5 - 0.25 * (t - 1.0)])
            })
            .unwrap();
        assert_eq!(best, [0.5]);
    }
}
