//! The sampled-data pieces of the ARC law (docs/model.md §4.6): the exact compensator step,
//! the implicit (backward-Euler) robust solve, and the behaviour that motivates it on a scalar
//! sliding-mode system.

use arc_core::control::{Compensator, CompensatorStep, ImplicitRobustSolver, RobustTerm};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's robust-term gains (docs/model.md §4.2) for n joints: K_s = 20 I, φ = 30,
/// ε1 = 1, ε2 = 0.5, β_M = 18.76, h_f = 30.
fn paper_robust(n: usize) -> RobustTerm {
    RobustTerm::new(DMatrix::identity(n, n) * 20.0, 30.0, 1.0, 0.5, 18.76, 30.0).unwrap()
}

#[test]
fn exact_compensator_step_equals_the_matrix_exponential() {
    // A_c = [[−1, 2], [−2, −1]]: e^{A_c h} = e^{−h} [[cos 2h, sin 2h], [−sin 2h, cos 2h]],
    // and Γ_c = A_c⁻¹ (e^{A_c h} − I) B_c.
    let a_c = DMatrix::from_row_slice(2, 2, &[-1.0, 2.0, -2.0, -1.0]);
    let b_c = DMatrix::from_row_slice(2, 2, &[3.0, 0.5, -1.0, 2.0]);
    let comp = Compensator::new(
        a_c.clone(),
        b_c.clone(),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2) * 4.0,
    )
    .unwrap();
    for h in [1e-4, 1e-3, 4e-3, 0.1] {
        let step = CompensatorStep::new(&comp, h).unwrap();
        let (c, s) = ((2.0 * h).cos(), (2.0 * h).sin());
        let phi = DMatrix::from_row_slice(2, 2, &[c, s, -s, c]) * (-h).exp();
        let gamma = a_c.clone().try_inverse().unwrap() * (&phi - DMatrix::identity(2, 2)) * &b_c;
        assert!((step.phi() - &phi).amax() < 1e-12, "Φ at h = {h}");
        assert!((step.gamma() - &gamma).amax() < 1e-12, "Γ_c at h = {h}");
    }
    // the paper's compensator, A_c = 0: Φ = I, Γ_c = h B_c = 100 h I
    let paper = Compensator::paper(9).unwrap();
    let step = CompensatorStep::new(&paper, 1e-3).unwrap();
    assert!((step.phi() - DMatrix::identity(9, 9)).amax() < 1e-15);
    assert!((step.gamma() - DMatrix::identity(9, 9) * 0.1).amax() < 1e-15);
    assert!(CompensatorStep::new(&paper, 0.0).is_err());
}

#[test]
fn implicit_solve_satisfies_its_equation_and_is_bounded_by_h_s() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let n = 9;
    let robust = paper_robust(n);
    let mut solver = ImplicitRobustSolver::new(n);
    let mut regions = [0_usize; 3];
    for _ in 0..300 {
        // A = M/h + C + K_ξ: M SPD with eigenvalues from 2e-3 to 4 kg·m², C skew plus a small
        // symmetric part, K_ξ = 40 I; h from 1e-5 to 4e-3 s
        let h = 10f64.powf(rng.random_range(-5.0..-2.4));
        let r = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let q = r.qr().q();
        let eig = DVector::from_fn(n, |i, _| 2e-3 * (2000.0f64).powf(i as f64 / 8.0));
        let m = &q * DMatrix::from_diagonal(&eig) * q.transpose();
        let w = DMatrix::from_fn(n, n, |_, _| rng.random_range(-0.5..0.5));
        let c = (&w - w.transpose()) + DMatrix::identity(n, n) * 0.01;
        let a = &m / h + c + DMatrix::identity(n, n) * 40.0;
        let xi_k = DVector::from_fn(n, |_, _| rng.random_range(-1.0..1.0))
            * 10f64.powf(rng.random_range(-4.0..1.0));
        let b = &m * &xi_k / h;
        let h_s = robust.gain(rng.random_range(0.0..30.0));
        let mut xi = xi_k.clone();
        let mut u_r = DVector::zeros(n);
        let stats = solver
            .solve(&robust, h_s, &a, &b, &mut xi, &mut u_r)
            .unwrap();
        // the defining equation, evaluated independently of the solver
        let mut u_check = vec![0.0; n];
        robust.eval(xi.as_slice(), h_s, &mut u_check).unwrap();
        let u_check = DVector::from_vec(u_check);
        let residual = &a * &xi - &u_check - &b;
        let scale = (&a * &xi).norm() + u_check.norm() + b.norm();
        assert!(
            residual.norm() <= 1e-12 * scale,
            "relative residual {:e}",
            residual.norm() / scale
        );
        assert!(
            u_r.norm() <= h_s * (1.0 + 1e-12),
            "‖u_r‖ = {} > h_s",
            u_r.norm()
        );
        regions[stats.robust.region as usize] += 1;
    }
    // the draws cover every region of eq. (12)
    assert!(regions.iter().all(|&k| k > 0), "regions hit: {regions:?}");
}

/// The scalar sliding-mode system m ξ̇ = u (a light joint: m = 2e-3 kg·m²) under the robust
/// term alone, u = u_r(ξ) (eq. (12) with the paper's gains and h_s = 300), sampled at h
/// with the torque held; over a held period ξ_{k+1} = ξ_k + h u_k/m exactly. Returns the
/// largest |ξ_k| over the last half of `samples` samples from ξ_0 = 1.
fn chatter_amplitude(h: f64, implicit: bool, samples: usize) -> f64 {
    let (m, h_s) = (2e-3, 300.0);
    let robust = paper_robust(1);
    let mut solver = ImplicitRobustSolver::new(1);
    let a = DMatrix::from_element(1, 1, m / h);
    let mut xi = 1.0;
    let mut amplitude: f64 = 0.0;
    for k in 0..samples {
        let mut at = DVector::from_element(1, xi);
        let mut u_r = DVector::zeros(1);
        if implicit {
            let b = DVector::from_element(1, m * xi / h);
            solver
                .solve(&robust, h_s, &a, &b, &mut at, &mut u_r)
                .unwrap();
        } else {
            robust.eval(at.as_slice(), h_s, u_r.as_mut_slice()).unwrap();
        }
        let u = u_r[0];
        xi += h * u / m;
        if k >= samples / 2 {
            amplitude = amplitude.max(xi.abs());
        }
    }
    amplitude
}

#[test]
fn explicit_hold_chatters_with_growing_amplitude_and_implicit_does_not() {
    // above h = 2m/K_s = 2e-4 s the explicit hold is unstable inside the boundary layer
    let periods = [5e-4, 1e-3, 2e-3, 4e-3];
    let explicit: Vec<f64> = periods
        .iter()
        .map(|&h| chatter_amplitude(h, false, 2000))
        .collect();
    let implicit: Vec<f64> = periods
        .iter()
        .map(|&h| chatter_amplitude(h, true, 2000))
        .collect();
    // explicit: a limit cycle of amplitude ≈ h h_s / (2m) (the switching term overshoots the
    // layer every sample), growing with h
    for (i, (&h, &amp)) in periods.iter().zip(&explicit).enumerate() {
        assert!(amp > 0.1 * h * 300.0 / 2e-3, "h = {h}: amplitude {amp}");
        if i > 0 {
            assert!(amp > 1.5 * explicit[i - 1], "not growing: {explicit:?}");
        }
    }
    // implicit: ξ settles at 0 to round-off whatever h
    for (&h, &amp) in periods.iter().zip(&implicit) {
        assert!(amp < 1e-12, "h = {h}: implicit amplitude {amp}");
    }
}
