//! A wrapper that records the norm ‖f̃‖₂ actually seen during a run, so the run can report it
//! against the h_f assumed by the robust gain h_s = ‖Y‖_F β_M + h_f (docs/model.md §4.3).

use crate::control::ControlError;
use crate::control::uncertainty::{UnmodeledTerm, euclidean_norm};

/// What a [`Measured`] term saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormReport {
    /// Largest ‖f̃‖ over all evaluations (0 before the first).
    pub max_norm: f64,
    /// ‖f̃‖ of the last evaluation.
    pub last_norm: f64,
    /// Number of evaluations.
    pub evaluations: u64,
    /// Number of evaluations with ‖f̃‖ > h_f.
    pub exceedances: u64,
    /// The h_f compared against.
    pub h_f: f64,
    /// The a-priori bound of the wrapped term.
    pub a_priori_bound: Option<f64>,
}

/// Any [`UnmodeledTerm`] with a norm log.
#[derive(Clone, Debug)]
pub struct Measured<T> {
    inner: T,
    report: NormReport,
}

impl<T: UnmodeledTerm> Measured<T> {
    /// Wraps `inner`, comparing each evaluation with `h_f`.
    #[must_use]
    pub fn new(inner: T, h_f: f64) -> Self {
        let a_priori_bound = inner.norm_bound();
        Self {
            inner,
            report: NormReport {
                max_norm: 0.0,
                last_norm: 0.0,
                evaluations: 0,
                exceedances: 0,
                h_f,
                a_priori_bound,
            },
        }
    }

    /// The log so far.
    #[must_use]
    pub fn report(&self) -> NormReport {
        self.report
    }

    /// The wrapped term.
    #[must_use]
    pub fn inner(&self) -> &T {
        &self.inner
    }
}

impl<T: UnmodeledTerm> UnmodeledTerm for Measured<T> {
    fn ndof(&self) -> usize {
        self.inner.ndof()
    }

    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        self.inner.eval(t, q, qd, out)?;
        let norm = euclidean_norm(out);
        let r = &mut self.report;
        r.last_norm = norm;
        r.max_norm = r.max_norm.max(norm);
        r.evaluations += 1;
        if norm > r.h_f {
            r.exceedances += 1;
        }
        Ok(())
    }

    fn norm_bound(&self) -> Option<f64> {
        self.inner.norm_bound()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::uncertainty::SquareWave;

    #[test]
    fn records_norms() {
        let mut m = Measured::new(SquareWave::new(&[3.0, 4.0], 1.0).unwrap(), 4.5);
        let mut out = [0.0; 2];
        m.eval(0.5, &[0.0; 2], &[0.0; 2], &mut out).unwrap();
        m.eval(1.5, &[0.0; 2], &[0.0; 2], &mut out).unwrap();
        let r = m.report();
        assert_eq!((r.evaluations, r.exceedances), (2, 2));
        assert!((r.max_norm - 5.0).abs() < 1e-15 && (r.last_norm - 5.0).abs() < 1e-15);
        assert_eq!(r.a_priori_bound, Some(5.0));
    }
}
