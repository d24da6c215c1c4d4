//! Every run ends: the work budget (`simulation.budget`) and cancellation turn a run that
//! would crawl or never end into a structured outcome (`budget_exceeded`,
//! `step_size_underflow`, `cancelled`) with its time, step and state; settings whose run could
//! never end or never fail honestly are refused before the run, naming their key.
//! Cancellation is tested in `simulation_cancel.rs` (its request reaches every run of the
//! process, so it has a test binary of its own).
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

use std::time::{Duration, Instant};

use biped_dyn::simulation::{
    ControlTiming, ControllerCase, FailureKind, IntegratorChoice, Outcome, RunBudget, Setup,
    SetupError,
};

fn failure_kind(setup: &Setup) -> FailureKind {
    let r = setup.run().expect("the setup is valid");
    match r.outcome {
        Outcome::Failed(f) => {
            println!(
                "{:?} at t = {:.6} s, step {}: {} ({} accepted steps, {} rhs evaluations)",
                f.kind, f.t, f.step, f.message, r.stats.accepted, r.stats.rhs_evals
            );
            assert!(f.t.is_finite() && f.step >= 1);
            f.kind
        }
        Outcome::Completed => panic!("expected a failure, the run completed"),
    }
}

/// A change to a setup.
type Edit = Box<dyn Fn(&mut Setup)>;

fn key_of(err: SetupError) -> String {
    match err {
        SetupError::Key(k) => k.path,
        other => panic!("expected a key error, got {other}"),
    }
}

fn refused(setup: &Setup) -> String {
    let err = setup.validate().expect_err("the setup must be refused");
    println!("refused: {err}");
    key_of(err)
}

#[test]
fn a_paper_step_stays_far_inside_the_default_budget() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    let r = setup.run().unwrap();
    assert_eq!(r.outcome, Outcome::Completed);
    let b = RunBudget::default();
    println!(
        "paper ARC step: {} accepted steps, {} rhs evaluations (budget {} / {})",
        r.stats.accepted, r.stats.rhs_evals, b.steps_per_step, b.rhs_evals_per_step
    );
    assert!(r.stats.accepted * 100 < b.steps_per_step);
    assert!(r.stats.rhs_evals * 100 < b.rhs_evals_per_step);
}

#[test]
fn a_crawling_run_ends_as_budget_exceeded() {
    // a 3 rad initial error crawls under DOPRI5 (26 M evaluations for one step without a
    // budget); RADAU5, the default, is not stability-limited and ends the step early instead
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    setup.simulation.integrator = IntegratorChoice::Dopri5 {
        rtol: 1e-8,
        atol: 1e-10,
    };
    setup.simulation.initial.position_error = [3.0; 9];
    // the robot starts with its hip near the ground: the fall guard is off so it must crawl
    setup.simulation.limits.min_hip_height = -1.0;
    setup.simulation.budget.rhs_evals_per_step = 20_000;
    assert_eq!(failure_kind(&setup), FailureKind::BudgetExceeded);
    // the same with the step limit
    setup.simulation.budget.rhs_evals_per_step = RunBudget::default().rhs_evals_per_step;
    setup.simulation.budget.steps_per_step = 2_000;
    assert_eq!(failure_kind(&setup), FailureKind::BudgetExceeded);
}

#[test]
fn the_budget_counts_over_the_segments_of_a_sampled_phase() {
    // a walking step at 1 kHz has ~450 segments, each at least one accepted step
    let mut setup = Setup::paper(ControllerCase::ComputedTorque);
    setup.simulation.steps = 1;
    setup.simulation.timing = ControlTiming::zoh(1e-3);
    setup.simulation.budget.steps_per_step = 300;
    assert_eq!(failure_kind(&setup), FailureKind::BudgetExceeded);
}

#[test]
fn an_adaptive_step_below_min_step_is_a_step_size_underflow() {
    // the stiff ARC loop needs steps of ~1e-6 s; a floor of 1e-3 s cannot be met
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    setup.simulation.budget.min_step = 1e-3;
    assert_eq!(failure_kind(&setup), FailureKind::StepSizeUnderflow);
}

#[test]
fn settings_that_allocate_or_never_end_are_refused_with_their_key() {
    let paper = || Setup::paper(ControllerCase::Arc);
    let cases: Vec<(&str, Edit)> = vec![
        (
            "gait.fit_samples",
            Box::new(|s| s.gait.options.plan.fit_samples = 1_000_000_000),
        ),
        (
            "gait.bezier_degree",
            Box::new(|s| s.gait.options.plan.degree = 1000),
        ),
        (
            "gait.phase_range.max",
            Box::new(|s| s.gait.options.phase_range.max = 1e300),
        ),
        (
            "gait.phase_range.min",
            Box::new(|s| s.gait.options.phase_range.min = -1e300),
        ),
        (
            "simulation.record_period",
            Box::new(|s| s.simulation.record_period = 1e-9),
        ),
        (
            "simulation.record_period",
            Box::new(|s| s.simulation.record_period = 1e-300),
        ),
        (
            "simulation.steps",
            Box::new(|s| s.simulation.steps = 1_000_000_000),
        ),
        (
            "simulation.integrator.rtol",
            Box::new(|s| {
                s.simulation.integrator = IntegratorChoice::Dopri5 {
                    rtol: 1e-300,
                    atol: 1e-10,
                }
            }),
        ),
        (
            "simulation.integrator.dt",
            Box::new(|s| s.simulation.integrator = IntegratorChoice::Rk4 { dt: 1e-18 }),
        ),
        (
            "simulation.timing.control_period",
            Box::new(|s| s.simulation.timing = ControlTiming::zoh(1e-300)),
        ),
        (
            "controller.gains.phi",
            Box::new(|s| s.controller.gains.phi = 1e-300),
        ),
        (
            "controller.gains.eps1",
            Box::new(|s| s.controller.gains.eps1 = 1e-300),
        ),
        (
            "controller.gains.k_xi[0][0]",
            Box::new(|s| s.controller.gains = s.controller.gains.clone().with_k_xi(1e9)),
        ),
        (
            "controller.gains.beta_hat0[2]",
            Box::new(|s| s.controller.gains.beta_hat0[2] = 100.0),
        ),
        (
            "uncertainty.friction[1]",
            Box::new(|s| s.unmodeled.friction = Some((1.0, 1e-300, 0.0))),
        ),
        (
            "simulation.budget.min_step",
            Box::new(|s| s.simulation.budget.min_step = 0.0),
        ),
        (
            "simulation.budget.steps_per_step",
            Box::new(|s| s.simulation.budget.steps_per_step = 0),
        ),
        (
            "simulation.initial.position_error[0]",
            Box::new(|s| s.simulation.initial.position_error[0] = 1e300),
        ),
    ];
    for (key, edit) in cases {
        let mut s = paper();
        edit(&mut s);
        let start = Instant::now();
        assert_eq!(refused(&s), key);
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{key} took {:?}",
            start.elapsed()
        );
    }
}

#[test]
fn a_fall_guard_that_could_never_fire_is_refused() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.limits.min_hip_height = 5.0;
    let err = setup
        .run()
        .expect_err("a hip limit above the starting hip must be refused");
    println!("{err}");
    assert_eq!(key_of(err), "simulation.limits.min_hip_height");
    // a negative limit disables the guard on purpose
    setup.simulation.limits.min_hip_height = -1.0;
    setup.build_gait().unwrap();
}
