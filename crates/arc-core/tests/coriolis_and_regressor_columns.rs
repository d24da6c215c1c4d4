//! Column-by-column checks of the Coriolis matrix and the full regressor against the recursion
//! they factor (`slotine_li_into`, linear in q̇_r, q̈_r and in the inertial parameters), on
//! seeded random trees with and without massless (virtual) bodies:
//! C[:, k] = SL(q, q̇, e_k, 0) − G(q) and Y_π[:, 10 i + c] = SL with the single unit parameter
//! (body i, parameter c) and every other inertia zero. Plus the Slotine–Li and RNEA identities
//! on trees with massless bodies, which the recursions skip.

mod common;

use arc_core::algorithms::{
    coriolis_matrix_into, full_regressor_into, gravity_into, mass_matrix_into, rnea_into,
    slotine_li_into,
};
use arc_core::spatial::{Inertia, PARAMS_PER_BODY};
use arc_core::{Model, Workspace};
use common::{IDENTITY_TOL, random_tree, rel_err, rng, state};
use nalgebra::{DMatrix, DVector};

const CASES: u64 = 30;

/// Random trees of 1–12 bodies; odd seeds make every other body massless (body 0 first).
fn for_random_cases(mut check: impl FnMut(u64, &Model, &mut rand_chacha::ChaCha8Rng)) {
    for seed in 0..CASES {
        let mut r = rng(1000 + seed);
        let model = random_tree(&mut r, 1 + (seed as usize % 12));
        let model = if seed % 2 == 1 {
            let inertias = model
                .inertias()
                .iter()
                .enumerate()
                .map(|(i, inertia)| {
                    if i % 2 == 0 {
                        Inertia::zero()
                    } else {
                        *inertia
                    }
                })
                .collect();
            model.with_inertias(inertias).expect("same body count")
        } else {
            model
        };
        check(seed, &model, &mut r);
    }
}

fn slotine_li(model: &Model, q: &[f64], qd: &[f64], qdr: &[f64], qddr: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    let mut tau = vec![0.0; model.ndof()];
    slotine_li_into(model, &mut ws, q, qd, qdr, qddr, &mut tau).expect("slotine-li");
    tau
}

#[test]
fn coriolis_columns_are_the_recursion_at_unit_reference_rates() {
    for_random_cases(|seed, model, r| {
        let n = model.ndof();
        let (q, qd) = (state(r, n, 2.0), state(r, n, 2.0));
        let mut ws = Workspace::new(model);
        let mut c = DMatrix::zeros(n, n);
        coriolis_matrix_into(model, &mut ws, &q, &qd, &mut c).expect("coriolis");
        let mut g = vec![0.0; n];
        gravity_into(model, &mut ws, &q, &mut g).expect("gravity");
        let zeros = vec![0.0; n];
        for k in 0..n {
            let mut e_k = vec![0.0; n];
            e_k[k] = 1.0;
            let tau = slotine_li(model, &q, &qd, &e_k, &zeros);
            let expected: Vec<f64> = tau.iter().zip(&g).map(|(t, g)| t - g).collect();
            let err = rel_err(c.column(k).as_slice(), &expected);
            assert!(err < IDENTITY_TOL, "seed {seed}, column {k}: rel = {err:e}");
        }
    });
}

#[test]
fn full_regressor_columns_are_the_recursion_of_unit_parameters() {
    for_random_cases(|seed, model, r| {
        let n = model.ndof();
        let (q, qd, qdr, qddr) = (
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
        );
        let mut ws = Workspace::new(model);
        let mut y = DMatrix::zeros(n, model.nparams_full());
        full_regressor_into(model, &mut ws, &q, &qd, &qdr, &qddr, &mut y).expect("regressor");
        for i in 0..n {
            for c in 0..PARAMS_PER_BODY {
                let mut unit = [0.0; PARAMS_PER_BODY];
                unit[c] = 1.0;
                let mut inertias = vec![Inertia::zero(); n];
                inertias[i] = Inertia::from_params(&unit);
                let unit_model = model.with_inertias(inertias).expect("same body count");
                let expected = slotine_li(&unit_model, &q, &qd, &qdr, &qddr);
                let col = PARAMS_PER_BODY * i + c;
                let err = rel_err(y.column(col).as_slice(), &expected);
                assert!(
                    err < IDENTITY_TOL,
                    "seed {seed}, column {col}: rel = {err:e}"
                );
            }
        }
    });
}

#[test]
fn identities_hold_with_massless_bodies() {
    for_random_cases(|seed, model, r| {
        let n = model.ndof();
        let (q, qd, qdr, qddr) = (
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
        );
        let mut ws = Workspace::new(model);
        let (mut m, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        mass_matrix_into(model, &mut ws, &q, &mut m).expect("mass matrix");
        coriolis_matrix_into(model, &mut ws, &q, &qd, &mut c).expect("coriolis");
        let mut g = vec![0.0; n];
        gravity_into(model, &mut ws, &q, &mut g).expect("gravity");
        let g = DVector::from_vec(g);
        // Slotine–Li torque = M q̈_r + C q̇_r + G
        let expected =
            &m * DVector::from_column_slice(&qddr) + &c * DVector::from_column_slice(&qdr) + &g;
        let tau = slotine_li(model, &q, &qd, &qdr, &qddr);
        let err = rel_err(&tau, expected.as_slice());
        assert!(err < IDENTITY_TOL, "seed {seed}: Slotine–Li rel = {err:e}");
        // RNEA = M q̈ + C q̇ + G
        let mut tau = vec![0.0; n];
        rnea_into(model, &mut ws, &q, &qd, &qddr, &mut tau).expect("rnea");
        let expected =
            &m * DVector::from_column_slice(&qddr) + &c * DVector::from_column_slice(&qd) + &g;
        let err = rel_err(&tau, expected.as_slice());
        assert!(err < IDENTITY_TOL, "seed {seed}: RNEA rel = {err:e}");
    });
}
