//! Algebraic properties of the spatial types on seeded random values: X X⁻¹ = 1, composition,
//! power invariance (X v)·(X* f) = v·f, the dual relation of ×/×*, inertia congruence
//! I_A = Xᵀ I_B X against explicit 6×6 matrices, π → I → π round trips and I(π)v = A(v)π.

mod common;

use arc_core::spatial::{Force, Inertia, Motion};
use common::{inertia, rng, transform, vector3};
use nalgebra::{SVector, Vector6};

const TOL: f64 = 1e-12;

fn motion(r: &mut rand_chacha::ChaCha8Rng) -> Motion {
    Motion::new(vector3(r, 2.0), vector3(r, 2.0))
}

fn force(r: &mut rand_chacha::ChaCha8Rng) -> Force {
    Force::new(vector3(r, 2.0), vector3(r, 2.0))
}

#[test]
fn transform_inverse_and_composition() {
    for seed in 0..100 {
        let mut r = rng(seed);
        let (x, y, m) = (transform(&mut r), transform(&mut r), motion(&mut r));
        let back = x.inverse().apply_motion(&x.apply_motion(&m));
        assert!(
            (back - m).ang.amax() < TOL && (back - m).lin.amax() < TOL,
            "seed {seed}"
        );
        let via_inverse = x.inverse_apply_motion(&x.apply_motion(&m));
        assert!((via_inverse - m).lin.amax() < TOL, "seed {seed}");
        let composed = (y * x).apply_motion(&m);
        let stepwise = y.apply_motion(&x.apply_motion(&m));
        assert!((composed - stepwise).lin.amax() < TOL, "seed {seed}");
        let mat = (y * x).to_matrix() - y.to_matrix() * x.to_matrix();
        assert!(mat.amax() < TOL, "seed {seed}: 6×6 composition");
    }
}

#[test]
fn power_is_invariant_and_cross_products_are_dual() {
    for seed in 0..100 {
        let mut r = rng(seed);
        let (x, v, u, f) = (
            transform(&mut r),
            motion(&mut r),
            motion(&mut r),
            force(&mut r),
        );
        let p = v.dot(&f);
        let p_b = x.apply_motion(&v).dot(&x.apply_force(&f));
        assert!(
            (p - p_b).abs() < TOL * p.abs().max(1.0),
            "seed {seed}: {p} vs {p_b}"
        );
        // Xᵀ is the dual of X: (X v)·f_B = v·(Xᵀ f_B)
        let lhs = x.apply_motion(&v).dot(&f);
        let rhs = v.dot(&x.transpose_apply_force(&f));
        assert!((lhs - rhs).abs() < TOL * lhs.abs().max(1.0), "seed {seed}");
        // v ×* = −(v ×)ᵀ: (v × u)·f = −u·(v ×* f)
        let a = v.cross_motion(&u).dot(&f);
        let b = -u.dot(&v.cross_force(&f));
        assert!((a - b).abs() < TOL * a.abs().max(1.0), "seed {seed}");
    }
}

#[test]
fn inertia_congruence_round_trip_and_linearity() {
    for seed in 0..100 {
        let mut r = rng(seed);
        let (x, i_b, v) = (transform(&mut r), inertia(&mut r), motion(&mut r));
        let explicit = x.to_matrix().transpose() * i_b.to_matrix() * x.to_matrix();
        let congruent = i_b.expressed_in_parent(&x).to_matrix();
        assert!((explicit - congruent).amax() < 1e-11, "seed {seed}: Xᵀ I X");
        let round = Inertia::from_params(&i_b.to_params());
        assert_eq!(round, i_b, "seed {seed}: π round trip");
        let pi = SVector::<f64, 10>::from(i_b.to_params());
        let lin = Inertia::apply_linear_in_params(&v) * pi;
        let direct = Vector6::from(i_b.apply(&v).to_array());
        assert!((lin - direct).amax() < TOL, "seed {seed}: A(v) π = I v");
        let mat = i_b.to_matrix() * Vector6::from(v.to_array());
        assert!((mat - direct).amax() < TOL, "seed {seed}: 6×6 I v");
        assert!(
            i_b.to_matrix().cholesky().is_some(),
            "seed {seed}: physical inertia is PD"
        );
    }
}
