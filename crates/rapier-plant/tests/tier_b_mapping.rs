//! Tier B (a): the state mapping round trip of the free-root contact plant.

use biped_dyn::{BipedParams, NDOF, Side};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier_plant::{CONTACT_NDOFS, ContactOptions, ContactPlant};

/// Round-trip tolerance: quaternion conversion, Euler extraction and the Jacobian product are
/// a few dozen flops each (errors ~1e-15); 1e-9 is the bound required of the mapping.
const ROUND_TRIP_TOL: f64 = 1e-9;

fn random_state(rng: &mut ChaCha8Rng) -> ([f64; NDOF], [f64; NDOF]) {
    let q = std::array::from_fn(|_| rng.random_range(-0.6..0.6));
    let qd = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
    (q, qd)
}

#[test]
fn state_round_trip_both_sides() {
    let mut plant =
        ContactPlant::new(BipedParams::paper(), ContactOptions::default()).expect("plant builds");
    assert_eq!(plant.ndofs(), CONTACT_NDOFS);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst: f64 = 0.0;
    for k in 0..20 {
        let side = if k % 2 == 0 { Side::Left } else { Side::Right };
        let (q, qd) = random_state(&mut rng);
        let ankle = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            0.0,
        );
        plant.set_state(side, &q, &qd, &ankle).expect("set_state");
        let (q2, qd2) = plant.state().expect("state");
        for i in 0..NDOF {
            worst = worst.max((q[i] - q2[i]).abs()).max((qd[i] - qd2[i]).abs());
        }
        let foot = plant.foot_position(side);
        assert!(
            (foot - ankle).norm() < ROUND_TRIP_TOL,
            "stance ankle at {foot}"
        );
        let v = plant.foot_velocity(side);
        assert!(v.norm() < ROUND_TRIP_TOL, "stance ankle velocity {v}");
    }
    assert!(worst < ROUND_TRIP_TOL, "round-trip error {worst:e}");
}

/// One step from rest with random torques while the stance foot is held: rapier's
/// (q̇(dt) − 0)/dt against biped-dyn's q̈ = M⁻¹(τ − G). rapier's step is first order, so the
/// gap is O(dt·q⃛) plus the hold joint's compliance; measured ≤ 1e-2 relative over the random states
/// (most below 1e-4), bound 2e-2. Checks the torque mapping (hips and
/// knees ±τ a, ankle A⁻ᵀ τ) and the hold.
#[test]
fn one_step_from_rest_matches_forward_dynamics() {
    let dt = 1e-5;
    let options = ContactOptions {
        dt,
        ..ContactOptions::default()
    };
    let mut plant = ContactPlant::new(BipedParams::paper(), options).expect("plant builds");
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst: f64 = 0.0;
    let mut tested = 0;
    for k in 0..12 {
        let side = if k % 2 == 0 { Side::Left } else { Side::Right };
        let q: [f64; NDOF] = std::array::from_fn(|_| rng.random_range(-0.3..0.3));
        let tau: [f64; NDOF] = std::array::from_fn(|_| rng.random_range(-5.0..5.0));
        let mut q_lift = q;
        // keep the swing foot well above the ground
        q_lift[7] = -0.5;
        q_lift[8] = 0.6;
        plant
            .set_state(side, &q_lift, &[0.0; NDOF], &Vector3::zeros())
            .expect("set_state");
        // the swing foot must stay clear of the ground (no contact in this check)
        if plant.foot_position(side.other()).z < 0.02 {
            continue;
        }
        tested += 1;
        plant.step(&tau).expect("step");
        let (_, qd) = plant.state().expect("state");
        let mut biped = biped_dyn::Biped::new(BipedParams::paper(), side).expect("biped");
        let mut qdd = [0.0; NDOF];
        biped
            .forward_dynamics_into(&q_lift, &[0.0; NDOF], &tau, &mut qdd)
            .expect("fd");
        let scale = qdd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for i in 0..NDOF {
            let gap = (qd[i] / dt - qdd[i]).abs() / scale;
            assert!(
                gap < 2e-2,
                "case {k} joint {i}: rapier {:?} vs {qdd:?} at {q_lift:?}, hold {:?}",
                qd.map(|v| v / dt),
                plant.hold_impulse()
            );
            worst = worst.max(gap);
        }
    }
    eprintln!("one-step relative gap {worst:e} over {tested} states");
    assert!(tested >= 4, "only {tested} states tested");
    assert!(worst < 2e-2, "relative q̈ gap {worst:e}");
}
