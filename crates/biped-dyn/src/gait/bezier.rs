//! Bezier polynomials of degree M in the phase s (docs/model.md §3.2):
//!
//! b(s) = Σ_{i=0}^{M} α_i B_{i,M}(s),  B_{i,M}(s) = C(M, i) s^i (1 − s)^{M−i},
//! b′(s) = M Σ_{i=0}^{M−1} (α_{i+1} − α_i) B_{i,M−1}(s),
//! b″(s) = M (M − 1) Σ_{i=0}^{M−2} (α_{i+2} − 2α_{i+1} + α_i) B_{i,M−2}(s).
//!
//! With s = (t − τ_k)/T_s the time derivatives are q̇ = b′/T_s, q̈ = b″/T_s². Endpoint
//! identities: b(0) = α_0, b′(0) = M (α_1 − α_0), b(1) = α_M, b′(1) = M (α_M − α_{M−1}).
//! The same formulas are the polynomial itself for s outside [0, 1] (extrapolation after an
//! early or late impact); [`PhaseRange`] says how far that is allowed.
//! Evaluation allocates nothing.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::GaitError;

/// The allowed phase range for extrapolation, default [−0.25, 1.25] (docs/model.md §3.2). Serde
/// form: the pair [min, max].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct PhaseRange {
    /// Smallest allowed s (≤ 0).
    pub min: f64,
    /// Largest allowed s (≥ 1).
    pub max: f64,
}

impl From<[f64; 2]> for PhaseRange {
    fn from([min, max]: [f64; 2]) -> Self {
        Self { min, max }
    }
}

impl From<PhaseRange> for [f64; 2] {
    fn from(r: PhaseRange) -> Self {
        [r.min, r.max]
    }
}

impl Default for PhaseRange {
    fn default() -> Self {
        Self {
            min: -0.25,
            max: 1.25,
        }
    }
}

impl PhaseRange {
    /// Checks min in [−1, 0] and max in [1, 4] (a wider range only extrapolates the polynomial
    /// further, and sizes the recording: docs/conventions.md "Setting ranges").
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`].
    pub fn validate(&self) -> Result<(), GaitError> {
        if !(self.min >= -1.0 && self.min <= 0.0) {
            return Err(GaitError::InvalidSpec {
                what: "phase_range.min",
                requirement: "in [-1, 0]",
                value: self.min,
            });
        }
        if !(self.max >= 1.0 && self.max <= 4.0) {
            return Err(GaitError::InvalidSpec {
                what: "phase_range.max",
                requirement: "in [1, 4]",
                value: self.max,
            });
        }
        Ok(())
    }

    /// Whether s lies in [min, max].
    #[must_use]
    pub fn contains(&self, s: f64) -> bool {
        s >= self.min && s <= self.max
    }
}

/// The Bernstein basis polynomial B_{i,n}(s) = C(n, i) s^i (1 − s)^{n−i} (0 for i > n).
#[must_use]
pub fn bernstein(n: usize, i: usize, s: f64) -> f64 {
    if i > n {
        return 0.0;
    }
    let mut binom = 1.0;
    for j in 0..i {
        binom = binom * (n - j) as f64 / (j + 1) as f64;
    }
    binom * powu(s, i) * powu(1.0 - s, n - i)
}

fn powu(x: f64, k: usize) -> f64 {
    let mut r = 1.0;
    for _ in 0..k {
        r *= x;
    }
    r
}

/// A Bezier polynomial of degree M with N-dimensional coefficients α_0..α_M (each `[f64; N]`;
/// for the biped N = 9 joint angles in rad, in q order).
#[derive(Clone, Debug, PartialEq)]
pub struct Bezier<const N: usize> {
    coeffs: Vec<[f64; N]>,
}

impl<const N: usize> Bezier<N> {
    /// The polynomial with coefficients `coeffs` (M + 1 of them, M ≥ 1).
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] for fewer than 2 coefficients, [`GaitError::NonFiniteInput`]
    /// for a non-finite entry.
    pub fn new(coeffs: Vec<[f64; N]>) -> Result<Self, GaitError> {
        if coeffs.len() < 2 {
            return Err(GaitError::InvalidSpec {
                what: "Bezier coefficient count",
                requirement: "at least 2 (degree >= 1)",
                value: coeffs.len() as f64,
            });
        }
        for c in &coeffs {
            super::check_finite("Bezier coefficient", c)?;
        }
        Ok(Self { coeffs })
    }

    /// The degree M.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// The coefficients α_0..α_M.
    #[must_use]
    pub fn coefficients(&self) -> &[[f64; N]] {
        &self.coeffs
    }

    /// Replaces coefficient α_i (crate-internal: used by the reset-consistent re-planning; the
    /// caller guarantees i ≤ M and finite values).
    pub(crate) fn set(&mut self, i: usize, value: [f64; N]) {
        if let Some(c) = self.coeffs.get_mut(i) {
            *c = value;
        }
    }

    /// b(s) (N).
    #[must_use]
    pub fn value(&self, s: f64) -> [f64; N] {
        let mut b = [0.0; N];
        let m = self.degree();
        for (i, a) in self.coeffs.iter().enumerate() {
            let w = bernstein(m, i, s);
            for j in 0..N {
                b[j] += w * a[j];
            }
        }
        b
    }

    /// b(s), b′(s), b″(s) (N each; derivatives with respect to s), written into the outputs.
    pub fn eval(&self, s: f64, b: &mut [f64; N], db: &mut [f64; N], ddb: &mut [f64; N]) {
        let m = self.degree();
        let mf = m as f64;
        b.fill(0.0);
        db.fill(0.0);
        ddb.fill(0.0);
        for i in 0..=m {
            let w = bernstein(m, i, s);
            let a = &self.coeffs[i];
            for j in 0..N {
                b[j] += w * a[j];
            }
            if i < m {
                let w1 = mf * bernstein(m - 1, i, s);
                let a1 = &self.coeffs[i + 1];
                for j in 0..N {
                    db[j] += w1 * (a1[j] - a[j]);
                }
            }
            if m >= 2 && i + 2 <= m {
                let w2 = mf * (mf - 1.0) * bernstein(m - 2, i, s);
                let (a1, a2) = (&self.coeffs[i + 1], &self.coeffs[i + 2]);
                for j in 0..N {
                    ddb[j] += w2 * (a2[j] - 2.0 * a1[j] + a[j]);
                }
            }
        }
    }

    /// q = b(s), q̇ = b′(s)/T, q̈ = b″(s)/T² for s = (t − τ)/T with period `period` = T (s).
    pub fn eval_time(
        &self,
        s: f64,
        period: f64,
        q: &mut [f64; N],
        qd: &mut [f64; N],
        qdd: &mut [f64; N],
    ) {
        self.eval(s, q, qd, qdd);
        let inv = 1.0 / period;
        for j in 0..N {
            qd[j] *= inv;
            qdd[j] *= inv * inv;
        }
    }
}
