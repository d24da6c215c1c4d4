//! The sampled ARC law on the paper's biped (docs/model.md §4.6): the implicit discretization
//! tends to the continuous law as h → 0 (measured order), the explicit hold is the continuous
//! law at the sample, the digital loop walks at 1 kHz, and the settings of a real loop
//! (quantization, computation delay, prediction scale) are read, validated and applied.

use arc_core::control::{Discretization, ReferenceSample, SampleSpec};
use biped_dyn::simulation::{
    ControlTiming, ControllerCase, NoiseSpec, Setup, SetupError, measure, read_setup,
};
use serde_json::json;

/// The paper's ARC at a state off its reference at t = 0.1 s: (torque, state derivative) of
/// the continuous law and of `sample` at the same instant.
fn torques(h: f64, discretization: Discretization) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let s = Setup::paper(ControllerCase::Arc);
    let gait = s.build_gait().unwrap();
    let mut c = s.build_controller().unwrap();
    let t = 0.1;
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; 9], [0.0; 9], [0.0; 9]);
    gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d).unwrap();
    let q: Vec<f64> = q_d
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.01 * (1.0 + i as f64 / 9.0))
        .collect();
    let qd: Vec<f64> = qd_d.iter().map(|v| v + 0.03).collect();
    let reference = ReferenceSample {
        q: &q_d,
        qd: &qd_d,
        qdd: &qdd_d,
    };
    let mut state = vec![0.0; c.state_len()];
    c.initial_state(&mut state);
    for (i, x) in state.iter_mut().take(9).enumerate() {
        *x = 1e-3 * i as f64;
    }
    let (mut u0, mut d0) = (vec![0.0; 9], vec![0.0; state.len()]);
    c.torque(t, &q, &qd, &reference, &state, &mut u0, &mut d0)
        .unwrap();
    let (mut u1, mut d1) = (vec![0.0; 9], vec![0.0; state.len()]);
    let spec = SampleSpec {
        period: h,
        discretization,
        prediction_scale: 1.0,
    };
    c.sample(t, &q, &qd, &reference, spec, &state, &mut u1, &mut d1)
        .unwrap();
    (u0, u1, d0, d1)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn implicit_torque_converges_to_the_continuous_law_at_first_order() {
    let periods = [1e-6, 1e-7, 1e-8, 1e-9];
    let diffs: Vec<f64> = periods
        .iter()
        .map(|&h| {
            let (u0, u1, d0, d1) = torques(h, Discretization::Implicit);
            // the state's mean rate: x_c exactly (A_c = 0: the same as Euler), β̂ by Euler
            assert!(max_diff(&d0, &d1) < 1e-9, "state rate at h = {h}");
            max_diff(&u0, &u1)
        })
        .collect();
    for w in diffs.windows(2) {
        let order = (w[0] / w[1]).log10();
        assert!((0.9..1.1).contains(&order), "orders from {diffs:?}");
    }
    assert!(diffs[3] < 1e-3, "{diffs:?}");
}

#[test]
fn the_explicit_hold_is_the_continuous_law_at_the_sample() {
    let (u0, u1, d0, d1) = torques(1e-3, Discretization::ZohExplicit);
    assert_eq!(u0, u1);
    assert_eq!(d0, d1);
}

fn paper_at(hz: f64, discretization: Discretization, scale: f64, steps: usize) -> Setup {
    let mut s = Setup::paper(ControllerCase::Arc);
    s.simulation.steps = steps;
    s.simulation.timing = ControlTiming::Sampled {
        period: 1.0 / hz,
        discretization,
        computation_delay: false,
        prediction_scale: scale,
    };
    s
}

#[test]
fn implicit_arc_walks_at_one_kilohertz_where_the_explicit_hold_fails() {
    let explicit = paper_at(1e3, Discretization::ZohExplicit, 1.0, 1)
        .run()
        .unwrap();
    assert!(
        explicit.outcome.name() != "completed",
        "{:?}",
        explicit.outcome
    );
    let implicit = paper_at(1e3, Discretization::Implicit, 0.15, 2)
        .run()
        .unwrap();
    assert!(
        implicit.outcome.name() == "completed",
        "{:?}",
        implicit.outcome
    );
    // the controller's own (heavier) model overshoots: docs/model.md §4.6
    let own = paper_at(1e3, Discretization::Implicit, 1.0, 1)
        .run()
        .unwrap();
    assert!(own.outcome.name() != "completed", "{:?}", own.outcome);
}

#[test]
fn a_computation_delay_applies_the_previous_sample_torque() {
    let mut s = paper_at(2e3, Discretization::Implicit, 0.15, 1);
    let undelayed = s.run().unwrap();
    if let ControlTiming::Sampled {
        computation_delay, ..
    } = &mut s.simulation.timing
    {
        *computation_delay = true;
    }
    let delayed = s.run().unwrap();
    // the first rows agree (the first sample's torque is applied at once), later ones not
    assert_eq!(undelayed.u[..9], delayed.u[..9]);
    let n = undelayed.u.len().min(delayed.u.len());
    assert!(max_diff(&undelayed.u[9..n], &delayed.u[9..n]) > 1e-3);
}

#[test]
fn real_loop_settings_are_read_validated_and_applied() {
    let s = read_setup(&json!({
        "simulation": {"timing": {"mode": "sampled", "control_period": 1e-3,
            "discretization": "implicit", "computation_delay": true, "prediction_scale": 0.2}},
        "noise": {"q_resolution": 1e-3, "qd_resolution": 0.01},
        "controller": {"torque_limit": 50.0},
    }))
    .unwrap();
    assert_eq!(
        s.simulation.timing,
        ControlTiming::Sampled {
            period: 1e-3,
            discretization: Discretization::Implicit,
            computation_delay: true,
            prediction_scale: 0.2,
        }
    );
    // an omitted discretization is the explicit hold
    let s0 =
        read_setup(&json!({"simulation": {"timing": {"mode": "sampled", "control_period": 1e-3}}}))
            .unwrap();
    assert_eq!(s0.simulation.timing, ControlTiming::zoh(1e-3));
    for (tree, key) in [
        (
            json!({"simulation": {"timing": {"mode": "sampled", "control_period": 1e-3, "prediction_scale": 0.0}}}),
            "simulation.timing.prediction_scale",
        ),
        (
            json!({"noise": {"q_resolution": -1e-3}}),
            "noise.q_resolution",
        ),
    ] {
        match read_setup(&tree) {
            Err(SetupError::Key(e)) => assert_eq!(e.path, key),
            other => panic!("{tree}: expected a key error at {key}, got {other:?}"),
        }
    }
    assert!(
        read_setup(&json!({"simulation": {"timing": {"mode": "sampled",
        "control_period": 1e-3, "discretization": "backward"}}}))
        .is_err()
    );
    // quantization: the measured q on the 1e-3 rad grid, q̇ on the 0.01 rad/s grid
    let noise = Setup {
        noise: Some(NoiseSpec {
            q_resolution: 1e-3,
            qd_resolution: 0.01,
            ..NoiseSpec::default()
        }),
        ..Setup::paper(ControllerCase::Arc)
    }
    .build_noise()
    .unwrap();
    let mut measured = [0.0; 18];
    measure(
        noise.as_ref(),
        0.0,
        &[0.12345; 9],
        &[-0.456; 9],
        &mut measured,
    )
    .unwrap();
    assert!((measured[0] - 0.123).abs() < 1e-15 && (measured[9] + 0.46).abs() < 1e-15);
}
