//! Touchdown location. The step ends where the swing-foot height z_sw(q) crosses zero moving
//! down (docs/model.md §2.1). The driver locates the crossing by Brent's method on the dense
//! output to 1e-12 s and recomputes the state there with one main-method step, so at the
//! recorded pre-impact state z_sw is zero to the interpolation error (≈ 1e-12 m at rtol
//! 1e-12) and ż_sw < 0. Independently of the event machinery, re-integrating the same phase
//! without any event to t_td − 1e-10 s and t_td + 1e-10 s must show the sign change
//! (z_sw > 0 before, < 0 after): the touchdown instant is located to better than 1e-10 s.
//! The guard is armed only after 0.2·T_s, so a run that starts at phase 0 with the swing foot
//! exactly on the ground (z_sw = 0) is not stopped at t = 0 and completes its steps.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

mod simulation_common;

use biped_dyn::gait::GaitOptions;
use biped_dyn::integrator::{IntegrateOptions, Outcome, integrate_until};
use biped_dyn::simulation::{
    ClosedLoop, ControllerCase, EstimatedImpactMap, InitialCondition, IntegratorChoice, Setup,
    UnmodeledSpec,
};
use biped_dyn::{NDOF, Side, mode_of};
use simulation_common::{dopri, paper_biped};

const DELTA: f64 = 1e-10;
const Z_TOL: f64 = 1e-11;

fn ct_setup(initial: InitialCondition, steps: usize, rtol: f64) -> Setup {
    let mut s = Setup::paper(ControllerCase::ComputedTorque);
    s.unmodeled = UnmodeledSpec::default();
    s.simulation.steps = steps;
    s.simulation.initial = initial;
    s.simulation.integrator = IntegratorChoice::Dopri5 {
        rtol,
        atol: rtol * 1e-2,
    };
    s
}

#[test]
fn touchdown_is_on_the_ground_and_bracketed_within_1e_10_s() {
    let setup = ct_setup(InitialCondition::default(), 2, 1e-12);
    let r = setup.run().expect("valid setup");
    assert_eq!(r.outcome.name(), "completed", "{:?}", r.outcome);

    // independent re-integration of both phases (computed torque has no controller state)
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    assert_eq!(controller.state_len(), 0);
    let mut gait = setup.build_gait().expect("gait");
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let t0 = setup.simulation.initial.start_phase * gait.period();
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t0, &mut q, &mut qd, &mut qdd).unwrap();
    let mut x: Vec<f64> = (0..NDOF)
        .map(|i| q[i] + setup.simulation.initial.position_error[i])
        .chain((0..NDOF).map(|i| qd[i] + setup.simulation.initial.velocity_error[i]))
        .collect();
    let mut t = t0;
    for s in &r.steps {
        let mut biped = paper_biped(s.side);
        let z = biped.swing_foot_position(&s.q_minus).unwrap().z;
        let zd = biped
            .swing_foot_velocity(&s.q_minus, &s.qd_minus)
            .unwrap()
            .z;
        controller.set_mode(mode_of(s.side)).unwrap();
        let mut z_at = |t_end: f64| {
            let mut cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
            let run = integrate_until(
                &mut cl,
                t,
                &x,
                t_end,
                &mut [],
                &IntegrateOptions::new(dopri(1e-12, 1e-14)),
            )
            .unwrap();
            match run.outcome {
                Outcome::Reached { x, .. } => biped.swing_foot_position(&x[..NDOF]).unwrap().z,
                other => panic!("re-integration failed: {other:?}"),
            }
        };
        let (z_before, z_after) = (z_at(s.end - DELTA), z_at(s.end + DELTA));
        println!(
            "step {} ({:?}): t_td = {:.12} s (planned {:.3}), z_sw(t_td) = {z:.3e} m, ż_sw = {zd:.4} m/s; re-integrated z_sw(t_td − 1e-10) = {z_before:.3e}, z_sw(t_td + 1e-10) = {z_after:.3e} (|ż|·1e-10 = {:.1e})",
            s.index,
            s.side,
            s.end,
            s.planned_end,
            zd.abs() * DELTA
        );
        assert!(z.abs() <= Z_TOL, "z_sw at touchdown {z:.3e} m");
        assert!(zd < 0.0, "ż_sw at touchdown {zd}");
        assert!(
            z_before > 0.0 && z_after < 0.0,
            "no sign change within ±1e-10 s: {z_before:.3e}, {z_after:.3e}"
        );
        // on to the next phase: the recorded post-impact state and the re-planned gait
        gait.on_impact(s.end, s.side, setup.robot.masses, &mut reset)
            .unwrap();
        x = s.q_plus.iter().chain(&s.qd_plus).copied().collect();
        t = s.end;
    }
    // the first step, started 0.2 rad off, is visibly not at the planned instant: the check
    // above is not the trivial one
    assert!((r.steps[0].end - 0.4).abs() > 1e-4);
}

#[test]
fn guard_is_not_fooled_by_the_foot_starting_on_the_ground() {
    let setup = ct_setup(InitialCondition::on_reference(0.0), 3, 1e-8);
    let mut biped = paper_biped(Side::Left);
    let gait = setup.build_gait().unwrap();
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(0.0, &mut q, &mut qd, &mut qdd).unwrap();
    let z0 = biped.swing_foot_position(&q).unwrap().z;
    let r = setup.run().expect("valid setup");
    let durations: Vec<f64> = r.steps.iter().map(|s| s.end - s.start).collect();
    println!(
        "start at phase 0: z_sw(0) = {z0:.3e} m, outcome {}, step durations {durations:.9?} s",
        r.outcome.name()
    );
    assert!(
        z0.abs() < 1e-12,
        "the swing foot should start on the ground"
    );
    assert_eq!(r.outcome.name(), "completed", "{:?}", r.outcome);
    assert_eq!(r.steps.len(), 3);
    for d in &durations {
        assert!((d - 0.4).abs() <= 0.004, "step lasted {d} s");
    }

    // the arming window is what makes this work: armed from t = 0 the same run is stopped at
    // once (touchdown at the start, or a spurious crossing just after lift-off)
    let mut unarmed = setup.clone();
    unarmed.gait.options = GaitOptions {
        guard_arm_fraction: 0.0,
        ..unarmed.gait.options
    };
    let r0 = unarmed.run().expect("valid setup");
    let first = r0.steps.first().map(|s| s.end - s.start);
    println!(
        "same run with the guard armed at t = 0: outcome {}, first step duration {first:?}",
        r0.outcome.name()
    );
}
