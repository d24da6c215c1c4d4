//! The finite-difference Lipschitz estimator and the eigenvalue bounds on known matrices.

use arc_core::stability::{Spread, estimate_lipschitz, symmetric_eigen_range, weighted_block_norm};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn eigenvalue_bounds_of_a_known_matrix() {
    // Q diag(1, 2, 5) Qᵀ with a rotation Q
    let (c, s) = (0.6_f64, 0.8_f64);
    let rot = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
    let m =
        &rot * DMatrix::from_diagonal(&DVector::from_row_slice(&[1.0, 2.0, 5.0])) * rot.transpose();
    let (lo, hi) = symmetric_eigen_range("M", &m).unwrap();
    assert!((lo - 1.0).abs() < 1e-12 && (hi - 5.0).abs() < 1e-12);
}

#[test]
fn linear_map_gives_its_spectral_norm() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let a = DMatrix::from_fn(5, 7, |_, _| rng.random_range(-2.0..2.0));
    let exact = a.clone().singular_values().max();
    let points: Vec<Vec<f64>> = (0..6)
        .map(|_| (0..7).map(|_| rng.random_range(-1.0..1.0)).collect())
        .collect();
    let f = |x: &[f64]| -> Result<Vec<f64>, String> {
        Ok((&a * DVector::from_column_slice(x)).as_slice().to_vec())
    };
    let est = estimate_lipschitz(f, &points, &[1e-4; 7], &[("x", 0..7)]).unwrap();
    let l = est.constant("x").unwrap();
    assert!((l - exact).abs() <= 1e-8 * exact, "{l} vs {exact}");
    let b = &est.blocks[0];
    assert_eq!(b.spread.n, 6);
    assert!(
        b.spread.ratio() - 1.0 < 1e-8,
        "a linear map has no spread: {:?}",
        b.spread
    );
}

#[test]
fn affine_map_in_each_argument() {
    // f(t, x, β) = a t + A x + B β + c + small curvature in t only
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let av = DVector::from_fn(4, |_, _| rng.random_range(-1.0..1.0));
    let am = DMatrix::from_fn(4, 3, |_, _| rng.random_range(-1.0..1.0));
    let bm = DMatrix::from_fn(4, 2, |_, _| rng.random_range(-1.0..1.0));
    let c = DVector::from_fn(4, |_, _| rng.random_range(-1.0..1.0));
    let f = |p: &[f64]| -> Result<Vec<f64>, String> {
        let x = DVector::from_column_slice(&p[1..4]);
        let b = DVector::from_column_slice(&p[4..6]);
        Ok((&av * p[0] + &am * x + &bm * b + &c).as_slice().to_vec())
    };
    let points: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..6).map(|_| rng.random_range(-3.0..3.0)).collect())
        .collect();
    let est = estimate_lipschitz(
        f,
        &points,
        &[1e-3; 6],
        &[("t", 0..1), ("x", 1..4), ("beta", 4..6)],
    )
    .unwrap();
    let rel = |got: f64, exact: f64| (got - exact).abs() / exact;
    assert!(rel(est.constant("t").unwrap(), av.norm()) < 1e-9);
    assert!(
        rel(
            est.constant("x").unwrap(),
            am.clone().singular_values().max()
        ) < 1e-9
    );
    assert!(
        rel(
            est.constant("beta").unwrap(),
            bm.clone().singular_values().max()
        ) < 1e-9
    );

    // weighted coordinates: y′ = 2y, x′ = x/2 multiplies the constant by 4
    let j = &est.jacobians[0];
    let w = weighted_block_norm(j, 0..4, 1..4, &[2.0; 4], &[0.5; 3]);
    assert!(rel(w, 4.0 * am.singular_values().max()) < 1e-9);
}

#[test]
fn nonlinear_map_spread_and_failures() {
    // f(x) = sin(x): local constants |cos x| spread over the samples
    let f = |x: &[f64]| -> Result<Vec<f64>, String> { Ok(vec![x[0].sin()]) };
    let pts = vec![vec![0.0], vec![1.0], vec![1.5]];
    let est = estimate_lipschitz(f, &pts, &[1e-5], &[("x", 0..1)]).unwrap();
    let s = est.blocks[0].spread;
    assert!((s.max - 1.0).abs() < 1e-9 && (s.min - 1.5_f64.cos()).abs() < 1e-9);
    assert_eq!(Spread::of(&[3.0, 1.0, 2.0]).median, 2.0);
    let failing = |x: &[f64]| -> Result<Vec<f64>, String> {
        if x[0] > 0.5 {
            Err("out of domain".into())
        } else {
            Ok(vec![x[0]])
        }
    };
    let err = estimate_lipschitz(failing, &[vec![0.0], vec![1.0]], &[1e-3], &[("x", 0..1)]);
    assert!(matches!(
        err,
        Err(arc_core::stability::StabilityError::Evaluation { sample: 1, .. })
    ));
}
