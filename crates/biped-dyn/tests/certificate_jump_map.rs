//! The certificate's pieces on known cases: the linear controller maps of Δ_z, and the
//! mass-matrix bounds of a hand-made result.

use biped_dyn::NDOF;
use biped_dyn::certificate::jump_map::controller_maps;
use nalgebra::{DMatrix, DVector};

#[test]
fn controller_maps_match_the_reset_formulas() {
    let c_c = DMatrix::identity(NDOF, NDOF);
    let d_c = DMatrix::identity(NDOF, NDOF) * 20.0;
    let sigma = 0.1;
    let (l, r) = controller_maps(&c_c, &d_c, sigma);
    // x′ = (σ x_c, e, ξ) → (e, ė = ξ − x_c − 20 e)
    let xc = DVector::from_fn(NDOF, |i, _| 0.3 * i as f64 - 1.0);
    let e = DVector::from_fn(NDOF, |i, _| 0.01 * i as f64);
    let xi = DVector::from_fn(NDOF, |i, _| 0.5 - 0.1 * i as f64);
    let mut x = DVector::zeros(3 * NDOF);
    x.rows_mut(0, NDOF).copy_from(&(&xc * sigma));
    x.rows_mut(NDOF, NDOF).copy_from(&e);
    x.rows_mut(2 * NDOF, NDOF).copy_from(&xi);
    let y = &l * x;
    let ed = &xi - &xc - &e * 20.0;
    assert!((y.rows(0, NDOF) - &e).norm() < 1e-14 && (y.rows(NDOF, NDOF) - &ed).norm() < 1e-12);
    // (e⁺, ė⁺) → (σ x_c⁺, e⁺) with x_c⁺ = −ė⁺ − 20 e⁺ (ξ⁺ = 0)
    let mut p = DVector::zeros(2 * NDOF);
    p.rows_mut(0, NDOF).copy_from(&e);
    p.rows_mut(NDOF, NDOF).copy_from(&ed);
    let z = &r * p;
    let xc_plus = -&ed - &e * 20.0;
    assert!((z.rows(0, NDOF) - xc_plus * sigma).norm() < 1e-12);
    assert!((z.rows(NDOF, NDOF) - &e).norm() < 1e-14);
    // ξ⁺ = ė⁺ + x_c⁺ + 20 e⁺ = 0 by construction
    let xi_plus = &ed + (z.rows(0, NDOF) / sigma) + &e * 20.0;
    assert!(xi_plus.norm() < 1e-12);
}
