//! The planner impact map Δ as the gait planner uses it: the real rigid impact map and relabeling
//! (docs/model.md §2.2) of a robot with the *estimated* masses, so the replanned reference respects
//! the estimated planner impact map (Δ_z(τ_{k+1}, 0, β̂_π) = 0, docs/model.md §3.2).

use arc_core::DynamicsError;

use crate::gait::PlannerImpactMap;
use crate::{BipedParams, NDOF, NPARAMS, Side, impact_map, relabel_positions};

/// Δ with the geometry of `params` and the masses the planner supplies.
#[derive(Clone, Copy, Debug)]
pub struct EstimatedImpactMap {
    params: BipedParams,
}

impl EstimatedImpactMap {
    /// The planner impact map of robots with the geometry of `params`.
    #[must_use]
    pub fn new(params: BipedParams) -> Self {
        Self { params }
    }
}

impl PlannerImpactMap for EstimatedImpactMap {
    type Error = DynamicsError;

    fn positions(
        &mut self,
        side: Side,
        q_minus: &[f64; NDOF],
    ) -> Result<[f64; NDOF], DynamicsError> {
        relabel_positions(&self.params, side, q_minus)
    }

    fn velocities(
        &mut self,
        side: Side,
        masses: [f64; NPARAMS],
        q_minus: &[f64; NDOF],
        qd_minus: &[f64; NDOF],
    ) -> Result<[f64; NDOF], DynamicsError> {
        Ok(impact_map(&self.params.with_masses(masses), side, q_minus, qd_minus)?.qd_plus)
    }
}
