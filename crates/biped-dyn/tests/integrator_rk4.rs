//! RK4: convergence order on nonlinear ODEs with exact solutions, and failure reporting.

use biped_dyn::integrator::{
    Failure, FnOde, IntegrateOptions, Method, OdeSystem, Outcome, Rk4, integrate_until,
};

/// ẏ = 1 + y², y(0) = 0 → y = tan t.
fn tan_system() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = 1.0 + x[0] * x[0])
}

/// Nonlinear rotation ẋ = −y (x² + y²), ẏ = x (x² + y²): the radius r is constant and the
/// angle grows at rate r², so x = r cos(r² t), y = r sin(r² t) from (r, 0).
fn rotation_system() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(2, |_t, x: &[f64], dx: &mut [f64]| {
        let r2 = x[0] * x[0] + x[1] * x[1];
        dx[0] = -x[1] * r2;
        dx[1] = x[0] * r2;
    })
}

/// Logistic ẏ = y (1 − y), y(0) = 0.1 → y = 1 / (1 + 9 e^{−t}).
fn rk4_error_logistic(dt: f64) -> f64 {
    let mut sys = FnOde::new(1, |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[0] * (1.0 - x[0])
    });
    let mut rk = Rk4::new(1);
    let t_end = 5.0;
    let steps = (t_end / dt).round() as usize;
    let mut x = [0.1];
    for k in 0..steps {
        rk.step(&mut sys, k as f64 * dt, dt, &mut x)
            .expect("finite");
    }
    assert_eq!(rk.stats().rhs_evals, 4 * steps as u64);
    (x[0] - 1.0 / (1.0 + 9.0 * (-t_end).exp())).abs()
}

fn orders(e: &[f64]) -> Vec<f64> {
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn rk4_order_four_on_logistic() {
    let e: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&dt| rk4_error_logistic(dt))
        .collect();
    for p in orders(&e) {
        assert!((3.8..=4.2).contains(&p), "order {p}, errors {e:?}");
    }
}

#[test]
fn rk4_order_four_through_driver_on_rotation() {
    let r: f64 = 1.2;
    let t_end = 3.0;
    let exact = [r * (r * r * t_end).cos(), r * (r * r * t_end).sin()];
    let e: Vec<f64> = [0.02, 0.01, 0.005]
        .iter()
        .map(|&dt| {
            let mut sys = rotation_system();
            let opts = IntegrateOptions::new(Method::Rk4 { dt });
            let run = integrate_until(&mut sys, 0.0, &[r, 0.0], t_end, &mut [], &opts)
                .expect("valid config");
            let Outcome::Reached { t, x } = run.outcome else {
                panic!("not reached: {:?}", run.outcome)
            };
            assert_eq!(t, t_end);
            // 4 rhs evaluations per step plus one at t0.
            assert_eq!(run.stats.rhs_evals, 4 * run.stats.accepted + 1);
            assert_eq!(run.stats.accepted, (t_end / dt).round() as u64);
            (x[0] - exact[0]).hypot(x[1] - exact[1])
        })
        .collect();
    for p in orders(&e) {
        assert!((3.8..=4.2).contains(&p), "order {p}, errors {e:?}");
    }
}

#[test]
fn rk4_grid_not_dividing_span_lands_on_t_end() {
    let mut sys = tan_system();
    let opts = IntegrateOptions::new(Method::Rk4 { dt: 0.003 });
    let run = integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut [], &opts).expect("valid");
    assert!(matches!(run.outcome, Outcome::Reached { t, .. } if t == 1.0));
    assert!((run.outcome.x()[0] - 1.0_f64.tan()).abs() < 1e-8);
    assert_eq!(run.stats.accepted, 334);
}

#[test]
fn rk4_non_finite_rhs_is_a_failure_with_last_state() {
    // ẋ = 1 until t > 0.5, then NaN.
    let mut sys = FnOde::new(1, |t, _x: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.5 { f64::NAN } else { 1.0 };
    });
    let opts = IntegrateOptions::new(Method::Rk4 { dt: 0.1 });
    let run = integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut [], &opts).expect("valid");
    match run.outcome {
        Outcome::Failed {
            t,
            x,
            failure: Failure::NonFiniteDerivative { t_eval },
        } => {
            assert!(t_eval > 0.5);
            assert!((t - 0.5).abs() < 1e-12, "t = {t}");
            assert!((x[0] - 0.5).abs() < 1e-12);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn rk4_length_mismatch_is_an_error_not_a_panic() {
    let mut sys = tan_system();
    let mut rk = Rk4::new(1);
    let mut x = [0.0, 0.0];
    assert!(matches!(
        rk.step(&mut sys, 0.0, 0.1, &mut x),
        Err(Failure::DimensionMismatch {
            expected: 1,
            got: 2
        })
    ));
    let opts = IntegrateOptions::new(Method::Rk4 { dt: -0.1 });
    assert!(integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut [], &opts).is_err());
    let opts = IntegrateOptions::new(Method::Rk4 { dt: 0.1 });
    assert!(integrate_until(&mut sys, 0.0, &[0.0, 1.0], 1.0, &mut [], &opts).is_err());
    assert!(integrate_until(&mut sys, 1.0, &[0.0], 0.0, &mut [], &opts).is_err());
    assert!(integrate_until(&mut sys, 0.0, &[f64::NAN], 1.0, &mut [], &opts).is_err());
}
