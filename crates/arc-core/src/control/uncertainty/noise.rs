//! Deterministic sensor noise (docs/model.md §5 robustness studies [D]): per channel j
//!
//! n_j(t) = σ_j · g(seed, k, j),   k = ⌊t/Δ⌋, i.e. t_k ≤ t < t_{k+1} with t_k = k·Δ,
//!
//! piecewise constant over each sample period Δ, with g a standard normal drawn from a hash of
//! (seed, sample index k, channel j) — SplitMix64 mixing, then Box–Muller. Because the value
//! is a pure function of (seed, k, j), an adaptive-step integrator that revisits or rejects
//! steps sees the same noise, so runs are reproducible and step-size independent (up to the Δ
//! grid). The sample instants t_k are the floating-point products k·Δ and the index of t is
//! taken against them ([`SensorNoise::sample_index`]), so a time exactly on an instant gets
//! its new sample and an integrator that stops at the instants ([`SensorNoise::sample_time`])
//! can hold one sample over each piece [t_k, t_{k+1}] ([`SensorNoise::eval_sample`]).

use std::f64::consts::PI;

use crate::control::ControlError;
use crate::control::checks::check_slice;
use crate::control::uncertainty::{Quantization, check_setting, grid_index};

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform in the open interval (0, 1) from the top 53 bits of a hash.
fn unit_open(h: u64) -> f64 {
    ((h >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number that depends only on (seed, sample index, channel).
#[must_use]
pub fn hashed_standard_normal(seed: u64, sample: i64, channel: u64) -> f64 {
    // Sample index as two's-complement bits: negative indices (t < 0) are distinct too.
    let h1 = splitmix64(seed ^ splitmix64((sample as u64) ^ splitmix64(channel)));
    let h2 = splitmix64(h1);
    let (u1, u2) = (unit_open(h1), unit_open(h2));
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// Piecewise-constant Gaussian noise on m channels.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorNoise {
    /// Seed of the hash.
    seed: u64,
    /// Δ (s) > 0, the sample period.
    period: f64,
    /// σ (m), standard deviation per channel, ≥ 0.
    sigma: Vec<f64>,
    /// Encoder quantization applied after the noise (None: exact).
    quantization: Option<Quantization>,
}

impl SensorNoise {
    /// Noise with sample period Δ > 0 and standard deviations σ (m channels, each ≥ 0).
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] naming the offending setting.
    pub fn new(seed: u64, period: f64, sigma: &[f64]) -> Result<Self, ControlError> {
        check_setting("period", &[period], 1, true)?;
        check_setting("sigma", sigma, sigma.len(), false)?;
        Ok(Self {
            seed,
            period,
            sigma: sigma.to_vec(),
            quantization: None,
        })
    }

    /// The same noise followed by `quantization` (quantization.rs) on the same m channels.
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] when the quantization has another number of channels.
    pub fn with_quantization(mut self, quantization: Quantization) -> Result<Self, ControlError> {
        if quantization.channels() != self.sigma.len() {
            return Err(ControlError::setting(
                "resolution",
                format!(
                    "expected {} channels, got {}",
                    self.sigma.len(),
                    quantization.channels()
                ),
            ));
        }
        self.quantization = Some(quantization);
        Ok(self)
    }

    /// Rounds measured values (m, noise already added) to the encoder resolutions; a no-op
    /// without quantization.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `values` does not have length m.
    pub fn quantize(&self, values: &mut [f64]) -> Result<(), ControlError> {
        match &self.quantization {
            Some(q) => q.apply(values),
            None => Ok(()),
        }
    }

    /// Number of channels m.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.sigma.len()
    }

    /// The sample index k of t: t_k ≤ t < t_{k+1} for the instants t_k = k·Δ as computed by
    /// [`SensorNoise::sample_time`] (⌊t/Δ⌋ corrected by one where the division rounds across
    /// an instant, e.g. t_43 = 43·0.1 = 4.3 but 4.3/0.1 = 42.99999999999999; saturating for
    /// |t/Δ| beyond the i64 range).
    #[must_use]
    pub fn sample_index(&self, t: f64) -> i64 {
        grid_index(t, self.period)
    }

    /// The sample instant t_k = k·Δ (s), where sample k starts.
    #[must_use]
    pub fn sample_time(&self, k: i64) -> f64 {
        k as f64 * self.period
    }

    /// Writes the noise (m) of sample k, held over [t_k, t_{k+1}), into `out`.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `out` does not have length m.
    pub fn eval_sample(&self, k: i64, out: &mut [f64]) -> Result<(), ControlError> {
        check_slice("out", out, self.sigma.len())?;
        for (j, (o, s)) in out.iter_mut().zip(&self.sigma).enumerate() {
            *o = s * hashed_standard_normal(self.seed, k, j as u64);
        }
        Ok(())
    }

    /// Writes the noise (m) at time t into `out`.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `out` does not have length m or t is not finite.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), ControlError> {
        crate::control::checks::check_input("t", &[t], 1)?;
        self.eval_sample(self.sample_index(t), out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_constant_and_reproducible() {
        let n = SensorNoise::new(7, 1e-3, &[0.01, 0.02]).unwrap();
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        n.eval(0.0101, &mut a).unwrap();
        n.eval(0.0109, &mut b).unwrap();
        assert_eq!(a, b);
        n.eval(0.0111, &mut b).unwrap();
        assert_ne!(a, b);
        let n2 = SensorNoise::new(7, 1e-3, &[0.01, 0.02]).unwrap();
        n2.eval(0.0101, &mut b).unwrap();
        assert_eq!(a, b);
        let n3 = SensorNoise::new(8, 1e-3, &[0.01, 0.02]).unwrap();
        n3.eval(0.0101, &mut b).unwrap();
        assert_ne!(a, b);
        assert!(SensorNoise::new(1, 0.0, &[1.0]).is_err());
    }

    #[test]
    fn sample_index_agrees_with_the_instants() {
        let n = SensorNoise::new(3, 0.1, &[1.0]).unwrap();
        // t_43 = 4.3, but 4.3 / 0.1 = 42.99999999999999: plain ⌊t/Δ⌋ gives 42
        assert_eq!((n.sample_time(43) / 0.1).floor(), 42.0);
        for k in -2000_i64..2000 {
            let t = n.sample_time(k);
            assert_eq!(n.sample_index(t), k, "at t_{k} = {t}");
            assert_eq!(n.sample_index(t.next_down()), k - 1, "just before t_{k}");
            assert_eq!(n.sample_index(t.next_up()), k, "just after t_{k}");
        }
        let (mut a, mut b) = ([0.0], [0.0]);
        n.eval(4.35, &mut a).unwrap();
        n.eval_sample(43, &mut b).unwrap();
        assert_eq!(a, b);
        n.eval(4.3, &mut a).unwrap();
        assert_eq!(a, b, "an instant gets its new sample");
    }

    #[test]
    fn standard_normal_moments() {
        // 40 000 samples: the standard error of the mean is 0.005, of the variance ≈ 0.007;
        // 5-sigma tolerances.
        let m = 40_000;
        let xs: Vec<f64> = (0..m)
            .map(|k| hashed_standard_normal(42, k - 20_000, 3))
            .collect();
        let mean = xs.iter().sum::<f64>() / m as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1) as f64;
        let frac_1sigma = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / m as f64;
        assert!(mean.abs() < 0.025, "mean {mean}");
        assert!((var - 1.0).abs() < 0.035, "var {var}");
        assert!(
            (frac_1sigma - 0.6827).abs() < 0.012,
            "P(|x|<1) = {frac_1sigma}"
        );
    }
}
