//! The smoothed sliding-mode robust term u_r = h̃(ξ) of paper eq. (12) (docs/model.md §4.1), a
//! continuous approximation of −h_s ξ/‖ξ‖:
//!
//! φ_h = φ/(h_s + ε1),  c1 = (‖ξ‖ − φ_h)/(ε2 φ_h),
//! - ‖ξ‖ ≤ φ_h (boundary layer):                u_r = −K_s ξ
//! - φ_h < ‖ξ‖ ≤ (1 + ε2) φ_h (transition):      u_r = −(1 − c1) K_s ξ − c1 h_s ξ/‖ξ‖
//! - ‖ξ‖ > (1 + ε2) φ_h (switching):            u_r = −h_s ξ/‖ξ‖
//!
//! continuous at both boundaries (c1 = 0 at the inner one, c1 = 1 at the outer one). With K_s
//! positive definite, ξᵀu_r ≤ 0 everywhere (condition C2 of docs/model.md §6.3 erratum 10).
//!
//! Robust gain (never defined in the paper; docs/model.md §4.3 [D]):
//! h_s = ‖Y‖_F · β_M + h_f,  β_M = ‖β_max − β_min + ε_β‖ (Euclidean), which bounds
//! ‖Y β̃_π‖ + ‖f̃‖ whenever ‖f̃‖ ≤ h_f (Frobenius ≥ spectral norm, conservative).
//! Paper numbers (§4.2): φ = 30, ε1 = 1, ε2 = 0.5, K_s = 20 I, h_f = 30.

use nalgebra::{DMatrix, DVectorView, DVectorViewMut};

use crate::control::ControlError;
use crate::control::checks::{
    check_input, check_non_negative, check_positive, check_slice, check_spd,
};
use crate::control::gain_matrix::GainMatrix;

/// Which region of eq. (12) was active (for chattering diagnostics).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RobustRegion {
    /// ‖ξ‖ ≤ φ_h: linear gain −K_s ξ.
    BoundaryLayer,
    /// φ_h < ‖ξ‖ ≤ (1 + ε2) φ_h: blend of the two.
    Transition,
    /// ‖ξ‖ > (1 + ε2) φ_h: full switching term −h_s ξ/‖ξ‖.
    Switching,
}

/// Scalars of one evaluation of eq. (12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustEvaluation {
    /// The robust gain h_s used.
    pub h_s: f64,
    /// The boundary-layer width φ_h = φ/(h_s + ε1).
    pub phi_h: f64,
    /// ‖ξ‖ (Euclidean).
    pub xi_norm: f64,
    /// The blending coefficient clamped to [0, 1]: 0 in the boundary layer, 1 when switching.
    pub c1: f64,
    /// The active region.
    pub region: RobustRegion,
}

/// Gains of the robust term (K_s, φ, ε1, ε2) and of the robust gain h_s (β_M, h_f).
#[derive(Clone, Debug)]
pub struct RobustTerm {
    /// K_s (n × n), symmetric positive definite.
    k_s: GainMatrix,
    /// φ > 0.
    phi: f64,
    /// ε1 > 0.
    eps1: f64,
    /// ε2 > 0.
    eps2: f64,
    /// β_M ≥ 0, bound on ‖β̃_π‖.
    beta_m: f64,
    /// h_f ≥ 0, assumed bound on ‖f̃‖.
    h_f: f64,
}

impl RobustTerm {
    /// Builds the term from its gains.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] when K_s is not a finite symmetric positive definite
    /// square matrix, φ, ε1, ε2 are not finite and > 0, or β_M, h_f are not finite and ≥ 0.
    pub fn new(
        k_s: DMatrix<f64>,
        phi: f64,
        eps1: f64,
        eps2: f64,
        beta_m: f64,
        h_f: f64,
    ) -> Result<Self, ControlError> {
        let n = k_s.nrows();
        if n == 0 {
            return Err(ControlError::gain(
                "K_s",
                "must be at least 1x1, got 0 rows",
            ));
        }
        check_spd("K_s", &k_s, n)?;
        check_positive("phi", phi)?;
        check_positive("eps1", eps1)?;
        check_positive("eps2", eps2)?;
        check_non_negative("beta_M", beta_m)?;
        check_non_negative("h_f", h_f)?;
        Ok(Self {
            k_s: GainMatrix::new(k_s),
            phi,
            eps1,
            eps2,
            beta_m,
            h_f,
        })
    }

    /// β_M = ‖β_max − β_min + ε_β‖ (docs/model.md §4.1), the bound on ‖β̂_π − β‖ when β lies in
    /// [β_min, β_max] and β̂_π in [β_min − ε_β, β_max + ε_β]. All slices of length p.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] when the lengths differ, an entry is not finite,
    /// β_min ≥ β_max in some component or ε_β ≤ 0 in some component.
    pub fn beta_m_from_bounds(
        beta_min: &[f64],
        beta_max: &[f64],
        eps_beta: &[f64],
    ) -> Result<f64, ControlError> {
        crate::control::projection::check_box(beta_min, beta_max, eps_beta)?;
        Ok(beta_min
            .iter()
            .zip(beta_max)
            .zip(eps_beta)
            .map(|((a, b), e)| (b - a + e).powi(2))
            .sum::<f64>()
            .sqrt())
    }

    /// Number of joints n.
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.k_s.matrix().nrows()
    }

    /// K_s (n × n).
    #[must_use]
    pub fn k_s(&self) -> &DMatrix<f64> {
        self.k_s.matrix()
    }

    /// β_M.
    #[must_use]
    pub fn beta_m(&self) -> f64 {
        self.beta_m
    }

    /// h_f.
    #[must_use]
    pub fn h_f(&self) -> f64 {
        self.h_f
    }

    /// The robust gain h_s = ‖Y‖_F β_M + h_f for a regressor of Frobenius norm `y_norm_fro`.
    #[must_use]
    pub fn gain(&self, y_norm_fro: f64) -> f64 {
        y_norm_fro * self.beta_m + self.h_f
    }

    /// Evaluates eq. (12) for the sliding variable `xi` (n) with the robust gain `h_s`
    /// (≥ 0, e.g. from [`Self::gain`]) and writes u_r (n) into `u_r`. Allocation-free.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when a slice has the wrong length or `xi` a non-finite
    /// entry; [`ControlError::InvalidGain`] when `h_s` is negative or not finite.
    pub fn eval(
        &self,
        xi: &[f64],
        h_s: f64,
        u_r: &mut [f64],
    ) -> Result<RobustEvaluation, ControlError> {
        let n = self.ndof();
        check_input("xi", xi, n)?;
        check_slice("u_r", u_r, n)?;
        check_non_negative("h_s", h_s)?;
        let phi_h = self.phi / (h_s + self.eps1);
        let xi_norm = xi.iter().map(|v| v * v).sum::<f64>().sqrt();
        let xi_v = DVectorView::from_slice(xi, n);
        let (region, c1) = if xi_norm <= phi_h {
            self.k_s.gemv(u_r, -1.0, xi, 0.0);
            (RobustRegion::BoundaryLayer, 0.0)
        } else if xi_norm <= (1.0 + self.eps2) * phi_h {
            let c1 = (xi_norm - phi_h) / (self.eps2 * phi_h);
            // −(1 − c1) K_s ξ − c1 h_s ξ/‖ξ‖
            self.k_s.gemv(u_r, -(1.0 - c1), xi, 0.0);
            let mut out = DVectorViewMut::from_slice(u_r, n);
            out.axpy(-c1 * h_s / xi_norm, &xi_v, 1.0);
            (RobustRegion::Transition, c1)
        } else {
            let mut out = DVectorViewMut::from_slice(u_r, n);
            out.copy_from(&xi_v);
            out.scale_mut(-h_s / xi_norm);
            (RobustRegion::Switching, 1.0)
        };
        Ok(RobustEvaluation {
            h_s,
            phi_h,
            xi_norm,
            c1,
            region,
        })
    }
}

impl RobustTerm {
    /// The Jacobian ∂u_r/∂ξ (n × n) of eq. (12) at `xi` (n) for a fixed robust gain `h_s`,
    /// into `jac`, region by region (ξ̂ = ξ/‖ξ‖, c1′ = ξ̂ᵀ/(ε2 φ_h)):
    /// - boundary layer: −K_s;
    /// - transition: −(1 − c1) K_s − c1 h_s (I − ξ̂ξ̂ᵀ)/‖ξ‖ + (K_s ξ − h_s ξ̂) ξ̂ᵀ/(ε2 φ_h);
    /// - switching: −h_s (I − ξ̂ξ̂ᵀ)/‖ξ‖.
    ///
    /// It is the Newton matrix of the implicit (backward-Euler) robust term
    /// (implicit_robust.rs).
    ///
    /// # Errors
    /// As [`Self::eval`].
    pub fn jacobian(
        &self,
        xi: &[f64],
        h_s: f64,
        jac: &mut DMatrix<f64>,
    ) -> Result<RobustEvaluation, ControlError> {
        let n = self.ndof();
        check_input("xi", xi, n)?;
        check_non_negative("h_s", h_s)?;
        if jac.shape() != (n, n) {
            return Err(ControlError::Dynamics(
                crate::DynamicsError::DimensionMismatch {
                    what: "robust-term Jacobian",
                    expected: format!("{n}x{n}"),
                    got: format!("{}x{}", jac.nrows(), jac.ncols()),
                },
            ));
        }
        let phi_h = self.phi / (h_s + self.eps1);
        let xi_norm = xi.iter().map(|v| v * v).sum::<f64>().sqrt();
        let xi_v = DVectorView::from_slice(xi, n);
        // −(I − ξ̂ξ̂ᵀ)/‖ξ‖ scaled by `s`, added to `jac`
        let add_tangential = |jac: &mut DMatrix<f64>, s: f64| {
            for i in 0..n {
                jac[(i, i)] -= s / xi_norm;
                for j in 0..n {
                    jac[(i, j)] += s * xi[i] * xi[j] / (xi_norm * xi_norm * xi_norm);
                }
            }
        };
        let (region, c1) = if xi_norm <= phi_h {
            jac.copy_from(self.k_s.matrix());
            jac.neg_mut();
            (RobustRegion::BoundaryLayer, 0.0)
        } else if xi_norm <= (1.0 + self.eps2) * phi_h {
            let c1 = (xi_norm - phi_h) / (self.eps2 * phi_h);
            jac.copy_from(self.k_s.matrix());
            jac.scale_mut(-(1.0 - c1));
            add_tangential(jac, c1 * h_s);
            let k_xi = self.k_s.matrix() * xi_v;
            let w = self.eps2 * phi_h * xi_norm;
            for i in 0..n {
                let left = k_xi[i] - h_s * xi[i] / xi_norm;
                for j in 0..n {
                    jac[(i, j)] += left * xi[j] / w;
                }
            }
            (RobustRegion::Transition, c1)
        } else {
            jac.fill(0.0);
            add_tangential(jac, h_s);
            (RobustRegion::Switching, 1.0)
        };
        Ok(RobustEvaluation {
            h_s,
            phi_h,
            xi_norm,
            c1,
            region,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// K_s = 20 I, φ = 30, ε1 = 1, ε2 = 0.5, β_M = 2, h_f = 5; with ‖Y‖_F = 7 the gain is
    /// h_s = 19, φ_h = 30/20 = 1.5, outer boundary (1 + ε2) φ_h = 2.25.
    fn term() -> RobustTerm {
        RobustTerm::new(DMatrix::identity(2, 2) * 20.0, 30.0, 1.0, 0.5, 2.0, 5.0).unwrap()
    }

    fn eval(t: &RobustTerm, xi: &[f64], h_s: f64) -> (Vec<f64>, RobustEvaluation) {
        let mut u = vec![0.0; xi.len()];
        let ev = t.eval(xi, h_s, &mut u).unwrap();
        (u, ev)
    }

    #[test]
    fn hand_computed_values_in_each_region() {
        let t = term();
        let h_s = t.gain(7.0);
        assert_eq!(h_s, 19.0);
        // Boundary layer: ξ = [0.6, 0.8], ‖ξ‖ = 1 ≤ 1.5 → u_r = −20 ξ = [−12, −16].
        let (u, ev) = eval(&t, &[0.6, 0.8], h_s);
        assert_eq!(ev.region, RobustRegion::BoundaryLayer);
        assert!((ev.phi_h - 1.5).abs() < 1e-15);
        assert!((u[0] + 12.0).abs() < 1e-12 && (u[1] + 16.0).abs() < 1e-12);
        // Transition: ξ = [1.2, 1.6], ‖ξ‖ = 2, c1 = 0.5/0.75 = 2/3,
        // u_r = −(1/3)·20 ξ − (2/3)·19 ξ/2 = −13 ξ = [−15.6, −20.8].
        let (u, ev) = eval(&t, &[1.2, 1.6], h_s);
        assert_eq!(ev.region, RobustRegion::Transition);
        assert!((ev.c1 - 2.0 / 3.0).abs() < 1e-14);
        assert!(
            (u[0] + 15.6).abs() < 1e-12 && (u[1] + 20.8).abs() < 1e-12,
            "{u:?}"
        );
        // Switching: ξ = [3, 4], ‖ξ‖ = 5 → u_r = −19·[0.6, 0.8] = [−11.4, −15.2].
        let (u, ev) = eval(&t, &[3.0, 4.0], h_s);
        assert_eq!(ev.region, RobustRegion::Switching);
        assert!((u[0] + 11.4).abs() < 1e-12 && (u[1] + 15.2).abs() < 1e-12);
    }

    #[test]
    fn continuous_at_both_boundaries() {
        let t = term();
        let h_s = 19.0;
        let dir = [0.6, 0.8];
        for boundary in [1.5, 2.25] {
            let below: Vec<f64> = dir.iter().map(|d| d * (boundary - 1e-9)).collect();
            let above: Vec<f64> = dir.iter().map(|d| d * (boundary + 1e-9)).collect();
            let (ub, eb) = eval(&t, &below, h_s);
            let (ua, ea) = eval(&t, &above, h_s);
            assert_ne!(eb.region, ea.region, "boundary {boundary} not crossed");
            // Largest slope of eq. (12) near the boundaries: ‖∂u_r/∂ξ‖ ≲ max(K_s, h_s/(ε2 φ_h))
            // + h_s/φ_h ≈ 38; a 2e-9 step moves u_r by < 1e-7. A jump would be O(1).
            for k in 0..2 {
                assert!(
                    (ub[k] - ua[k]).abs() < 1e-7,
                    "jump at {boundary}: {ub:?} vs {ua:?}"
                );
            }
        }
    }

    #[test]
    fn xi_dot_u_r_non_positive() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // A non-diagonal SPD K_s.
        let k_s =
            DMatrix::from_row_slice(3, 3, &[20.0, 3.0, -1.0, 3.0, 15.0, 2.0, -1.0, 2.0, 10.0]);
        let t = RobustTerm::new(k_s, 30.0, 1.0, 0.5, 18.76, 30.0).unwrap();
        let mut u = [0.0; 3];
        for _ in 0..10_000 {
            let scale = 10f64.powf(rng.random_range(-4.0..1.0));
            let xi: Vec<f64> = (0..3)
                .map(|_| scale * rng.random_range(-1.0..1.0))
                .collect();
            let h_s = t.gain(rng.random_range(0.0..20.0));
            t.eval(&xi, h_s, &mut u).unwrap();
            let dot: f64 = xi.iter().zip(&u).map(|(a, b)| a * b).sum();
            assert!(dot <= 0.0, "xi.u_r = {dot}");
        }
        // ξ = 0 gives u_r = 0 (boundary layer, no division by ‖ξ‖).
        let ev = t.eval(&[0.0; 3], 40.0, &mut u).unwrap();
        assert_eq!(ev.region, RobustRegion::BoundaryLayer);
        assert_eq!(u, [0.0; 3]);
    }

    #[test]
    fn jacobian_matches_central_differences_in_every_region() {
        let k_s =
            DMatrix::from_row_slice(3, 3, &[20.0, 3.0, -1.0, 3.0, 15.0, 2.0, -1.0, 2.0, 10.0]);
        let t = RobustTerm::new(k_s, 30.0, 1.0, 0.5, 2.0, 5.0).unwrap();
        let h_s = t.gain(7.0); // φ_h = 1.5, outer boundary 2.25
        let dir = [0.48, 0.6, 0.64]; // unit length
        let mut jac = DMatrix::zeros(3, 3);
        for (norm, region) in [
            (1.0, RobustRegion::BoundaryLayer),
            (1.9, RobustRegion::Transition),
            (4.0, RobustRegion::Switching),
        ] {
            let xi: Vec<f64> = dir.iter().map(|d| d * norm).collect();
            let ev = t.jacobian(&xi, h_s, &mut jac).unwrap();
            assert_eq!(ev.region, region);
            let step = 1e-6;
            for j in 0..3 {
                let (mut plus, mut minus) = (xi.clone(), xi.clone());
                plus[j] += step;
                minus[j] -= step;
                let (up, _) = eval(&t, &plus, h_s);
                let (um, _) = eval(&t, &minus, h_s);
                for i in 0..3 {
                    let fd = (up[i] - um[i]) / (2.0 * step);
                    assert!(
                        (jac[(i, j)] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{region:?} ({i}, {j}): {} vs {fd}",
                        jac[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn bad_gains_rejected() {
        let k = DMatrix::identity(2, 2) * 20.0;
        assert!(matches!(
            RobustTerm::new(k.clone(), 0.0, 1.0, 0.5, 1.0, 1.0),
            Err(ControlError::InvalidGain { what: "phi", .. })
        ));
        assert!(matches!(
            RobustTerm::new(k.clone(), 30.0, 1.0, 0.5, 1.0, -1.0),
            Err(ControlError::InvalidGain { what: "h_f", .. })
        ));
        assert!(matches!(
            RobustTerm::new(-k, 30.0, 1.0, 0.5, 1.0, 1.0),
            Err(ControlError::InvalidGain { what: "K_s", .. })
        ));
        let b = RobustTerm::beta_m_from_bounds(&[-1.1, -0.4, -1.2], &[3.4, 2.3, 16.8], &[0.01; 3])
            .unwrap();
        // ‖[4.51, 2.71, 18.01]‖ ≈ 18.76 (docs/model.md §4.2).
        assert!((b - (4.51f64.powi(2) + 2.71f64.powi(2) + 18.01f64.powi(2)).sqrt()).abs() < 1e-12);
        assert!((b - 18.76).abs() < 0.01);
    }
}
