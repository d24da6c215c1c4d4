//! A sum of unmodeled terms, f̃ = Σ_k f̃_k (e.g. the baseline term plus the square wave of the
//! robustness test, docs/model.md §4.3). Its bound is the triangle-inequality sum of the terms'
//! bounds (`None` if any term is unbounded).

use crate::control::ControlError;
use crate::control::uncertainty::{UnmodeledTerm, check_eval_args};

/// Σ_k f̃_k over boxed terms of equal n.
pub struct SumOfTerms {
    /// n.
    n: usize,
    /// The terms, each with `ndof() == n`.
    terms: Vec<Box<dyn UnmodeledTerm>>,
    /// Scratch (n) for one term's value.
    scratch: Vec<f64>,
}

impl std::fmt::Debug for SumOfTerms {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SumOfTerms")
            .field("n", &self.n)
            .field("terms", &self.terms.len())
            .finish()
    }
}

impl SumOfTerms {
    /// The sum of `terms` over n joints (an empty list is f̃ = 0).
    ///
    /// # Errors
    /// [`ControlError::InvalidSetting`] when a term's `ndof()` differs from n.
    pub fn new(n: usize, terms: Vec<Box<dyn UnmodeledTerm>>) -> Result<Self, ControlError> {
        if let Some(k) = terms.iter().position(|t| t.ndof() != n) {
            return Err(ControlError::setting(
                "terms",
                format!("term {k} has {} joints, expected {n}", terms[k].ndof()),
            ));
        }
        Ok(Self {
            n,
            terms,
            scratch: vec![0.0; n],
        })
    }

    /// Number of terms.
    #[must_use]
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// True when there is no term (f̃ = 0).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

impl UnmodeledTerm for SumOfTerms {
    fn ndof(&self) -> usize {
        self.n
    }

    fn eval(&mut self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        check_eval_args(self.n, t, q, qd, out)?;
        out.fill(0.0);
        for term in &mut self.terms {
            term.eval(t, q, qd, &mut self.scratch)?;
            for (o, s) in out.iter_mut().zip(&self.scratch) {
                *o += s;
            }
        }
        Ok(())
    }

    fn norm_bound(&self) -> Option<f64> {
        self.terms.iter().map(|t| t.norm_bound()).sum()
    }

    fn next_switch(&self, t: f64) -> Option<f64> {
        self.terms
            .iter()
            .filter_map(|term| term.next_switch(t))
            .reduce(f64::min)
    }

    fn enter_piece(&mut self, start: Option<f64>) {
        for term in &mut self.terms {
            term.enter_piece(start);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::uncertainty::{BaselineUnmodeled, SmoothFriction, SquareWave};

    #[test]
    fn sums_values_and_bounds() {
        let mut s = SumOfTerms::new(
            2,
            vec![
                Box::new(BaselineUnmodeled::paper(2)),
                Box::new(SquareWave::paper(2)),
            ],
        )
        .unwrap();
        let mut out = [0.0; 2];
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        let (q, qd) = ([0.1, 0.2], [0.3, -0.4]);
        s.eval(0.3, &q, &qd, &mut out).unwrap();
        BaselineUnmodeled::paper(2)
            .eval(0.3, &q, &qd, &mut a)
            .unwrap();
        SquareWave::paper(2).eval(0.3, &q, &qd, &mut b).unwrap();
        for k in 0..2 {
            assert!((out[k] - a[k] - b[k]).abs() < 1e-14);
        }
        let want = 2f64.sqrt() * 9.0 + 2f64.sqrt() * 10.0;
        assert!((s.norm_bound().unwrap() - want).abs() < 1e-12);
        let with_viscous = SumOfTerms::new(
            2,
            vec![Box::new(SmoothFriction::uniform(2, 1.0, 0.1, 1.0).unwrap())],
        )
        .unwrap();
        assert_eq!(with_viscous.norm_bound(), None);
        assert_eq!(SumOfTerms::new(3, vec![]).unwrap().norm_bound(), Some(0.0));
        assert!(SumOfTerms::new(3, vec![Box::new(SquareWave::paper(2))]).is_err());
    }
}
