//! DOPRI5: order, tolerance proportionality, dense output, statistics and failures.

use biped_dyn::integrator::{
    Atol, Dopri5, Dopri5Options, Failure, FnOde, IntegrateOptions, Method, Observer, OdeSystem,
    Outcome, Recorder, Sampling, integrate_until, integrate_until_observed,
};

/// Nonlinear rotation with exact solution x = r cos(r² t), y = r sin(r² t) from (r, 0).
fn rotation_system() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(2, |_t, x: &[f64], dx: &mut [f64]| {
        let r2 = x[0] * x[0] + x[1] * x[1];
        dx[0] = -x[1] * r2;
        dx[1] = x[0] * r2;
    })
}

const R: f64 = 1.2;

fn rotation_exact(t: f64) -> [f64; 2] {
    [R * (R * R * t).cos(), R * (R * R * t).sin()]
}

fn err_norm(x: &[f64], e: &[f64]) -> f64 {
    x.iter()
        .zip(e)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Counts its own rhs calls, to check the integrator's statistics.
struct Counting<S> {
    inner: S,
    calls: u64,
}

impl<S: OdeSystem> OdeSystem for Counting<S> {
    type Error = S::Error;
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), S::Error> {
        self.calls += 1;
        self.inner.rhs(t, x, dx)
    }
}

fn run_rotation(opts: Dopri5Options, t_end: f64) -> (f64, u64) {
    let mut sys = rotation_system();
    let run = integrate_until(
        &mut sys,
        0.0,
        &[R, 0.0],
        t_end,
        &mut [],
        &IntegrateOptions::new(Method::Dopri5(opts)),
    )
    .expect("valid");
    let Outcome::Reached { t, x } = run.outcome else {
        panic!("not reached: {:?}", run.outcome)
    };
    assert_eq!(t, t_end);
    (err_norm(&x, &rotation_exact(t_end)), run.stats.rhs_evals)
}

#[test]
fn fixed_step_dopri5_has_order_five() {
    // rtol = 1 and a huge atol make every trial acceptable, h_init = h_max fixes the step.
    let e: Vec<f64> = [0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| {
            let opts = Dopri5Options {
                rtol: 1.0,
                atol: Atol::Scalar(1e6),
                h_max: h,
                h_init: Some(h),
                ..Dopri5Options::default()
            };
            run_rotation(opts, 2.0).0
        })
        .collect();
    for w in e.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!((4.7..=5.3).contains(&p), "order {p}, errors {e:?}");
    }
}

#[test]
fn global_error_scales_with_tolerance() {
    let (e6, n6) = run_rotation(Dopri5Options::with_tol(1e-6, 1e-9), 10.0);
    let (e9, n9) = run_rotation(Dopri5Options::with_tol(1e-9, 1e-12), 10.0);
    assert!(e6 / e9 >= 100.0, "e(1e-6) = {e6:e}, e(1e-9) = {e9:e}");
    assert!(e9 < 1e-6, "e(1e-9) = {e9:e}");
    assert!(n9 > n6);
}

/// Records the states at step ends and at samples, with their exact errors.
#[derive(Default)]
struct ErrObserver {
    step_err: f64,
    sample_err: f64,
    samples: usize,
    steps: usize,
}

impl Observer for ErrObserver {
    fn sample(&mut self, t: f64, x: &[f64]) {
        self.sample_err = self.sample_err.max(err_norm(x, &rotation_exact(t)));
        self.samples += 1;
    }
    fn step(&mut self, t: f64, x: &[f64]) {
        self.step_err = self.step_err.max(err_norm(x, &rotation_exact(t)));
        self.steps += 1;
    }
}

#[test]
fn dense_output_error_is_comparable_to_step_error() {
    for rtol in [1e-5, 1e-8] {
        let mut sys = rotation_system();
        let mut obs = ErrObserver::default();
        let mut opts = IntegrateOptions::new(Method::Dopri5(Dopri5Options::with_tol(rtol, rtol)));
        // 1000 samples per unit time: many per step, mostly strictly inside steps.
        opts.sampling = Sampling::Every(1e-3);
        let run = integrate_until_observed(&mut sys, 0.0, &[R, 0.0], 5.0, &mut [], &opts, &mut obs)
            .expect("valid");
        assert!(matches!(run.outcome, Outcome::Reached { .. }));
        assert_eq!(obs.samples, 5001);
        assert!(obs.steps < 1000, "steps {}", obs.steps);
        assert!(
            obs.sample_err <= 3.0 * obs.step_err,
            "rtol {rtol:e}: dense {:e} vs step {:e}",
            obs.sample_err,
            obs.step_err
        );
    }
}

#[test]
fn dense_output_is_fourth_order_inside_a_step() {
    // One step of size h from the exact state; error at θ = 1/2 must scale like h⁵.
    let errs: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| {
            let opts = Dopri5Options {
                rtol: 1.0,
                atol: Atol::Scalar(1e6),
                h_init: Some(h),
                ..Dopri5Options::default()
            };
            let mut sys = rotation_system();
            let mut d = Dopri5::new(2, opts).expect("valid");
            d.init(&mut sys, 0.0, &[R, 0.0], 10.0).expect("init");
            d.step(&mut sys, 10.0).expect("step");
            assert!((d.t() - h).abs() < 1e-15);
            let mut x = [0.0; 2];
            d.dense(0.5 * h, &mut x).expect("len");
            err_norm(&x, &rotation_exact(0.5 * h))
        })
        .collect();
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!((4.6..=5.4).contains(&p), "local order {p}, errors {errs:?}");
    }
}

#[test]
fn statistics_are_counted() {
    let mut sys = Counting {
        inner: rotation_system(),
        calls: 0,
    };
    // A first step far too large forces rejections.
    let opts = Dopri5Options {
        h_init: Some(1.0),
        ..Dopri5Options::with_tol(1e-8, 1e-10)
    };
    let run = integrate_until(
        &mut sys,
        0.0,
        &[R, 0.0],
        5.0,
        &mut [],
        &IntegrateOptions::new(Method::Dopri5(opts)),
    )
    .expect("valid");
    assert!(matches!(run.outcome, Outcome::Reached { .. }));
    let s = run.stats;
    assert!(s.rejected >= 1, "{s:?}");
    assert!(s.accepted > 10, "{s:?}");
    assert_eq!(s.rhs_evals, sys.calls);
    // FSAL: 6 evaluations per trial plus the initial one (h_init given: no hinit call).
    assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected) + 1);

    // With hinit: one more evaluation.
    let mut sys = Counting {
        inner: rotation_system(),
        calls: 0,
    };
    let run = integrate_until(
        &mut sys,
        0.0,
        &[R, 0.0],
        5.0,
        &mut [],
        &IntegrateOptions::default(),
    )
    .expect("valid");
    let s = run.stats;
    assert_eq!(s.rhs_evals, sys.calls);
    assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected) + 2);
}

#[test]
fn blow_up_gives_step_size_underflow() {
    // ẋ = x², x(0) = 1 → x = 1/(1 − t), singular at t = 1.
    let mut sys = FnOde::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = x[0] * x[0]);
    for h_min in [0.0, 1e-10] {
        let opts = Dopri5Options {
            h_min,
            ..Dopri5Options::with_tol(1e-8, 1e-10)
        };
        let run = integrate_until(
            &mut sys,
            0.0,
            &[1.0],
            2.0,
            &mut [],
            &IntegrateOptions::new(Method::Dopri5(opts)),
        )
        .expect("valid");
        match run.outcome {
            Outcome::Failed {
                t,
                x,
                failure: Failure::StepSizeUnderflow { h },
            } => {
                // The numerical solution is 1/(t_p − t) with its pole t_p shifted from 1 by
                // the global error, so the integration may stop just beyond t = 1.
                assert!(t > 0.999 && t < 1.0 + 1e-8, "t = {t}");
                assert!(h < 1e-9, "h = {h:e}");
                assert!(x[0].is_finite() && x[0] > 1e6, "x = {}", x[0]);
                let t_pole = t + 1.0 / x[0];
                assert!((t_pole - 1.0).abs() < 1e-8, "numerical pole at {t_pole}");
            }
            other => panic!("unexpected {other:?}"),
        }
    }
}

#[test]
fn non_finite_rhs_gives_failure_with_time_and_state() {
    let mut sys = FnOde::new(1, |t, _x: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.5 { f64::INFINITY } else { 2.0 };
    });
    let run = integrate_until(
        &mut sys,
        0.0,
        &[1.0],
        1.0,
        &mut [],
        &IntegrateOptions::default(),
    )
    .expect("valid");
    match run.outcome {
        Outcome::Failed {
            t,
            x,
            failure: Failure::NonFiniteDerivative { t_eval },
        } => {
            assert!(
                t_eval > 0.5 && t <= 0.5 && t < t_eval,
                "t = {t}, t_eval = {t_eval}"
            );
            assert!((x[0] - (1.0 + 2.0 * t)).abs() < 1e-12);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[derive(Debug, thiserror::Error)]
#[error("model singular at t = {0}")]
struct ModelError(f64);

struct Failing;

impl OdeSystem for Failing {
    type Error = ModelError;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        if t > 0.3 {
            return Err(ModelError(t));
        }
        dx[0] = -1.0;
        Ok(())
    }
}

#[test]
fn rhs_error_is_carried_in_the_outcome() {
    for method in [
        Method::Rk4 { dt: 0.01 },
        Method::Dopri5(Dopri5Options::default()),
    ] {
        let run = integrate_until(
            &mut Failing,
            0.0,
            &[0.0],
            1.0,
            &mut [],
            &IntegrateOptions::new(method),
        )
        .expect("valid");
        match run.outcome {
            Outcome::Failed {
                t,
                x,
                failure: Failure::Rhs { t_eval, source },
            } => {
                assert!(t <= 0.3 && t_eval > 0.3);
                assert_eq!(source.0, t_eval);
                assert!((x[0] + t).abs() < 1e-12);
            }
            other => panic!("unexpected {other:?}"),
        }
    }
}

#[test]
fn invalid_options_are_config_errors() {
    let mut sys = rotation_system();
    for opts in [
        Dopri5Options::with_tol(-1.0, 1e-9),
        Dopri5Options::with_tol(1e-8, f64::NAN),
        Dopri5Options {
            atol: Atol::PerComponent(vec![1e-9]),
            ..Dopri5Options::default()
        },
        Dopri5Options {
            h_max: 0.0,
            ..Dopri5Options::default()
        },
        Dopri5Options {
            h_init: Some(-1.0),
            ..Dopri5Options::default()
        },
    ] {
        assert!(Dopri5::new(2, opts.clone()).is_err());
        let r = integrate_until(
            &mut sys,
            0.0,
            &[R, 0.0],
            1.0,
            &mut [],
            &IntegrateOptions::new(Method::Dopri5(opts)),
        );
        assert!(r.is_err());
    }
    let d = Dopri5::new(2, Dopri5Options::default()).expect("valid");
    assert!(d.dense(0.0, &mut [0.0; 3]).is_err());
    let mut d = Dopri5::new(2, Dopri5Options::default()).expect("valid");
    assert!(matches!(
        d.step(&mut sys, 1.0),
        Err(Failure::NotInitialized)
    ));
}

#[test]
fn per_component_atol_and_sampling_at_times() {
    let mut sys = rotation_system();
    let mut rec = Recorder::default();
    let mut opts = IntegrateOptions::new(Method::Dopri5(Dopri5Options {
        atol: Atol::PerComponent(vec![1e-11, 1e-11]),
        ..Dopri5Options::with_tol(1e-9, 0.0)
    }));
    let times = vec![0.0, 0.25, 0.5, 1.0, 2.0];
    opts.sampling = Sampling::At(times.clone());
    let run = integrate_until_observed(&mut sys, 0.0, &[R, 0.0], 2.0, &mut [], &opts, &mut rec)
        .expect("valid");
    assert!(matches!(run.outcome, Outcome::Reached { .. }));
    assert_eq!(rec.t, times);
    for (k, &t) in times.iter().enumerate() {
        assert!(err_norm(&rec.x[2 * k..2 * k + 2], &rotation_exact(t)) < 1e-8);
    }
    opts.sampling = Sampling::At(vec![0.5, 0.25]);
    assert!(integrate_until(&mut sys, 0.0, &[R, 0.0], 2.0, &mut [], &opts).is_err());
}
