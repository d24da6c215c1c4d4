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
use super::planner::MAX_BEZIER_DEGREE;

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
    /// First differences α_{i+1} − α_i (M of them), the coefficients of b′/M.
    first_differences: Vec<[f64; N]>,
    /// Second differences α_{i+2} − 2α_{i+1} + α_i (M − 1 of them), the coefficients of
    /// b″/(M (M − 1)).
    second_differences: Vec<[f64; N]>,
}

impl<const N: usize> Bezier<N> {
    /// The polynomial with coefficients `coeffs` (M + 1 of them, 1 ≤ M ≤ [`MAX_BEZIER_DEGREE`]).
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
        if coeffs.len() > MAX_BEZIER_DEGREE + 1 {
            return Err(GaitError::InvalidSpec {
                what: "Bezier coefficient count",
                requirement: "at most 21 (degree <= MAX_BEZIER_DEGREE = 20)",
                value: coeffs.len() as f64,
            });
        }
        for c in &coeffs {
            super::check_finite("Bezier coefficient", c)?;
        }
        let mut bezier = Self {
            coeffs,
            first_differences: Vec::new(),
            second_differences: Vec::new(),
        };
        bezier.update_differences();
        Ok(bezier)
    }

    /// Recomputes the first and second differences from the coefficients.
    fn update_differences(&mut self) {
        let a = &self.coeffs;
        self.first_differences = a
            .windows(2)
            .map(|w| std::array::from_fn(|j| w[1][j] - w[0][j]))
            .collect();
        self.second_differences = a
            .windows(3)
            .map(|w| std::array::from_fn(|j| w[2][j] - 2.0 * w[1][j] + w[0][j]))
            .collect();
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
            self.update_differences();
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
    ///
    /// The three Bernstein bases share one table of powers s^k, (1 − s)^k and running binomial
    /// coefficients, formed by the same products as [`bernstein`], and the differences of the
    /// coefficients are formed once per polynomial, so the values are those of the module
    /// formulas with [`bernstein`] bit for bit, at O(M) basis cost instead of O(M²).
    pub fn eval(&self, s: f64, b: &mut [f64; N], db: &mut [f64; N], ddb: &mut [f64; N]) {
        let m = self.degree();
        let mf = m as f64;
        let r = 1.0 - s;
        // s^k and (1 − s)^k, k = 0..=M, by repeated multiplication as `powu` forms them
        let (mut s_pow, mut r_pow) = ([1.0; MAX_BEZIER_DEGREE + 1], [1.0; MAX_BEZIER_DEGREE + 1]);
        for k in 1..=m {
            s_pow[k] = s_pow[k - 1] * s;
            r_pow[k] = r_pow[k - 1] * r;
        }
        // C(M, i), C(M − 1, i), C(M − 2, i), advanced as `bernstein` forms them
        let (mut c0, mut c1, mut c2) = (1.0_f64, 1.0_f64, 1.0_f64);
        b.fill(0.0);
        db.fill(0.0);
        ddb.fill(0.0);
        for i in 0..=m {
            let w = c0 * s_pow[i] * r_pow[m - i];
            let a = &self.coeffs[i];
            for j in 0..N {
                b[j] += w * a[j];
            }
            if let Some(d1) = self.first_differences.get(i) {
                let w1 = mf * (c1 * s_pow[i] * r_pow[m - 1 - i]);
                for j in 0..N {
                    db[j] += w1 * d1[j];
                }
                c1 = c1 * (m - 1 - i) as f64 / (i + 1) as f64;
            }
            if let Some(d2) = self.second_differences.get(i) {
                let w2 = mf * (mf - 1.0) * (c2 * s_pow[i] * r_pow[m - 2 - i]);
                for j in 0..N {
                    ddb[j] += w2 * d2[j];
                }
                c2 = c2 * (m - 2 - i) as f64 / (i + 1) as f64;
            }
            c0 = c0 * (m - i) as f64 / (i + 1) as f64;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The module formulas term by term with [`bernstein`] (the definition `eval` must equal).
    fn by_definition<const N: usize>(b: &Bezier<N>, s: f64) -> [[f64; N]; 3] {
        let a = b.coefficients();
        let m = b.degree();
        let mf = m as f64;
        let mut out = [[0.0; N]; 3];
        for i in 0..=m {
            let w = bernstein(m, i, s);
            for j in 0..N {
                out[0][j] += w * a[i][j];
            }
            if i < m {
                let w1 = mf * bernstein(m - 1, i, s);
                for j in 0..N {
                    out[1][j] += w1 * (a[i + 1][j] - a[i][j]);
                }
            }
            if m >= 2 && i + 2 <= m {
                let w2 = mf * (mf - 1.0) * bernstein(m - 2, i, s);
                for j in 0..N {
                    out[2][j] += w2 * (a[i + 2][j] - 2.0 * a[i + 1][j] + a[i][j]);
                }
            }
        }
        out
    }

    #[test]
    fn eval_is_the_definition_bit_for_bit() {
        let mut seed = 0x1234_5678_u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for m in 1..=MAX_BEZIER_DEGREE {
            let coeffs = (0..=m).map(|_| std::array::from_fn(|_| next())).collect();
            let mut b = Bezier::<4>::new(coeffs).unwrap();
            for replaced in [false, true] {
                if replaced {
                    // a re-planned coefficient (the reset-consistent α_0, α_1) updates b′, b″
                    b.set(m / 2, std::array::from_fn(|_| next()));
                }
                for s in [-1.0, -0.25, 0.0, 0.013, 0.3, 0.5, 0.77, 1.0, 1.25, 3.7] {
                    let (mut v, mut d, mut dd) = ([0.0; 4], [0.0; 4], [0.0; 4]);
                    b.eval(s, &mut v, &mut d, &mut dd);
                    let want = by_definition(&b, s);
                    assert_eq!([v, d, dd], want, "degree {m}, s = {s}, replaced {replaced}");
                }
            }
        }
        let too_many = vec![[0.0; 4]; MAX_BEZIER_DEGREE + 2];
        assert!(matches!(
            Bezier::<4>::new(too_many),
            Err(GaitError::InvalidSpec { .. })
        ));
    }
}
