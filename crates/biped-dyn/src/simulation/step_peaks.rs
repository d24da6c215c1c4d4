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
//! Cost: 3 evaluations of the channels per searched step, and about 10 more per channel with
//! an interior maximum; usually a few steps per phase are searched (those next to the largest
//! end values).

use super::super::integrator::StepPolynomial;

/// Golden ratio conjugate (√5 − 1)/2.
const INV_PHI: f64 = 0.618_033_988_749_894_9;
/// The bracket at which the golden-section search stops, relative to the step.
const BRACKET: f64 = 1e-4;

/// The largest second divided difference |g[t_a, t_b, t_c]| over the triples of step ends
/// (indices into `t`, `g`) that contain step j (from t_j to t_{j+1}), or None if there is none.
fn curvature(t: &[f64], g: &[f64], j: usize) -> Option<f64> {
    let divided = |a: usize| {
        let (ta, tb, tc) = (t[a], t[a + 1], t[a + 2]);
        let d1 = (g[a + 1] - g[a]) / (tb - ta);
        let d2 = (g[a + 2] - g[a + 1]) / (tc - tb);
        ((d2 - d1) / (tc - ta)).abs()
    };
    let first = j.saturating_sub(1);
    let last = j.min(t.len().saturating_sub(3));
    (first..=last)
        .filter(|&a| a + 2 < t.len())
        .map(divided)
        .filter(|d| d.is_finite())
        .reduce(f64::max)
}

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

/// Per channel, the maximum over the steps of `polys` of the channels `g`.
///
/// - `step_t` (m + 1 times, s) and `step_g` (m + 1 rows of C values): the step ends where the
///   channels are known, `step_t[0]` the start of the first polynomial;
/// - `polys`: the m accepted steps in order, `polys[j]` on [step_t[j], step_t[j + 1]], and
///   possibly one more that ends at a terminal event (its end value is evaluated here);
/// - `x`: scratch of the state's dimension; `g(t, x)` evaluates the C channels.
///
/// # Errors
/// The first error of `g`.
pub fn interior_peaks<const C: usize, E>(
    step_t: &[f64],
    step_g: &[[f64; C]],
    polys: &[StepPolynomial],
    x: &mut [f64],
    mut g: impl FnMut(f64, &[f64]) -> Result<[f64; C], E>,
) -> Result<[f64; C], E> {
    let mut best = [0.0_f64; C];
    for row in step_g {
        for (b, v) in best.iter_mut().zip(row) {
            *b = b.max(*v);
        }
    }
    let columns: Vec<Vec<f64>> = (0..C)
        .map(|c| step_g.iter().map(|row| row[c]).collect())
        .collect();
    for (j, poly) in polys.iter().enumerate() {
        let (t0, h) = (poly.t0(), poly.t1() - poly.t0());
        let left = step_g[j];
        let right = match step_g.get(j + 1) {
            Some(r) => *r,
            None => {
                poly.eval(poly.t1(), x);
                g(poly.t1(), x)?
            }
        };
        for c in 0..C {
            best[c] = best[c].max(right[c]);
        }
        let searched: Vec<usize> = (0..C)
            .filter(|&c| {
                let margin = curvature(step_t, &columns[c], j).map_or(f64::INFINITY, |d| d * h * h);
                // no curvature: the channel is locally linear (or held), its maximum at an end
                h > 0.0 && margin > 0.0 && left[c].max(right[c]) + margin >= best[c]
            })
            .collect();
        if searched.is_empty() {
            continue;
        }
        // the channels at the five nodes θ = 0, ¼, ½, ¾, 1 (the ends known)
        let mut nodes = [left, left, left, left, right];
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

    /// Steps of `h` over [0, t_end] of x(t) = t (one state), the channels given as functions of t.
    fn run<const C: usize>(
        h: f64,
        t_end: f64,
        g: impl Fn(f64) -> [f64; C],
    ) -> ([f64; C], [f64; C], usize) {
        let steps = (t_end / h).round() as usize;
        let t: Vec<f64> = (0..=steps).map(|k| k as f64 * h).collect();
        let rows: Vec<[f64; C]> = t.iter().map(|&s| g(s)).collect();
        let polys: Vec<StepPolynomial> = t
            .windows(2)
            .map(|w| {
                let mut p = StepPolynomial::default();
                p.capture(w[0], w[1], 1, &|s, out: &mut [f64]| out[0] = s);
                p
            })
            .collect();
        let mut sampled = [0.0_f64; C];
        for row in &rows {
            for (s, v) in sampled.iter_mut().zip(row) {
                *s = s.max(*v);
            }
        }
        let mut evals = 0;
        let peaks = interior_peaks(&t, &rows, &polys, &mut [0.0], |_, x| {
            evals += 1;
            Ok::<_, Infallible>(g(x[0]))
        })
        .unwrap();
        (peaks, sampled, evals)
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
        let (peaks, sampled, evals) = run(0.05, 1.0, g);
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
        let (peaks, sampled, evals) = run(0.01, 1.0, |t: f64| [t * t]);
        assert_eq!(peaks, sampled);
        assert!(evals <= 50, "{evals}");
    }

    #[test]
    fn a_peak_between_a_step_end_and_the_first_node_is_bracketed() {
        // peaks at t = 0.02, inside [0, ¼] of the one step [0, 1]: the end node is the largest
        let v = |t: f64| 1.0 - (t - 0.02).powi(2);
        assert_eq!(bracket(&[0.0, 0.25, 0.5, 0.75, 1.0].map(v)), Some((0, 1)));
        // falling away from the end: no bracket
        let w = |t: f64| 1.0 - t * t;
        assert_eq!(bracket(&[0.0, 0.25, 0.5, 0.75, 1.0].map(w)), None);
        let mut poly = StepPolynomial::default();
        poly.capture(0.0, 1.0, 1, &|s, out: &mut [f64]| out[0] = s);
        let peaks = interior_peaks(
            &[0.0, 1.0],
            &[[v(0.0)], [v(1.0)]],
            &[poly],
            &mut [0.0],
            |_, x| Ok::<_, Infallible>([v(x[0])]),
        )
        .unwrap();
        assert!((peaks[0] - 1.0).abs() < 1e-10, "{peaks:?}");
    }

    #[test]
    fn a_terminal_step_without_an_end_value_is_searched_up_to_its_end() {
        let t = [0.0, 0.5];
        let rows = [[0.0], [0.25]];
        let mut polys = vec![StepPolynomial::default(), StepPolynomial::default()];
        polys[0].capture(0.0, 0.5, 1, &|s, out: &mut [f64]| out[0] = s);
        polys[1].capture(0.5, 0.9, 1, &|s, out: &mut [f64]| out[0] = s);
        // g = x(1.6 − x): largest at x = 0.8, inside the cut-short last step
        let peaks = interior_peaks(&t, &rows, &polys, &mut [0.0], |_, x| {
            Ok::<_, Infallible>([x[0] * (1.6 - x[0])])
        })
        .unwrap();
        assert!((peaks[0] - 0.64).abs() < 1e-10, "{peaks:?}");
    }
}
