//! ARC and its baselines tracking a URDF arm with an unknown payload (biped_dyn::tracking).

use arc_core::urdf::{BaseKind, Robot};
use biped_dyn::simulation::ControlTiming;
use biped_dyn::tracking::{
    TrackingCase, TrackingError, TrackingProblem, TrackingResult, TrackingSetup, track,
};
use serde_json::json;

const INERTIA: &str = r#"<inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.005"/>"#;

/// A three-joint arm (yaw, pitch, pitch) with a tool frame on a fixed joint.
fn arm() -> Robot {
    let link = |name: &str, mass: f64| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="0 0 0.15"/><mass value="{mass}"/>{INERTIA}</inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, z: f64, axis: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 {z}"/><axis xyz="{axis}"/><limit lower="-2.5" upper="2.5" effort="80" velocity="3"/></joint>"#
        )
    };
    let xml = format!(
        r#"<robot name="arm3"><link name="base"/>{}{}{}<link name="tool"/>{}{}{}<joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0 0 0.3"/></joint></robot>"#,
        link("l1", 2.0),
        link("l2", 1.5),
        link("l3", 1.0),
        joint("j1", "base", "l1", 0.1, "0 0 1"),
        joint("j2", "l1", "l2", 0.3, "0 1 0"),
        joint("j3", "l2", "l3", 0.3, "0 1 0"),
    );
    Robot::from_urdf_str(&xml, BaseKind::Fixed).expect("a valid arm")
}

fn run(controller: &str, extra: serde_json::Value) -> TrackingResult {
    let mut tree = json!({"controller": controller, "duration": 2.0});
    for (k, v) in extra.as_object().expect("an object") {
        tree[k] = v.clone();
    }
    let setup = TrackingSetup::from_value(tree).expect("a valid setup");
    let problem = TrackingProblem::new(&arm(), &setup).expect("setup fits the arm");
    track(&problem).expect("the run starts")
}

#[test]
fn arc_tracks_an_unknown_payload_and_keeps_its_estimate_in_the_box() {
    let r = run("arc", json!({}));
    assert!(r.completed, "{}", r.message);
    assert_eq!(r.parameter_names, ["payload@tool.m"]);
    assert_eq!((r.beta_true[0], r.beta_hat0[0]), (2.0, 0.0));
    let m = &r.metrics;
    assert!(m.estimate_in_bounds);
    assert!(m.within_joint_limits);
    assert!(m.rms_error_second_half < 0.01, "{m:?}");
    // the estimate has moved from 0 towards the true 2 kg
    assert!(m.final_estimate[0] > 0.5, "{m:?}");
}

#[test]
fn arc_tracks_better_than_the_nominal_computed_torque() {
    let arc = run("arc", json!({}));
    let io_pd = run("io_pd", json!({}));
    assert!(io_pd.completed && arc.completed);
    assert!(arc.metrics.rms_error_second_half < io_pd.metrics.rms_error_second_half);
    assert_eq!(io_pd.beta_hat, io_pd.beta_hat_raw);
}

#[test]
fn ac_and_rc_run_and_rc_keeps_its_nominal_estimate() {
    let ac = run("ac", json!({}));
    let rc = run("rc", json!({}));
    assert!(ac.completed && rc.completed);
    assert_eq!(ac.controller, "AC");
    assert!(rc.beta_hat.iter().all(|b| *b == 0.0));
}

#[test]
fn sampled_control_records_at_the_control_instants() {
    let r = run(
        "arc",
        json!({"duration": 0.5, "timing": {"mode": "sampled", "control_period": 2e-4},
               "record_period": 0.01}),
    );
    assert!(r.completed, "{}", r.message);
    assert_eq!(r.t.len(), 51);
    assert!((r.t[1] - 0.01).abs() < 1e-12);
    assert!(r.metrics.final_abs_error < 0.02, "{:?}", r.metrics);
}

#[test]
fn sampled_control_too_slow_for_the_arm_ends_as_a_failure() {
    let r = run(
        "arc",
        json!({"duration": 0.5, "timing": {"mode": "sampled", "control_period": 0.01}}),
    );
    assert!(!r.completed);
    assert!(!r.message.is_empty());
}

#[test]
fn link_masses_can_be_the_uncertain_parameters() {
    let r = run(
        "arc",
        json!({"uncertain": [{"kind": "mass", "link": "l2"}, {"kind": "mass", "link": "l3", "true_value": 1.8}]}),
    );
    assert!(r.completed, "{}", r.message);
    assert_eq!(r.beta_true, [1.3 * 1.5, 1.8]);
    assert_eq!(r.beta_hat0, [1.5, 1.0]);
}

#[test]
fn a_true_value_outside_the_box_names_its_key() {
    let setup =
        TrackingSetup::from_value(json!({"uncertain": [{"kind": "payload", "true_value": 7.0}]}))
            .expect("ranges are robot-independent");
    let err = TrackingProblem::new(&arm(), &setup).unwrap_err();
    assert!(
        err.to_string().starts_with("uncertain[0].true_value:"),
        "{err}"
    );
    let err = TrackingSetup::from_value(json!({"gains": {"phi": -1.0}})).unwrap_err();
    assert_eq!(err.path, "gains.phi");
    let err = TrackingSetup::from_value(json!({"controler": "arc"})).unwrap_err();
    assert!(err.to_string().contains("controler"), "{err}");
    let setup =
        TrackingSetup::from_value(json!({"uncertain": [{"kind": "payload", "link": "hand"}]}))
            .expect("valid");
    assert!(matches!(
        TrackingProblem::new(&arm(), &setup),
        Err(TrackingError::Urdf(_))
    ));
}

#[test]
fn the_default_setup_is_arc_with_a_payload_at_the_tip() {
    let setup = TrackingSetup::default();
    assert_eq!(setup.controller, TrackingCase::Arc);
    assert_eq!(setup.timing, ControlTiming::Continuous);
    let back = TrackingSetup::from_value(setup.to_value()).expect("round trip");
    assert_eq!(back, setup);
}
