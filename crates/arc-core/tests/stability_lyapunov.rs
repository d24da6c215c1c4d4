//! The Lyapunov solver: residual on random Hurwitz matrices, docs/model.md §6.2's numbers, and the
//! rejection of non-Hurwitz A.

use arc_core::stability::{
    LyapunovConstants, StabilityError, scaled_a, solve_lyapunov, symmetric_eigen_range,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's A_z (docs/model.md §4.2) for n joints: [[0, 100 I], [−I, −20 I]].
fn paper_a_z(n: usize) -> DMatrix<f64> {
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 100.0;
        a[(n + i, i)] = -1.0;
        a[(n + i, n + i)] = -20.0;
    }
    a
}

#[test]
fn residual_small_on_random_hurwitz_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for n in [1, 2, 3, 5, 8, 12, 18] {
        for _ in 0..3 {
            let mut a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let shift =
                arc_core::stability::spectral_abscissa(&a).unwrap() + rng.random_range(0.1..2.0);
            for i in 0..n {
                a[(i, i)] -= shift;
            }
            let g = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let q = &g * g.transpose() + DMatrix::identity(n, n) * 0.1;
            let s = solve_lyapunov(&a, &q).unwrap();
            let r = (a.transpose() * &s.p + &s.p * &a + &q).norm() / q.norm();
            assert!(r <= 1e-10, "n = {n}: residual {r:e}");
            assert!(s.residual <= 1e-10);
            assert_eq!(s.p, s.p.transpose());
            let (lo, hi) = symmetric_eigen_range("P", &s.p).unwrap();
            assert!(lo > 0.0 && (lo - s.eig_min).abs() <= 1e-12 * hi);
        }
    }
}

#[test]
fn model_section_6_2_numbers() {
    let a = paper_a_z(1);
    let q = DMatrix::identity(2, 2);
    let s = solve_lyapunov(&a, &q).unwrap();
    let expect = [[0.1253, 0.5], [0.5, 2.525]];
    for i in 0..2 {
        for j in 0..2 {
            assert!((s.p[(i, j)] - expect[i][j]).abs() < 5e-4, "P = {}", s.p);
        }
    }
    let k = LyapunovConstants::from_solution(&s);
    assert!((k.k1 - 0.0252).abs() < 5e-4, "{k:?}");
    assert!((k.k2 - 2.625).abs() < 5e-3, "{k:?}");
    assert!((k.k3 - 0.381).abs() < 1e-3, "{k:?}");
    assert!((k.k2 / k.k1 - 104.0).abs() < 1.0, "{}", k.k2 / k.k1);

    // x_c scaled by 1/10: block [[0, 10], [−10, −20]]
    let a_s = scaled_a(&a, 1, 0.1);
    assert!((a_s[(0, 1)] - 10.0).abs() < 1e-12 && (a_s[(1, 0)] + 10.0).abs() < 1e-12);
    let k = LyapunovConstants::from_solution(&solve_lyapunov(&a_s, &q).unwrap());
    assert!((k.k3 - 5.86).abs() < 0.01, "{k:?}");
    assert!((k.k2 / k.k1 - 5.83).abs() < 0.01, "{}", k.k2 / k.k1);

    // the 18 × 18 problem has the same spectrum as the per-joint block
    let a9 = paper_a_z(9);
    let s9 = solve_lyapunov(&a9, &DMatrix::identity(18, 18)).unwrap();
    let k9 = LyapunovConstants::from_solution(&s9);
    assert!((k9.k1 - 0.025_2).abs() < 5e-4 && (k9.k2 - 2.625).abs() < 5e-3);
    assert!(s9.residual <= 1e-10);
}

#[test]
fn non_hurwitz_and_bad_q_rejected() {
    let mut a = paper_a_z(2);
    a[(3, 3)] = 20.0;
    match solve_lyapunov(&a, &DMatrix::identity(4, 4)) {
        Err(StabilityError::NotHurwitz { abscissa }) => assert!(abscissa >= 0.0),
        other => panic!("expected NotHurwitz, got {other:?}"),
    }
    // marginally stable (an integrator) is not Hurwitz either
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, -1.0]);
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(2, 2)),
        Err(StabilityError::NotHurwitz { .. })
    ));
    let a = paper_a_z(1);
    let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    assert!(matches!(
        solve_lyapunov(&a, &q),
        Err(StabilityError::NotPositiveDefinite { what: "Q", .. })
    ));
    let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    assert!(matches!(
        solve_lyapunov(&a, &q),
        Err(StabilityError::NotSymmetric { .. })
    ));
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(3, 3)),
        Err(StabilityError::Dimension { .. })
    ));
}
