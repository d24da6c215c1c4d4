//! The baseline unmodeled term of the nominal ARC run (docs/model.md §4.3 [D]; the paper never
//! gives the f̃ of its Fig. 3, erratum 18):
//!
//! f̃_i(t, q̇) = a sin(2π ν t + i) + b tanh(q̇_i / v_s),   i = 1..n (the joint number),
//!
//! defaults a = 5 N·m, ν = 1 Hz, b = 4 N·m, v_s = 0.1 rad/s, so |f̃_i| ≤ 9 and
//! ‖f̃‖ ≤ √n·9 = 27 < h_f = 30 for n = 9.

use std::f64::consts::PI;

use crate::control::ControlError;
use crate::control::uncertainty::{UnmodeledTerm, check_eval_args};

/// f̃_i = a sin(2πνt + i) + b tanh(q̇_i / v_s).
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineUnmodeled {
    /// n.
    n: usize,
    /// a (N·m), amplitude of the sine.
    sine_amplitude: f64,
    /// ν (Hz), frequency of the sine.
    frequency: f64,
    /// b (N·m), amplitude of the tanh (smoothed Coulomb-like) part.
    tanh_amplitude: f64,
    /// v_s (rad/s), velocity scale of the tanh.
    velocity_scale: f64,
}

impl BaselineUnmodeled {
    /// The docs/model.md §4.3 defaults (a = 5, ν = 1 Hz, b = 4, v_s = 0.1) for n joints.
    #[must_use]
    pub fn paper(n: usize) -> Self {
        Self {
            n,
            sine_amplitude: 5.0,
            frequency: 1.0,
            tanh_amplitude: 4.0,
            velocity_scale: 0.1,
        }
    }

    /// Custom amplitudes (≥ 0), frequency (finite) and velocity scale (> 0).
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] naming the offending setting.
    pub fn new(
        n: usize,
        sine_amplitude: f64,
        frequency: f64,
        tanh_amplitude: f64,
        velocity_scale: f64,
    ) -> Result<Self, ControlError> {
        super::check_setting("sine_amplitude", &[sine_amplitude], 1, false)?;
        super::check_setting("tanh_amplitude", &[tanh_amplitude], 1, false)?;
        super::check_setting("velocity_scale", &[velocity_scale], 1, true)?;
        if !frequency.is_finite() {
            return Err(ControlError::setting(
                "frequency",
                format!("must be finite, got {frequency}"),
            ));
        }
        Ok(Self {
            n,
            sine_amplitude,
            frequency,
            tanh_amplitude,
            velocity_scale,
        })
    }
}

impl UnmodeledTerm for BaselineUnmodeled {
    fn ndof(&self) -> usize {
        self.n
    }

    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        check_eval_args(self.n, t, q, qd, out)?;
        for (i, (o, v)) in out.iter_mut().zip(qd).enumerate() {
            let joint = (i + 1) as f64;
            *o = self.sine_amplitude * (2.0 * PI * self.frequency * t + joint).sin()
                + self.tanh_amplitude * (v / self.velocity_scale).tanh();
        }
        Ok(())
    }

    fn norm_bound(&self) -> Option<f64> {
        Some((self.n as f64).sqrt() * (self.sine_amplitude + self.tanh_amplitude))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_and_bound() {
        let mut f = BaselineUnmodeled::paper(2);
        let mut out = [0.0; 2];
        f.eval(0.25, &[0.0; 2], &[0.1, -1e3], &mut out).unwrap();
        // i = 1: 5 sin(π/2 + 1) + 4 tanh(1); i = 2: 5 sin(π/2 + 2) − 4.
        let want = [
            5.0 * (PI / 2.0 + 1.0).sin() + 4.0 * 1f64.tanh(),
            5.0 * (PI / 2.0 + 2.0).sin() - 4.0,
        ];
        assert!((out[0] - want[0]).abs() < 1e-12 && (out[1] - want[1]).abs() < 1e-12);
        assert!((BaselineUnmodeled::paper(9).norm_bound().unwrap() - 27.0).abs() < 1e-12);
        assert!(f.eval(0.0, &[0.0; 3], &[0.0; 2], &mut out).is_err());
    }
}
