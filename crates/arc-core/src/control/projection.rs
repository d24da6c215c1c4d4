//! The smooth parameter projection β̂_π = π(β̂) of docs/model.md §4.3 (conditions C3/C4 of the
//! paper, with docs/model.md §6.3 erratum 14), applied per component with box [a, b] = [β_min,i,
//! β_max,i] and margin ε = ε_β,i:
//!
//! π(x) = x                          for a ≤ x ≤ b,
//! π(x) = b + ε tanh((x − b)/ε)      for x > b,
//! π(x) = a − ε tanh((a − x)/ε)      for x < a.
//!
//! π is the identity on the box (C3), its range lies in [a − ε, b + ε] (C4), and it is C²
//! (π' = 1 and π'' = 0 on both sides of each boundary; π''' jumps). Derivative:
//! π'(x) = 1 inside, sech²((x − b)/ε) above, sech²((a − x)/ε) below, in (0, 1] (in floating point it underflows to 0 far outside
//! the box, e.g. at 20 ε_β away).

use crate::control::ControlError;

/// π(x) for one component with box [a, b] and margin ε (a < b, ε > 0 assumed, see
/// [`SmoothProjection::new`] for the validated vector form).
#[must_use]
pub fn smooth_project(x: f64, a: f64, b: f64, eps: f64) -> f64 {
    if x > b {
        b + eps * ((x - b) / eps).tanh()
    } else if x < a {
        a - eps * ((a - x) / eps).tanh()
    } else {
        x
    }
}

/// π'(x) for one component with box [a, b] and margin ε.
#[must_use]
pub fn smooth_project_derivative(x: f64, a: f64, b: f64, eps: f64) -> f64 {
    let sech2 = |s: f64| {
        let t = s.tanh();
        1.0 - t * t
    };
    if x > b {
        sech2((x - b) / eps)
    } else if x < a {
        sech2((a - x) / eps)
    } else {
        1.0
    }
}

/// Checks a parameter box: equal lengths, finite, β_min < β_max and ε_β > 0 componentwise.
pub(crate) fn check_box(lower: &[f64], upper: &[f64], eps: &[f64]) -> Result<(), ControlError> {
    let p = lower.len();
    if upper.len() != p {
        return Err(ControlError::gain(
            "beta_max",
            format!("length {} differs from beta_min's {p}", upper.len()),
        ));
    }
    if eps.len() != p {
        return Err(ControlError::gain(
            "eps_beta",
            format!("length {} differs from beta_min's {p}", eps.len()),
        ));
    }
    for (what, v) in [("beta_min", lower), ("beta_max", upper), ("eps_beta", eps)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(ControlError::gain(
                what,
                format!("entry {i} is not finite ({})", v[i]),
            ));
        }
    }
    for i in 0..p {
        if lower[i] >= upper[i] {
            return Err(ControlError::gain(
                "beta_min",
                format!(
                    "entry {i}: beta_min = {} must be < beta_max = {}",
                    lower[i], upper[i]
                ),
            ));
        }
        if eps[i] <= 0.0 {
            return Err(ControlError::gain(
                "eps_beta",
                format!("entry {i} must be > 0, got {}", eps[i]),
            ));
        }
    }
    Ok(())
}

/// The componentwise smooth projection onto the box [β_min, β_max] with margins ε_β.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothProjection {
    /// β_min (p).
    lower: Vec<f64>,
    /// β_max (p).
    upper: Vec<f64>,
    /// ε_β (p), margins of the enlarged box.
    eps: Vec<f64>,
}

impl SmoothProjection {
    /// Builds the projection from β_min, β_max and ε_β, each of length p.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] when lengths differ, an entry is not finite,
    /// β_min,i ≥ β_max,i or ε_β,i ≤ 0.
    pub fn new(lower: &[f64], upper: &[f64], eps: &[f64]) -> Result<Self, ControlError> {
        check_box(lower, upper, eps)?;
        Ok(Self {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            eps: eps.to_vec(),
        })
    }

    /// Number of components p.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// True when p = 0.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }

    /// β_min (p).
    #[must_use]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// β_max (p).
    #[must_use]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// ε_β (p).
    #[must_use]
    pub fn eps(&self) -> &[f64] {
        &self.eps
    }

    /// True when every component of `x` (p) lies in [β_min, β_max] (where π is the identity).
    #[must_use]
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.len()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (a, b))| *a <= *v && *v <= *b)
    }

    /// Writes π(x) (p) into `out`. Allocation-free.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `x` or `out` does not have length p.
    pub fn project_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        self.check(x, out)?;
        for i in 0..self.len() {
            out[i] = smooth_project(x[i], self.lower[i], self.upper[i], self.eps[i]);
        }
        Ok(())
    }

    /// Writes the diagonal Jacobian π'(x) (p) into `out`. Allocation-free.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when `x` or `out` does not have length p.
    pub fn derivative_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), ControlError> {
        self.check(x, out)?;
        for i in 0..self.len() {
            out[i] = smooth_project_derivative(x[i], self.lower[i], self.upper[i], self.eps[i]);
        }
        Ok(())
    }

    fn check(&self, x: &[f64], out: &[f64]) -> Result<(), ControlError> {
        crate::control::checks::check_slice("x", x, self.len())?;
        crate::control::checks::check_slice("out", out, self.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = -1.1;
    const B: f64 = 3.4;
    const EPS: f64 = 0.01;

    #[test]
    fn identity_inside() {
        for k in 0..=100 {
            let x = A + (B - A) * f64::from(k) / 100.0;
            assert_eq!(smooth_project(x, A, B, EPS), x);
            assert_eq!(smooth_project_derivative(x, A, B, EPS), 1.0);
        }
    }

    #[test]
    fn bounds_respected_for_extreme_inputs() {
        for x in [1e6, -1e6, 1e3, -1e3, B + 0.5, A - 0.5, f64::MAX, -f64::MAX] {
            let y = smooth_project(x, A, B, EPS);
            assert!((A - EPS..=B + EPS).contains(&y), "pi({x}) = {y}");
        }
        assert_eq!(smooth_project(1e6, A, B, EPS), B + EPS);
        assert_eq!(smooth_project(-1e6, A, B, EPS), A - EPS);
        // Strictly inside the enlarged box for moderate excursions.
        let y = smooth_project(B + EPS, A, B, EPS);
        assert!(y < B + EPS && y > B);
    }

    #[test]
    fn continuous_and_c1_at_both_boundaries() {
        let h = 1e-7;
        for c in [A, B] {
            let f = |x| smooth_project(x, A, B, EPS);
            // Continuity: values at c ± 1e-12 agree with π(c) = c.
            assert!((f(c + 1e-12) - c).abs() < 1e-11);
            assert!((f(c - 1e-12) - c).abs() < 1e-11);
            // One-sided finite differences: slope 1 on both sides (C¹). Truncation of the
            // one-sided difference is h·|π''|/2 = 0 on the identity side and ~h²/ε² ≈ 1e-10
            // on the tanh side (π'' vanishes at the boundary); round-off ε_mach·|c|/h ≈ 1e-9.
            let right = (f(c + h) - f(c)) / h;
            let left = (f(c) - f(c - h)) / h;
            assert!((right - 1.0).abs() < 1e-7, "right slope at {c}: {right}");
            assert!((left - 1.0).abs() < 1e-7, "left slope at {c}: {left}");
            assert_eq!(smooth_project_derivative(c, A, B, EPS), 1.0);
            assert!((smooth_project_derivative(c + 1e-12, A, B, EPS) - 1.0).abs() < 1e-15);
            assert!((smooth_project_derivative(c - 1e-12, A, B, EPS) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn derivative_matches_central_difference() {
        // Central differences, h = 1e-7 on a tanh of width ε = 0.01: truncation
        // h²|π'''|/6 ≈ 1e-14·(2/ε²) ≈ 3e-10, round-off ε_mach·|x|/h ≈ 1e-8 → tolerance 1e-7.
        let h = 1e-7;
        let mut xs = vec![];
        for k in -40..=40 {
            let d = f64::from(k) * 0.0013 + 0.00017;
            xs.push(B + d);
            xs.push(A + d);
        }
        xs.extend([0.0, 1.0, 10.0, -10.0]);
        for x in xs {
            let fd =
                (smooth_project(x + h, A, B, EPS) - smooth_project(x - h, A, B, EPS)) / (2.0 * h);
            let d = smooth_project_derivative(x, A, B, EPS);
            assert!((fd - d).abs() < 1e-7, "x = {x}: fd {fd} vs {d}");
            assert!((0.0..=1.0).contains(&d));
        }
    }

    #[test]
    fn vector_form_and_validation() {
        let p = SmoothProjection::new(&[-1.1, -0.4, -1.2], &[3.4, 2.3, 16.8], &[0.01; 3]).unwrap();
        let mut out = [0.0; 3];
        p.project_into(&[2.7, 5.0, -1e6], &mut out).unwrap();
        assert_eq!(out[0], 2.7);
        assert!(out[1] > 2.3 && out[1] <= 2.31);
        assert_eq!(out[2], -1.21);
        assert!(p.contains(&[2.7, 2.1, 10.8]));
        assert!(!p.contains(&[2.7, 2.4, 10.8]));
        assert!(p.project_into(&[0.0; 2], &mut out).is_err());
        let err = SmoothProjection::new(&[1.0], &[1.0], &[0.01]).unwrap_err();
        assert!(
            matches!(
                err,
                ControlError::InvalidGain {
                    what: "beta_min",
                    ..
                }
            ),
            "{err}"
        );
        let err = SmoothProjection::new(&[0.0], &[1.0], &[0.0]).unwrap_err();
        assert!(
            matches!(
                err,
                ControlError::InvalidGain {
                    what: "eps_beta",
                    ..
                }
            ),
            "{err}"
        );
    }
}
