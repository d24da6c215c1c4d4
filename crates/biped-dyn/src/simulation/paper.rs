//! The paper's Section V (docs/model.md §4.2–§4.4), the one place its setup values are written:
//! the gains of §4.2 with the biped's parameter box and initial estimate, K_ξ = 60 I for Case 2,
//! PD gains 100 / 20 (poles −10, −10), the baseline f̃, and everything else at its type's
//! default (robot [`BipedParams::paper`], gait [`NominalGaitSpec::default`],
//! simulation [`SimulationConfig::default`]: 3 steps from 0.2 rad / 0.3 rad/s at s0 = 0.15,
//! RADAU5 rtol 1e-8 / atol 1e-10).

use arc_core::control::{ArcGains, ScalarGains};

use super::config::SimulationConfig;
use super::setup::{ControllerCase, ControllerSpec, GaitSetup, Setup, UnmodeledSpec};
use crate::gait::{GaitOptions, NominalGaitSpec};
use crate::{BipedParams, NDOF, Side};

/// Lower corner β_min of the projection box (kg), docs/model.md §4.2.
const BETA_MIN: [f64; 3] = [-1.1, -0.4, -1.2];
/// Upper corner β_max (kg).
const BETA_MAX: [f64; 3] = [3.4, 2.3, 16.8];
/// Initial estimate β̂(0) (kg), the nominal (wrong) masses.
const BETA_HAT0: [f64; 3] = [2.7, 2.1, 10.8];
/// K_ξ of the adaptive baseline (Case 2): 60 I, the ARC linear gain K_ξ + K_s inside the
/// boundary layer (docs/model.md §4.4).
pub const ADAPTIVE_K_XI: f64 = 60.0;
/// K_p and K_d of the IO-PD baseline (Case 1): 100 and 20, poles −10, −10 (docs/model.md §4.4).
pub const PD_GAINS: (f64, f64) = (100.0, 20.0);

/// The paper's scalar gains (docs/model.md §4.2): A_c = 0, B_c = 100 I, C_c = I, D_c = 20 I,
/// K_ξ = 40 I, K_s = 20 I, φ = 30, ε1 = 1, ε2 = 0.5, Γ = 40 I, ε_β = 0.01, h_f = 30.
pub const PAPER_SCALAR_GAINS: ScalarGains = ScalarGains {
    a_c: 0.0,
    b_c: 100.0,
    c_c: 1.0,
    d_c: 20.0,
    k_xi: 40.0,
    k_s: 20.0,
    phi: 30.0,
    eps1: 1.0,
    eps2: 0.5,
    gamma: 40.0,
    eps_beta: 0.01,
    h_f: 30.0,
};

/// The paper's ARC gains for the biped, n = 9, p = 3: [`PAPER_SCALAR_GAINS`] with the box and
/// β̂(0) above.
#[must_use]
pub fn paper_gains() -> ArcGains {
    ArcGains::from_scalars(NDOF, &PAPER_SCALAR_GAINS, &BETA_MIN, &BETA_MAX, &BETA_HAT0)
}

impl ControllerSpec {
    /// The paper's gains for `case`; Case 2 uses K_ξ = 60 I (docs/model.md §4.4).
    #[must_use]
    pub fn paper(case: ControllerCase) -> Self {
        let gains = paper_gains();
        let gains = if case == ControllerCase::Adaptive {
            gains.with_k_xi(ADAPTIVE_K_XI)
        } else {
            gains
        };
        Self {
            case,
            gains,
            kp: PD_GAINS.0,
            kd: PD_GAINS.1,
            torque_limit: None,
        }
    }
}

impl Setup {
    /// The paper's Section V for `case`: true masses [0.4, 0.8, 4.8] kg, the gains of
    /// docs/model.md §4.2, the baseline f̃, no noise, 3 steps from 0.2 rad / 0.3 rad/s initial
    /// errors, left stance first.
    #[must_use]
    pub fn paper(case: ControllerCase) -> Self {
        Self {
            robot: BipedParams::paper(),
            gait: GaitSetup {
                spec: NominalGaitSpec::default(),
                first_side: Side::Left,
                options: GaitOptions::default(),
            },
            controller: ControllerSpec::paper(case),
            unmodeled: UnmodeledSpec {
                baseline: true,
                ..UnmodeledSpec::default()
            },
            noise: None,
            simulation: SimulationConfig::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_gains_validate_with_the_biped_box() {
        let g = paper_gains();
        assert_eq!((g.ndof(), g.nparams()), (9, 3));
        g.validate().unwrap();
        // β_M = ‖[4.51, 2.71, 18.01]‖
        assert!((g.beta_m().unwrap() - 18.76).abs() < 0.01);
        for case in ControllerCase::ALL {
            Setup::paper(case).validate().unwrap();
        }
        let ac = Setup::paper(ControllerCase::Adaptive);
        assert_eq!(ac.controller.gains.k_xi[(4, 4)], 60.0);
    }
}
