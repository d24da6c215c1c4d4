//! The biped's dynamics for one stance side: M, C, G, inverse and forward dynamics, the
//! Slotine–Li regressor in β = [m1, m2, mT] (f0 ≡ 0), energies and the swing foot.
//!
//! Every method validates its inputs and writes into caller-provided outputs; the struct owns
//! its workspace, so one `Biped` serves one thread (clone it for another).

use arc_core::algorithms::{
    coriolis_matrix_into, forward_dynamics_into, full_regressor_into, gravity_into,
    grouped_regressor_into, kinetic_energy, mass_matrix_into, point_jacobian_into, point_position,
    point_velocity, potential_energy, rnea_into, slotine_li_into,
};
use arc_core::{DynamicsError, LinearInParameters, Model, ParameterGrouping, Workspace};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::model::{body, build_model, swing_foot_local};
use crate::{BipedParams, Side};

/// Number of joints (q has 9 entries).
pub const NDOF: usize = 9;
/// Number of uncertain parameters (β has 3 entries).
pub const NPARAMS: usize = 3;

/// The 9-DOF biped with a given stance side and true masses.
#[derive(Clone, Debug)]
pub struct Biped {
    params: BipedParams,
    side: Side,
    model: Model,
    grouping: ParameterGrouping,
    ws: Workspace,
    foot_local: Vector3<f64>,
}

impl Biped {
    /// The biped with `params` standing on `side`.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] for a non-positive length, radius or mass.
    pub fn new(params: BipedParams, side: Side) -> Result<Self, DynamicsError> {
        let (model, grouping) = build_model(&params, side)?;
        let ws = Workspace::new(&model);
        Ok(Self {
            foot_local: swing_foot_local(&params),
            params,
            side,
            model,
            grouping,
            ws,
        })
    }

    /// The same robot on the other stance side.
    ///
    /// # Errors
    /// Never for a valid robot (the parameters were checked at construction).
    pub fn with_side(&self, side: Side) -> Result<Self, DynamicsError> {
        Self::new(self.params, side)
    }

    /// The physical parameters.
    #[must_use]
    pub fn params(&self) -> &BipedParams {
        &self.params
    }

    /// The stance side.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// The true masses β = [m1, m2, mT] (kg).
    #[must_use]
    pub fn beta(&self) -> [f64; NPARAMS] {
        self.params.masses
    }

    /// The underlying kinematic tree (9 bodies, body order = q order).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The β grouping π = P β (π₀ = 0).
    #[must_use]
    pub fn grouping(&self) -> &ParameterGrouping {
        &self.grouping
    }

    /// M(q) (9 × 9).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn mass_matrix_into(
        &mut self,
        q: &[f64],
        m: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        mass_matrix_into(&self.model, &mut self.ws, q, m)
    }

    /// C(q, q̇) (9 × 9), Christoffel-consistent (Ṁ − 2C skew-symmetric).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn coriolis_matrix_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        c: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        coriolis_matrix_into(&self.model, &mut self.ws, q, qd, c)
    }

    /// G(q) (9).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn gravity_into(&mut self, q: &[f64], g: &mut [f64]) -> Result<(), DynamicsError> {
        gravity_into(&self.model, &mut self.ws, q, g)
    }

    /// τ = M q̈ + C q̇ + G (9).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn inverse_dynamics_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DynamicsError> {
        rnea_into(&self.model, &mut self.ws, q, qd, qdd, tau)
    }

    /// q̈ = M⁻¹ (τ − C q̇ − G) (9), with B_u = I.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn forward_dynamics_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynamicsError> {
        forward_dynamics_into(&self.model, &mut self.ws, q, qd, tau, qdd)
    }

    /// M q̈_r + C(q, q̇) q̇_r + G (9) with the true masses.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn slotine_li_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DynamicsError> {
        slotine_li_into(&self.model, &mut self.ws, q, qd, qd_r, qdd_r, tau)
    }

    /// Y (9 × 3) and f0 (9, identically 0) with M q̈_r + C q̇_r + G = f0 + Y β.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    #[allow(
        clippy::too_many_arguments,
        reason = "the four state vectors and two outputs of the regressor"
    )]
    pub fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        grouped_regressor_into(
            &self.model,
            &mut self.ws,
            &self.grouping,
            q,
            qd,
            qd_r,
            qdd_r,
            y,
            f0,
        )
    }

    /// The full regressor Y_π (9 × 90) in the ten inertial parameters of every body.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn full_regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        full_regressor_into(&self.model, &mut self.ws, q, qd, qd_r, qdd_r, y)
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ (J).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn kinetic_energy(&mut self, q: &[f64], qd: &[f64]) -> Result<f64, DynamicsError> {
        kinetic_energy(&self.model, &mut self.ws, q, qd)
    }

    /// Potential energy relative to the ground (J).
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn potential_energy(&mut self, q: &[f64]) -> Result<f64, DynamicsError> {
        potential_energy(&self.model, &mut self.ws, q)
    }

    /// Swing foot (swing shank tip) position in the world frame (m); z is z_sw.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn swing_foot_position(&mut self, q: &[f64]) -> Result<Vector3<f64>, DynamicsError> {
        point_position(
            &self.model,
            &mut self.ws,
            q,
            body::SWING_SHANK,
            &self.foot_local,
        )
    }

    /// Swing foot velocity in the world frame (m/s); z is ż_sw.
    ///
    /// # Errors
    /// Wrong lengths or non-finite inputs.
    pub fn swing_foot_velocity(
        &mut self,
        q: &[f64],
        qd: &[f64],
    ) -> Result<Vector3<f64>, DynamicsError> {
        point_velocity(
            &self.model,
            &mut self.ws,
            q,
            qd,
            body::SWING_SHANK,
            &self.foot_local,
        )
    }

    /// Swing foot Jacobian (3 × 9, world frame).
    ///
    /// # Errors
    /// Wrong lengths, non-finite inputs or a wrong output shape.
    pub fn swing_foot_jacobian_into(
        &mut self,
        q: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<(), DynamicsError> {
        point_jacobian_into(
            &self.model,
            &mut self.ws,
            q,
            body::SWING_SHANK,
            &self.foot_local,
            jac,
        )
    }

    /// World position of the point `local` (body coordinates) of body `body_index`.
    ///
    /// # Errors
    /// Wrong lengths, non-finite inputs or a bad body index.
    pub fn point_position(
        &mut self,
        q: &[f64],
        body_index: usize,
        local: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        point_position(&self.model, &mut self.ws, q, body_index, local)
    }
}

impl LinearInParameters for Biped {
    fn ndof(&self) -> usize {
        NDOF
    }

    fn nparams(&self) -> usize {
        NPARAMS
    }

    fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        Biped::regressor_into(self, q, qd, qd_r, qdd_r, y, f0)
    }
}
