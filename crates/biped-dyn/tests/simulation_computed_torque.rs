//! Closed loop with exact-model computed torque (K_p = 100, K_d = 20, the plant's true
//! masses, no unmodeled term, no noise): in every continuous phase the error obeys
//! ë + 20ė + 100e = 0 exactly, and because the reference is re-planned at every impact with
//! the true masses, a zero-error pre-impact state at the planned instant maps to a zero-error
//! post-impact state (docs/model.md §3.2). So a run started on the reference stays on it (error at
//! the integrator's accuracy), touches down at the planned instants τ_k = (k − 1)·0.4 s, every
//! impact is valid (normal impulse > 0, the old stance foot lifts off, the swing foot lands
//! moving down), and a run started from the paper's initial error (0.2 rad, 0.3 rad/s on every
//! joint) converges to the reference (geometrically, ≈ ×0.39 per step). Left and right steps are mirror
//! images: q_left(t) = D q_right(t + T_s) on the reference, and a run started on the right
//! foot with the mirrored initial error is the mirror image of the left-foot run.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

mod simulation_common;

use biped_dyn::simulation::{
    ControllerCase, InitialCondition, IntegratorChoice, Setup, SimulationResult, UnmodeledSpec,
};
use biped_dyn::{MIRROR_SIGNS, NDOF, Side, mirror};
use simulation_common::max_abs_diff;

const STEPS: usize = 20;
const PERIOD: f64 = 0.4;
/// Tracking bound on the reference (rad) at rtol 1e-10.
const TRACK_TOL: f64 = 1e-6;

fn ct_setup(initial: InitialCondition, first_side: Side, steps: usize) -> Setup {
    let mut s = Setup::paper(ControllerCase::ComputedTorque);
    s.unmodeled = UnmodeledSpec::default();
    s.noise = None;
    s.gait.first_side = first_side;
    s.simulation.steps = steps;
    s.simulation.initial = initial;
    s.simulation.integrator = IntegratorChoice::Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
    };
    s
}

fn row_error(r: &SimulationResult, i: usize) -> f64 {
    max_abs_diff(
        &r.q[i * NDOF..(i + 1) * NDOF],
        &r.q_des[i * NDOF..(i + 1) * NDOF],
    )
}

/// max |q − q_d| over the rows of each step (index k−1), impact rows included.
fn error_per_step(r: &SimulationResult) -> Vec<f64> {
    let n = r.steps.len() + 1;
    let mut e = vec![0.0_f64; n];
    for (i, &k) in r.step.iter().enumerate() {
        e[k - 1] = e[k - 1].max(row_error(r, i));
    }
    e
}

fn check_impacts(r: &SimulationResult) -> (f64, f64, f64) {
    let mut min_fz = f64::INFINITY;
    let mut min_lift = f64::INFINITY;
    let mut max_vz = f64::NEG_INFINITY;
    for s in &r.steps {
        min_fz = min_fz.min(s.impulse[2]);
        min_lift = min_lift.min(s.old_foot_vertical_velocity);
        max_vz = max_vz.max(s.touchdown_velocity[2]);
        assert!(
            s.impulse[2] > 0.0,
            "step {}: F_z = {}",
            s.index,
            s.impulse[2]
        );
        assert!(
            s.old_foot_vertical_velocity >= 0.0,
            "step {}: old foot v_z = {}",
            s.index,
            s.old_foot_vertical_velocity
        );
        assert!(
            s.touchdown_velocity[2] < 0.0,
            "step {}: touchdown v_z = {}",
            s.index,
            s.touchdown_velocity[2]
        );
    }
    (min_fz, min_lift, max_vz)
}

fn worst_timing(r: &SimulationResult, from_step: usize) -> f64 {
    r.steps
        .iter()
        .filter(|s| s.index >= from_step)
        .map(|s| ((s.end - s.planned_end).abs()).max((s.end - s.start - PERIOD).abs()) / PERIOD)
        .fold(0.0, f64::max)
}

#[test]
fn on_reference_walk_4_steps() {
    on_reference_walk(4, 3);
}

/// The full 20 steps (≈ 1 min in debug; run with `--ignored`, or in release).
#[test]
#[ignore = "slow in debug: run with --release -- --ignored"]
fn on_reference_walk_20_steps() {
    on_reference_walk(STEPS, 11);
}

fn on_reference_walk(steps: usize, k: usize) {
    let r = ct_setup(InitialCondition::on_reference(0.0), Side::Left, steps)
        .run()
        .expect("valid setup");
    assert_eq!(r.outcome.name(), "completed", "{:?}", r.outcome);
    assert_eq!(r.steps.len(), steps);
    let e_max = (0..r.t.len()).map(|i| row_error(&r, i)).fold(0.0, f64::max);
    let timing = worst_timing(&r, 1);
    let (fz, lift, vz) = check_impacts(&r);
    println!(
        "on reference, {steps} steps: max |q − q_d| = {e_max:.3e} rad (bound {TRACK_TOL:e}); worst step-time deviation {:.3e} % of T_s; min F_z {fz:.4} N·s, min old-foot v_z {lift:.4} m/s, max touchdown v_z {vz:.4} m/s; {} rhs evals",
        timing * 100.0,
        r.stats.rhs_evals
    );
    assert!(e_max <= TRACK_TOL, "tracking error {e_max:.3e}");
    assert!(
        timing <= 0.01,
        "step times off plan by {:.3} %",
        timing * 100.0
    );

    // symmetry: step k (left) vs the mirror of step k + 1 (right) on the same phase grid
    let (sk, sk1) = (&r.steps[k - 1], &r.steps[k]);
    assert_eq!((sk.side, sk1.side), (Side::Left, Side::Right));
    let rows_of = |step: &biped_dyn::simulation::StepRecord| -> Vec<(i64, usize)> {
        r.t.iter()
            .enumerate()
            .filter(|(i, t)| {
                r.step[*i] == step.index && **t > step.start + 1e-9 && **t < step.end - 1e-9
            })
            .map(|(i, t)| (((t - step.planned_start) / 1e-3).round() as i64, i))
            .collect()
    };
    let (a, b) = (rows_of(sk), rows_of(sk1));
    let mut worst_q: f64 = 0.0;
    let mut worst_ref: f64 = 0.0;
    let mut compared = 0;
    for (n, i) in &a {
        if let Some((_, j)) = b.iter().find(|(m, _)| m == n) {
            let qa: [f64; NDOF] = r.q[i * NDOF..(i + 1) * NDOF].try_into().unwrap();
            let qb: [f64; NDOF] = r.q[j * NDOF..(j + 1) * NDOF].try_into().unwrap();
            let da: [f64; NDOF] = r.q_des[i * NDOF..(i + 1) * NDOF].try_into().unwrap();
            let db: [f64; NDOF] = r.q_des[j * NDOF..(j + 1) * NDOF].try_into().unwrap();
            worst_q = worst_q.max(max_abs_diff(&qa, &mirror(&qb)));
            worst_ref = worst_ref.max(max_abs_diff(&da, &mirror(&db)));
            compared += 1;
        }
    }
    // |q_k − D q_{k+1}| ≤ e_k + e_{k+1} + |q_d,k − D q_d,k+1| ≤ 2·e_max + (reference asymmetry)
    let sym_tol = 2.0 * e_max + worst_ref + 1e-12;
    println!(
        "mirror step {k} vs {}: {compared} phase samples, max |q_k − D q_(k+1)| = {worst_q:.3e} rad, reference asymmetry {worst_ref:.3e}, bound 2·e_max + ref = {sym_tol:.3e}",
        k + 1
    );
    assert!(compared >= 390, "only {compared} common phase samples");
    assert!(
        worst_ref <= 1e-12,
        "reference not mirror-symmetric: {worst_ref:.3e}"
    );
    assert!(
        worst_q <= sym_tol,
        "mirror asymmetry {worst_q:.3e} > {sym_tol:.3e}"
    );
}

#[test]
fn initial_error_3_steps_valid_and_mirrored() {
    initial_error_run(3);
}

/// The full 20 steps: convergence to the on-reference bound (slow in debug).
#[test]
#[ignore = "slow in debug: run with --release -- --ignored"]
fn initial_error_20_steps_converges_and_mirrors() {
    initial_error_run(STEPS);
}

fn initial_error_run(steps: usize) {
    let left = ct_setup(InitialCondition::default(), Side::Left, steps)
        .run()
        .expect("valid setup");
    assert_eq!(left.outcome.name(), "completed", "{:?}", left.outcome);
    let per_step = error_per_step(&left);
    let (fz, lift, vz) = check_impacts(&left);
    println!(
        "paper initial error: max |e| per step = {}",
        simulation_common::sci(&per_step)
    );
    let timing_all = worst_timing(&left, 1);
    let timing_late = worst_timing(&left, 4);
    println!(
        "step-time deviation: all steps {:.3} % of T_s, from step 4 {:.2e} %; min F_z {fz:.4}, min lift-off v_z {lift:.4}, max touchdown v_z {vz:.4}",
        timing_all * 100.0,
        timing_late * 100.0
    );
    if steps >= 10 {
        // measured contraction ≈ 0.39 per step (the impacts feed part of the pre-impact
        // error back): 0.2 rad → 1.4e-6 after 13 steps, below the bound from step 15 on
        let late = per_step[14..].iter().copied().fold(0.0, f64::max);
        println!("max |e| from step 15 on: {late:.3e} rad");
        assert!(late <= TRACK_TOL, "error from step 15 on: {late:.3e}");
        assert!(
            timing_late <= 0.01,
            "late step times off by {:.3} %",
            timing_late * 100.0
        );
    }

    // the mirrored run: right stance first, mirrored initial error
    let mut initial = InitialCondition::default();
    for i in 0..NDOF {
        initial.position_error[i] *= MIRROR_SIGNS[i];
        initial.velocity_error[i] *= MIRROR_SIGNS[i];
    }
    let right = ct_setup(initial, Side::Right, steps)
        .run()
        .expect("valid setup");
    assert_eq!(right.outcome.name(), "completed");
    let dt_steps = left
        .steps
        .iter()
        .zip(&right.steps)
        .map(|(a, b)| (a.end - b.end).abs())
        .fold(0.0, f64::max);
    assert_eq!(left.t.len(), right.t.len());
    let mut worst: f64 = 0.0;
    for i in 0..left.t.len() {
        let qa: [f64; NDOF] = left.q[i * NDOF..(i + 1) * NDOF].try_into().unwrap();
        let qb: [f64; NDOF] = right.q[i * NDOF..(i + 1) * NDOF].try_into().unwrap();
        worst = worst.max(max_abs_diff(&qa, &mirror(&qb)));
    }
    // both runs carry a global error ≲ 1e-9 at rtol 1e-10; the mirrored dynamics agree to round-off
    println!(
        "mirrored start: max |q_L − D q_R| over {} rows = {worst:.3e} rad, max |ΔT_k| = {dt_steps:.3e} s",
        left.t.len()
    );
    assert!(worst <= 1e-8, "mirror asymmetry {worst:.3e}");
    assert!(dt_steps <= 1e-9, "impact times differ by {dt_steps:.3e}");
}
