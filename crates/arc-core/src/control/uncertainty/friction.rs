//! Smoothed joint friction as an unmodeled term (the journal's motivating example of
//! unmodeled uncertainty; docs/model.md §6.4): per joint
//!
//! f̃_i(q̇) = F_c,i tanh(q̇_i / v_s,i) + b_i q̇_i,
//!
//! Coulomb level F_c ≥ 0 (N·m) smoothed over the velocity scale v_s > 0 (rad/s), viscous
//! coefficient b ≥ 0 (N·m·s/rad). On the left-hand side of M q̈ + C q̇ + G + f̃ = u it opposes
//! the motion. Bounded (by ‖F_c‖) only when b = 0.

use crate::control::ControlError;
use crate::control::uncertainty::{UnmodeledTerm, check_eval_args, check_setting, euclidean_norm};

/// F_c tanh(q̇/v_s) + b q̇ per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothFriction {
    /// F_c (n), Coulomb levels, ≥ 0.
    coulomb: Vec<f64>,
    /// v_s (n), smoothing velocities, > 0.
    velocity_scale: Vec<f64>,
    /// b (n), viscous coefficients, ≥ 0.
    viscous: Vec<f64>,
}

impl SmoothFriction {
    /// Per-joint settings, each of length n.
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] naming the offending setting.
    pub fn new(
        coulomb: &[f64],
        velocity_scale: &[f64],
        viscous: &[f64],
    ) -> Result<Self, ControlError> {
        let n = coulomb.len();
        check_setting("coulomb", coulomb, n, false)?;
        check_setting("velocity_scale", velocity_scale, n, true)?;
        check_setting("viscous", viscous, n, false)?;
        Ok(Self {
            coulomb: coulomb.to_vec(),
            velocity_scale: velocity_scale.to_vec(),
            viscous: viscous.to_vec(),
        })
    }

    /// The same F_c, v_s, b on every one of n joints.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn uniform(
        n: usize,
        coulomb: f64,
        velocity_scale: f64,
        viscous: f64,
    ) -> Result<Self, ControlError> {
        Self::new(
            &vec![coulomb; n],
            &vec![velocity_scale; n],
            &vec![viscous; n],
        )
    }
}

impl UnmodeledTerm for SmoothFriction {
    fn ndof(&self) -> usize {
        self.coulomb.len()
    }

    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        check_eval_args(self.coulomb.len(), t, q, qd, out)?;
        for i in 0..out.len() {
            out[i] =
                self.coulomb[i] * (qd[i] / self.velocity_scale[i]).tanh() + self.viscous[i] * qd[i];
        }
        Ok(())
    }

    fn norm_bound(&self) -> Option<f64> {
        if self.viscous.iter().all(|b| *b == 0.0) {
            Some(euclidean_norm(&self.coulomb))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_and_bound() {
        let mut f = SmoothFriction::uniform(2, 2.0, 0.05, 0.5).unwrap();
        let mut out = [0.0; 2];
        f.eval(0.0, &[0.0; 2], &[0.05, -2.0], &mut out).unwrap();
        assert!((out[0] - (2.0 * 1f64.tanh() + 0.025)).abs() < 1e-12);
        assert!((out[1] - (2.0 * (-40f64).tanh() - 1.0)).abs() < 1e-12);
        assert_eq!(f.norm_bound(), None);
        let g = SmoothFriction::uniform(4, 3.0, 0.05, 0.0).unwrap();
        assert_eq!(g.norm_bound(), Some(6.0));
        assert!(SmoothFriction::uniform(2, 1.0, 0.0, 0.0).is_err());
    }
}
