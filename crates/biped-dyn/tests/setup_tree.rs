//! The setup's value-tree form: the paper's defaults under a partial tree, a round trip of
//! random valid setups, and an error naming the key path for every kind of bad input.

use biped_dyn::simulation::{
    ControlTiming, ControllerCase, IntegratorChoice, KeyProblem, NoiseSpec, Setup, SetupError,
    read_setup, setup_schema, setup_tree,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

fn read(tree: Value) -> Result<Setup, SetupError> {
    read_setup(&tree)
}

#[test]
fn an_empty_tree_is_the_paper_arc_setup_and_the_case_selects_the_defaults() {
    assert_eq!(read(json!({})).unwrap(), Setup::paper(ControllerCase::Arc));
    for case in ControllerCase::ALL {
        let tree = json!({"controller": {"case": case.name()}});
        assert_eq!(read(tree).unwrap(), Setup::paper(case));
        // the serde name is the short name
        assert_eq!(serde_json::to_value(case).unwrap(), json!(case.name()));
    }
    let ac = read(json!({"controller": {"case": "ac"}})).unwrap();
    assert_eq!(ac.controller.gains.k_xi[(0, 0)], 60.0);
}

#[test]
fn numbers_expand_to_identity_matrices_and_constant_lists() {
    let s = read(json!({
        "controller": {"gains": {"k_s": 7, "eps_beta": 0.02}},
        "simulation": {"initial": {"position_error": 0.1}}
    }))
    .unwrap();
    assert_eq!(s.controller.gains.k_s, DMatrix::identity(9, 9) * 7.0);
    assert_eq!(s.controller.gains.eps_beta.as_slice(), &[0.02; 3]);
    assert_eq!(s.simulation.initial.position_error, [0.1; 9]);
}

#[test]
fn a_partial_union_merges_with_its_default_and_another_variant_replaces_it() {
    let s = read(json!({"simulation": {"integrator": {"rtol": 1e-6}}})).unwrap();
    assert_eq!(
        s.simulation.integrator,
        IntegratorChoice::Radau5 {
            rtol: 1e-6,
            atol: 1e-10
        }
    );
    let s = read(
        json!({"simulation": {"integrator": {"method": "rk4", "dt": 1e-4},
                                       "timing": {"mode": "sampled", "control_period": 1e-3}}}),
    )
    .unwrap();
    assert_eq!(s.simulation.integrator, IntegratorChoice::Rk4 { dt: 1e-4 });
    assert_eq!(s.simulation.timing, ControlTiming::zoh(1e-3));
    let s = read(json!({"noise": {"seed": 7}})).unwrap();
    assert_eq!(
        s.noise,
        Some(NoiseSpec {
            seed: 7,
            ..NoiseSpec::default()
        })
    );
}

/// A random valid setup touching every kind of field.
fn random_setup(rng: &mut ChaCha8Rng) -> Setup {
    let case = ControllerCase::ALL[rng.random_range(0..5)];
    let mut s = Setup::paper(case);
    s.robot.masses = [rng.random_range(0.3..0.5), 0.8, rng.random_range(4.0..5.5)];
    s.gait.spec.step_width = rng.random_bool(0.5).then(|| rng.random_range(0.14..0.16));
    s.gait.first_side = if rng.random_bool(0.5) {
        biped_dyn::Side::Left
    } else {
        biped_dyn::Side::Right
    };
    s.gait.options.strict_checks = rng.random_bool(0.5);
    s.controller.gains.phi = rng.random_range(1.0..50.0);
    s.controller.gains.k_xi = DMatrix::from_fn(9, 9, |i, j| {
        if i == j {
            rng.random_range(10.0..60.0)
        } else {
            0.0
        }
    });
    s.controller.gains.beta_hat0[1] = rng.random_range(0.5..2.0);
    s.controller.torque_limit = rng.random_bool(0.5).then(|| rng.random_range(20.0..90.0));
    s.unmodeled.square_wave = rng
        .random_bool(0.5)
        .then(|| (rng.random_range(0.0..3.0), 0.5));
    s.unmodeled.friction = rng.random_bool(0.5).then_some((0.2, 0.05, 0.01));
    s.noise = rng.random_bool(0.5).then(|| NoiseSpec {
        seed: rng.random_range(0..1000),
        period: 2e-3,
        sigma_q: rng.random_range(0.0..1e-3),
        sigma_qd: 1e-3,
        ..NoiseSpec::default()
    });
    s.simulation.steps = rng.random_range(1..6);
    if rng.random_bool(0.5) {
        s.simulation.integrator = IntegratorChoice::Rk4 {
            dt: rng.random_range(1e-5..1e-3),
        };
    }
    if rng.random_bool(0.5) {
        s.simulation.timing = ControlTiming::zoh(1e-3);
    }
    s.simulation.initial.velocity_error[4] = rng.random_range(-0.3..0.3);
    s
}

#[test]
fn random_valid_setups_round_trip_through_their_tree_and_text() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..200 {
        let s = random_setup(&mut rng);
        let tree = setup_tree(&s);
        assert_eq!(read_setup(&tree).unwrap(), s);
        let text = serde_json::to_string(&tree).unwrap();
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(read_setup(&back).unwrap(), s);
    }
}

#[test]
fn every_bad_key_type_shape_and_range_names_its_key_path() {
    use KeyProblem::{Invalid, Shape, Type, Unknown};
    let cases: Vec<(Value, KeyProblem, &str)> = vec![
        (json!({"robto": {}}), Unknown, "robto: unknown key"),
        (
            json!({"controller": {"gains": {"phii": 1}}}),
            Unknown,
            "controller.gains.phii: unknown key",
        ),
        (
            json!({"gait": {"step_perod": 0.4}}),
            Unknown,
            "gait.step_perod: unknown key",
        ),
        (
            json!({"simulation": {"integrator": {"dt": 1e-4}}}),
            Unknown,
            "simulation.integrator.dt: unknown key",
        ),
        (
            json!({"controller": {"gains": {"phi": -1}}}),
            Invalid,
            "controller.gains.phi: must be finite and > 0, got -1",
        ),
        (
            json!({"controller": {"gains": {"h_f": -1}}}),
            Invalid,
            "controller.gains.h_f:",
        ),
        (
            json!({"controller": {"gains": {"k_xi": -1}}}),
            Invalid,
            "controller.gains.k_xi: not positive definite",
        ),
        (
            json!({"controller": {"gains": {"d_c": -20}}}),
            Invalid,
            "controller.gains: A_z",
        ),
        (
            json!({"controller": {"gains": {"beta_min": [4, 0, 0]}}}),
            Invalid,
            "controller.gains.beta_min",
        ),
        (
            json!({"controller": {"kp": 0}}),
            Invalid,
            "controller.kp: expected a positive number, got 0",
        ),
        (
            json!({"controller": {"torque_limit": -5}}),
            Invalid,
            "controller.torque_limit",
        ),
        (
            json!({"controller": {"case": "acr"}}),
            Invalid,
            "controller.case: unknown controller case 'acr'",
        ),
        (
            json!({"controller": {"case": 3}}),
            Invalid,
            "controller.case: unknown controller case 3",
        ),
        (
            json!({"controller": {"gains": {"phi": "x"}}}),
            Type,
            "controller.gains.phi: expected a number, got 'x'",
        ),
        (
            json!({"controller": {"gains": {"k_s": vec![vec![1.0; 9]; 8]}}}),
            Shape,
            "controller.gains.k_s: expected a number (times the identity) or a 9x9 nested list, got 8 rows",
        ),
        (
            json!({"controller": {"gains": {"gamma": [[1, 0], [0, 1]]}}}),
            Shape,
            "controller.gains.gamma",
        ),
        (
            json!({"controller": {"gains": {"beta_hat0": [1, 2]}}}),
            Shape,
            "controller.gains.beta_hat0: expected 3 values, got 2",
        ),
        (
            json!({"controller": {"gains": {"beta_max": "big"}}}),
            Type,
            "controller.gains.beta_max",
        ),
        (
            json!({"robot": {"masses": [1, 2]}}),
            Shape,
            "robot.masses: expected 3 values, got 2",
        ),
        (
            json!({"robot": {"gravity": true}}),
            Type,
            "robot.gravity: expected a number, got true",
        ),
        (
            json!({"robot": {"lower_limb_length": -0.25}}),
            Invalid,
            "robot:",
        ),
        (
            json!({"gait": {"strict_checks": 1}}),
            Type,
            "gait.strict_checks: expected true or false, got 1",
        ),
        (
            json!({"gait": {"bezier_degree": 6.5}}),
            Type,
            "gait.bezier_degree: expected a non-negative integer",
        ),
        (
            json!({"gait": {"first_side": "up"}}),
            Invalid,
            "gait.first_side",
        ),
        (
            json!({"gait": {"step_period": -0.4}}),
            Invalid,
            "gait.step_period",
        ),
        (
            json!({"gait": {"mass_floor": 0}}),
            Invalid,
            "gait.mass_floor",
        ),
        (
            json!({"gait": {"phase_range": [0.1, 1.25]}}),
            Invalid,
            "gait.phase_range",
        ),
        (
            json!({"uncertainty": {"square_wave": [1, -1]}}),
            Invalid,
            "uncertainty.square_wave[1]",
        ),
        (
            json!({"uncertainty": {"square_wave": [-1, 0.5]}}),
            Invalid,
            "uncertainty.square_wave[0]",
        ),
        (
            json!({"uncertainty": {"friction": [-1, 0.1, 0]}}),
            Invalid,
            "uncertainty.friction[0]",
        ),
        (
            json!({"uncertainty": {"baseline": "yes"}}),
            Type,
            "uncertainty.baseline",
        ),
        (json!({"noise": {"seed": -1}}), Invalid, "noise.seed"),
        (json!({"noise": {"sigma_q": -1}}), Invalid, "noise.sigma_q"),
        (json!({"noise": {"sigam_q": 1}}), Unknown, "noise"),
        (
            json!({"simulation": {"steps": 0}}),
            Invalid,
            "simulation.steps: expected an integer in [1, 10000], got 0",
        ),
        (
            json!({"simulation": {"steps": 2.5}}),
            Type,
            "simulation.steps: expected a non-negative integer, got 2.5",
        ),
        (
            json!({"simulation": {"integrator": {"rtol": -1e-8}}}),
            Invalid,
            "simulation.integrator.rtol: expected a tolerance in [1e-14, 0.1], got -1e-8",
        ),
        (
            json!({"simulation": {"integrator": {"method": "rk4"}}}),
            Invalid,
            "simulation.integrator.dt: required",
        ),
        (
            json!({"simulation": {"integrator": {"method": "euler"}}}),
            Invalid,
            "simulation.integrator",
        ),
        (
            json!({"simulation": {"timing": {"mode": "sampled", "control_period": 0}}}),
            Invalid,
            "simulation.timing.control_period",
        ),
        (
            json!({"simulation": {"record_period": 0}}),
            Invalid,
            "simulation.record_period",
        ),
        (
            json!({"simulation": {"limits": {"min_step_fraction": 1}}}),
            Invalid,
            "simulation.limits.min_step_fraction",
        ),
        (
            json!({"simulation": {"initial": {"start_phase": 1.5}}}),
            Invalid,
            "simulation.initial.start_phase",
        ),
        (
            json!({"simulation": {"initial": {"position_error": [0.1, 0.2]}}}),
            Shape,
            "simulation.initial.position_error: expected 9 values, got 2",
        ),
        (
            json!({"simulation": {"initial": {"velocity_error": [0, 0, 0, 0, "a", 0, 0, 0, 0]}}}),
            Type,
            "simulation.initial.velocity_error[4]",
        ),
        (json!([1, 2]), Type, "setup: expected a table"),
    ];
    for (tree, problem, words) in cases {
        match read(tree.clone()) {
            Err(SetupError::Key(e)) => {
                let text = e.to_string();
                assert!(
                    text.starts_with(words),
                    "{tree}: {text:?} does not start with {words:?}"
                );
                assert_eq!(e.problem, problem, "{tree}: {text}");
            }
            other => panic!("{tree}: expected a key error {words:?}, got {other:?}"),
        }
    }
}

#[test]
fn a_wrong_length_estimate_is_an_error_not_the_true_masses() {
    let mut s = Setup::paper(ControllerCase::Arc);
    s.controller.gains.beta_hat0 = nalgebra::DVector::from_vec(vec![1.0, 2.0]);
    let err = s.build_gait().unwrap_err();
    assert!(
        err.to_string()
            .starts_with("controller.gains.beta_hat0: expected 3 values, got 2"),
        "{err}"
    );
    assert!(s.validate().is_err());
    assert!(s.initial_estimate().is_err());
}

#[test]
fn the_schema_lists_every_section_and_the_union_tags() {
    let schema = setup_schema();
    let text = schema.to_string();
    for key in [
        "robot",
        "gait",
        "controller",
        "uncertainty",
        "noise",
        "simulation",
    ] {
        assert!(schema["properties"].get(key).is_some(), "{key}");
    }
    for tag in ["\"method\"", "\"mode\""] {
        assert!(text.contains(tag), "{tag}");
    }
    assert!(text.contains("bezier_degree") && text.contains("control_period"));
}
