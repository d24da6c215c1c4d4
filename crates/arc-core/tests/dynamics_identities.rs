//! Identities every correct rigid-body dynamics implementation satisfies, checked on seeded
//! random trees (mixed revolute/prismatic joints, branching) and random states:
//! Slotine–Li torque = M q̈_r + C q̇_r + G with the C matrix; RNEA = Slotine–Li at q̇_r = q̇;
//! Y_π π = Slotine–Li torque; Ṁ − 2C skew-symmetric; ½ q̇ᵀ M q̇ = kinetic energy;
//! τ · q̇ = dE/dt; forward ∘ inverse dynamics = identity; point Jacobian = d(point)/dq.

mod common;

use arc_core::algorithms::{
    coriolis_matrix_into, forward_dynamics_into, full_regressor_into, gravity_into, kinetic_energy,
    mass_matrix_into, point_jacobian_into, point_position, point_velocity, potential_energy,
    rnea_into, slotine_li_into,
};
use arc_core::{Model, Workspace};
use common::{FD_STEP, FD_TOL, IDENTITY_TOL, random_tree, rel_err, rng, state, vector3};
use nalgebra::{DMatrix, DVector};

const CASES: u64 = 40;

fn for_random_cases(
    mut check: impl FnMut(u64, &Model, &mut Workspace, &mut rand_chacha::ChaCha8Rng),
) {
    for seed in 0..CASES {
        let mut r = rng(seed);
        let nb = 1 + (seed as usize % 12);
        let model = random_tree(&mut r, nb);
        let mut ws = Workspace::new(&model);
        check(seed, &model, &mut ws, &mut r);
    }
}

fn mass(model: &Model, ws: &mut Workspace, q: &[f64]) -> DMatrix<f64> {
    let n = model.ndof();
    let mut m = DMatrix::zeros(n, n);
    mass_matrix_into(model, ws, q, &mut m).expect("mass matrix");
    m
}

fn coriolis(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = model.ndof();
    let mut c = DMatrix::zeros(n, n);
    coriolis_matrix_into(model, ws, q, qd, &mut c).expect("coriolis");
    c
}

fn gravity(model: &Model, ws: &mut Workspace, q: &[f64]) -> DVector<f64> {
    let mut g = DVector::zeros(model.ndof());
    gravity_into(model, ws, q, g.as_mut_slice()).expect("gravity");
    g
}

#[test]
fn slotine_li_torque_equals_m_qddr_plus_c_qdr_plus_g() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, qdr, qddr) = (
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
        );
        let mut tau = vec![0.0; n];
        slotine_li_into(model, ws, &q, &qd, &qdr, &qddr, &mut tau).expect("slotine-li");
        let expected = mass(model, ws, &q) * DVector::from_column_slice(&qddr)
            + coriolis(model, ws, &q, &qd) * DVector::from_column_slice(&qdr)
            + gravity(model, ws, &q);
        let err = rel_err(&tau, expected.as_slice());
        assert!(
            err < IDENTITY_TOL,
            "seed {seed}: |SL − (M q̈r + C q̇r + G)| rel = {err:e}"
        );
    });
}

#[test]
fn rnea_is_slotine_li_with_actual_rates() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, qdd) = (state(r, n, 2.0), state(r, n, 2.0), state(r, n, 2.0));
        let (mut tau_rnea, mut tau_sl) = (vec![0.0; n], vec![0.0; n]);
        rnea_into(model, ws, &q, &qd, &qdd, &mut tau_rnea).expect("rnea");
        slotine_li_into(model, ws, &q, &qd, &qd, &qdd, &mut tau_sl).expect("slotine-li");
        let err = rel_err(&tau_sl, &tau_rnea);
        assert!(err < IDENTITY_TOL, "seed {seed}: rel = {err:e}");
        // and RNEA = M q̈ + C q̇ + G with the same C (C q̇ is the true Coriolis term)
        let expected = mass(model, ws, &q) * DVector::from_column_slice(&qdd)
            + coriolis(model, ws, &q, &qd) * DVector::from_column_slice(&qd)
            + gravity(model, ws, &q);
        let err = rel_err(&tau_rnea, expected.as_slice());
        assert!(
            err < IDENTITY_TOL,
            "seed {seed}: RNEA vs M q̈ + C q̇ + G rel = {err:e}"
        );
    });
}

#[test]
fn full_regressor_times_parameters_is_the_slotine_li_torque() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, qdr, qddr) = (
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
            state(r, n, 2.0),
        );
        let mut y = DMatrix::zeros(n, model.nparams_full());
        full_regressor_into(model, ws, &q, &qd, &qdr, &qddr, &mut y).expect("regressor");
        let y_pi = &y * DVector::from_vec(model.params_full());
        let mut tau = vec![0.0; n];
        slotine_li_into(model, ws, &q, &qd, &qdr, &qddr, &mut tau).expect("slotine-li");
        let err = rel_err(y_pi.as_slice(), &tau);
        assert!(err < IDENTITY_TOL, "seed {seed}: |Y π − τ| rel = {err:e}");
    });
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd) = (state(r, n, 2.0), state(r, n, 2.0));
        let shifted = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
        let mdot = (mass(model, ws, &shifted(FD_STEP)) - mass(model, ws, &shifted(-FD_STEP)))
            / (2.0 * FD_STEP);
        let n_mat = &mdot - coriolis(model, ws, &q, &qd) * 2.0;
        let asym = (&n_mat + n_mat.transpose()).amax();
        let scale = mdot.amax().max(1.0);
        assert!(
            asym / scale < FD_TOL,
            "seed {seed}: |N + Nᵀ| / |Ṁ| = {:e}",
            asym / scale
        );
        // negative control: C' = C + u wᵀ with w ⊥ q̇ gives the same C' q̇ but breaks the
        // skew property, and the check must see it
        if n >= 2 {
            let qd_v = DVector::from_column_slice(&qd);
            let mut w = DVector::from_vec(state(r, n, 1.0));
            w -= &qd_v * (w.dot(&qd_v) / qd_v.norm_squared());
            let u = DVector::from_vec(state(r, n, 1.0));
            let c_alt = coriolis(model, ws, &q, &qd) + &u * w.transpose();
            let n_alt = &mdot - c_alt * 2.0;
            let asym_alt = (&n_alt + n_alt.transpose()).amax() / scale;
            assert!(
                asym_alt > 1e3 * FD_TOL,
                "seed {seed}: the skew check cannot tell C from C + u wᵀ"
            );
        }
    });
}

#[test]
fn half_qd_m_qd_is_kinetic_energy() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd) = (state(r, n, 2.0), state(r, n, 2.0));
        let qd_v = DVector::from_column_slice(&qd);
        let from_m = 0.5 * qd_v.dot(&(mass(model, ws, &q) * &qd_v));
        let ke = kinetic_energy(model, ws, &q, &qd).expect("ke");
        assert!(
            (from_m - ke).abs() <= IDENTITY_TOL * ke.abs().max(1.0),
            "seed {seed}: {from_m} vs {ke}"
        );
    });
}

#[test]
fn power_equals_energy_rate() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, tau) = (state(r, n, 1.0), state(r, n, 1.0), state(r, n, 5.0));
        let mut qdd = vec![0.0; n];
        forward_dynamics_into(model, ws, &q, &qd, &tau, &mut qdd).expect("forward dynamics");
        let energy = |s: f64, ws: &mut Workspace| -> f64 {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            let qds: Vec<f64> = qd.iter().zip(&qdd).map(|(a, b)| a + s * b).collect();
            kinetic_energy(model, ws, &qs, &qds).expect("ke")
                + potential_energy(model, ws, &qs).expect("pe")
        };
        let de_dt = (energy(FD_STEP, ws) - energy(-FD_STEP, ws)) / (2.0 * FD_STEP);
        let power: f64 = tau.iter().zip(&qd).map(|(a, b)| a * b).sum();
        let scale = power.abs().max(1.0);
        assert!(
            (de_dt - power).abs() / scale < FD_TOL,
            "seed {seed}: dE/dt = {de_dt}, τ·q̇ = {power}"
        );
    });
}

#[test]
fn forward_after_inverse_dynamics_is_identity() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd, qdd) = (state(r, n, 2.0), state(r, n, 2.0), state(r, n, 2.0));
        let mut tau = vec![0.0; n];
        rnea_into(model, ws, &q, &qd, &qdd, &mut tau).expect("rnea");
        let mut back = vec![0.0; n];
        forward_dynamics_into(model, ws, &q, &qd, &tau, &mut back).expect("forward dynamics");
        let err = rel_err(&back, &qdd);
        // cond(M) of random trees reaches ~1e4: round-off in the solve scales with it
        assert!(err < 1e-9, "seed {seed}: |FD(ID(q̈)) − q̈| rel = {err:e}");
    });
}

#[test]
fn mass_matrix_columns_are_rnea_differences() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let q = state(r, n, 2.0);
        let m = mass(model, ws, &q);
        let g = gravity(model, ws, &q);
        let zero = vec![0.0; n];
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let mut tau = vec![0.0; n];
            rnea_into(model, ws, &q, &zero, &e, &mut tau).expect("rnea");
            let col: Vec<f64> = tau.iter().zip(g.iter()).map(|(a, b)| a - b).collect();
            let err = rel_err(&col, m.column(k).as_slice());
            assert!(err < IDENTITY_TOL, "seed {seed}, column {k}: rel = {err:e}");
        }
        assert!(
            (&m - m.transpose()).amax() < 1e-12 * m.amax(),
            "seed {seed}: M not symmetric"
        );
        assert!(
            m.clone().cholesky().is_some(),
            "seed {seed}: M not positive definite"
        );
    });
}

#[test]
fn point_jacobian_matches_finite_differences_and_velocity() {
    for_random_cases(|seed, model, ws, r| {
        let n = model.ndof();
        let (q, qd) = (state(r, n, 2.0), state(r, n, 2.0));
        let body = n - 1;
        let local = vector3(r, 0.4);
        let mut jac = DMatrix::zeros(3, n);
        point_jacobian_into(model, ws, &q, body, &local, &mut jac).expect("jacobian");
        for k in 0..n {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += FD_STEP;
            qm[k] -= FD_STEP;
            let fd = (point_position(model, ws, &qp, body, &local).expect("p")
                - point_position(model, ws, &qm, body, &local).expect("p"))
                / (2.0 * FD_STEP);
            let err = (fd - jac.column(k)).amax();
            assert!(err < FD_TOL, "seed {seed}, column {k}: {err:e}");
        }
        let v = point_velocity(model, ws, &q, &qd, body, &local).expect("v");
        let jv = &jac * DVector::from_column_slice(&qd);
        assert!(
            (v - jv).amax() < IDENTITY_TOL * v.amax().max(1.0),
            "seed {seed}: velocity vs J q̇"
        );
    });
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut r = rng(7);
    let model = random_tree(&mut r, 4);
    let mut ws = Workspace::new(&model);
    let mut tau = vec![0.0; 4];
    let short = vec![0.0; 3];
    let good = vec![0.0; 4];
    let err = rnea_into(&model, &mut ws, &short, &good, &good, &mut tau).expect_err("short q");
    assert!(
        matches!(
            err,
            arc_core::DynamicsError::DimensionMismatch { what: "q", .. }
        ),
        "{err}"
    );
    let nan = vec![0.0, f64::NAN, 0.0, 0.0];
    let err = rnea_into(&model, &mut ws, &good, &nan, &good, &mut tau).expect_err("nan qd");
    assert!(
        matches!(
            err,
            arc_core::DynamicsError::NonFinite {
                what: "qd",
                index: 1,
                ..
            }
        ),
        "{err}"
    );
    let mut wrong = DMatrix::zeros(3, 4);
    let err = mass_matrix_into(&model, &mut ws, &good, &mut wrong).expect_err("shape");
    assert!(err.to_string().contains("4x4"), "{err}");
}
