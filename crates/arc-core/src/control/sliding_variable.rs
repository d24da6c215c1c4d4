//! The sliding variable of eq. (9) and the reference velocity and acceleration it defines
//! (docs/model.md §4.1), from the compensator output y_c = C_c x_c + D_c e and its rate
//! ẏ_c = C_c ẋ_c + D_c ė (compensator.rs):
//!
//! ξ = ė + y_c = q̇ − q̇_r,   q̇_r := q̇_d − y_c,   q̈_r = q̈_d − ẏ_c.
//!
//! The law keeps ξ near zero; q̇_r and q̈_r are the arguments of the regressor Y and of f0 in
//! eq. (18) (adaptive_robust.rs).

use nalgebra::DVector;

/// ξ, q̇_r and q̈_r of one evaluation, in preallocated buffers (n each).
#[derive(Clone, Debug)]
pub(crate) struct SlidingVariable {
    /// q̇_r = q̇_d − y_c (n).
    qd_r: DVector<f64>,
    /// q̈_r = q̈_d − ẏ_c (n).
    qdd_r: DVector<f64>,
    /// ξ = ė + y_c (n).
    xi: DVector<f64>,
}

impl SlidingVariable {
    /// Zeroed buffers for n joints.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            qd_r: DVector::zeros(n),
            qdd_r: DVector::zeros(n),
            xi: DVector::zeros(n),
        }
    }

    /// Eq. (9): ξ = ė + y_c, with q̇_r = q̇_d − y_c and q̈_r = q̈_d − ẏ_c. Every input has
    /// length n (checked by the caller): `ed` = ė = q̇ − q̇_d, `qd_d` = q̇_d, `qdd_d` = q̈_d,
    /// `y_c`, `yc_dot` = ẏ_c. Allocation-free.
    pub(crate) fn evaluate(
        &mut self,
        ed: &[f64],
        qd_d: &[f64],
        qdd_d: &[f64],
        y_c: &[f64],
        yc_dot: &[f64],
    ) {
        for i in 0..self.xi.len() {
            self.qd_r[i] = qd_d[i] - y_c[i];
            self.qdd_r[i] = qdd_d[i] - yc_dot[i];
            self.xi[i] = ed[i] + y_c[i];
        }
    }

    /// q̇_r (n) of the last evaluation.
    pub(crate) fn qd_r(&self) -> &[f64] {
        self.qd_r.as_slice()
    }

    /// q̈_r (n) of the last evaluation.
    pub(crate) fn qdd_r(&self) -> &[f64] {
        self.qdd_r.as_slice()
    }

    /// ξ (n) of the last evaluation.
    pub(crate) fn xi(&self) -> &DVector<f64> {
        &self.xi
    }
}
