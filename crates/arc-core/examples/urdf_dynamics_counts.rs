//! Native cost of RNEA and the Slotine–Li regressor on a robot loaded from a URDF, for counting
//! instructions per call with callgrind (the native side of `bench/urdf_callgrind.py`):
//!
//!     cargo build --release -p arc-core --example urdf_dynamics_counts
//!     valgrind --tool=callgrind target/release/examples/urdf_dynamics_counts \
//!         ROBOT.urdf fixed|floating [CALLS]
//!     callgrind_annotate --inclusive=yes callgrind.out.<pid> | grep -E 'call_(rnea|regressor)'
//!
//! The inclusive count of `call_rnea` / `call_regressor` divided by CALLS is the count per
//! call. Both run CALLS times at one fixed state (q, q̇, q̇_r, q̈_r uniform in [−1, 1] from a
//! fixed seed). The regressor's uncertain parameters are the ten parameters of every body's own
//! link (the link whose frame is the body frame), as in `bench/urdf_vs_pinocchio.py`.

use std::hint::black_box;

use arc_core::algorithms::rnea_into;
use arc_core::spatial::Transform;
use arc_core::urdf::{BaseKind, Robot, SelectedRegressor, UncertainParameter};
use arc_core::{Model, Workspace};
use nalgebra::{DMatrix, DVector};

/// Uniform values in [−1, 1) from a 64-bit LCG (fixed seed: the same state in every run).
fn uniform(count: usize, seed: &mut u64) -> Vec<f64> {
    (0..count)
        .map(|_| {
            *seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

#[inline(never)]
fn call_rnea(model: &Model, ws: &mut Workspace, state: &[Vec<f64>; 4], tau: &mut [f64]) {
    rnea_into(model, ws, &state[0], &state[1], &state[3], tau).expect("rnea inputs");
}

#[inline(never)]
fn call_regressor(
    model: &Model,
    ws: &mut Workspace,
    regressor: &mut SelectedRegressor,
    state: &[Vec<f64>; 4],
    y: &mut DMatrix<f64>,
    f0: &mut DVector<f64>,
) {
    regressor
        .regressor_into(model, ws, &state[0], &state[1], &state[2], &state[3], y, f0)
        .expect("regressor inputs");
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, path, base, rest @ ..] = args.as_slice() else {
        return Err("usage: urdf_dynamics_counts ROBOT.urdf fixed|floating [CALLS]".into());
    };
    let calls: usize = rest.first().map_or(Ok(1000), |c| c.parse())?;
    let base: BaseKind = base.parse()?;
    let robot = Robot::from_urdf(path, base)?;
    let model = robot.model();
    let n = model.ndof();
    let body_links: Vec<UncertainParameter> = (0..model.nbodies())
        .filter_map(|b| {
            robot
                .links()
                .iter()
                .find(|l| l.body == Some(b) && l.placement == Transform::identity())
                .map(|l| UncertainParameter::Link(l.name.clone()))
        })
        .collect();
    let selection = robot.select_parameters(&body_links)?;
    let mut regressor = SelectedRegressor::new(model, &selection);
    let mut ws = Workspace::new(model);
    let mut seed = 0x9E37_79B9_7F4A_7C15;
    let state = [(); 4].map(|()| uniform(n, &mut seed));
    let mut tau = vec![0.0; n];
    let mut y = DMatrix::zeros(n, regressor.nparams());
    let mut f0 = DVector::zeros(n);
    for _ in 0..calls {
        call_rnea(model, &mut ws, black_box(&state), &mut tau);
        black_box(&tau);
    }
    for _ in 0..calls {
        call_regressor(
            model,
            &mut ws,
            &mut regressor,
            black_box(&state),
            &mut y,
            &mut f0,
        );
        black_box(&y);
    }
    let summary = format!(
        "n = {n}, p = {}, calls = {calls}, tau[0] = {:.6e}, Y[0, 0] = {:.6e}\n",
        regressor.nparams(),
        tau[0],
        y[(0, 0)]
    );
    std::io::Write::write_all(&mut std::io::stdout(), summary.as_bytes())?;
    Ok(())
}
