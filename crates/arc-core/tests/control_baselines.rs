//! Hand-computed single-evaluation values of every control law (Cases 1–4) and of the torque
//! saturation wrapper, on a 1-DOF test model with p = 2 (so n ≠ p exercises Y and Yᵀ).
//!
//! Test model: M = β1, C = 0, G = β2 sin q, plus a known part f0 = 0.5 q̇_r, i.e.
//! M q̈_r + C q̇_r + G = f0 + Y β with Y = [q̈_r, sin q].
//!
//! Common evaluation point: q = 0.5, q̇ = 0.2, q_d = 0.3, q̇_d = 0.1, q̈_d = 0.4, x_c = 0.01,
//! with the paper's compensator (A_c = 0, B_c = 100, C_c = 1, D_c = 20). By hand:
//! e = 0.2, ė = 0.1, ẋ_c = 20, y_c = 0.01 + 4 = 4.01, q̇_r = 0.1 − 4.01 = −3.91,
//! q̈_r = 0.4 − 20 − 2 = −21.6, ξ = 0.1 + 4.01 = 4.11, Y = [−21.6, sin 0.5],
//! f0 = −1.955, ‖Y‖_F = √(21.6² + sin² 0.5) = 21.60531992003511.

mod common;

use arc_core::control::{
    AdaptiveControl, AdaptiveRobustControl, ArcGains, ControlError, Controller, IoPd,
    ReferenceSample, RobustControl, RobustRegion, TorqueSaturation,
};
use arc_core::error::check_vector;
use arc_core::{DynamicsError, LinearInParameters};
use nalgebra::{DMatrix, DVector};

/// Round-off of a handful of flops on O(100) numbers.
const TOL: f64 = 1e-10;

const SIN05: f64 = 0.479_425_538_604_203;

#[derive(Debug, Clone, Copy)]
struct Pendulum;

impl LinearInParameters for Pendulum {
    fn ndof(&self) -> usize {
        1
    }
    fn nparams(&self) -> usize {
        2
    }
    fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        check_vector("q", q, 1)?;
        check_vector("qd", qd, 1)?;
        check_vector("qd_r", qd_r, 1)?;
        check_vector("qdd_r", qdd_r, 1)?;
        y[(0, 0)] = qdd_r[0];
        y[(0, 1)] = q[0].sin();
        f0[0] = 0.5 * qd_r[0];
        Ok(())
    }
}

const Q: [f64; 1] = [0.5];
const QD: [f64; 1] = [0.2];
const QREF: [f64; 1] = [0.3];
const QDREF: [f64; 1] = [0.1];
const QDDREF: [f64; 1] = [0.4];

fn reference() -> ReferenceSample<'static> {
    ReferenceSample {
        q: &QREF,
        qd: &QDREF,
        qdd: &QDDREF,
    }
}

/// Paper scalar gains for n = 1 with the box β_min = [0.5, 0.5], β_max = [4, 6] and
/// β̂(0) = [2, 3]. β_M = ‖[3.51, 5.51]‖ = 6.533008495325871.
fn gains() -> ArcGains {
    ArcGains::from_scalars(
        1,
        &common::PAPER_SIZED_GAINS,
        &[0.5, 0.5],
        &[4.0, 6.0],
        &[2.0, 3.0],
    )
}

const Y_NORM: f64 = 21.605_319_920_035_11;
const BETA_M: f64 = 6.533_008_495_325_871;

fn run(c: &mut dyn Controller, state: &[f64]) -> (f64, Vec<f64>) {
    let mut u = [0.0];
    let mut sd = vec![0.0; c.state_len()];
    c.torque(0.0, &Q, &QD, &reference(), state, &mut u, &mut sd)
        .unwrap();
    (u[0], sd)
}

#[test]
fn io_pd_hand_value() {
    let mut c = IoPd::with_default_gains(Pendulum, &[2.0, 3.0]).unwrap();
    assert_eq!(c.state_len(), 0);
    // v = 0.4 − 100·0.2 − 20·0.1 = −21.6; u = f0(q̇_r = q̇) + Y(q̈_r = v) β̂0
    //   = 0.5·0.2 + (−21.6·2 + 3 sin 0.5) = −41.66172338418739.
    let (u, _) = run(&mut c, &[]);
    assert!((u - (0.1 - 43.2 + 3.0 * SIN05)).abs() < TOL);
    assert!((u + 41.661_723_384_187_39).abs() < TOL);
    assert!((c.last_commanded_acceleration()[0] + 21.6).abs() < TOL);
    let mut est = [0.0; 2];
    assert!(c.parameter_estimate(&[], &mut est));
    assert_eq!(est, [2.0, 3.0]);
}

#[test]
fn adaptive_control_hand_value() {
    let g = gains().with_k_xi(AdaptiveControl::<Pendulum>::DEFAULT_K_XI);
    let mut c = AdaptiveControl::new(Pendulum, &g).unwrap();
    assert_eq!(c.state_len(), 3);
    let mut s0 = [9.0; 3];
    c.initial_state(&mut s0);
    assert_eq!(s0, [0.0, 2.0, 3.0]);
    // u = f0 + Y β̂ − 60 ξ = −1.955 + (−43.2 + 3 sin 0.5) − 246.6 = −290.3167233841874;
    // ẋ_c = 20; β̂̇ = −40 Yᵀ ξ = −164.4·[−21.6, sin 0.5] = [3551.04, −78.81755854653098].
    let (u, sd) = run(&mut c, &[0.01, 2.0, 3.0]);
    assert!((u + 290.316_723_384_187_4).abs() < TOL, "{u}");
    assert!((sd[0] - 20.0).abs() < TOL);
    assert!((sd[1] - 3551.04).abs() < TOL);
    assert!((sd[2] + 78.817_558_546_530_98).abs() < TOL);
    let d = c.last_evaluation();
    assert!((d.xi[0] - 4.11).abs() < TOL && (d.qd_r[0] + 3.91).abs() < TOL);
    assert!((d.qdd_r[0] + 21.6).abs() < TOL && d.robust.is_none() && d.u_r == [0.0]);
    // No projection: the raw estimate is used and returned even outside any box.
    let mut est = [0.0; 2];
    assert!(c.parameter_estimate(&[0.0, 2.0, 70.0], &mut est));
    assert_eq!(est, [2.0, 70.0]);
}

#[test]
fn robust_control_hand_value() {
    let mut c = RobustControl::new(Pendulum, &gains()).unwrap();
    assert_eq!(c.state_len(), 1);
    // h_s = ‖Y‖_F β_M + 30 = 171.14773858182264, φ_h = 30/(h_s + 1) ≈ 0.174 < ξ = 4.11, so
    // the switching region: u_r = −h_s. u = f0 + Y β̂0 − 40 ξ − h_s = −379.26446196601.
    let (u, sd) = run(&mut c, &[0.01]);
    let h_s = Y_NORM * BETA_M + 30.0;
    assert!((h_s - 171.147_738_581_822_64).abs() < TOL);
    assert!((u - (-1.955 - 43.2 + 3.0 * SIN05 - 164.4 - h_s)).abs() < TOL);
    assert!((u + 379.264_461_966_01).abs() < TOL, "{u}");
    assert_eq!(sd.len(), 1);
    assert!((sd[0] - 20.0).abs() < TOL);
    let d = c.last_evaluation();
    let r = d.robust.unwrap();
    assert_eq!(r.region, RobustRegion::Switching);
    assert!((r.h_s - h_s).abs() < TOL && (d.u_r[0] + h_s).abs() < TOL);
    assert!((d.y_norm_fro - Y_NORM).abs() < TOL);
    let mut est = [0.0; 2];
    assert!(c.parameter_estimate(&[0.3], &mut est));
    assert_eq!(est, [2.0, 3.0]);
}

#[test]
fn arc_hand_value_with_active_projection() {
    let mut c = AdaptiveRobustControl::new(Pendulum, &gains()).unwrap();
    assert_eq!(c.state_len(), 3);
    // Raw β̂ = [2, 7]: the second component is 1 above β_max = 6, so
    // π = 6 + 0.01 tanh(100) = 6.01 (tanh(100) = 1 in f64). β̂_π = [2, 6.01].
    // u = f0 + Y β̂_π − 40 ξ − h_s = −377.82139109481136; β̂̇ = −40 Yᵀ ξ as for AC.
    let (u, sd) = run(&mut c, &[0.01, 2.0, 7.0]);
    let h_s = Y_NORM * BETA_M + 30.0;
    assert!((u - (-1.955 - 43.2 + 6.01 * SIN05 - 164.4 - h_s)).abs() < TOL);
    assert!((u + 377.821_391_094_811_36).abs() < TOL, "{u}");
    assert!((sd[0] - 20.0).abs() < TOL);
    assert!((sd[1] - 3551.04).abs() < TOL);
    assert!((sd[2] + 78.817_558_546_530_98).abs() < TOL);
    let d = c.last_evaluation();
    assert_eq!(d.beta_hat_used, [2.0, 6.01]);
    assert_eq!(d.beta_hat_raw, [2.0, 7.0]);
    assert_eq!(d.robust.unwrap().region, RobustRegion::Switching);
    let mut est = [0.0; 2];
    assert!(c.parameter_estimate(&[0.01, 2.0, 7.0], &mut est));
    assert_eq!(est, [2.0, 6.01]);
    assert!(!c.parameter_estimate(&[0.01, 2.0], &mut est));
}

#[test]
fn step_start_reset_zeroes_xi_and_keeps_estimate() {
    let mut c = AdaptiveRobustControl::new(Pendulum, &gains()).unwrap();
    let mut state = [0.01, 2.5, 4.0];
    c.reset_at_step_start(0.0, &Q, &QD, &reference(), &mut state)
        .unwrap();
    // x_c = −ė − 20 e = −0.1 − 4 = −4.1; β̂ untouched.
    assert!((state[0] + 4.1).abs() < 1e-14);
    assert_eq!(&state[1..], &[2.5, 4.0]);
    run(&mut c, &state);
    let d = c.last_evaluation();
    assert!(d.xi[0].abs() <= 1e-12);
    assert_eq!(d.robust.unwrap().region, RobustRegion::BoundaryLayer);
}

#[test]
fn wrong_sizes_and_values_are_errors_not_panics() {
    let mut c = AdaptiveRobustControl::new(Pendulum, &gains()).unwrap();
    let mut u = [0.0];
    let mut sd = [0.0; 3];
    let err = c
        .torque(0.0, &Q, &QD, &reference(), &[0.0; 2], &mut u, &mut sd)
        .unwrap_err();
    assert!(matches!(
        err,
        ControlError::Dynamics(DynamicsError::DimensionMismatch { what: "state", .. })
    ));
    let err = c
        .torque(
            0.0,
            &[f64::NAN],
            &QD,
            &reference(),
            &[0.0; 3],
            &mut u,
            &mut sd,
        )
        .unwrap_err();
    assert!(matches!(
        err,
        ControlError::Dynamics(DynamicsError::NonFinite { what: "q", .. })
    ));
    // Gains of the wrong size for the model.
    let g = ArcGains::from_scalars(
        9,
        &common::PAPER_SIZED_GAINS,
        &[0.5, 0.5],
        &[4.0, 6.0],
        &[2.0, 3.0],
    );
    let err = AdaptiveRobustControl::new(Pendulum, &g).unwrap_err();
    assert!(matches!(err, ControlError::InvalidGain { .. }), "{err}");
    // A non-PD K_ξ is rejected by every law that uses it.
    let mut g = gains();
    g.k_xi[(0, 0)] = -40.0;
    for err in [
        AdaptiveRobustControl::new(Pendulum, &g).unwrap_err(),
        AdaptiveControl::new(Pendulum, &g).unwrap_err(),
        RobustControl::new(Pendulum, &g).unwrap_err(),
    ] {
        assert!(
            matches!(err, ControlError::InvalidGain { what: "K_xi", .. }),
            "{err}"
        );
    }
    let err = IoPd::new(
        Pendulum,
        DMatrix::from_element(1, 1, 0.0),
        DMatrix::from_element(1, 1, 20.0),
        DVector::from_vec(vec![2.0, 3.0]),
    )
    .unwrap_err();
    assert!(
        matches!(err, ControlError::InvalidGain { what: "K_p", .. }),
        "{err}"
    );
}

#[test]
fn saturation_clips_and_reports() {
    let inner = IoPd::with_default_gains(Pendulum, &[2.0, 3.0]).unwrap();
    let mut c = TorqueSaturation::new(inner, &[10.0]).unwrap();
    assert_eq!(c.name(), "IO-PD+sat");
    let (u, _) = run(&mut c, &[]);
    // Unclipped value −41.66 (see io_pd_hand_value) → −10.
    assert_eq!(u, -10.0);
    assert!(c.last_clipped());
    assert_eq!(c.last_clipped_joints(), [true]);
    let mut c = TorqueSaturation::new(c.into_inner(), &[100.0]).unwrap();
    let (u, _) = run(&mut c, &[]);
    assert!((u + 41.661_723_384_187_39).abs() < TOL);
    assert!(!c.last_clipped());
    assert_eq!(c.clip_counts(), (0, 1));
    let inner = IoPd::with_default_gains(Pendulum, &[2.0, 3.0]).unwrap();
    assert!(matches!(
        TorqueSaturation::new(inner, &[-1.0]),
        Err(ControlError::InvalidSetting { what: "u_max", .. })
    ));
}
