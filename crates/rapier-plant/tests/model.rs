//! The rapier multibody against biped-dyn's model: DoF count, kinematics (axes and signs),
//! mass matrix, and the acceleration of one step from rest (torque mapping and gravity).

mod common;

use biped_dyn::{Biped, BipedParams, NDOF, Side};
use nalgebra::{DMatrix, Vector3};
use rapier_plant::{PlantOptions, RapierPlant};

/// Cross-checks of identities in f64 (docs/conventions.md): 1e-10 relative.
const TOL: f64 = 1e-10;

#[test]
fn fixed_root_collapses_to_nine_dofs() {
    let plant = RapierPlant::new(BipedParams::paper(), Side::Left, 1e-3).unwrap();
    assert_eq!(plant.ndofs().unwrap(), NDOF);
}

#[test]
fn body_poses_match_biped_dyn_kinematics() {
    let params = BipedParams::paper();
    let mut rng = common::rng(1);
    for side in [Side::Left, Side::Right] {
        let mut biped = Biped::new(params, side).unwrap();
        let mut plant = RapierPlant::new(params, side, 1e-3).unwrap();
        for _ in 0..5 {
            let q = common::random_q(&mut rng, 1.0);
            plant.set_state(&q, &[0.0; NDOF]).unwrap();
            assert_eq!(plant.state().0, q);
            for b in 0..NDOF {
                let (r, p) = plant.body_pose(b).unwrap();
                for local in [Vector3::zeros(), Vector3::x(), Vector3::y(), Vector3::z()] {
                    let expected = biped.point_position(&q, b, &local).unwrap();
                    let got = r * local + p;
                    assert!((got - expected).norm() < TOL, "body {b} point {local:?}");
                }
            }
        }
    }
}

#[test]
fn mass_matrix_matches_biped_dyn() {
    let params = BipedParams::paper();
    let mut rng = common::rng(2);
    let mut m_ref = DMatrix::zeros(NDOF, NDOF);
    for side in [Side::Left, Side::Right] {
        let mut biped = Biped::new(params, side).unwrap();
        let mut plant = RapierPlant::new(params, side, 1e-3).unwrap();
        for _ in 0..5 {
            let q = common::random_q(&mut rng, 1.2);
            biped.mass_matrix_into(&q, &mut m_ref).unwrap();
            plant.set_state(&q, &[0.0; NDOF]).unwrap();
            let m = plant.mass_matrix().unwrap();
            let rel = (&m - &m_ref).abs().max() / m_ref.abs().max();
            assert!(rel < TOL, "relative M gap {rel:e}");
        }
    }
}

/// The usual workaround of a tiny mass on the virtual links is not needed (rapier accepts
/// massless multibody links); its effect on M is of the order of the added inertia.
#[test]
fn tiny_virtual_link_mass_perturbs_m_by_its_inertia() {
    let params = BipedParams::paper();
    let q = common::random_q(&mut common::rng(3), 1.0);
    let mut m_ref = DMatrix::zeros(NDOF, NDOF);
    Biped::new(params, Side::Left)
        .unwrap()
        .mass_matrix_into(&q, &mut m_ref)
        .unwrap();
    for mass in [1e-6, 1e-3] {
        let options = PlantOptions {
            virtual_link_mass: mass,
            ..PlantOptions::exact()
        };
        let mut plant = RapierPlant::with_options(params, Side::Left, 1e-3, options).unwrap();
        plant.set_state(&q, &[0.0; NDOF]).unwrap();
        let gap = (&plant.mass_matrix().unwrap() - &m_ref).abs().max();
        // Each point mass m sits up to ~0.6 m from the ankle: ΔM ~ Σ m r² (measured ≈ 0.52 m).
        eprintln!("virtual link mass {mass:e} kg: max |ΔM| = {gap:e}");
        assert!(
            gap > 0.1 * mass && gap < 2.0 * mass,
            "mass {mass}: gap {gap:e}"
        );
    }
}

/// From rest, one step gives q̇₁ = dt · M⁻¹(τ − G) exactly (no velocity terms yet): this checks
/// the torque mapping (±τ a_world on child and parent, negative axes included) and gravity.
#[test]
fn one_step_from_rest_matches_forward_dynamics() {
    let params = BipedParams::paper();
    let mut rng = common::rng(4);
    let dt = 1e-3;
    for side in [Side::Left, Side::Right] {
        let mut biped = Biped::new(params, side).unwrap();
        let mut plant = RapierPlant::new(params, side, dt).unwrap();
        for _ in 0..4 {
            let q = common::random_q(&mut rng, 1.0);
            let tau = common::random_q(&mut rng, 2.0);
            let mut qdd = [0.0; NDOF];
            biped
                .forward_dynamics_into(&q, &[0.0; NDOF], &tau, &mut qdd)
                .unwrap();
            plant.set_state(&q, &[0.0; NDOF]).unwrap();
            plant.step(&tau).unwrap();
            let (q1, qd1) = plant.state();
            let scale = qdd.iter().fold(0.0_f64, |a, v| a.max(v.abs())) * dt;
            for i in 0..NDOF {
                assert!((qd1[i] - dt * qdd[i]).abs() < 1e-9 * scale, "joint {i}");
                assert!((q1[i] - q[i] - dt * qd1[i]).abs() < 1e-12, "joint {i}");
            }
        }
    }
}

#[test]
fn gravity_compensation_holds_the_robot_still() {
    let params = BipedParams::paper();
    let q = common::random_q(&mut common::rng(5), 0.8);
    let mut g = [0.0; NDOF];
    Biped::new(params, Side::Right)
        .unwrap()
        .gravity_into(&q, &mut g)
        .unwrap();
    let mut plant = RapierPlant::new(params, Side::Right, 1e-3).unwrap();
    plant.set_state(&q, &[0.0; NDOF]).unwrap();
    for _ in 0..20 {
        plant.step(&g).unwrap();
    }
    let (q1, qd1) = plant.state();
    for i in 0..NDOF {
        assert!(
            (q1[i] - q[i]).abs() < 1e-12 && qd1[i].abs() < 1e-10,
            "joint {i}"
        );
    }
}
