//! The recursions' fast paths and the projected regressor against independent evaluations, on
//! seeded random trees whose tree transforms are pure translations for about half of the bodies
//! and whose axes are mostly coordinate axes (where X_up is a pure translation or an elementary
//! rotation, `model/up_structure.rs`):
//! - X_base from the kinematics pass = the product of the public X_J(q) X_tree;
//! - RNEA(q, q̇, q̈) − G(q) = M q̈ + C q̇ with M from the CRBA and C from the world-frame Coriolis
//!   pass (neither uses the fast paths);
//! - the projected regressor (`projected_regressor_into`, and `projected_regressor_rows_into`
//!   with Y row-major) = Y_π P and Y_π π₀ from the full regressor, for a grouping with whole
//!   links, sparse and dense directions and a π₀.

mod common;

use arc_core::algorithms::{
    RegressorPlan, coriolis_matrix_into, full_regressor_into, gravity_into, mass_matrix_into,
    projected_regressor_into, projected_regressor_rows_into, rnea_into, update_kinematics,
};
use arc_core::spatial::{Inertia, PARAMS_PER_BODY, Transform};
use arc_core::{Joint, Model, ModelBuilder, ParameterGrouping, Workspace};
use common::{IDENTITY_TOL, axis, inertia, rel_err, rng, state, transform, vector3};
use nalgebra::{DMatrix, DVector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

const CASES: u64 = 30;

/// A random tree where about half the tree transforms are pure translations, some bodies are
/// massless, and joints are revolute or prismatic about random axes.
fn translation_tree(rng: &mut ChaCha8Rng, nb: usize) -> Model {
    let mut b = ModelBuilder::new();
    for i in 0..nb {
        let parent = (i > 0 && rng.random_range(0..4) != 0).then(|| rng.random_range(0..i));
        let joint = if rng.random_range(0..3) == 0 {
            Joint::prismatic(axis(rng))
        } else {
            Joint::revolute(axis(rng))
        };
        let x_tree = match rng.random_range(0..3) {
            0 => Transform::identity(),
            1 => Transform::translation(vector3(rng, 0.5)),
            _ => transform(rng),
        };
        let body_inertia = if rng.random_range(0..4) == 0 {
            Inertia::zero()
        } else {
            inertia(rng)
        };
        b.add_body(&format!("b{i}"), parent, joint, x_tree, body_inertia);
    }
    b.build().expect("valid random tree")
}

fn cases(mut check: impl FnMut(u64, &Model, &mut Workspace, &mut ChaCha8Rng)) {
    for seed in 0..CASES {
        let mut r = rng(1000 + seed);
        let nb = 1 + (seed as usize % 10);
        let model = translation_tree(&mut r, nb);
        let mut ws = Workspace::new(&model);
        check(seed, &model, &mut ws, &mut r);
    }
}

#[test]
fn kinematics_fast_paths_equal_the_general_product() {
    cases(|seed, model, ws, r| {
        let q = state(r, model.ndof(), 2.0);
        update_kinematics(model, ws, &q).expect("kinematics");
        for (i, x_base) in ws.base_transforms().iter().enumerate() {
            let x_up = model.joints()[i].transform(q[i]) * model.tree_transforms()[i];
            let expected = match model.parent(i) {
                Some(p) => x_up * ws.base_transforms()[p],
                None => x_up,
            };
            let err = (x_base.rot - expected.rot).amax() + (x_base.trans - expected.trans).amax();
            assert!(
                err < IDENTITY_TOL,
                "seed {seed} body {i}: X_base error {err:e}"
            );
        }
    });
}

#[test]
fn rnea_equals_crba_and_world_coriolis() {
    cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, qdd) = (state(r, n, 2.0), state(r, n, 2.0), state(r, n, 2.0));
        let mut tau = vec![0.0; n];
        let mut g = vec![0.0; n];
        rnea_into(model, ws, &q, &qd, &qdd, &mut tau).expect("rnea");
        gravity_into(model, ws, &q, &mut g).expect("gravity");
        let mut m = DMatrix::zeros(n, n);
        let mut c = DMatrix::zeros(n, n);
        mass_matrix_into(model, ws, &q, &mut m).expect("mass matrix");
        coriolis_matrix_into(model, ws, &q, &qd, &mut c).expect("coriolis");
        let expected = &m * DVector::from_column_slice(&qdd) + &c * DVector::from_column_slice(&qd);
        let got: Vec<f64> = tau.iter().zip(&g).map(|(t, g)| t - g).collect();
        let err = rel_err(&got, expected.as_slice());
        assert!(
            err < IDENTITY_TOL,
            "seed {seed}: RNEA − G vs M q̈ + C q̇ error {err:e}"
        );
    });
}

/// Whole links (unit directions into consecutive columns), one shared column, a sparse and a
/// dense direction, and π₀ for every body not chosen whole.
fn mixed_grouping(model: &Model, r: &mut ChaCha8Rng) -> ParameterGrouping {
    let nb = model.nbodies();
    let whole: Vec<bool> = (0..nb).map(|_| r.random_range(0..2) == 0).collect();
    let nwhole = whole.iter().filter(|w| **w).count();
    let p = PARAMS_PER_BODY * nwhole + 3;
    let mut grouping = ParameterGrouping::empty(nb, p);
    let mut column = 0;
    for (body, &is_whole) in whole.iter().enumerate() {
        if is_whole {
            for k in 0..PARAMS_PER_BODY {
                let mut unit = [0.0; PARAMS_PER_BODY];
                unit[k] = 1.0;
                grouping
                    .add_term(body, column, Inertia::from_params(&unit))
                    .expect("term");
                column += 1;
            }
        } else {
            grouping.set_base(body, inertia(r)).expect("base");
        }
    }
    // column p − 3: the masses of two bodies (a shared column, dense directions)
    for body in [0, nb - 1] {
        grouping.add_term(body, p - 3, inertia(r)).expect("term");
    }
    // column p − 2: a sparse direction (mass and one first moment)
    let mut sparse = [0.0; PARAMS_PER_BODY];
    sparse[0] = 1.5;
    sparse[2] = -0.25;
    grouping
        .add_term(nb / 2, p - 2, Inertia::from_params(&sparse))
        .expect("term");
    // column p − 1: a whole body's direction again (no longer a block of its own)
    grouping.add_term(nb - 1, p - 1, inertia(r)).expect("term");
    grouping
}

#[test]
fn projected_regressor_equals_full_regressor_times_p() {
    cases(|seed, model, ws, r| {
        let n = model.ndof();
        let grouping = mixed_grouping(model, r);
        let plan = RegressorPlan::new(model, &grouping);
        let (q, qd, qdr, qddr) = (
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
        );
        let p = grouping.nparams();
        // outputs full of garbage: every entry must be overwritten
        let mut y = DMatrix::from_element(n, p, 7.0);
        let mut f0 = DVector::from_element(n, -3.0);
        projected_regressor_into(model, ws, &plan, &q, &qd, &qdr, &qddr, &mut y, &mut f0)
            .expect("projected regressor");
        let mut y_full = DMatrix::zeros(n, PARAMS_PER_BODY * model.nbodies());
        full_regressor_into(model, ws, &q, &qd, &qdr, &qddr, &mut y_full).expect("full");
        let (pm, pi0) = grouping.to_matrices();
        let y_expected = &y_full * pm;
        let f0_expected = &y_full * pi0;
        let err_y = rel_err(y.as_slice(), y_expected.as_slice());
        let err_f0 = rel_err(f0.as_slice(), f0_expected.as_slice());
        assert!(err_y < IDENTITY_TOL, "seed {seed}: Y error {err_y:e}");
        assert!(err_f0 < IDENTITY_TOL, "seed {seed}: f0 error {err_f0:e}");
        // the row-major form: entry (j, c) at j · p + c, the same values
        let mut rows_into = |y: &mut [f64], f0: &mut [f64]| {
            projected_regressor_rows_into(model, ws, &plan, &q, &qd, &qdr, &qddr, y, f0)
        };
        let mut y_rows = vec![7.0; n * p];
        let mut f0_rows = vec![-3.0; n];
        rows_into(&mut y_rows, &mut f0_rows).expect("row-major projected regressor");
        let y_expected_rows = y_expected.transpose();
        let err_rows = rel_err(&y_rows, y_expected_rows.as_slice());
        let err_f0_rows = rel_err(&f0_rows, f0_expected.as_slice());
        assert!(
            err_rows < IDENTITY_TOL,
            "seed {seed}: row-major Y error {err_rows:e}"
        );
        assert!(
            err_f0_rows < IDENTITY_TOL,
            "seed {seed}: row-major f0 error {err_f0_rows:e}"
        );
        let rejected = rows_into(&mut vec![0.0; n * p - 1], &mut f0_rows);
        assert!(
            rejected.is_err(),
            "seed {seed}: a short row-major Y must be rejected"
        );
    });
}

#[test]
fn a_plan_for_a_tree_of_the_same_size_with_other_parents_is_rejected() {
    let mut r = rng(8);
    let mut build = |parents: [Option<usize>; 3]| {
        let mut b = ModelBuilder::new();
        for (i, parent) in parents.into_iter().enumerate() {
            let joint = Joint::revolute(axis(&mut r));
            b.add_body(
                &format!("b{i}"),
                parent,
                joint,
                transform(&mut r),
                inertia(&mut r),
            );
        }
        b.build().expect("valid tree")
    };
    let chain = build([None, Some(0), Some(1)]);
    let star = build([None, Some(0), Some(0)]);
    let grouping = mixed_grouping(&chain, &mut rng(9));
    let plan = RegressorPlan::new(&chain, &grouping);
    let zeros = vec![0.0; 3];
    let (mut y, mut f0) = (DMatrix::zeros(3, grouping.nparams()), DVector::zeros(3));
    let mut evaluate = |model: &Model| {
        let mut ws = Workspace::new(model);
        projected_regressor_into(
            model, &mut ws, &plan, &zeros, &zeros, &zeros, &zeros, &mut y, &mut f0,
        )
    };
    assert!(
        evaluate(&star).is_err(),
        "a plan built for a chain must not evaluate a star of as many bodies"
    );
    let same = evaluate(&chain);
    assert!(same.is_ok(), "{same:?}");
}

#[test]
fn a_plan_for_another_tree_is_rejected() {
    let mut r = rng(7);
    let model = translation_tree(&mut r, 4);
    let other = ParameterGrouping::empty(3, 1);
    let plan = RegressorPlan::new(&model, &other);
    let mut ws = Workspace::new(&model);
    let zeros = vec![0.0; 4];
    let mut y = DMatrix::zeros(4, 1);
    let mut f0 = DVector::zeros(4);
    let result = projected_regressor_into(
        &model, &mut ws, &plan, &zeros, &zeros, &zeros, &zeros, &mut y, &mut f0,
    );
    assert!(
        result.is_err(),
        "a 3-body plan on a 4-body model must be rejected"
    );
}
