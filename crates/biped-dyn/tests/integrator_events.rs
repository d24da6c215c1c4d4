//! Event location with every method (RK4, DOPRI5, RADAU5): falling ball, direction filter, arming, accuracy of the
//! event time and state, non-terminal events and sampling up to a terminal event.

use biped_dyn::integrator::{
    Arming, Direction, Dopri5Options, Event, FnOde, IntegrateOptions, Method, OdeSystem, Outcome,
    Radau5Options, Recorder, Sampling, brent, integrate_until, integrate_until_observed,
};

const G: f64 = 9.81;

/// Ball: state (z, v), ż = v, v̇ = −g.
fn ball() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(2, |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -G;
    })
}

fn methods() -> [Method; 3] {
    [
        Method::Rk4 { dt: 0.01 },
        Method::Dopri5(Dopri5Options::default()),
        Method::Radau5(Radau5Options::default()),
    ]
}

#[test]
fn falling_ball_touchdown_located_by_every_method() {
    let h = 10.0;
    let t_star = (2.0 * h / G).sqrt();
    for method in methods() {
        for refine in [true, false] {
            let mut sys = ball();
            let mut events = [Event::new(|_t, x: &[f64]| x[0])];
            let mut opts = IntegrateOptions::new(method.clone());
            opts.refine_event_state = refine;
            let run =
                integrate_until(&mut sys, 0.0, &[h, 0.0], 5.0, &mut events, &opts).expect("valid");
            let Outcome::Event { index, t, x } = run.outcome else {
                panic!("{method:?}: no event: {:?}", run.outcome)
            };
            assert_eq!(index, 0);
            assert!(
                (t - t_star).abs() <= 1e-10,
                "{method:?}: t − t* = {:e}",
                t - t_star
            );
            // Every method is exact on this quadratic trajectory: state to round-off.
            assert!(x[0].abs() < 1e-9, "z = {:e}", x[0]);
            assert!((x[1] + G * t_star).abs() < 1e-9, "v = {}", x[1]);
            assert!(run.stats.event_evals > 2);
        }
    }
}

#[test]
fn direction_filter_ignores_the_wrong_crossing() {
    // Thrown up from z = −1 with v0 = 10: crosses 0 upward, then downward.
    let v0: f64 = 10.0;
    let disc = (v0 * v0 - 2.0 * G).sqrt();
    let t_up = (v0 - disc) / G;
    let t_down = (v0 + disc) / G;
    for method in methods() {
        for (dir, expect) in [
            (Direction::Down, t_down),
            (Direction::Up, t_up),
            (Direction::Either, t_up),
        ] {
            let mut sys = ball();
            let mut events = [Event::new(|_t, x: &[f64]| x[0]).with_direction(dir)];
            let opts = IntegrateOptions::new(method.clone());
            let run = integrate_until(&mut sys, 0.0, &[-1.0, v0], 5.0, &mut events, &opts)
                .expect("valid");
            let Outcome::Event { t, .. } = run.outcome else {
                panic!("no event: {:?}", run.outcome)
            };
            assert!(
                (t - expect).abs() <= 1e-10,
                "{method:?} {dir:?}: t = {t}, want {expect}"
            );
        }
    }
}

/// A "swing foot" z(t) = t (t − 0.01)(0.4 − t): starts on the ground, dips slightly below
/// (t < 0.01, as a numerically imperfect lift-off might), rises and lands at t = 0.4.
fn foot() -> impl OdeSystem<Error = std::convert::Infallible> {
    // d/dt [−t³ + 0.41 t² − 0.004 t]
    FnOde::new(1, |t, _x: &[f64], dx: &mut [f64]| {
        dx[0] = -3.0 * t * t + 0.82 * t - 0.004;
    })
}

#[test]
fn guard_starting_at_zero_needs_arming() {
    for method in [
        Method::Rk4 { dt: 1e-3 },
        Method::Dopri5(Dopri5Options::default()),
    ] {
        // Unarmed (always armed) guard: fires immediately at the start.
        let mut sys = foot();
        let mut events = [Event::new(|_t, x: &[f64]| x[0])];
        let opts = IntegrateOptions::new(method.clone());
        let run = integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut events, &opts).expect("ok");
        let Outcome::Event { t, .. } = run.outcome else {
            panic!("{method:?}: {:?}", run.outcome)
        };
        assert!(
            t < 0.01,
            "{method:?}: spurious event expected at start, got t = {t}"
        );

        // Armed after a time, or after the foot has lifted: only the touchdown counts.
        for arming in [Arming::AfterTime(0.05), Arming::AfterAbove(1e-3)] {
            let mut sys = foot();
            let mut events = [Event::new(|_t, x: &[f64]| x[0]).with_arming(arming)];
            let run = integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut events, &opts).expect("ok");
            let Outcome::Event { t, x, .. } = run.outcome else {
                panic!("{method:?} {arming:?}: {:?}", run.outcome)
            };
            assert!((t - 0.4).abs() <= 1e-10, "{method:?} {arming:?}: t = {t}");
            assert!(x[0].abs() < 1e-12);
        }
    }
}

#[test]
fn guard_starting_at_zero_and_rising_is_not_an_event() {
    // z = t (0.4 − t): starts at 0 going up; the half-open crossing rule ignores t0.
    for method in methods() {
        let mut sys = FnOde::new(1, |t, _x: &[f64], dx: &mut [f64]| dx[0] = 0.4 - 2.0 * t);
        let mut events = [Event::new(|_t, x: &[f64]| x[0])];
        let opts = IntegrateOptions::new(method.clone());
        let run = integrate_until(&mut sys, 0.0, &[0.0], 1.0, &mut events, &opts).expect("ok");
        let Outcome::Event { t, .. } = run.outcome else {
            panic!("{method:?}: {:?}", run.outcome)
        };
        assert!((t - 0.4).abs() <= 1e-10, "{method:?}: t = {t}");
    }
}

/// Nonlinear rotation, exact x = r cos(r² t), y = r sin(r² t).
fn rotation() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(2, |_t, x: &[f64], dx: &mut [f64]| {
        let r2 = x[0] * x[0] + x[1] * x[1];
        dx[0] = -x[1] * r2;
        dx[1] = x[0] * r2;
    })
}

#[test]
fn event_time_and_state_match_exact_solution_to_method_accuracy() {
    let r: f64 = 1.2;
    let w = r * r;
    // x crosses 0 downward at w t = π/2 + 2πk; take the third crossing (k = 2).
    let t_star = (0.5 * std::f64::consts::PI + 4.0 * std::f64::consts::PI) / w;
    let exact = [0.0, r];
    // (method, bound on |Δt|, bound on the state error) at the method's accuracy.
    let cases = [
        (Method::Rk4 { dt: 1e-3 }, 1e-9, 1e-9),
        (
            Method::Dopri5(Dopri5Options::with_tol(1e-10, 1e-12)),
            1e-9,
            1e-8,
        ),
        // RADAU5's global error on this non-stiff problem is ≈ 10× DOPRI5's at equal rtol
        (
            Method::Radau5(Radau5Options::with_tol(1e-11, 1e-13)),
            1e-9,
            1e-8,
        ),
    ];
    for (method, tol_t, tol_x) in cases {
        let mut sys = rotation();
        let mut events = [Event::new(|_t, x: &[f64]| x[0]).with_arming(Arming::AfterTime(6.0))];
        let opts = IntegrateOptions::new(method.clone());
        let run =
            integrate_until(&mut sys, 0.0, &[r, 0.0], 20.0, &mut events, &opts).expect("valid");
        let Outcome::Event { t, x, .. } = run.outcome else {
            panic!("{method:?}: {:?}", run.outcome)
        };
        let dx = (x[0] - exact[0]).hypot(x[1] - exact[1]);
        assert!(
            (t - t_star).abs() <= tol_t,
            "{method:?}: Δt = {:e}",
            t - t_star
        );
        assert!(dx <= tol_x, "{method:?}: state error {dx:e}");
    }
}

#[test]
fn refined_event_state_is_no_worse_than_interpolated() {
    // Loose tolerance: the dense output's error shows, the re-stepped state is better.
    let r: f64 = 1.2;
    let t_star = 0.5 * std::f64::consts::PI / (r * r);
    let mut errs = Vec::new();
    for refine in [false, true] {
        let mut sys = rotation();
        let mut events = [Event::new(|_t, x: &[f64]| x[0])];
        let mut opts = IntegrateOptions::new(Method::Dopri5(Dopri5Options::with_tol(1e-4, 1e-6)));
        opts.refine_event_state = refine;
        let run =
            integrate_until(&mut sys, 0.0, &[r, 0.0], 5.0, &mut events, &opts).expect("valid");
        let Outcome::Event { t, x, .. } = run.outcome else {
            panic!("{:?}", run.outcome)
        };
        let ex = [r * (r * r * t).cos(), r * (r * r * t).sin()];
        errs.push((x[0] - ex[0]).hypot(x[1] - ex[1]));
        assert!((t - t_star).abs() < 1e-3);
    }
    assert!(
        errs[1] <= errs[0] * 1.01 + 1e-15,
        "refined {:e} vs dense {:e}",
        errs[1],
        errs[0]
    );
}

#[test]
fn non_terminal_events_and_samples_in_time_order() {
    let h = 10.0;
    let t_star = (2.0 * h / G).sqrt();
    for method in methods() {
        let mut sys = ball();
        let mut rec = Recorder::default();
        let mut events = [
            // Passing z = 5 m, non-terminal.
            Event::new(|_t, x: &[f64]| x[0] - 5.0).with_terminal(false),
            // Touchdown, terminal.
            Event::new(|_t, x: &[f64]| x[0]),
        ];
        let mut opts = IntegrateOptions::new(method.clone());
        opts.sampling = Sampling::Every(0.1);
        let run =
            integrate_until_observed(&mut sys, 0.0, &[h, 0.0], 5.0, &mut events, &opts, &mut rec)
                .expect("valid");
        let Outcome::Event { index, t, .. } = run.outcome else {
            panic!("{:?}", run.outcome)
        };
        assert_eq!(index, 1);
        assert!((t - t_star).abs() < 1e-10);
        assert_eq!(rec.events.len(), 1);
        let (i0, t5) = rec.events[0];
        assert_eq!(i0, 0);
        assert!((t5 - (2.0 * 5.0 / G).sqrt()).abs() < 1e-10);
        // Samples at 0, 0.1, …, 1.4 (< t* = 1.428), exact quadratic values.
        assert_eq!(rec.t.len(), 15);
        for (k, &ts) in rec.t.iter().enumerate() {
            assert!((ts - 0.1 * k as f64).abs() < 1e-12);
            assert!((rec.x[2 * k] - (h - 0.5 * G * ts * ts)).abs() < 1e-9);
        }
    }
}

#[test]
fn brent_finds_roots_and_reports_bad_brackets() {
    let r = brent(
        |x: f64| x.cos() - x,
        0.0,
        1.0,
        1.0,
        1.0_f64.cos() - 1.0,
        1e-14,
        100,
    )
    .expect("bracketed");
    assert!((r.cos() - r).abs() < 1e-13);
    assert!(brent(|x: f64| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 1e-12, 100).is_err());
    assert!(brent(|_x: f64| f64::NAN, 0.0, 1.0, -1.0, 1.0, 1e-12, 100).is_err());
}
