//! The forward-difference Jacobian (used by RADAU5) of the paper's ARC closed loop (plant +
//! controller state + parameter estimate), checked against an independent central difference
//! at random states near the reference, and exactly on its kinematic rows (q̇ = q̇); the
//! refresh of its fast columns alone (RADAU5 between full Jacobians).

use arc_core::control::controller::Controller;
use biped_dyn::integrator::{FdJacobian, OdeSystem, Stats, fd_jacobian};
use biped_dyn::simulation::{ClosedLoop, ControllerCase, Setup};
use biped_dyn::{NDOF, mode_of};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Central differences with a step 1e-6 · max(1, |xⱼ|), an independent computation.
fn central_jacobian<S: OdeSystem>(sys: &mut S, t: f64, x: &[f64]) -> DMatrix<f64> {
    let n = x.len();
    let mut jac = DMatrix::zeros(n, n);
    let (mut xp, mut fp, mut fm) = (x.to_vec(), vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let d = 1e-6 * x[j].abs().max(1.0);
        xp[j] = x[j] + d;
        sys.rhs(t, &xp, &mut fp).expect("rhs");
        xp[j] = x[j] - d;
        sys.rhs(t, &xp, &mut fm).expect("rhs");
        xp[j] = x[j];
        for i in 0..n {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    jac
}

/// A random state near the paper's reference at a random time of the step (t, x).
fn random_state(rng: &mut ChaCha8Rng, gait: &biped_dyn::gait::Gait, x0: &[f64]) -> (f64, Vec<f64>) {
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    let t = gait.planned_step_start() + rng.random_range(0.2..0.8) * gait.period();
    gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
        .expect("reference");
    let mut x = x0.to_vec();
    for i in 0..NDOF {
        x[i] = q_d[i] + rng.random_range(-0.05..0.05);
        x[NDOF + i] = qd_d[i] + rng.random_range(-0.2..0.2);
    }
    for v in &mut x[2 * NDOF..] {
        *v += rng.random_range(-0.1..0.1);
    }
    (t, x)
}

#[test]
fn refreshing_the_fast_columns_updates_exactly_those() {
    let setup = Setup::paper(ControllerCase::Arc);
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    let gait = setup.build_gait().expect("gait");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let m = controller.state_len();
    let mut x0 = vec![0.0; 2 * NDOF + m];
    controller.initial_state(&mut x0[2 * NDOF..]);
    let mut cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
    let n = cl.dim();
    let fast = cl.fast_jacobian_columns();
    assert_eq!(fast, NDOF..2 * NDOF, "the q̇ columns");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut fd = FdJacobian::new(n);
    let mut stats = Stats::default();
    for _ in 0..4 {
        let (t1, x1) = random_state(&mut rng, &gait, &x0);
        let (t2, x2) = random_state(&mut rng, &gait, &x0);
        let old = fd_jacobian(&mut cl, t1, &x1).expect("jacobian at x1");
        let full = fd_jacobian(&mut cl, t2, &x2).expect("jacobian at x2");
        let mut f2 = vec![0.0; n];
        cl.rhs(t2, &x2, &mut f2).expect("rhs");
        let mut jac = old.clone();
        let evals = stats.rhs_evals;
        fd.compute_columns(&mut cl, t2, &x2, &f2, fast.clone(), &mut jac, &mut stats)
            .expect("fast columns");
        assert_eq!(stats.rhs_evals - evals, fast.len() as u64);
        for j in 0..n {
            let expected = if fast.contains(&j) { &full } else { &old };
            assert_eq!(jac.column(j), expected.column(j), "column {j}");
        }
        // the refreshed columns did change: the robust term's slope moved with ξ
        let change = (full.columns(NDOF, NDOF) - old.columns(NDOF, NDOF)).amax();
        assert!(change > 1e2, "q̇ columns changed by only {change:e}");
    }
    // a column range past n is refused
    let mut jac = DMatrix::zeros(n, n);
    let (t, x) = random_state(&mut rng, &gait, &x0);
    let f = vec![0.0; n];
    assert!(
        fd.compute_columns(&mut cl, t, &x, &f, 0..n + 1, &mut jac, &mut stats)
            .is_err()
    );
}

#[test]
fn closed_loop_jacobian_matches_central_differences_at_random_states() {
    let setup = Setup::paper(ControllerCase::Arc);
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    let gait = setup.build_gait().expect("gait");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let m = controller.state_len();
    let mut x0 = vec![0.0; 2 * NDOF + m];
    controller.initial_state(&mut x0[2 * NDOF..]);
    let mut cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
    let n = cl.dim();
    assert_eq!(n, 2 * NDOF + m);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    let mut largest = 0.0_f64;
    for _ in 0..8 {
        let t = gait.planned_step_start() + rng.random_range(0.2..0.8) * gait.period();
        gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
            .expect("reference");
        let mut x = x0.clone();
        for i in 0..NDOF {
            x[i] = q_d[i] + rng.random_range(-0.05..0.05);
            x[NDOF + i] = qd_d[i] + rng.random_range(-0.2..0.2);
        }
        // controller state: ±0.1 keeps β̂ = [2.7, 2.1, 10.8] ± 0.1 inside the projection box
        // and out of its ε_β = 0.01 transition band (β_max,2 = 2.3), where the smooth
        // projection's second derivative jumps and no difference quotient converges
        for v in &mut x[2 * NDOF..] {
            *v += rng.random_range(-0.1..0.1);
        }
        let forward = fd_jacobian(&mut cl, t, &x).expect("jacobian");
        let central = central_jacobian(&mut cl, t, &x);
        // kinematic rows d(q)/dt = q̇: exactly [0 I 0]
        for i in 0..NDOF {
            for j in 0..n {
                let expected = if j == NDOF + i { 1.0 } else { 0.0 };
                assert_eq!(forward[(i, j)], expected, "row {i}, column {j}");
            }
        }
        // Error model of forward differences: truncation (≈ δ|f''|, here below 1e-5 of the
        // column's size) plus cancellation (≈ ε |f|∞ / δ, which dominates the columns with
        // small entries: f holds accelerations of 1e3–1e4 during the transient).
        let mut f = vec![0.0; n];
        cl.rhs(t, &x, &mut f).expect("rhs");
        let f_size = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for j in 0..n {
            let scale = central.column(j).amax().max(1.0);
            let diff = (forward.column(j) - central.column(j)).amax();
            let delta = (f64::EPSILON * x[j].abs().max(1e-5)).sqrt();
            let roundoff = f64::EPSILON * f_size / delta;
            assert!(
                diff <= 1e-5 * scale + 10.0 * roundoff,
                "column {j}: |Δ| = {diff:e}, column size {scale:e}, ε|f|/δ = {roundoff:e}"
            );
        }
        largest = largest.max(central.amax());
    }
    // the stiff entries (robust term through M⁻¹) are present and large
    assert!(largest > 1e4, "largest entry {largest:e}");
}
