//! Encoder quantization of a measured channel (docs/model.md §4.6): each value is rounded to
//! the nearest multiple of its channel's resolution r_j,
//!
//!   y_j = r_j · round(x_j / r_j)   (r_j > 0; r_j = 0 leaves the channel exact),
//!
//! applied after the sensor noise (noise.rs), so that the controller sees what a digital
//! encoder reports.

use crate::control::ControlError;
use crate::control::checks::check_slice;
use crate::control::uncertainty::check_setting;

/// Per-channel quantization to fixed resolutions.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantization {
    /// r (m), ≥ 0 per channel; 0: not quantized.
    resolution: Vec<f64>,
}

impl Quantization {
    /// Quantization with resolutions r (m channels, each finite and ≥ 0).
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] for a negative or non-finite resolution.
    pub fn new(resolution: &[f64]) -> Result<Self, ControlError> {
        check_setting("resolution", resolution, resolution.len(), false)?;
        Ok(Self {
            resolution: resolution.to_vec(),
        })
    }

    /// Number of channels m.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.resolution.len()
    }

    /// Rounds `values` (m) in place to their channels' resolutions.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `values` does not have length m.
    pub fn apply(&self, values: &mut [f64]) -> Result<(), ControlError> {
        check_slice("values", values, self.resolution.len())?;
        for (v, r) in values.iter_mut().zip(&self.resolution) {
            if *r > 0.0 {
                *v = r * (*v / r).round();
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_to_the_nearest_multiple_per_channel() {
        let q = Quantization::new(&[0.01, 0.0, 0.5]).unwrap();
        let mut v = [0.0149, 0.123_456, -0.76];
        q.apply(&mut v).unwrap();
        assert!((v[0] - 0.01).abs() < 1e-15);
        assert_eq!(v[1], 0.123_456);
        assert!((v[2] + 1.0).abs() < 1e-15);
        assert!(Quantization::new(&[-1e-3]).is_err());
        assert!(q.apply(&mut [0.0; 2]).is_err());
    }
}
