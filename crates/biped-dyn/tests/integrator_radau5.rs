//! RADAU5: order on a smooth problem, a stiff linear problem at large steps (against DOPRI5's
//! step count), event location on a stiff problem, dense output, statistics and failures.

use std::f64::consts::PI;

use biped_dyn::integrator::{
    Atol, Dopri5Options, Event, Failure, FnOde, IntegrateOptions, Method, OdeSystem, Outcome,
    Radau5, Radau5Options, integrate_until,
};

/// Logistic growth and a rotation: y′ = y(1 − y), u′ = −v, v′ = u, from (0.1, 1, 0);
/// y = 1/(1 + 9 e^{−t}), (u, v) = (cos t, sin t).
fn smooth() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(3, |_t, x: &[f64], dx: &mut [f64]| {
        dx[0] = x[0] * (1.0 - x[0]);
        dx[1] = -x[2];
        dx[2] = x[1];
    })
}

fn smooth_exact(t: f64) -> [f64; 3] {
    [1.0 / (1.0 + 9.0 * (-t).exp()), t.cos(), t.sin()]
}

fn max_err(x: &[f64], e: &[f64]) -> f64 {
    x.iter()
        .zip(e)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// Error at t = 2 with the fixed step h: a loose error test that accepts every step, a step
/// cap of h and a tight Newton tolerance, so that only the method's truncation error shows.
fn fixed_step_error(h: f64) -> (f64, u64, u64) {
    let opts = Radau5Options {
        h_init: h,
        h_max: h,
        newton_tol: Some(1e-10),
        max_newton: 20,
        ..Radau5Options::with_tol(0.1, 0.1)
    };
    let run = integrate_until(
        &mut smooth(),
        0.0,
        &[0.1, 1.0, 0.0],
        2.0,
        &mut [],
        &IntegrateOptions::new(Method::Radau5(opts)),
    )
    .expect("valid");
    let Outcome::Reached { x, .. } = run.outcome else {
        panic!("not reached: {:?}", run.outcome)
    };
    (
        max_err(&x, &smooth_exact(2.0)),
        run.stats.accepted,
        run.stats.rejected,
    )
}

#[test]
fn fixed_step_radau5_has_order_five() {
    let hs = [0.2, 0.1, 0.05];
    let runs: Vec<_> = hs.iter().map(|&h| fixed_step_error(h)).collect();
    for (&h, &(_, accepted, rejected)) in hs.iter().zip(&runs) {
        assert_eq!(rejected, 0, "h = {h}: a step was rejected");
        assert_eq!(accepted, (2.0 / h).round() as u64, "h = {h}");
    }
    for w in runs.windows(2) {
        let order = (w[0].0 / w[1].0).log2();
        assert!(
            (4.6..=5.6).contains(&order),
            "measured order {order:.2} (errors {:e}, {:e})",
            w[0].0,
            w[1].0
        );
    }
}

/// A stiff linear system with a known solution: x′ = A (x − g(t)) + g′(t), A = Q Λ Qᵀ with
/// Λ = diag(−1, −1e2, −1e4, −1e6) and an orthogonal (Householder) Q, g(t) = (sin t, cos t,
/// sin 2t, cos 2t); x(t) = g(t) + Q e^{Λt} Qᵀ (x₀ − g(0)).
struct StiffLinear {
    a: [[f64; 4]; 4],
    q: [[f64; 4]; 4],
    lambda: [f64; 4],
}

impl StiffLinear {
    fn new() -> Self {
        let v = [1.0, 2.0, -1.0, 0.5];
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let mut q = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                q[i][j] = f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
            }
        }
        let lambda = [-1.0, -1e2, -1e4, -1e6];
        let mut a = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] = (0..4).map(|k| q[i][k] * lambda[k] * q[j][k]).sum();
            }
        }
        Self { a, q, lambda }
    }

    fn g(t: f64) -> [f64; 4] {
        [t.sin(), t.cos(), (2.0 * t).sin(), (2.0 * t).cos()]
    }

    fn dg(t: f64) -> [f64; 4] {
        [
            t.cos(),
            -t.sin(),
            2.0 * (2.0 * t).cos(),
            -2.0 * (2.0 * t).sin(),
        ]
    }

    const X0: [f64; 4] = [1.0, 0.0, -1.0, 2.0];

    fn exact(&self, t: f64) -> [f64; 4] {
        let g0 = Self::g(0.0);
        let d: Vec<f64> = (0..4).map(|i| Self::X0[i] - g0[i]).collect();
        // Qᵀ d, scaled by e^{λt}, then Q ·
        let c: Vec<f64> = (0..4)
            .map(|k| (0..4).map(|i| self.q[i][k] * d[i]).sum::<f64>() * (self.lambda[k] * t).exp())
            .collect();
        let g = Self::g(t);
        std::array::from_fn(|i| g[i] + (0..4).map(|k| self.q[i][k] * c[k]).sum::<f64>())
    }
}

impl OdeSystem for StiffLinear {
    type Error = std::convert::Infallible;
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        let (g, dg) = (Self::g(t), Self::dg(t));
        for i in 0..4 {
            dx[i] = dg[i] + (0..4).map(|j| self.a[i][j] * (x[j] - g[j])).sum::<f64>();
        }
        Ok(())
    }
}

#[test]
fn stiff_linear_problem_is_solved_accurately_at_large_steps() {
    let t_end = 1.0;
    let mut sys = StiffLinear::new();
    let exact = sys.exact(t_end);
    let radau = integrate_until(
        &mut sys,
        0.0,
        &StiffLinear::X0,
        t_end,
        &mut [],
        &IntegrateOptions::new(Method::Radau5(Radau5Options::with_tol(1e-8, 1e-10))),
    )
    .expect("valid");
    let Outcome::Reached { x, .. } = &radau.outcome else {
        panic!("{:?}", radau.outcome)
    };
    let err = max_err(x, &exact);
    assert!(err < 1e-7, "RADAU5 error {err:e}");
    let dopri = integrate_until(
        &mut sys,
        0.0,
        &StiffLinear::X0,
        t_end,
        &mut [],
        &IntegrateOptions::new(Method::Dopri5(Dopri5Options::with_tol(1e-8, 1e-10))),
    )
    .expect("valid");
    let Outcome::Reached { x, .. } = &dopri.outcome else {
        panic!("{:?}", dopri.outcome)
    };
    assert!(max_err(x, &exact) < 1e-7);
    // DOPRI5 is held at h·1e6 ≈ 3.3 (≈ 3e5 steps); RADAU5's steps are set by accuracy.
    let (r, d) = (radau.stats.accepted, dopri.stats.accepted);
    assert!(d > 250_000, "DOPRI5 took {d} steps");
    assert!(r < 300, "RADAU5 took {r} steps");
    assert!(radau.stats.jac_evals >= 1 && radau.stats.lu_decomps >= 1);
    // the linear system's Jacobian is constant: it is reused over most steps
    assert!(
        radau.stats.jac_evals * 4 < radau.stats.accepted,
        "{:?}",
        radau.stats
    );
}

/// x₀′ = −1e6 (x₀ − cos t) − sin t, x₁′ = x₀ (exact x₀ = cos t, x₁ = sin t from (1, 0)).
fn stiff_cosine() -> impl OdeSystem<Error = std::convert::Infallible> {
    FnOde::new(2, |t, x: &[f64], dx: &mut [f64]| {
        dx[0] = -1e6 * (x[0] - t.cos()) - t.sin();
        dx[1] = x[0];
    })
}

#[test]
fn events_on_a_stiff_problem_are_located_to_1e_10_s() {
    // x₀ = cos t crosses 0.5 downward at π/3, x₁ = sin t crosses 0.8 upward at asin 0.8.
    for refine in [true, false] {
        let mut sys = stiff_cosine();
        let mut events = [
            Event::new(|_t, x: &[f64]| x[1] - 0.8)
                .with_direction(biped_dyn::integrator::Direction::Up)
                .with_terminal(false),
            Event::new(|_t, x: &[f64]| x[0] - 0.5),
        ];
        let mut opts = IntegrateOptions::new(Method::Radau5(Radau5Options {
            h_max: 1e-2,
            ..Radau5Options::with_tol(1e-10, 1e-12)
        }));
        opts.refine_event_state = refine;
        let mut rec = biped_dyn::integrator::Recorder::default();
        let run = biped_dyn::integrator::integrate_until_observed(
            &mut sys,
            0.0,
            &[1.0, 0.0],
            3.0,
            &mut events,
            &opts,
            &mut rec,
        )
        .expect("valid");
        let Outcome::Event { index, t, x } = run.outcome else {
            panic!("{:?}", run.outcome)
        };
        assert_eq!(index, 1);
        assert!((t - PI / 3.0).abs() <= 1e-10, "Δt = {:e}", t - PI / 3.0);
        assert!((x[0] - 0.5).abs() < 1e-9 && (x[1] - t.sin()).abs() < 1e-9);
        assert_eq!(rec.events.len(), 1);
        let t_up = 0.8_f64.asin();
        assert!((rec.events[0].1 - t_up).abs() <= 1e-10);
        // stability-limited DOPRI5 would need ≈ 3e5 steps to get here
        assert!(run.stats.accepted < 2000, "{:?}", run.stats);
    }
}

#[test]
fn dense_output_is_exact_at_the_ends_and_accurate_inside() {
    let mut sys = smooth();
    let mut r = Radau5::new(3, Radau5Options::with_tol(1e-9, 1e-11)).expect("valid");
    r.init(&mut sys, 0.0, &[0.1, 1.0, 0.0], 3.0).expect("init");
    let mut out = [0.0; 3];
    let mut worst = 0.0_f64;
    while r.t() < 3.0 {
        r.step(&mut sys, 3.0).expect("step");
        r.dense(r.t(), &mut out).expect("len");
        assert_eq!(out.as_slice(), r.x());
        r.dense(r.t_prev(), &mut out).expect("len");
        assert!(max_err(&out, r.x_prev()) < 1e-13);
        for k in 1..8 {
            let t = r.t_prev() + (r.t() - r.t_prev()) * f64::from(k) / 8.0;
            r.dense(t, &mut out).expect("len");
            worst = worst.max(max_err(&out, &smooth_exact(t)));
        }
    }
    // the collocation polynomial is of stage order 3: inside a step its error exceeds
    // the step-end error but stays at the tolerance's level
    assert!(worst < 1e-7, "dense output error {worst:e}");
    assert!(r.dense(1.0, &mut [0.0; 2]).is_err());
}

#[test]
fn statistics_count_jacobians_factorisations_and_solves() {
    let mut calls = 0_u64;
    let mut sys = FnOde::new(2, |t, x: &[f64], dx: &mut [f64]| {
        calls += 1;
        dx[0] = -1e4 * (x[0] - t.cos());
        dx[1] = x[0] * x[1].sin();
    });
    let run = integrate_until(
        &mut sys,
        0.0,
        &[0.0, 1.0],
        1.0,
        &mut [],
        &IntegrateOptions::new(Method::Radau5(Radau5Options::default())),
    )
    .expect("valid");
    assert!(matches!(run.outcome, Outcome::Reached { .. }));
    let s = run.stats;
    assert_eq!(s.rhs_evals, calls);
    assert!(s.jac_evals >= 1 && s.jac_evals <= s.accepted + s.rejected);
    assert!(s.lu_decomps >= s.jac_evals);
    // per Newton iteration one real and one complex solve, plus one per error estimate
    assert!(s.linear_solves >= 3 * s.accepted);
    // rhs: init, 2 per Jacobian (n = 2), 3 per Newton iteration, 1 per accepted step, and
    // at most one extra per error estimate
    let newton_evals = s.rhs_evals - 1 - 2 * s.jac_evals - s.accepted;
    assert!(newton_evals >= 3 * s.accepted, "{s:?}");
}

#[test]
fn blow_up_gives_step_size_underflow() {
    // ẋ = x², x(0) = 1 → x = 1/(1 − t), singular at t = 1 (as for DOPRI5).
    let mut sys = FnOde::new(1, |_t, x: &[f64], dx: &mut [f64]| dx[0] = x[0] * x[0]);
    let run = integrate_until(
        &mut sys,
        0.0,
        &[1.0],
        2.0,
        &mut [],
        &IntegrateOptions::new(Method::Radau5(Radau5Options::default())),
    )
    .expect("valid");
    match run.outcome {
        Outcome::Failed {
            t,
            x,
            failure: Failure::StepSizeUnderflow { h },
        } => {
            assert!(t > 0.999 && t < 1.0 + 1e-7, "t = {t}");
            assert!(h < 1e-9, "h = {h:e}");
            assert!(x[0] > 1e5, "x = {}", x[0]);
            let t_pole = t + 1.0 / x[0];
            assert!((t_pole - 1.0).abs() < 1e-7, "numerical pole at {t_pole}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[derive(Debug, thiserror::Error)]
#[error("model singular at t = {0}")]
struct ModelError(f64);

#[test]
fn rhs_errors_and_non_finite_derivatives_end_the_run_with_the_last_point() {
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
    let method = Method::Radau5(Radau5Options::default());
    let run = integrate_until(
        &mut Failing,
        0.0,
        &[0.0],
        1.0,
        &mut [],
        &IntegrateOptions::new(method.clone()),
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
    let mut sys = FnOde::new(1, |t, _x: &[f64], dx: &mut [f64]| {
        dx[0] = if t > 0.5 { f64::INFINITY } else { 2.0 };
    });
    let run = integrate_until(
        &mut sys,
        0.0,
        &[1.0],
        1.0,
        &mut [],
        &IntegrateOptions::new(method),
    )
    .expect("valid");
    match run.outcome {
        Outcome::Failed {
            t,
            x,
            failure: Failure::NonFiniteDerivative { t_eval },
        } => {
            assert!(t_eval > 0.5 && t <= 0.5, "t = {t}, t_eval = {t_eval}");
            assert!((x[0] - (1.0 + 2.0 * t)).abs() < 1e-12);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn invalid_options_are_config_errors() {
    let bad = [
        Radau5Options {
            rtol: 0.0,
            ..Radau5Options::default()
        },
        Radau5Options {
            atol: Atol::PerComponent(vec![1e-10; 5]),
            ..Radau5Options::default()
        },
        Radau5Options {
            h_init: -1.0,
            ..Radau5Options::default()
        },
        Radau5Options {
            max_newton: 0,
            ..Radau5Options::default()
        },
        Radau5Options {
            jacobian_reuse_theta: 1.5,
            ..Radau5Options::default()
        },
        Radau5Options {
            newton_tol: Some(0.0),
            ..Radau5Options::default()
        },
    ];
    for o in bad {
        assert!(Radau5::new(2, o.clone()).is_err(), "{o:?}");
        let r = integrate_until(
            &mut smooth(),
            0.0,
            &[0.1, 1.0, 0.0],
            1.0,
            &mut [],
            &IntegrateOptions::new(Method::Radau5(o)),
        );
        assert!(r.is_err());
    }
}

/// Van der Pol with μ = 1000 (stiff): y₁′ = y₂, y₂′ = μ((1 − y₁²) y₂ − y₁), optionally declaring
/// the y₂ column of the Jacobian (∂f₂/∂y₂ = μ(1 − y₁²), the one that changes sign along the
/// solution) as its fast column.
struct VanDerPol {
    fast_y2: bool,
}

impl OdeSystem for VanDerPol {
    type Error = std::convert::Infallible;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        dx[0] = x[1];
        dx[1] = 1000.0 * ((1.0 - x[0] * x[0]) * x[1] - x[0]);
        Ok(())
    }
    fn fast_jacobian_columns(&self) -> std::ops::Range<usize> {
        if self.fast_y2 { 1..2 } else { 0..2 }
    }
}

fn van_der_pol(fast_y2: bool, rtol: f64) -> (Vec<f64>, biped_dyn::integrator::Stats) {
    let run = integrate_until(
        &mut VanDerPol { fast_y2 },
        0.0,
        &[2.0, 0.0],
        3.0,
        &mut [],
        &IntegrateOptions::new(Method::Radau5(Radau5Options::with_tol(rtol, rtol))),
    )
    .expect("valid");
    let Outcome::Reached { x, .. } = run.outcome else {
        panic!("not reached: {:?}", run.outcome)
    };
    (x, run.stats)
}

#[test]
fn refreshing_only_the_fast_columns_gives_the_same_solution() {
    // several relaxation jumps of y₁ between ±2: the global error there is a few rtol
    let (reference, _) = van_der_pol(false, 1e-12);
    let scale = reference.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    for rtol in [1e-6, 1e-8] {
        let (full, s_full) = van_der_pol(false, rtol);
        let (fast, s_fast) = van_der_pol(true, rtol);
        let e_full = max_err(&full, &reference) / scale;
        let e_fast = max_err(&fast, &reference) / scale;
        assert!(
            e_full < 10.0 * rtol,
            "rtol {rtol:e}, full refresh: error {e_full:e}"
        );
        assert!(
            e_fast < 10.0 * rtol,
            "rtol {rtol:e}, fast columns: error {e_fast:e}"
        );
        // the declaration changed the refreshes (a partial one costs 1 evaluation, a full one 2)
        assert_ne!(s_fast.rhs_evals, s_full.rhs_evals);
    }
}
