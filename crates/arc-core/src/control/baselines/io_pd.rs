//! Case 1, IO-linearisation + PD baseline (docs/model.md §4.4; inferred from the authors' earlier
//! IO-linearising controllers, not stated in the paper), with B_u = I: computed torque on the
//! nominal (wrong) model β̂(0),
//!
//! v = q̈_d − K_p e − K_d ė,   u = M(q; β̂0) v + C(q, q̇; β̂0) q̇ + G(q; β̂0)
//!                              = f0(q, q̇, q̇, v) + Y(q, q̇, q̇, v) β̂0
//!
//! (the regressor evaluated with q̇_r = q̇ and q̈_r = v). Defaults K_p = 100 I, K_d = 20 I give
//! the error poles −10, −10 of the ARC compensator. No internal state; no step-start reset.

use nalgebra::{DMatrix, DVector};

use crate::LinearInParameters;
use crate::control::checks::{check_gain_vector, check_input, check_slice, check_spd};
use crate::control::{ControlError, Controller, ReferenceSample};

/// The IO-PD baseline (Case 1).
#[derive(Clone, Debug)]
pub struct IoPd<M> {
    model: M,
    /// n.
    n: usize,
    /// K_p (n × n), symmetric positive definite.
    kp: DMatrix<f64>,
    /// K_d (n × n), symmetric positive definite.
    kd: DMatrix<f64>,
    /// β̂0 (p), the nominal parameters.
    beta_hat0: DVector<f64>,
    /// e (n).
    e: DVector<f64>,
    /// ė (n).
    ed: DVector<f64>,
    /// v = q̈_d − K_p e − K_d ė (n).
    v: DVector<f64>,
    /// Y (n × p).
    y: DMatrix<f64>,
    /// f0 (n).
    f0: DVector<f64>,
    /// u (n).
    u: DVector<f64>,
}

impl<M: LinearInParameters + Send> IoPd<M> {
    /// Default K_p = 100 I (docs/model.md §4.4).
    pub const DEFAULT_KP: f64 = 100.0;
    /// Default K_d = 20 I (docs/model.md §4.4).
    pub const DEFAULT_KD: f64 = 20.0;

    /// Builds the law with K_p, K_d (n × n) and the nominal parameters β̂0 (p).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] when K_p or K_d is not an n × n finite symmetric positive
    /// definite matrix or β̂0 is not a finite vector of length p.
    pub fn new(
        model: M,
        kp: DMatrix<f64>,
        kd: DMatrix<f64>,
        beta_hat0: DVector<f64>,
    ) -> Result<Self, ControlError> {
        let n = model.ndof();
        let p = model.nparams();
        check_spd("K_p", &kp, n)?;
        check_spd("K_d", &kd, n)?;
        check_gain_vector("beta_hat0", &beta_hat0, p)?;
        Ok(Self {
            model,
            n,
            kp,
            kd,
            beta_hat0,
            e: DVector::zeros(n),
            ed: DVector::zeros(n),
            v: DVector::zeros(n),
            y: DMatrix::zeros(n, p),
            f0: DVector::zeros(n),
            u: DVector::zeros(n),
        })
    }

    /// The default gains K_p = 100 I, K_d = 20 I with nominal parameters `beta_hat0` (p).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_default_gains(model: M, beta_hat0: &[f64]) -> Result<Self, ControlError> {
        let n = model.ndof();
        Self::new(
            model,
            DMatrix::identity(n, n) * Self::DEFAULT_KP,
            DMatrix::identity(n, n) * Self::DEFAULT_KD,
            DVector::from_column_slice(beta_hat0),
        )
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &M {
        &self.model
    }

    /// v = q̈_d − K_p e − K_d ė (n) of the last torque call.
    #[must_use]
    pub fn last_commanded_acceleration(&self) -> &[f64] {
        self.v.as_slice()
    }
}

impl<M: LinearInParameters + Send> Controller for IoPd<M> {
    fn name(&self) -> &str {
        "IO-PD"
    }

    fn ndof(&self) -> usize {
        self.n
    }

    fn state_len(&self) -> usize {
        0
    }

    fn initial_state(&self, _state: &mut [f64]) {}

    fn torque(
        &mut self,
        _t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        let n = self.n;
        check_input("q", q, n)?;
        check_input("qd", qd, n)?;
        check_input("reference.q", reference.q, n)?;
        check_input("reference.qd", reference.qd, n)?;
        check_input("reference.qdd", reference.qdd, n)?;
        check_slice("state", state, 0)?;
        check_slice("state_dot", state_dot, 0)?;
        check_slice("u", u, n)?;
        for i in 0..n {
            self.e[i] = q[i] - reference.q[i];
            self.ed[i] = qd[i] - reference.qd[i];
        }
        self.v.copy_from_slice(reference.qdd);
        self.v.gemv(-1.0, &self.kp, &self.e, 1.0);
        self.v.gemv(-1.0, &self.kd, &self.ed, 1.0);
        self.model
            .regressor_into(q, qd, qd, self.v.as_slice(), &mut self.y, &mut self.f0)?;
        self.u.copy_from(&self.f0);
        self.u.gemv(1.0, &self.y, &self.beta_hat0, 1.0);
        u.copy_from_slice(self.u.as_slice());
        Ok(())
    }

    fn reset_at_step_start(
        &mut self,
        _t: f64,
        _q: &[f64],
        _qd: &[f64],
        _reference: &ReferenceSample<'_>,
        _state: &mut [f64],
    ) -> Result<(), ControlError> {
        Ok(())
    }

    /// The nominal parameters β̂0 (the model this law believes, e.g. for planning). False
    /// when `out` does not have length p.
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        Ok(self.model.set_mode(mode)?)
    }

    fn parameter_estimate(&self, _state: &[f64], out: &mut [f64]) -> bool {
        if out.len() != self.beta_hat0.len() {
            return false;
        }
        out.copy_from_slice(self.beta_hat0.as_slice());
        true
    }
}
