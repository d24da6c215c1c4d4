//! The reference gait q_d(t) of docs/model.md §3 (design §3.2): one Bezier polynomial per joint and
//! step on a global clock, fitted to a nominal task-space gait by inverse kinematics, with the
//! first two coefficients of every step recomputed at each actual impact from the current mass
//! estimate β̂ so that the reference respects the *estimated* planner impact map.
//!
//! Conventions: `docs/conventions.md` (world frame x forward, y left, z up, origin at the stance
//! ankle; joint order q1..q9 of Design C; mirror D = diag(−1, −1, 1, 1, 1, −1, −1, 1, 1)).
//!
//! # Pieces (one idea per file)
//! - [`bezier`]: b(s) = Σ_{i=0}^{M} α_i C(M,i) s^i (1−s)^{M−i}, its s- and t-derivatives,
//!   polynomial extrapolation outside [0, 1] within a configurable phase range.
//! - [`task_space`]: the nominal task-space step (pelvis position and orientation, swing tip)
//!   of docs/model.md §3.2 with its units, defaults and validation.
//! - [`inverse_kinematics`]: Newton's method from a task pose to q (9) for either stance side.
//! - [`planner`]: the nominal joint-space step (left stance) fitted by least squares to IK
//!   samples, the right step by the exact mirror map, and the plan-time checks.
//! - [`reference`](mod@reference): the [`Gait`] object on the global clock, advanced only at actual impacts,
//!   with the reset-consistent coefficients α_{k+1,0}, α_{k+1,1}.
//!
//! # What the planner needs from the planner impact map
//! The impact map and the leg relabeling are written elsewhere; the planner only needs the two
//! halves of Δ = (Δ_q, Δ_q̇) for a given pre-impact stance side, expressed by [`PlannerImpactMap`].

pub mod bezier;
mod error;
pub mod inverse_kinematics;
pub mod planner;
pub mod reference;
pub mod task_space;

pub use bezier::{Bezier, PhaseRange};
pub use error::{GaitError, PlanViolation};
pub use inverse_kinematics::{IkError, IkOptions, IkSolution, InverseKinematics};
pub use planner::{NominalPlan, PlanOptions, PlanStats, StepCheck, check_step, check_violations};
pub use reference::{Gait, GaitOptions, ImpactReport};
pub use task_space::{NominalGaitSpec, NominalTaskGait, TaskPose, TaskRate};

use crate::{NDOF, NPARAMS, Side};

/// The planner impact map Δ (docs/model.md §2.2 steps 3–5): position relabeling Δ_q and the
/// velocity map Δ_q̇ (rigid impact followed by relabeling), both for an impact that ends a step
/// whose stance leg is `side`. The returned state is in the coordinates of the *new* stance
/// side (`side.other()`).
///
/// `simulation::EstimatedImpactMap` implements this with the real `impact_map` /
/// `relabel_positions`; tests use stand-ins. Implementations must be mirror-consistent for the left and right plans to stay
/// exact mirror images: Δ(Right, D q, D q̇) = D Δ(Left, q, q̇).
pub trait PlannerImpactMap {
    /// The implementation's error (boxed into [`GaitError::PlannerImpactMap`] by the planner).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Δ_q: the post-impact joint angles q⁺ (9, rad, new stance side) of the pre-impact
    /// configuration `q_minus` (9, rad, stance side `side`). Mass independent.
    ///
    /// # Errors
    /// Whatever the implementation reports (e.g. a singular ankle Euler set).
    fn positions(&mut self, side: Side, q_minus: &[f64; NDOF]) -> Result<[f64; NDOF], Self::Error>;

    /// Δ_q̇: the post-impact joint rates q̇⁺ (9, rad/s, new stance side) of the pre-impact
    /// state (`q_minus` rad, `qd_minus` rad/s, 9 each, stance side `side`) for the link masses
    /// `masses` = [m1, m2, mT] (kg, each positive: the planner floors them).
    ///
    /// # Errors
    /// Whatever the implementation reports (e.g. a singular impact system).
    fn velocities(
        &mut self,
        side: Side,
        masses: [f64; NPARAMS],
        q_minus: &[f64; NDOF],
        qd_minus: &[f64; NDOF],
    ) -> Result<[f64; NDOF], Self::Error>;
}

/// Checks that every entry of `values` is finite.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), GaitError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(GaitError::NonFiniteInput {
            what,
            index,
            value: values[index],
        }),
    }
}
