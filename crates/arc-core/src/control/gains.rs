//! The gains of the ARC law (docs/model.md §4.1) and their validation. The paper's values for the
//! biped (Section V, docs/model.md §4.2) are not defined here: arc-core knows no robot; they are
//! biped-dyn's `paper` module. [`ArcGains::from_scalars`] builds the gains for any n from
//! [`ScalarGains`] (each matrix gain a multiple of I) and a caller-supplied parameter box.
//!
//! | field | size | meaning | the paper's scalar value (for reference) |
//! |---|---|---|---|
//! | `a_c`, `b_c`, `c_c`, `d_c` | n × n | compensator ẋ_c = A_c x_c + B_c e, y_c = C_c x_c + D_c e | 0, 100 I, I, 20 I |
//! | `k_xi` | n × n | K_ξ, linear feedback −K_ξ ξ | 40 I |
//! | `k_s` | n × n | K_s, boundary-layer gain of eq. (12) | 20 I |
//! | `phi`, `eps1`, `eps2` | scalars | φ, ε1, ε2 of eq. (12) | 30, 1, 0.5 |
//! | `gamma` | p × p | Γ, adaptation gain of β̂̇ = −Γ Yᵀ ξ | 40 I |
//! | `beta_min`, `beta_max` | p | projection box | the model's |
//! | `eps_beta` | p | ε_β, projection margin | 0.01 each |
//! | `h_f` | scalar | assumed bound on ‖f̃‖ in h_s = ‖Y‖_F β_M + h_f | 30 |
//! | `beta_hat0` | p | β̂(0) | the model's |
//!
//! Requirements checked by [`ArcGains::validate`] (each controller checks the subset it uses
//! when it is built): consistent dimensions; every entry finite; K_ξ, K_s, Γ symmetric
//! positive definite (Cholesky); C_c invertible; A_z = [[A_c, B_c], [−C_c, −D_c]] Hurwitz
//! (condition C5); β_min < β_max componentwise; φ, ε1, ε2, ε_β > 0; h_f ≥ 0.
//!
//! Serde form: the field names below, matrices as lists of rows, vectors as lists
//! ([`crate::matrix_serde`]); an unknown key is an error.

use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::control::checks::{check_gain_vector, check_non_negative, check_positive, check_spd};
use crate::control::{Compensator, ControlError, RobustTerm, SmoothProjection};
use crate::matrix_serde::{rows, vector};

/// All gains of the ARC law and of the baselines that share its structure (AC, RC).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ArcGains {
    /// A_c (n × n).
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub a_c: DMatrix<f64>,
    /// B_c (n × n).
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub b_c: DMatrix<f64>,
    /// C_c (n × n), invertible.
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub c_c: DMatrix<f64>,
    /// D_c (n × n).
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub d_c: DMatrix<f64>,
    /// K_ξ (n × n), symmetric positive definite.
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub k_xi: DMatrix<f64>,
    /// K_s (n × n), symmetric positive definite.
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub k_s: DMatrix<f64>,
    /// φ > 0 (eq. (12)).
    pub phi: f64,
    /// ε1 > 0 (eq. (12)).
    pub eps1: f64,
    /// ε2 > 0 (eq. (12)).
    pub eps2: f64,
    /// Γ (p × p), symmetric positive definite.
    #[serde(with = "rows")]
    #[schemars(with = "Vec<Vec<f64>>")]
    pub gamma: DMatrix<f64>,
    /// β_min (p), lower corner of the parameter box (the parameters' unit, kg for masses).
    #[serde(with = "vector")]
    #[schemars(with = "Vec<f64>")]
    pub beta_min: DVector<f64>,
    /// β_max (p), upper corner of the parameter box, β_min < β_max.
    #[serde(with = "vector")]
    #[schemars(with = "Vec<f64>")]
    pub beta_max: DVector<f64>,
    /// ε_β (p), projection margins, > 0.
    #[serde(with = "vector")]
    #[schemars(with = "Vec<f64>")]
    pub eps_beta: DVector<f64>,
    /// h_f ≥ 0, the assumed bound on ‖f̃‖ (the torque unit, N·m).
    pub h_f: f64,
    /// β̂(0) (p), initial raw estimate.
    #[serde(with = "vector")]
    #[schemars(with = "Vec<f64>")]
    pub beta_hat0: DVector<f64>,
}

/// ARC gains with every matrix gain a scalar multiple of I (the form the paper gives): the
/// fields of [`ArcGains`] of the same names, without the parameter box and initial estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarGains {
    /// A_c = a_c I.
    pub a_c: f64,
    /// B_c = b_c I.
    pub b_c: f64,
    /// C_c = c_c I.
    pub c_c: f64,
    /// D_c = d_c I.
    pub d_c: f64,
    /// K_ξ = k_xi I.
    pub k_xi: f64,
    /// K_s = k_s I.
    pub k_s: f64,
    /// φ of eq. (12).
    pub phi: f64,
    /// ε1 of eq. (12).
    pub eps1: f64,
    /// ε2 of eq. (12).
    pub eps2: f64,
    /// Γ = gamma I_p.
    pub gamma: f64,
    /// ε_β in every entry.
    pub eps_beta: f64,
    /// h_f, the assumed bound on ‖f̃‖.
    pub h_f: f64,
}

impl ArcGains {
    /// The gains for n joints with every matrix gain a multiple of I (`scalars`), the
    /// parameter box and initial estimate given as slices of length p (Γ is `gamma` I_p, ε_β
    /// is `eps_beta` in every entry). Not validated here (call [`Self::validate`] or build a
    /// controller).
    #[must_use]
    pub fn from_scalars(
        n: usize,
        scalars: &ScalarGains,
        beta_min: &[f64],
        beta_max: &[f64],
        beta_hat0: &[f64],
    ) -> Self {
        let p = beta_min.len();
        let eye = |k: usize, s: f64| DMatrix::identity(k, k) * s;
        Self {
            a_c: eye(n, scalars.a_c),
            b_c: eye(n, scalars.b_c),
            c_c: eye(n, scalars.c_c),
            d_c: eye(n, scalars.d_c),
            k_xi: eye(n, scalars.k_xi),
            k_s: eye(n, scalars.k_s),
            phi: scalars.phi,
            eps1: scalars.eps1,
            eps2: scalars.eps2,
            gamma: eye(p, scalars.gamma),
            beta_min: DVector::from_column_slice(beta_min),
            beta_max: DVector::from_column_slice(beta_max),
            eps_beta: DVector::from_element(p, scalars.eps_beta),
            h_f: scalars.h_f,
            beta_hat0: DVector::from_column_slice(beta_hat0),
        }
    }

    /// Returns the gains with K_ξ = k I (e.g. 60 for the AC baseline, docs/model.md §4.4).
    #[must_use]
    pub fn with_k_xi(mut self, k: f64) -> Self {
        let n = self.ndof();
        self.k_xi = DMatrix::identity(n, n) * k;
        self
    }

    /// Number of joints n (rows of A_c).
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.a_c.nrows()
    }

    /// Number of parameters p (length of β̂(0)).
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.beta_hat0.len()
    }

    /// β_M = ‖β_max − β_min + ε_β‖.
    ///
    /// # Errors
    /// As [`RobustTerm::beta_m_from_bounds`].
    pub fn beta_m(&self) -> Result<f64, ControlError> {
        RobustTerm::beta_m_from_bounds(
            self.beta_min.as_slice(),
            self.beta_max.as_slice(),
            self.eps_beta.as_slice(),
        )
    }

    /// Checks every requirement listed in the module docs.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first failing gain and the offending value.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.compensator()?;
        self.check_k_xi()?;
        self.check_adaptation()?;
        self.robust_term()?;
        self.projection()?;
        Ok(())
    }

    /// The compensator (validates A_c, B_c, C_c, D_c).
    pub(crate) fn compensator(&self) -> Result<Compensator, ControlError> {
        Compensator::new(
            self.a_c.clone(),
            self.b_c.clone(),
            self.c_c.clone(),
            self.d_c.clone(),
        )
    }

    /// Validates K_ξ (n × n, SPD).
    pub(crate) fn check_k_xi(&self) -> Result<(), ControlError> {
        check_spd("K_xi", &self.k_xi, self.ndof())
    }

    /// Validates Γ (p × p, SPD) and β̂(0) (p, finite).
    pub(crate) fn check_adaptation(&self) -> Result<(), ControlError> {
        let p = self.nparams();
        if p == 0 {
            return Err(ControlError::gain(
                "beta_hat0",
                "needs at least one parameter, got 0",
            ));
        }
        check_gain_vector("beta_hat0", &self.beta_hat0, p)?;
        check_spd("Gamma", &self.gamma, p)
    }

    /// Validates β̂(0) alone (p, finite) for the frozen-estimate baseline.
    pub(crate) fn check_beta_hat0(&self) -> Result<(), ControlError> {
        let p = self.nparams();
        if p == 0 {
            return Err(ControlError::gain(
                "beta_hat0",
                "needs at least one parameter, got 0",
            ));
        }
        check_gain_vector("beta_hat0", &self.beta_hat0, p)
    }

    /// The robust term (validates K_s, φ, ε1, ε2, h_f and the parameter box).
    pub(crate) fn robust_term(&self) -> Result<RobustTerm, ControlError> {
        let n = self.ndof();
        check_spd("K_s", &self.k_s, n)?;
        check_positive("phi", self.phi)?;
        check_positive("eps1", self.eps1)?;
        check_positive("eps2", self.eps2)?;
        check_non_negative("h_f", self.h_f)?;
        self.check_box_lengths()?;
        let beta_m = self.beta_m()?;
        RobustTerm::new(
            self.k_s.clone(),
            self.phi,
            self.eps1,
            self.eps2,
            beta_m,
            self.h_f,
        )
    }

    /// The projection (validates the parameter box).
    pub(crate) fn projection(&self) -> Result<SmoothProjection, ControlError> {
        self.check_box_lengths()?;
        SmoothProjection::new(
            self.beta_min.as_slice(),
            self.beta_max.as_slice(),
            self.eps_beta.as_slice(),
        )
    }

    fn check_box_lengths(&self) -> Result<(), ControlError> {
        let p = self.nparams();
        for (what, v) in [
            ("beta_min", &self.beta_min),
            ("beta_max", &self.beta_max),
            ("eps_beta", &self.eps_beta),
        ] {
            check_gain_vector(what, v, p)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's scalar gains, n = 9, with a box β ∈ [−1, 3]³ around β̂(0) = 1.
    /// Valid scalar gains (compensator poles −5, −5).
    const SCALARS: ScalarGains = ScalarGains {
        a_c: 0.0,
        b_c: 25.0,
        c_c: 1.0,
        d_c: 10.0,
        k_xi: 10.0,
        k_s: 5.0,
        phi: 2.0,
        eps1: 1.0,
        eps2: 0.5,
        gamma: 4.0,
        eps_beta: 0.01,
        h_f: 1.0,
    };

    fn sample() -> ArcGains {
        ArcGains::from_scalars(9, &SCALARS, &[-1.0; 3], &[3.0; 3], &[1.0; 3])
    }

    #[test]
    fn scalar_gains_validate() {
        let g = sample();
        assert_eq!((g.ndof(), g.nparams()), (9, 3));
        g.validate().unwrap();
        // β_M = ‖[4.01, 4.01, 4.01]‖ = 4.01 √3
        assert!((g.beta_m().unwrap() - 4.01 * 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(g.clone().with_k_xi(60.0).k_xi[(4, 4)], 60.0);
    }

    fn expect(g: &ArcGains, what: &str) -> String {
        match g.validate() {
            Err(ControlError::InvalidGain { what: w, reason }) => {
                assert_eq!(w, what, "{reason}");
                reason
            }
            other => panic!("expected InvalidGain {what}, got {other:?}"),
        }
    }

    #[test]
    fn bad_gains_rejected_with_named_errors() {
        let mut g = sample();
        g.k_xi[(2, 2)] = -1.0;
        let r = expect(&g, "K_xi");
        assert!(r.contains("positive definite") && r.contains("-1"), "{r}");

        let mut g = sample();
        g.k_xi[(0, 1)] = 3.0;
        let r = expect(&g, "K_xi");
        assert!(r.contains("symmetric"), "{r}");

        let mut g = sample();
        g.d_c = -g.d_c.clone();
        let r = expect(&g, "A_z");
        assert!(r.contains("Hurwitz"), "{r}");

        let mut g = sample();
        g.c_c[(3, 3)] = 0.0;
        expect(&g, "C_c");

        let mut g = sample();
        g.gamma = DMatrix::identity(2, 2);
        let r = expect(&g, "Gamma");
        assert!(r.contains("3x3"), "{r}");

        let mut g = sample();
        g.beta_min[1] = 3.5;
        let r = expect(&g, "beta_min");
        assert!(r.contains("3.5"), "{r}");

        let mut g = sample();
        g.phi = 0.0;
        expect(&g, "phi");
        let mut g = sample();
        g.eps2 = f64::NAN;
        expect(&g, "eps2");
        let mut g = sample();
        g.h_f = -1.0;
        expect(&g, "h_f");
        let mut g = sample();
        g.eps_beta[0] = 0.0;
        expect(&g, "eps_beta");
        let mut g = sample();
        g.beta_hat0[0] = f64::INFINITY;
        expect(&g, "beta_hat0");
        let mut g = sample();
        g.k_s = DMatrix::identity(8, 8);
        expect(&g, "K_s");
    }
}
