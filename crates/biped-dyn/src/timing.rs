//! The dynamics calls that the benchmarks time, on one shared set of random biped states, so
//! the criterion benches and the JSON timing example measure exactly the same work.

use nalgebra::{DMatrix, DVector};

use crate::{Biped, NDOF, NPARAMS};

/// One benchmark state: q, q̇, q̇_r, q̈_r (each 9).
pub type BenchState = [[f64; NDOF]; 4];

/// `count` deterministic pseudo-random walking-range states (a fixed linear congruential
/// sequence, so every run and every tool times the same inputs).
#[must_use]
pub fn bench_states(count: usize) -> Vec<BenchState> {
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..count)
        .map(|_| {
            std::array::from_fn(|k| {
                std::array::from_fn(|_| next() * if k == 0 { 0.6 } else { 1.5 })
            })
        })
        .collect()
}

/// The timed operations, named as in the reports.
pub const OPERATIONS: [&str; 7] = [
    "rnea",
    "mass_matrix",
    "coriolis_matrix",
    "slotine_li_torque",
    "regressor_9x3",
    "regressor_9x90",
    "forward_dynamics",
];

/// Output buffers for the timed operations.
#[derive(Clone, Debug)]
pub struct BenchBuffers {
    tau: [f64; NDOF],
    matrix: DMatrix<f64>,
    y: DMatrix<f64>,
    f0: DVector<f64>,
    y_full: DMatrix<f64>,
}

impl Default for BenchBuffers {
    fn default() -> Self {
        Self {
            tau: [0.0; NDOF],
            matrix: DMatrix::zeros(NDOF, NDOF),
            y: DMatrix::zeros(NDOF, NPARAMS),
            f0: DVector::zeros(NDOF),
            y_full: DMatrix::zeros(NDOF, 90),
        }
    }
}

/// Runs operation `op` (an index into [`OPERATIONS`]) once on `s`; returns a value derived
/// from the output so the optimiser cannot drop the work.
///
/// # Panics
/// Never for the states of [`bench_states`]; an operation error would be a bug and panics with
/// its message (benchmarks only).
#[must_use]
pub fn run_operation(op: usize, biped: &mut Biped, s: &BenchState, out: &mut BenchBuffers) -> f64 {
    let [q, qd, qdr, qddr] = s;
    let result = match op {
        0 => biped
            .inverse_dynamics_into(q, qd, qddr, &mut out.tau)
            .map(|()| out.tau[0]),
        1 => biped
            .mass_matrix_into(q, &mut out.matrix)
            .map(|()| out.matrix[(0, 0)]),
        2 => biped
            .coriolis_matrix_into(q, qd, &mut out.matrix)
            .map(|()| out.matrix[(0, 1)]),
        3 => biped
            .slotine_li_into(q, qd, qdr, qddr, &mut out.tau)
            .map(|()| out.tau[0]),
        4 => biped
            .regressor_into(q, qd, qdr, qddr, &mut out.y, &mut out.f0)
            .map(|()| out.y[(0, 0)]),
        5 => biped
            .full_regressor_into(q, qd, qdr, qddr, &mut out.y_full)
            .map(|()| out.y_full[(0, 0)]),
        _ => biped
            .forward_dynamics_into(q, qd, qddr, &mut out.tau)
            .map(|()| out.tau[0]),
    };
    result.unwrap_or_else(|e| panic!("benchmark operation {} failed: {e}", OPERATIONS[op]))
}
