//! The impact map Δ (docs/model.md §2.2 steps 1–3 and 6, then the relabeling of steps 4–5 in
//! [`crate::relabel`]).
//!
//! # Assumptions (docs/conventions.md "Impact assumptions")
//! - Rigid, instantaneous impact at the swing shank tip (a massless point foot) on flat ground:
//!   configurations do not change, velocities jump, non-impulsive forces (gravity, actuator
//!   torques) do not matter during the impact.
//! - Perfectly plastic: the landing point sticks (no rebound, no slip) — its post-impact velocity
//!   is zero.
//! - The old stance foot carries no impulse (it is assumed to lift off); whether its post-impact
//!   vertical velocity really is ≥ 0 is computed and reported, not enforced.
//! - Friction is not enforced: the ratio |F_xy| / F_z is reported for a check against μ.
//!
//! # Computation
//! Extended model q_e = [p_a (3, world position of the old stance ankle); q (9)] from
//! [`arc_core::Model::with_floating_translation`] with the masses of the given params (the
//! planner passes estimated masses). At impact p_a = 0 (world origin at the old stance ankle)
//! and q̇_e⁻ = [0; q̇⁻]. With the inertia M_e(q) (12 × 12) and the landing-point Jacobian J
//! (3 × 12, world), the impact equations
//!
//! [[M_e, −Jᵀ], [J, 0]]·[q̇_e⁺; F] = [M_e q̇_e⁻; 0]
//!
//! are solved by the Schur complement with Cholesky factorisations of M_e and of
//! Λ⁻¹ = J M_e⁻¹ Jᵀ (3 × 3; J has full row rank because its p_a columns are I₃):
//!
//! F = −(J M_e⁻¹ Jᵀ)⁻¹ J q̇_e⁻,  q̇_e⁺ = q̇_e⁻ + M_e⁻¹ Jᵀ F,
//!
//! F being the impulse of the ground on the landing foot (N·s, world). The kinetic energy
//! changes by ½ Fᵀ J q̇_e⁻ = −½ (J q̇_e⁻)ᵀ Λ (J q̇_e⁻) ≤ 0. The map depends on mass ratios only:
//! scaling all masses scales F and leaves the velocities unchanged.
//!
//! It runs once per step and allocates its matrices (12 × 12 and smaller).

use arc_core::algorithms::{kinetic_energy, mass_matrix_into, point_jacobian_into, point_position};
use arc_core::error::check_vector;
use arc_core::linalg::{
    cholesky_in_place, cholesky_solve_in_place, cholesky_solve_matrix_in_place,
};
use arc_core::{DynamicsError, Model, Workspace};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::model::{body, build_model, swing_foot_local};
use crate::relabel::{NDOF_EXTENDED, relabel_positions, relabel_velocities};
use crate::{BipedParams, NDOF, Side};

/// Body index of the swing shank in the extended model (three translation bodies come first).
pub const EXTENDED_SWING_SHANK: usize = body::SWING_SHANK + 3;

/// The per-impact validity data of docs/model.md §2.2 step 6 (reported, never enforced).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactValidity {
    /// F_z, vertical impulse of the ground on the landing foot (N·s); must be > 0.
    pub normal_impulse: f64,
    /// |F_xy| / F_z, the friction coefficient needed to avoid slip; `f64::INFINITY` when
    /// F_z ≤ 0 (no admissible μ).
    pub friction_ratio: f64,
    /// Post-impact world velocity of the old stance ankle point (m/s); lift-off needs z ≥ 0.
    pub old_stance_foot_velocity: Vector3<f64>,
    /// Pre-impact world velocity of the swing foot (m/s); a transversal touchdown has z < 0.
    pub swing_foot_velocity_before: Vector3<f64>,
}

impl ImpactValidity {
    /// F_z > 0: the ground pushes (a negative F_z would need an adhesive ground).
    #[must_use]
    pub fn normal_impulse_positive(&self) -> bool {
        self.normal_impulse > 0.0
    }

    /// The old stance foot leaves the ground: its post-impact vertical velocity is ≥ 0.
    #[must_use]
    pub fn old_foot_lifts_off(&self) -> bool {
        self.old_stance_foot_velocity.z >= 0.0
    }

    /// The swing foot was moving down before the impact (ż_sw⁻ < 0).
    #[must_use]
    pub fn swing_foot_descending(&self) -> bool {
        self.swing_foot_velocity_before.z < 0.0
    }

    /// F_z > 0 and |F_xy| ≤ μ F_z.
    #[must_use]
    pub fn friction_within(&self, mu: f64) -> bool {
        self.normal_impulse_positive() && self.friction_ratio <= mu
    }

    /// The three conditions the impact model needs to be self-consistent: F_z > 0, lift-off of
    /// the old stance foot, and a descending swing foot (friction not included).
    #[must_use]
    pub fn is_consistent(&self) -> bool {
        self.normal_impulse_positive() && self.old_foot_lifts_off() && self.swing_foot_descending()
    }

    /// [`Self::is_consistent`] and friction within μ.
    #[must_use]
    pub fn is_valid(&self, mu: f64) -> bool {
        self.is_consistent() && self.friction_within(mu)
    }
}

/// Everything the impact map produces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactOutcome {
    /// Relabeled post-impact configuration (new stance side, world origin at the landing point).
    pub q_plus: [f64; NDOF],
    /// Relabeled post-impact joint rates.
    pub qd_plus: [f64; NDOF],
    /// The new stance side (the other side).
    pub side_plus: Side,
    /// Impulse F of the ground on the landing foot (N·s, world).
    pub impulse: Vector3<f64>,
    /// Post-impact extended rates q̇_e⁺ = [ṗ_a (3); q̇ (9)], before relabeling (old labels).
    pub qd_extended_plus: [f64; NDOF_EXTENDED],
    /// The landing point (swing shank tip) in the pre-impact world frame (m): the translation by
    /// which the world origin moves to the new stance ankle.
    pub landing_point: Vector3<f64>,
    /// Kinetic energy just before the impact (J).
    pub kinetic_energy_before: f64,
    /// Kinetic energy just after the impact (J), from the extended model.
    pub kinetic_energy_after: f64,
    /// Validity data for logging.
    pub validity: ImpactValidity,
}

impl ImpactOutcome {
    /// Kinetic energy lost in the impact (J), ≥ 0 up to round-off.
    #[must_use]
    pub fn energy_loss(&self) -> f64 {
        self.kinetic_energy_before - self.kinetic_energy_after
    }
}

/// The extended (floating-translation) model of the biped with stance side `side`:
/// q_e = [p_a (3); q (9)], body i of the 9-DOF model is body i + 3.
///
/// # Errors
/// [`DynamicsError::InvalidParameter`] for invalid params (e.g. a non-positive mass).
pub fn extended_model(params: &BipedParams, side: Side) -> Result<Model, DynamicsError> {
    Ok(build_model(params, side)?.0.with_floating_translation())
}

/// The rigid plastic impact at the swing shank tip followed by relabeling (module doc), for the
/// pre-impact state (q, q̇) of stance side `side` and the robot `params` (true or estimated
/// masses). Does not check that the swing foot is on the ground: the planner applies it at
/// planned poses too.
///
/// # Errors
/// [`DynamicsError::InvalidParameter`] for invalid params or a gimbal-singular new ankle
/// orientation; [`DynamicsError::NonFinite`] for a non-finite state;
/// [`DynamicsError::NotPositiveDefinite`] if M_e or J M_e⁻¹ Jᵀ is not numerically positive
/// definite.
pub fn impact_map(
    params: &BipedParams,
    side: Side,
    q: &[f64; NDOF],
    qd: &[f64; NDOF],
) -> Result<ImpactOutcome, DynamicsError> {
    check_vector("q (pre-impact)", q, NDOF)?;
    check_vector("qd (pre-impact)", qd, NDOF)?;
    let ext = extended_model(params, side)?;
    let mut ws = Workspace::new(&ext);
    let mut q_e = [0.0; NDOF_EXTENDED];
    q_e[3..].copy_from_slice(q);
    let mut qd_minus = DVector::zeros(NDOF_EXTENDED);
    qd_minus.as_mut_slice()[3..].copy_from_slice(qd);

    let mut m = DMatrix::zeros(NDOF_EXTENDED, NDOF_EXTENDED);
    mass_matrix_into(&ext, &mut ws, &q_e, &mut m)?;
    let foot = swing_foot_local(params);
    let mut jac = DMatrix::zeros(3, NDOF_EXTENDED);
    point_jacobian_into(&ext, &mut ws, &q_e, EXTENDED_SWING_SHANK, &foot, &mut jac)?;
    let landing_point = point_position(&ext, &mut ws, &q_e, EXTENDED_SWING_SHANK, &foot)?;

    // M_e = L Lᵀ; X = M_e⁻¹ Jᵀ (12 × 3); J M_e⁻¹ Jᵀ = J X (3 × 3, factorised in place)
    let mut l = m.clone();
    cholesky_in_place("extended mass matrix M_e", &mut l)?;
    let mut x = jac.transpose();
    cholesky_solve_matrix_in_place(&l, &mut x);
    let mut schur = &jac * &x;
    cholesky_in_place("J M_e^-1 J^T", &mut schur)?;

    let v_minus = &jac * &qd_minus;
    let mut impulse = -&v_minus;
    cholesky_solve_in_place(&schur, &mut impulse);
    let qd_plus_ext = &qd_minus + &x * &impulse;

    let mut qd_extended_plus = [0.0; NDOF_EXTENDED];
    qd_extended_plus.copy_from_slice(qd_plus_ext.as_slice());
    let kinetic_energy_before = kinetic_energy(&ext, &mut ws, &q_e, qd_minus.as_slice())?;
    let kinetic_energy_after = kinetic_energy(&ext, &mut ws, &q_e, &qd_extended_plus)?;

    let impulse = Vector3::new(impulse[0], impulse[1], impulse[2]);
    let friction_ratio = if impulse.z > 0.0 {
        impulse.xy().norm() / impulse.z
    } else {
        f64::INFINITY
    };
    let validity = ImpactValidity {
        normal_impulse: impulse.z,
        friction_ratio,
        // the old stance ankle is the origin of the stance shank frame, moved by p_a only
        old_stance_foot_velocity: Vector3::new(
            qd_extended_plus[0],
            qd_extended_plus[1],
            qd_extended_plus[2],
        ),
        swing_foot_velocity_before: Vector3::new(v_minus[0], v_minus[1], v_minus[2]),
    };
    Ok(ImpactOutcome {
        q_plus: relabel_positions(params, side, q)?,
        qd_plus: relabel_velocities(params, side, q, &qd_extended_plus)?,
        side_plus: side.other(),
        impulse,
        qd_extended_plus,
        landing_point,
        kinetic_energy_before,
        kinetic_energy_after,
        validity,
    })
}
