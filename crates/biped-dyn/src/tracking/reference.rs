//! The desired joint trajectory q_d(t), q̇_d(t), q̈_d(t) of a tracking experiment: the built-in
//! sum of sines fitted inside the joint limits, or given samples joined by quintic Hermite
//! polynomials (each piece matches q, q̇, q̈ at both ends, so q_d is C² and q̈_d is exact).

use arc_core::urdf::JointLimits;

use super::setup::TrackingReference;
use crate::simulation::{KeyError, KeyProblem};

/// Ratio of the second sine's frequency to the first's.
const HARMONIC: f64 = 2.0;
/// Weights of the two sines (they sum to 1, so |q_d − c| ≤ A).
const WEIGHTS: [f64; 2] = [0.7, 0.3];
/// Phase step between joints (rad).
const PHASE_STEP: f64 = 0.9;

/// A joint trajectory for n joints.
#[derive(Clone, Debug, PartialEq)]
pub enum JointReference {
    /// q_d,i = c_i + A_i (0.7 sin(ω t + φ_i) + 0.3 sin(2 ω t + 2 φ_i)), φ_i = 0.9 i.
    Sines {
        /// c (n).
        center: Vec<f64>,
        /// A (n).
        amplitude: Vec<f64>,
        /// ω (rad/s).
        omega: f64,
    },
    /// Samples (rows of n values each), quintic Hermite between them; held beyond the last.
    Samples {
        /// Times.
        t: Vec<f64>,
        /// q_d rows.
        q: Vec<Vec<f64>>,
        /// q̇_d rows.
        qd: Vec<Vec<f64>>,
        /// q̈_d rows.
        qdd: Vec<Vec<f64>>,
    },
}

impl JointReference {
    /// The trajectory of `choice` for joints with `limits`.
    ///
    /// # Errors
    /// A [`KeyError`] (under `reference.`) for a centre outside the limits or of the wrong
    /// length, or samples of the wrong shape, not finite, not starting at 0 or not increasing.
    pub fn new(choice: &TrackingReference, limits: &[JointLimits]) -> Result<Self, KeyError> {
        let n = limits.len();
        match choice {
            TrackingReference::Sines {
                amplitude,
                period,
                limit_fraction,
                center,
            } => {
                let center = match center {
                    Some(c) if c.len() != n => {
                        return Err(KeyError::new(
                            "reference.center",
                            KeyProblem::Shape,
                            format!("expected {n} values (one per joint), got {}", c.len()),
                        ));
                    }
                    Some(c) => c.clone(),
                    None => limits.iter().map(middle).collect(),
                };
                let mut amp = Vec::with_capacity(n);
                for (j, (c, l)) in center.iter().zip(limits).enumerate() {
                    let room = (c - l.lower).min(l.upper - c);
                    if room <= 0.0 {
                        return Err(KeyError::range(
                            format!("reference.center[{j}]"),
                            &format!(
                                "strictly inside the joint limits [{}, {}]",
                                l.lower, l.upper
                            ),
                            *c,
                        ));
                    }
                    amp.push(amplitude.min(limit_fraction * room));
                }
                Ok(Self::Sines {
                    center,
                    amplitude: amp,
                    omega: std::f64::consts::TAU / period,
                })
            }
            TrackingReference::Samples { t, q, qd, qdd } => {
                if t[0] != 0.0
                    || t.windows(2)
                        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    return Err(KeyError::new(
                        "reference.t",
                        KeyProblem::Invalid,
                        "expected finite times starting at 0 and strictly increasing",
                    ));
                }
                for (key, rows) in [("q", q), ("qd", qd), ("qdd", qdd)] {
                    if rows.len() != t.len() {
                        return Err(KeyError::new(
                            format!("reference.{key}"),
                            KeyProblem::Shape,
                            format!(
                                "expected {} rows (one per time), got {}",
                                t.len(),
                                rows.len()
                            ),
                        ));
                    }
                    for (r, row) in rows.iter().enumerate() {
                        if row.len() != n || row.iter().any(|v| !v.is_finite()) {
                            return Err(KeyError::new(
                                format!("reference.{key}[{r}]"),
                                KeyProblem::Shape,
                                format!("expected {n} finite values, got {row:?}"),
                            ));
                        }
                    }
                }
                Ok(Self::Samples {
                    t: t.clone(),
                    q: q.clone(),
                    qd: qd.clone(),
                    qdd: qdd.clone(),
                })
            }
        }
    }

    /// Writes q_d, q̇_d, q̈_d (n each) at time t ≥ 0.
    pub fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        match self {
            Self::Sines {
                center,
                amplitude,
                omega,
            } => {
                for i in 0..center.len() {
                    let phase = PHASE_STEP * i as f64;
                    let (mut p, mut v, mut a) = (0.0, 0.0, 0.0);
                    for (k, w) in WEIGHTS.iter().enumerate() {
                        let f = if k == 0 { 1.0 } else { HARMONIC };
                        let arg = f * (omega * t + phase);
                        let wf = f * omega;
                        p += w * arg.sin();
                        v += w * wf * arg.cos();
                        a -= w * wf * wf * arg.sin();
                    }
                    q[i] = center[i] + amplitude[i] * p;
                    qd[i] = amplitude[i] * v;
                    qdd[i] = amplitude[i] * a;
                }
            }
            Self::Samples {
                t: times,
                q: qs,
                qd: qds,
                qdd: qdds,
            } => {
                let last = times.len() - 1;
                let k = times.partition_point(|&s| s <= t).clamp(1, last) - 1;
                let h = times[k + 1] - times[k];
                let s = ((t - times[k]) / h).clamp(0.0, 1.0);
                for i in 0..q.len() {
                    let ends = [
                        (qs[k][i], qds[k][i] * h, qdds[k][i] * h * h),
                        (qs[k + 1][i], qds[k + 1][i] * h, qdds[k + 1][i] * h * h),
                    ];
                    let (p, dp, ddp) = quintic_hermite(ends, s);
                    q[i] = p;
                    qd[i] = dp / h;
                    qdd[i] = ddp / (h * h);
                }
            }
        }
    }
}

/// The middle of a joint's range, 0 when a limit is infinite.
fn middle(l: &JointLimits) -> f64 {
    if l.lower.is_finite() && l.upper.is_finite() {
        0.5 * (l.lower + l.upper)
    } else {
        0.0
    }
}

/// The quintic with value, first and second derivative (in s) `ends[0]` at s = 0 and
/// `ends[1]` at s = 1, and its value and first two derivatives at s.
fn quintic_hermite(ends: [(f64, f64, f64); 2], s: f64) -> (f64, f64, f64) {
    let [(p0, v0, a0), (p1, v1, a1)] = ends;
    // p(s) = Σ c_k s^k with c0..c2 from s = 0 and c3..c5 from the conditions at s = 1.
    let c0 = p0;
    let c1 = v0;
    let c2 = 0.5 * a0;
    let c3 = 10.0 * (p1 - p0) - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
    let c4 = -15.0 * (p1 - p0) + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
    let c5 = 6.0 * (p1 - p0) - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
    let p = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
    let dp = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
    let ddp = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
    (p, dp, ddp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_matches_its_end_conditions() {
        let ends = [(0.3, -1.2, 2.5), (-0.7, 0.4, -3.0)];
        let (p0, v0, a0) = quintic_hermite(ends, 0.0);
        let (p1, v1, a1) = quintic_hermite(ends, 1.0);
        for (got, want) in [
            (p0, 0.3),
            (v0, -1.2),
            (a0, 2.5),
            (p1, -0.7),
            (v1, 0.4),
            (a1, -3.0),
        ] {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn sines_stay_inside_the_limits_and_are_consistent() {
        let limits = [
            JointLimits {
                lower: -0.2,
                upper: 1.0,
                effort: 1.0,
                velocity: 1.0,
            },
            JointLimits::none(),
        ];
        let r = JointReference::new(&TrackingReference::default(), &limits).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let (mut q2, mut qd2, mut qdd2) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let h = 1e-6;
        for k in 0..400 {
            let t = 0.01 * f64::from(k);
            r.sample(t, &mut q, &mut qd, &mut qdd);
            r.sample(t + h, &mut q2, &mut qd2, &mut qdd2);
            assert!(q[0] > -0.2 && q[0] < 1.0);
            for i in 0..2 {
                assert!(((q2[i] - q[i]) / h - qd[i]).abs() < 1e-4);
                assert!(((qd2[i] - qd[i]) / h - qdd[i]).abs() < 1e-4);
            }
        }
    }
}
