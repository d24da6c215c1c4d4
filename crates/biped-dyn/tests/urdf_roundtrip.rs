//! The biped's own URDF (`to_urdf`) loaded back by arc-core's URDF import gives the same
//! dynamics as the biped model to 1e-12: M, C, G, RNEA, the full Slotine–Li regressor (every
//! link's ten parameters) and the swing-foot frame, for both stance sides at random states; and
//! the regressor through Y_π P ([`SelectedRegressor`]) equals the grouped one.

use arc_core::Workspace;
use arc_core::algorithms::{
    coriolis_matrix_into, full_regressor_into, gravity_into, grouped_regressor_into,
    mass_matrix_into, rnea_into,
};
use arc_core::urdf::{BaseKind, Robot, SelectedRegressor, UncertainParameter};
use biped_dyn::{Biped, BipedParams, NDOF, Side, to_urdf};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TOL: f64 = 1e-12;

fn random_state(rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..NDOF).map(|_| rng.random_range(-1.5..1.5)).collect()
}

fn assert_close(what: &str, a: &[f64], b: &[f64]) {
    let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= TOL * scale, "{what}[{k}]: {x} vs {y}");
    }
}

#[test]
fn the_biped_urdf_loads_back_into_the_same_dynamics() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for side in [Side::Left, Side::Right] {
        let params = BipedParams::paper();
        let mut biped = Biped::new(params, side).expect("paper biped");
        let robot = Robot::from_urdf_str(&to_urdf(&params, side), BaseKind::Fixed).expect("urdf");
        assert_eq!(robot.ndof(), NDOF);
        let model = robot.model();
        let mut ws = Workspace::new(model);
        let choices: Vec<UncertainParameter> = model
            .names()
            .iter()
            .map(|name| UncertainParameter::Link(name.clone()))
            .collect();
        let selection = robot.select_parameters(&choices).expect("every link");
        // a mixed choice (payload, a link's mass, a whole link) with π₀ ≠ 0, for Y_π P = Y
        let mixed = robot
            .select_parameters(&[
                UncertainParameter::Payload {
                    frame: "swing_foot".into(),
                    offset: nalgebra::Vector3::new(0.01, 0.02, -0.03),
                },
                UncertainParameter::LinkMass(model.names()[8].clone()),
                UncertainParameter::Link(model.names()[4].clone()),
            ])
            .expect("mixed choice");
        let mut selected = SelectedRegressor::new(model, &mixed);
        for _ in 0..5 {
            let (q, qd) = (random_state(&mut rng), random_state(&mut rng));
            let (qdr, qddr) = (random_state(&mut rng), random_state(&mut rng));
            let (mut m_ref, mut m) = (DMatrix::zeros(NDOF, NDOF), DMatrix::zeros(NDOF, NDOF));
            biped.mass_matrix_into(&q, &mut m_ref).unwrap();
            mass_matrix_into(model, &mut ws, &q, &mut m).unwrap();
            assert_close("M", m.as_slice(), m_ref.as_slice());
            biped.coriolis_matrix_into(&q, &qd, &mut m_ref).unwrap();
            coriolis_matrix_into(model, &mut ws, &q, &qd, &mut m).unwrap();
            assert_close("C", m.as_slice(), m_ref.as_slice());
            let (mut g_ref, mut g) = ([0.0; NDOF], [0.0; NDOF]);
            biped.gravity_into(&q, &mut g_ref).unwrap();
            gravity_into(model, &mut ws, &q, &mut g).unwrap();
            assert_close("G", &g, &g_ref);
            biped
                .inverse_dynamics_into(&q, &qd, &qddr, &mut g_ref)
                .unwrap();
            rnea_into(model, &mut ws, &q, &qd, &qddr, &mut g).unwrap();
            assert_close("RNEA", &g, &g_ref);
            let mut y_ref = DMatrix::zeros(NDOF, 10 * NDOF);
            let mut y = DMatrix::zeros(NDOF, 10 * NDOF);
            let mut f0 = DVector::zeros(NDOF);
            biped
                .full_regressor_into(&q, &qd, &qdr, &qddr, &mut y_ref)
                .unwrap();
            full_regressor_into(model, &mut ws, &q, &qd, &qdr, &qddr, &mut y).unwrap();
            assert_close("Y_full", y.as_slice(), y_ref.as_slice());
            grouped_regressor_into(
                model,
                &mut ws,
                &selection.grouping,
                &q,
                &qd,
                &qdr,
                &qddr,
                &mut y,
                &mut f0,
            )
            .unwrap();
            assert_close("Y of every link", y.as_slice(), y_ref.as_slice());
            assert!(
                f0.iter().all(|v| *v == 0.0),
                "every link is uncertain: f0 = 0"
            );
            let p = mixed.grouping.nparams();
            let (mut y_g, mut y_s) = (DMatrix::zeros(NDOF, p), DMatrix::zeros(NDOF, p));
            let mut f0_s = DVector::zeros(NDOF);
            grouped_regressor_into(
                model,
                &mut ws,
                &mixed.grouping,
                &q,
                &qd,
                &qdr,
                &qddr,
                &mut y_g,
                &mut f0,
            )
            .unwrap();
            selected
                .regressor_into(model, &mut ws, &q, &qd, &qdr, &qddr, &mut y_s, &mut f0_s)
                .unwrap();
            assert_close("Y_π P", y_s.as_slice(), y_g.as_slice());
            assert_close("Y_π π₀", f0_s.as_slice(), f0.as_slice());
            let (_, foot) = robot.frame_placement(&mut ws, &q, "swing_foot").unwrap();
            let foot_ref = biped.swing_foot_position(&q).unwrap();
            assert_close("swing foot", foot.as_slice(), foot_ref.as_slice());
        }
    }
}
