//! A copy of one accepted step's dense output that outlives the integrator, so that a quantity
//! that is not part of the state (the torque u(t, x(t)), which needs the closed loop) can be
//! evaluated inside the step after the integration.
//!
//! Every dense output of this module is a polynomial of degree ≤ 4 in θ = (t − t₀)/(t₁ − t₀):
//! DOPRI5's continuous extension has degree 4 (Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., §II.6), RADAU5's collocation polynomial degree 3 (Hairer &
//! Wanner II, §IV.8), RK4's cubic Hermite degree 3. Five values at θ = 0, ¼, ½, ¾, 1 therefore
//! determine it, and the Lagrange form through them reproduces the integrator's own interpolant
//! (to rounding: the Lebesgue constant of five equispaced nodes on [0, 1] is below 3.2), whatever
//! the method.
//!
//! Storage: 5 n values per step, kept in one reused buffer ([`StepPolynomial::capture`]).

/// The nodes θ₀ … θ₄ in [0, 1].
const NODES: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// One accepted step's dense output on [t₀, t₁], as its values at the five nodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepPolynomial {
    t0: f64,
    t1: f64,
    /// Row k = the state at t₀ + θₖ (t₁ − t₀): 5 rows of n values.
    values: Vec<f64>,
}

impl StepPolynomial {
    /// Capture the step [t₀, t₁] from its interpolant `dense` (valid on the whole step), for
    /// dimension `n`, reusing this value's buffer.
    pub fn capture(&mut self, t0: f64, t1: f64, n: usize, dense: &dyn Fn(f64, &mut [f64])) {
        self.t0 = t0;
        self.t1 = t1;
        self.values.resize(5 * n, 0.0);
        for (k, row) in self.values.chunks_exact_mut(n).enumerate() {
            dense(t0 + NODES[k] * (t1 - t0), row);
        }
    }

    /// Start of the step (s).
    #[must_use]
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the step (s).
    #[must_use]
    pub fn t1(&self) -> f64 {
        self.t1
    }

    /// The state at `t` ∈ [t₀, t₁] into `out` (length n); t outside the step extrapolates.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = out.len();
        let h = self.t1 - self.t0;
        let theta = if h == 0.0 { 0.0 } else { (t - self.t0) / h };
        let mut weights = [0.0; 5];
        for (k, w) in weights.iter_mut().enumerate() {
            *w = NODES
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != k)
                .map(|(_, &nj)| (theta - nj) / (NODES[k] - nj))
                .product();
        }
        out.fill(0.0);
        for (row, w) in self.values.chunks_exact(n).zip(weights) {
            for (o, v) in out.iter_mut().zip(row) {
                *o += w * v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quartic_is_reproduced_and_the_ends_are_the_captured_values() {
        let p = |t: f64| [1.0 + t - 3.0 * t * t + 0.5 * t.powi(4), (2.0 * t).powi(3)];
        let dense = |t: f64, out: &mut [f64]| out.copy_from_slice(&p(t));
        let mut poly = StepPolynomial::default();
        poly.capture(0.3, 0.8, 2, &dense);
        let mut out = [0.0; 2];
        for t in [0.3, 0.41, 0.55, 0.7999, 0.8] {
            poly.eval(t, &mut out);
            let want = p(t);
            for (o, w) in out.iter().zip(want) {
                assert!((o - w).abs() <= 1e-13 * (1.0 + w.abs()), "{t}: {o} vs {w}");
            }
        }
        poly.eval(0.8, &mut out);
        assert_eq!(out, p(0.8));
    }

    #[test]
    fn a_quintic_is_not_reproduced() {
        // degree 5 is beyond five nodes: the test can fail, the capture is not magic
        let dense = |t: f64, out: &mut [f64]| out[0] = t.powi(5);
        let mut poly = StepPolynomial::default();
        poly.capture(0.0, 1.0, 1, &dense);
        let mut out = [0.0];
        poly.eval(0.1, &mut out);
        assert!((out[0] - 1e-5).abs() > 1e-4);
    }
}
