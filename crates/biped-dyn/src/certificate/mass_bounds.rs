//! k_m, k_M: eigenvalue bounds of M(q) (true masses) over the walking region.
//!
//! The region is sampled as the recorded reference q_d(t) of a run (every `stride`-th row, both
//! stance sides as they occur) plus the tracking-error envelope: per joint the largest |e_i|
//! seen in the run times `envelope_factor`. At every reference point M is evaluated at the
//! reference itself and at `perturbations` pseudo-random corners q_d ± envelope (signs from a
//! seeded splitmix64). The recorded trajectory q(t) itself is evaluated too, as a check that the
//! bounds cover it. Sampled bounds are estimates, not guarantees (docs/theorem1.md).

use arc_core::stability::symmetric_eigen_range;
use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::Serialize;

use crate::simulation::SimulationResult;
use crate::{Biped, BipedParams, NDOF, Side};

use super::CertificateError;

/// How the walking region is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RegionSampling {
    /// Use every `stride`-th recorded row as a reference point.
    pub stride: usize,
    /// Random corners of the envelope box per reference point.
    pub perturbations: usize,
    /// Envelope = factor × max |e_i| of the run, per joint.
    pub envelope_factor: f64,
    /// Seed of the corner signs.
    pub seed: u64,
}

impl Default for RegionSampling {
    fn default() -> Self {
        Self {
            stride: 10,
            perturbations: 8,
            envelope_factor: 1.0,
            seed: 1,
        }
    }
}

/// The bounds and how they were obtained. Serialized flat (the sampling's keys beside the
/// bounds), k_M as `k_M`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct MassBounds {
    /// k_m = min λmin(M) over the samples (kg·m²).
    pub k_m: f64,
    /// k_M = max λmax(M) over the samples (kg·m²).
    #[serde(rename = "k_M")]
    pub k_big_m: f64,
    /// The sampling used.
    #[serde(flatten)]
    pub sampling: RegionSampling,
    /// The envelope per joint (rad).
    pub envelope: [f64; NDOF],
    /// Reference points used.
    pub reference_points: usize,
    /// Total M evaluations on the region (reference points × (1 + perturbations)).
    pub evaluations: usize,
    /// λmin / λmax of M on the recorded trajectory itself.
    pub trajectory_range: (f64, f64),
    /// λmin / λmax of M on the reference alone (no envelope).
    pub reference_range: (f64, f64),
}

fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Samples the walking region of `result` for the robot `params`.
///
/// # Errors
/// [`CertificateError::Data`] for an empty result; dynamics errors.
pub fn walking_region_mass_bounds(
    params: BipedParams,
    result: &SimulationResult,
    sampling: RegionSampling,
) -> Result<MassBounds, CertificateError> {
    let rows = result.t.len();
    if rows == 0 {
        return Err(CertificateError::Data("empty simulation result".into()));
    }
    let mut bipeds = [
        Biped::new(params, Side::Left)?,
        Biped::new(params, Side::Right)?,
    ];
    let idx = |s: Side| usize::from(s == Side::Right);
    let mut m = DMatrix::zeros(NDOF, NDOF);
    let mut envelope = [0.0_f64; NDOF];
    for j in 0..rows {
        for i in 0..NDOF {
            let e = (result.q[j * NDOF + i] - result.q_des[j * NDOF + i]).abs();
            envelope[i] = envelope[i].max(e);
        }
    }
    for v in &mut envelope {
        *v *= sampling.envelope_factor;
    }
    let mut rng = sampling.seed;
    let mut eig = |b: &mut Biped, q: &[f64]| -> Result<(f64, f64), CertificateError> {
        b.mass_matrix_into(q, &mut m)?;
        symmetric_eigen_range("mass matrix", &m).map_err(CertificateError::Stability)
    };
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    let (mut rlo, mut rhi) = (f64::INFINITY, 0.0_f64);
    let (mut tlo, mut thi) = (f64::INFINITY, 0.0_f64);
    let mut reference_points = 0;
    let mut evaluations = 0;
    for j in (0..rows).step_by(sampling.stride.max(1)) {
        let b = &mut bipeds[idx(result.side[j])];
        let qd = &result.q_des[j * NDOF..(j + 1) * NDOF];
        let (a, c) = eig(b, qd)?;
        (rlo, rhi) = (rlo.min(a), rhi.max(c));
        (lo, hi) = (lo.min(a), hi.max(c));
        evaluations += 1;
        for _ in 0..sampling.perturbations {
            let bits = splitmix(&mut rng);
            let q: Vec<f64> = (0..NDOF)
                .map(|i| {
                    qd[i]
                        + if bits >> i & 1 == 1 {
                            envelope[i]
                        } else {
                            -envelope[i]
                        }
                })
                .collect();
            let (a, c) = eig(b, &q)?;
            (lo, hi) = (lo.min(a), hi.max(c));
            evaluations += 1;
        }
        reference_points += 1;
    }
    for j in 0..rows {
        let b = &mut bipeds[idx(result.side[j])];
        let (a, c) = eig(b, &result.q[j * NDOF..(j + 1) * NDOF])?;
        (tlo, thi) = (tlo.min(a), thi.max(c));
    }
    Ok(MassBounds {
        k_m: lo.min(tlo),
        k_big_m: hi.max(thi),
        sampling,
        envelope,
        reference_points,
        evaluations,
        trajectory_range: (tlo, thi),
        reference_range: (rlo, rhi),
    })
}
