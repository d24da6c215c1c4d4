//! The robustness-test disturbance (docs/model.md §4.3 [D]; the paper's "10·(−1)^(d/2)" is garbled,
//! erratum 17): a per-joint square wave
//!
//! d_i(t) = A_i · (−1)^{⌊t/P⌋},
//!
//! defaults A_i = 10 N·m, P = 0.2 s (half a step; the literal P = 2 s is run too, docs/model.md §4.3).
//! ‖d‖ = ‖A‖ (= 30 = h_f for n = 9 and A = 10): adding it to the baseline term can exceed h_f.
//!
//! The switches t_k = k·P are integrator breakpoints ([`UnmodeledTerm::next_switch`]); ⌊t/P⌋
//! is taken against them ([`grid_index`]), and an integrator stepping onto them holds each
//! piece's sign up to its end ([`UnmodeledTerm::enter_piece`]).

use crate::control::ControlError;
use crate::control::uncertainty::{
    UnmodeledTerm, check_eval_args, check_setting, euclidean_norm, grid_index,
};

/// d_i(t) = A_i (−1)^{⌊t/P⌋}.
#[derive(Clone, Debug, PartialEq)]
pub struct SquareWave {
    /// A (n), amplitude per joint (N·m), ≥ 0.
    amplitude: Vec<f64>,
    /// P (s) > 0, the length of each constant-sign interval.
    period: f64,
    /// The sign held over the piece an integrator is in (None: the sign of t).
    piece_sign: Option<f64>,
}

impl SquareWave {
    /// The default amplitude 10 N·m and P = 0.2 s for n joints.
    #[must_use]
    pub fn paper(n: usize) -> Self {
        Self {
            amplitude: vec![10.0; n],
            period: 0.2,
            piece_sign: None,
        }
    }

    /// Per-joint amplitudes (n, each finite ≥ 0) and period P > 0.
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] naming the offending setting.
    pub fn new(amplitude: &[f64], period: f64) -> Result<Self, ControlError> {
        check_setting("amplitude", amplitude, amplitude.len(), false)?;
        check_setting("period", &[period], 1, true)?;
        Ok(Self {
            amplitude: amplitude.to_vec(),
            period,
            piece_sign: None,
        })
    }

    /// The sign (−1)^{⌊t/P⌋} at time t (finite).
    #[must_use]
    pub fn sign(&self, t: f64) -> f64 {
        if grid_index(t, self.period).rem_euclid(2) == 0 {
            1.0
        } else {
            -1.0
        }
    }
}

impl UnmodeledTerm for SquareWave {
    fn ndof(&self) -> usize {
        self.amplitude.len()
    }

    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        check_eval_args(self.amplitude.len(), t, q, qd, out)?;
        let s = self.piece_sign.unwrap_or_else(|| self.sign(t));
        for (o, a) in out.iter_mut().zip(&self.amplitude) {
            *o = a * s;
        }
        Ok(())
    }

    fn norm_bound(&self) -> Option<f64> {
        Some(euclidean_norm(&self.amplitude))
    }

    fn next_switch(&self, t: f64) -> Option<f64> {
        Some(grid_index(t, self.period).saturating_add(1) as f64 * self.period)
    }

    fn enter_piece(&mut self, start: Option<f64>) {
        self.piece_sign = start.map(|t| self.sign(t));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alternates_every_period() {
        let mut d = SquareWave::paper(2);
        let mut out = [0.0; 2];
        for (t, s) in [
            (0.0, 1.0),
            (0.1999, 1.0),
            (0.2, -1.0),
            (0.39, -1.0),
            (0.41, 1.0),
            (-0.1, -1.0),
        ] {
            d.eval(t, &[0.0; 2], &[0.0; 2], &mut out).unwrap();
            assert_eq!(out, [10.0 * s; 2], "t = {t}");
        }
        assert!((SquareWave::paper(9).norm_bound().unwrap() - 30.0).abs() < 1e-12);
        assert!(SquareWave::new(&[1.0], 0.0).is_err());
    }

    #[test]
    fn switches_are_breakpoints_and_a_piece_holds_its_sign() {
        let mut d = SquareWave::new(&[1.0], 0.1).unwrap();
        let mut out = [0.0];
        // t_43 = 43·0.1 = 4.3, but 4.3 / 0.1 = 42.99999999999999: the switch still flips
        // the sign there
        let t43: f64 = 43.0 * 0.1;
        assert_eq!((t43 / 0.1).floor(), 42.0);
        assert_eq!(d.sign(t43), -1.0);
        assert_eq!(d.sign(t43.next_down()), 1.0);
        assert_eq!(d.next_switch(t43.next_down()), Some(t43));
        assert_eq!(d.next_switch(t43), Some(44.0 * 0.1));
        d.enter_piece(Some(42.0 * 0.1));
        d.eval(t43, &[0.0], &[0.0], &mut out).unwrap();
        assert_eq!(
            out,
            [1.0],
            "the piece [t_42, t_43] holds its sign at its end"
        );
        d.enter_piece(None);
        d.eval(t43, &[0.0], &[0.0], &mut out).unwrap();
        assert_eq!(out, [-1.0]);
    }
}
