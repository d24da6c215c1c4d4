//! The dynamic compensator of the ARC law (docs/model.md §4.1; its equation is missing from
//! the paper text, docs/model.md §6.3 erratum 16, and is reconstructed from the z-dynamics):
//!
//! ẋ_c = A_c x_c + B_c e,  y_c = C_c x_c + D_c e,  ẏ_c = C_c ẋ_c + D_c ė,
//!
//! with e = q − q_d. From y_c and ẏ_c, [`Compensator::evaluate`] also forms the sliding
//! variable of eq. (9), ξ = ė + y_c = q̇ − q̇_r, with q̇_r = q̇_d − y_c and q̈_r = q̈_d − ẏ_c
//! (sliding_variable.rs). The error system z = [x_c; e] obeys ż = A_z z + B_z ξ with
//! A_z = [[A_c, B_c], [−C_c, −D_c]], B_z = [0; I]; condition (C5) asks A_z to be Hurwitz.
//!
//! Step-start reset, corrected eq. (13) (docs/model.md §4.1 and §6.3 erratum 1): at t = 0 and at
//! every impact choose x_c so that ξ(T_k⁺) = 0, i.e. solve C_c x_c = −ė − D_c e (with C_c = I:
//! x_c = −ė − D_c e). This requires n_c = n and C_c invertible, which [`Compensator::new`]
//! enforces.
//!
//! The paper's values (docs/model.md §4.2): A_c = 0, B_c = 100 I, C_c = I, D_c = 20 I, so per joint
//! A_z = [[0, 100], [−1, −20]] with the double eigenvalue −10.

use nalgebra::{Complex, DMatrix, DVector, Dyn, LU, SVD, Schur};

use crate::control::ControlError;
use crate::control::checks::{MIN_RCOND, check_finite_matrix, check_input, check_shape};
use crate::control::condition_c5::check_condition_c5;
use crate::control::gain_matrix::GainMatrix;
use crate::control::sliding_variable::SlidingVariable;
use crate::stability::hurwitz::ITERATIONS_PER_ROW;
use crate::stability::spectral_abscissa;

/// The linear compensator (A_c, B_c, C_c, D_c), all n × n, with preallocated work buffers so
/// that [`Compensator::evaluate`] and [`Compensator::reset_at_step_start`] never allocate.
#[derive(Clone, Debug)]
pub struct Compensator {
    /// Number of joints n = compensator order n_c.
    n: usize,
    /// A_c (n × n).
    a_c: GainMatrix,
    /// B_c (n × n).
    b_c: GainMatrix,
    /// C_c (n × n), invertible.
    c_c: GainMatrix,
    /// D_c (n × n).
    d_c: GainMatrix,
    /// LU factorisation of C_c, used by the reset.
    c_c_lu: LU<f64, Dyn, Dyn>,
    /// ẋ_c = A_c x_c + B_c e (n), output of the last evaluation.
    xc_dot: DVector<f64>,
    /// y_c = C_c x_c + D_c e (n), output of the last evaluation.
    y_c: DVector<f64>,
    /// ẏ_c = C_c ẋ_c + D_c ė (n), output of the last evaluation.
    yc_dot: DVector<f64>,
    /// ξ, q̇_r, q̈_r of eq. (9) (n each), output of the last evaluation.
    sliding: SlidingVariable,
    /// Scratch of the step-start reset (n).
    tmp: DVector<f64>,
}

impl Compensator {
    /// Builds the compensator from four n × n matrices.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the matrix when a shape is not n × n (n from A_c,
    /// n ≥ 1), an entry is not finite, C_c is singular (σ_min/σ_max < 1e-12) or A_z is not
    /// Hurwitz (condition C5, checked by a method that always terminates: condition_c5.rs).
    pub fn new(
        a_c: DMatrix<f64>,
        b_c: DMatrix<f64>,
        c_c: DMatrix<f64>,
        d_c: DMatrix<f64>,
    ) -> Result<Self, ControlError> {
        let n = a_c.nrows();
        if n == 0 {
            return Err(ControlError::gain(
                "A_c",
                "must be at least 1x1, got 0 rows",
            ));
        }
        for (what, m) in [("A_c", &a_c), ("B_c", &b_c), ("C_c", &c_c), ("D_c", &d_c)] {
            check_shape(what, m, n, n)?;
            check_finite_matrix(what, m)?;
        }
        let limit = ITERATIONS_PER_ROW * n;
        let Some(svd) = SVD::try_new(c_c.clone(), false, false, f64::EPSILON, limit) else {
            return Err(ControlError::gain(
                "C_c",
                format!("singular value iteration did not converge in {limit} iterations"),
            ));
        };
        let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
        if smin <= MIN_RCOND * smax {
            return Err(ControlError::gain(
                "C_c",
                format!(
                    "must be invertible for the step-start reset; singular values range \
                     {smin:e}..{smax:e} (ratio below {MIN_RCOND:e})"
                ),
            ));
        }
        let a_z = Self::build_a_z(&a_c, &b_c, &c_c, &d_c);
        check_condition_c5(&a_c, &b_c, &c_c, &d_c, &a_z)?;
        let c_c_lu = c_c.clone().lu();
        let z = || DVector::zeros(n);
        Ok(Self {
            n,
            a_c: GainMatrix::new(a_c),
            b_c: GainMatrix::new(b_c),
            c_c: GainMatrix::new(c_c),
            d_c: GainMatrix::new(d_c),
            c_c_lu,
            xc_dot: z(),
            y_c: z(),
            yc_dot: z(),
            sliding: SlidingVariable::new(n),
            tmp: z(),
        })
    }

    /// The paper's compensator for n joints (docs/model.md §4.2): A_c = 0, B_c = 100 I, C_c = I,
    /// D_c = 20 I.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] when n = 0.
    pub fn paper(n: usize) -> Result<Self, ControlError> {
        Self::new(
            DMatrix::zeros(n, n),
            DMatrix::identity(n, n) * 100.0,
            DMatrix::identity(n, n),
            DMatrix::identity(n, n) * 20.0,
        )
    }

    /// Number of joints n (= n_c).
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.n
    }

    /// A_c (n × n).
    #[must_use]
    pub fn a_c(&self) -> &DMatrix<f64> {
        self.a_c.matrix()
    }

    /// B_c (n × n).
    #[must_use]
    pub fn b_c(&self) -> &DMatrix<f64> {
        self.b_c.matrix()
    }

    /// C_c (n × n).
    #[must_use]
    pub fn c_c(&self) -> &DMatrix<f64> {
        self.c_c.matrix()
    }

    /// D_c (n × n).
    #[must_use]
    pub fn d_c(&self) -> &DMatrix<f64> {
        self.d_c.matrix()
    }

    fn build_a_z(
        a_c: &DMatrix<f64>,
        b_c: &DMatrix<f64>,
        c_c: &DMatrix<f64>,
        d_c: &DMatrix<f64>,
    ) -> DMatrix<f64> {
        let n = a_c.nrows();
        let mut a_z = DMatrix::zeros(2 * n, 2 * n);
        a_z.view_mut((0, 0), (n, n)).copy_from(a_c);
        a_z.view_mut((0, n), (n, n)).copy_from(b_c);
        a_z.view_mut((n, 0), (n, n)).copy_from(&(-c_c));
        a_z.view_mut((n, n), (n, n)).copy_from(&(-d_c));
        a_z
    }

    /// The error-system matrix A_z = [[A_c, B_c], [−C_c, −D_c]] (2n × 2n) of z = [x_c; e].
    /// Allocates; not for the control loop.
    #[must_use]
    pub fn a_z(&self) -> DMatrix<f64> {
        Self::build_a_z(self.a_c(), self.b_c(), self.c_c(), self.d_c())
    }

    /// The 2n eigenvalues of A_z from its real Schur form, `None` when the Schur iteration
    /// does not converge within its limit (`crate::stability::hurwitz::ITERATIONS_PER_ROW`
    /// per row).
    #[must_use]
    pub fn a_z_eigenvalues(&self) -> Option<DVector<Complex<f64>>> {
        let a_z = self.a_z();
        let limit = ITERATIONS_PER_ROW * a_z.nrows();
        Schur::try_new(a_z, f64::EPSILON, limit).map(|s| s.complex_eigenvalues())
    }

    /// Largest real part of the eigenvalues of A_z (negative: Hurwitz, condition C5), `None`
    /// when the Schur iteration does not converge within its limit.
    #[must_use]
    pub fn a_z_spectral_abscissa(&self) -> Option<f64> {
        spectral_abscissa(&self.a_z())
    }

    /// Evaluates the compensator at one instant. Inputs, each of length n: `x_c` the
    /// compensator state, `e` = q − q_d, `ed` = q̇ − q̇_d, `qd_d` = q̇_d, `qdd_d` = q̈_d. The
    /// results are read with [`Self::xc_dot`], [`Self::y_c`], [`Self::qd_r`], [`Self::qdd_r`]
    /// and [`Self::xi`]. Allocation-free.
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when a slice has the wrong length or a non-finite entry.
    pub fn evaluate(
        &mut self,
        x_c: &[f64],
        e: &[f64],
        ed: &[f64],
        qd_d: &[f64],
        qdd_d: &[f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        check_input("x_c", x_c, n)?;
        check_input("e", e, n)?;
        check_input("ed", ed, n)?;
        check_input("qd_d", qd_d, n)?;
        check_input("qdd_d", qdd_d, n)?;
        self.evaluate_checked(x_c, e, ed, qd_d, qdd_d);
        Ok(())
    }

    /// [`Self::evaluate`] for inputs whose lengths (n) and finiteness the caller has checked.
    pub(crate) fn evaluate_checked(
        &mut self,
        x_c: &[f64],
        e: &[f64],
        ed: &[f64],
        qd_d: &[f64],
        qdd_d: &[f64],
    ) {
        let (xc_dot, y_c, yc_dot) = (
            self.xc_dot.as_mut_slice(),
            self.y_c.as_mut_slice(),
            self.yc_dot.as_mut_slice(),
        );
        // ẋ_c = A_c x_c + B_c e
        self.a_c.gemv(xc_dot, 1.0, x_c, 0.0);
        self.b_c.gemv(xc_dot, 1.0, e, 1.0);
        // y_c = C_c x_c + D_c e
        self.c_c.gemv(y_c, 1.0, x_c, 0.0);
        self.d_c.gemv(y_c, 1.0, e, 1.0);
        // ẏ_c = C_c ẋ_c + D_c ė
        self.c_c.gemv(yc_dot, 1.0, xc_dot, 0.0);
        self.d_c.gemv(yc_dot, 1.0, ed, 1.0);
        self.sliding.evaluate(ed, qd_d, qdd_d, y_c, yc_dot);
    }

    /// ẋ_c (n) of the last [`Self::evaluate`].
    #[must_use]
    pub fn xc_dot(&self) -> &[f64] {
        self.xc_dot.as_slice()
    }

    /// y_c (n) of the last [`Self::evaluate`].
    #[must_use]
    pub fn y_c(&self) -> &[f64] {
        self.y_c.as_slice()
    }

    /// ẏ_c = C_c ẋ_c + D_c ė (n) of the last [`Self::evaluate`].
    #[must_use]
    pub fn yc_dot(&self) -> &[f64] {
        self.yc_dot.as_slice()
    }

    /// q̇_r (n) of the last [`Self::evaluate`] (eq. (9), sliding_variable.rs).
    #[must_use]
    pub fn qd_r(&self) -> &[f64] {
        self.sliding.qd_r()
    }

    /// q̈_r (n) of the last [`Self::evaluate`] (eq. (9), sliding_variable.rs).
    #[must_use]
    pub fn qdd_r(&self) -> &[f64] {
        self.sliding.qdd_r()
    }

    /// ξ = ė + y_c (n) of the last [`Self::evaluate`] (eq. (9), sliding_variable.rs).
    #[must_use]
    pub fn xi(&self) -> &[f64] {
        self.sliding.xi().as_slice()
    }

    pub(crate) fn xi_vec(&self) -> &DVector<f64> {
        self.sliding.xi()
    }

    /// The step-start reset (corrected eq. (13)): writes into `x_c_out` (n) the x_c that
    /// solves C_c x_c = −ė − D_c e, so that ξ = ė + C_c x_c + D_c e = 0 right after the reset.
    /// `e` = q − q_d and `ed` = q̇ − q̇_d, length n. Allocation-free (LU solve in place).
    ///
    /// # Errors
    /// [`ControlError::Dynamics`] when a slice has the wrong length or a non-finite entry.
    pub fn reset_at_step_start(
        &mut self,
        e: &[f64],
        ed: &[f64],
        x_c_out: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        check_input("e", e, n)?;
        check_input("ed", ed, n)?;
        if x_c_out.len() != n {
            return Err(crate::DynamicsError::DimensionMismatch {
                what: "x_c_out",
                expected: n.to_string(),
                got: x_c_out.len().to_string(),
            }
            .into());
        }
        // tmp = −ė − D_c e
        self.tmp.copy_from_slice(ed);
        self.d_c.gemv(self.tmp.as_mut_slice(), -1.0, e, -1.0);
        if !self.c_c_lu.solve_mut(&mut self.tmp) {
            // Unreachable for a C_c accepted by `new`; reported rather than panicking.
            return Err(ControlError::gain("C_c", "LU solve failed (singular C_c)"));
        }
        x_c_out.copy_from_slice(self.tmp.as_slice());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// ξ after the reset, recomputed from the definition ξ = ė + C_c x_c + D_c e.
    fn xi_after_reset(c: &mut Compensator, e: &[f64], ed: &[f64]) -> f64 {
        let n = c.ndof();
        let mut xc = vec![0.0; n];
        c.reset_at_step_start(e, ed, &mut xc).unwrap();
        let zeros = vec![0.0; n];
        c.evaluate(&xc, e, ed, &zeros, &zeros).unwrap();
        c.xi().iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn reset_zeroes_xi_identity_c_c() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut c = Compensator::paper(9).unwrap();
        for _ in 0..100 {
            let e: Vec<f64> = (0..9).map(|_| rng.random_range(-1.0..1.0)).collect();
            let ed: Vec<f64> = (0..9).map(|_| rng.random_range(-5.0..5.0)).collect();
            assert!(xi_after_reset(&mut c, &e, &ed) <= 1e-12);
        }
        // C_c = I: x_c = −ė − 20 e exactly.
        let e = [0.2; 9];
        let ed = [0.3; 9];
        let mut xc = [0.0; 9];
        c.reset_at_step_start(&e, &ed, &mut xc).unwrap();
        for v in xc {
            assert!((v - (-0.3 - 20.0 * 0.2)).abs() < 1e-15);
        }
    }

    #[test]
    fn reset_zeroes_xi_general_c_c() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let n = 4;
        // Well-conditioned non-identity C_c: I + small random, plus random A_c, D_c with a
        // Hurwitz A_z (B_c = 100 I, D_c = 20 I + small, A_c = −I).
        let mut c_c = DMatrix::identity(n, n);
        for v in c_c.iter_mut() {
            *v += rng.random_range(-0.3..0.3);
        }
        let a_c = -DMatrix::identity(n, n);
        let b_c = DMatrix::identity(n, n) * 100.0;
        let d_c = DMatrix::from_fn(n, n, |i, j| if i == j { 20.0 } else { 0.5 });
        let mut c = Compensator::new(a_c, b_c, c_c.clone(), d_c).unwrap();
        assert!(c.a_z_spectral_abscissa().unwrap() < 0.0);
        assert!((c.c_c() - DMatrix::identity(n, n)).amax() > 0.05);
        for _ in 0..100 {
            let e: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let ed: Vec<f64> = (0..n).map(|_| rng.random_range(-5.0..5.0)).collect();
            assert!(xi_after_reset(&mut c, &e, &ed) <= 1e-12);
        }
    }

    #[test]
    fn paper_a_z_is_hurwitz_with_double_eigenvalue_minus_ten() {
        let c = Compensator::paper(9).unwrap();
        let a_z = c.a_z();
        // (A_z + 10 I)² = 0 exactly: the minimal polynomial is (s + 10)², so every eigenvalue
        // is exactly −10 and each joint's block is a 2×2 Jordan block (double eigenvalue).
        let shifted = &a_z + DMatrix::identity(18, 18) * 10.0;
        assert_eq!((&shifted * &shifted).amax(), 0.0);
        assert!(shifted.amax() > 0.0);
        // The numerical eigenvalues of a defective eigenvalue are perturbed by ~sqrt(eps·|A|)
        // ≈ 1e-7; allow 1e-5.
        let eig = c.a_z_eigenvalues().unwrap();
        assert_eq!(eig.len(), 18);
        for z in eig.iter() {
            assert!((z.re + 10.0).abs() < 1e-5 && z.im.abs() < 1e-5, "{z}");
        }
        assert!(c.a_z_spectral_abscissa().unwrap() < 0.0);
    }

    /// B_c = b I with the other paper gains (A_c = 0, C_c = I, D_c = 20 I, n = 9): for
    /// b = 0.5, 1 and 25 nalgebra's unlimited Schur iteration never returns on A_z. Per joint
    /// s² + 20 s + b, Hurwitz iff b > 0; b = 0 gives a zero eigenvalue and is rejected.
    #[test]
    fn b_c_values_of_the_hang_are_decided_with_the_other_paper_gains() {
        let n = 9;
        let eye = DMatrix::<f64>::identity(n, n);
        for b in [0.0, 0.5, 1.0, 25.0, 100.0] {
            let built = Compensator::new(DMatrix::zeros(n, n), &eye * b, eye.clone(), &eye * 20.0);
            if b > 0.0 {
                built.unwrap_or_else(|e| panic!("b_c = {b}: {e}"));
            } else {
                let err = built.unwrap_err();
                let ControlError::InvalidGain { what, reason } = &err else {
                    panic!("{err:?}");
                };
                assert_eq!(*what, "A_z");
                assert!(
                    reason.contains("B_c[0,0]") && reason.contains("determinant"),
                    "{reason}"
                );
            }
        }
    }

    /// The general route (no diagonal shortcut) on compensator matrices where the Schur
    /// iteration does not converge within its limit (found with nalgebra 0.34: n = 5 and 6 at
    /// b = 0.5, n = 7 at b = 1): the Lyapunov fallback decides, for `is_hurwitz` and for the
    /// certificate's `solve_lyapunov`.
    #[test]
    fn general_route_falls_back_where_the_schur_iteration_stalls() {
        for (n, b) in [(5, 0.5), (6, 0.5), (7, 1.0)] {
            let eye = DMatrix::<f64>::identity(n, n);
            let a_z =
                Compensator::build_a_z(&DMatrix::zeros(n, n), &(&eye * b), &eye, &(&eye * 20.0));
            assert!(
                crate::stability::spectral_abscissa(&a_z).is_none(),
                "n = {n}, b = {b}: the Schur iteration converged, this case no longer tests \
                 the fallback"
            );
            assert!(crate::stability::is_hurwitz(&a_z), "n = {n}, b = {b}");
            let q = DMatrix::identity(2 * n, 2 * n);
            assert!(crate::stability::solve_lyapunov(&a_z, &q).is_ok());
            // The same matrices with the sign of D_c flipped are not Hurwitz (trace > 0).
            let bad =
                Compensator::build_a_z(&DMatrix::zeros(n, n), &(&eye * b), &eye, &(&eye * -20.0));
            assert!(!crate::stability::is_hurwitz(&bad), "n = {n}, b = {b}");
            assert!(crate::stability::solve_lyapunov(&bad, &q).is_err());
        }
    }

    #[test]
    fn non_hurwitz_and_singular_rejected() {
        let n = 2;
        let i = DMatrix::<f64>::identity(n, n);
        // D_c = −20 I: per joint [[0, 100], [−1, 20]] has eigenvalues +10 (double).
        let err = Compensator::new(i.clone() * 0.0, &i * 100.0, i.clone(), &i * -20.0).unwrap_err();
        assert!(
            matches!(err, ControlError::InvalidGain { what: "A_z", .. }),
            "{err}"
        );
        let err =
            Compensator::new(i.clone() * 0.0, &i * 100.0, i.clone() * 0.0, &i * 20.0).unwrap_err();
        assert!(
            matches!(err, ControlError::InvalidGain { what: "C_c", .. }),
            "{err}"
        );
        let err = Compensator::new(i.clone() * 0.0, DMatrix::zeros(3, 2), i.clone(), &i * 20.0)
            .unwrap_err();
        assert!(
            matches!(err, ControlError::InvalidGain { what: "B_c", .. }),
            "{err}"
        );
        let mut bad = &i * 20.0;
        bad[(0, 1)] = f64::NAN;
        let err = Compensator::new(i.clone() * 0.0, &i * 100.0, i.clone(), bad).unwrap_err();
        assert!(
            matches!(err, ControlError::InvalidGain { what: "D_c", .. }),
            "{err}"
        );
    }

    #[test]
    fn evaluate_matches_definitions() {
        let mut c = Compensator::paper(2).unwrap();
        let xc = [1.0, -2.0];
        let e = [0.1, 0.2];
        let ed = [0.3, -0.4];
        let qd_d = [0.5, 0.6];
        let qdd_d = [0.7, 0.8];
        c.evaluate(&xc, &e, &ed, &qd_d, &qdd_d).unwrap();
        // ẋ_c = 100 e, y_c = x_c + 20 e, q̇_r = q̇_d − y_c, q̈_r = q̈_d − 100 e − 20 ė.
        let want_xcd = [10.0, 20.0];
        let want_yc = [3.0, 2.0];
        for k in 0..2 {
            assert!((c.xc_dot()[k] - want_xcd[k]).abs() < 1e-12);
            assert!((c.y_c()[k] - want_yc[k]).abs() < 1e-12);
            assert!((c.qd_r()[k] - (qd_d[k] - want_yc[k])).abs() < 1e-12);
            let qdd_r = qdd_d[k] - 100.0 * e[k] - 20.0 * ed[k];
            assert!((c.qdd_r()[k] - qdd_r).abs() < 1e-12);
            assert!((c.xi()[k] - (ed[k] + want_yc[k])).abs() < 1e-12);
        }
        assert!(c.evaluate(&xc, &e, &ed, &qd_d, &[0.0]).is_err());
    }
}
