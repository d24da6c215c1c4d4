//! Failures are outcomes, not panics. A physical failure ends the run with
//! `Outcome::Failed(SimulationFailure { kind, t, step, q, qd, message })` and keeps what was
//! recorded up to it; only an invalid configuration is an error (`SimulationSetupError`),
//! raised before anything is simulated. Each crafted setup below must end with its own
//! `FailureKind`, at a plausible time, in step 1, with a finite state and a message:
//! (a) a passive robot (zero torque) collapses → `Fell` (and, with the default limits, its
//! swing foot lands far too early → `StepTooShort`); (b) the swing foot is driven into
//! the ground before the touchdown guard is armed → `Scuffed`; (c) the swing foot is held
//! up so it never comes down before the end of the allowed phase range → `StepTooLong`;
//! (d) fixed-step RK4 with a huge step on the stiff ARC law blows up → `Diverged`;
//! (e) a negative rtol → `SimulationSetupError::Setting` naming `simulation.integrator.rtol`.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

mod simulation_common;

use arc_core::control::{ControlError, Controller, ReferenceSample};
use biped_dyn::simulation::{
    ControllerCase, EstimatedImpactMap, FailureKind, FailureLimits, InitialCondition,
    IntegratorChoice, Outcome, Plant, Setup, SetupError, SimulationConfig, SimulationFailure,
    SimulationResult, SimulationSetupError, UnmodeledSpec, simulate,
};
use biped_dyn::{NDOF, Side};
use simulation_common::{ConstantTorque, paper_biped};

fn ct_setup() -> Setup {
    let mut s = Setup::paper(ControllerCase::ComputedTorque);
    s.unmodeled = UnmodeledSpec::default();
    s.simulation.steps = 1;
    s
}

fn expect_failure(
    r: &SimulationResult,
    kind: FailureKind,
    t_range: (f64, f64),
) -> SimulationFailure {
    let Outcome::Failed(f) = &r.outcome else {
        panic!("expected {kind:?}, the run completed");
    };
    println!(
        "{:?}: t = {:.6} s, step {}, |q|_inf = {:.3}, message \"{}\"",
        f.kind,
        f.t,
        f.step,
        f.q.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        f.message
    );
    assert_eq!(f.kind, kind, "message: {}", f.message);
    assert!(f.t >= t_range.0 && f.t <= t_range.1, "t = {}", f.t);
    assert_eq!(f.step, 1);
    assert!(f.q.iter().chain(&f.qd).all(|v| v.is_finite()) || kind == FailureKind::Diverged);
    assert!(!f.message.is_empty());
    // what was recorded before the failure is kept
    assert!(!r.t.is_empty() && *r.t.last().unwrap() <= f.t + 1e-12);
    f.clone()
}

fn passive_run(limits: FailureLimits, arm: f64) -> SimulationResult {
    let mut setup = ct_setup();
    setup.gait.options.guard_arm_fraction = arm;
    let mut plant = setup.build_plant().unwrap();
    let mut gait = setup.build_gait().unwrap();
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let config = SimulationConfig {
        steps: 1,
        initial: InitialCondition::on_reference(0.15),
        limits,
        ..SimulationConfig::default()
    };
    simulate(
        &mut plant,
        &mut ConstantTorque::zero(),
        &mut gait,
        &mut reset,
        &config,
    )
    .expect("valid config")
}

#[test]
fn passive_robot_falls() {
    // zero torque; the swing foot may sink through the ground (scuff guard off, touchdown
    // armed late), so the collapse is seen by the fall guard
    let limits = FailureLimits {
        scuff_depth: 1.0,
        ..FailureLimits::default()
    };
    let r = passive_run(limits, 0.9);
    let f = expect_failure(&r, FailureKind::Fell, (0.06, 0.36));
    let hip = paper_biped(Side::Left)
        .point_position(
            &f.q,
            biped_dyn::model::body::TRUNK,
            &nalgebra::Vector3::zeros(),
        )
        .unwrap()
        .z;
    println!("stance hip at the failure: {hip:.9} m (limit 0.30)");
    assert!((hip - 0.30).abs() < 1e-6);
}

#[test]
fn passive_robot_with_default_limits_lands_too_early() {
    // zero torque, default limits: the collapsing swing foot hits the ground at t ≈ 0.15 s,
    // after 0.09 s of a planned 0.34 s remainder of step 1. (Before the fix in run.rs step 1
    // was exempt from this check and the run ended as a confusing ModelFailure: the next
    // step's reference evaluated at phase −0.62.)
    let r = passive_run(FailureLimits::default(), 0.2);
    let f = expect_failure(&r, FailureKind::StepTooShort, (0.08, 0.06 + 0.5 * 0.34));
    assert!(f.message.contains("planned"));
}

#[test]
fn swing_foot_driven_into_the_ground_scuffs() {
    let mut setup = ct_setup();
    let gait = setup.build_gait().unwrap();
    let s0 = 0.02;
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(s0 * gait.period(), &mut q, &mut qd, &mut qdd)
        .unwrap();
    // a joint-rate error that moves the swing foot straight down at 0.5 m/s
    let mut biped = paper_biped(Side::Left);
    let mut jac = nalgebra::DMatrix::zeros(3, NDOF);
    biped.swing_foot_jacobian_into(&q, &mut jac).unwrap();
    let jz: Vec<f64> = (0..NDOF).map(|j| jac[(2, j)]).collect();
    let n2: f64 = jz.iter().map(|v| v * v).sum();
    let mut initial = InitialCondition::on_reference(s0);
    for j in 0..NDOF {
        initial.velocity_error[j] = -0.5 * jz[j] / n2;
    }
    setup.simulation.initial = initial;
    let r = setup.run().unwrap();
    let f = expect_failure(&r, FailureKind::Scuffed, (s0 * 0.4, gait.guard_arm_time()));
    let z = biped.swing_foot_position(&f.q).unwrap().z;
    println!("swing foot at the failure: {z:.6} m (scuff depth 0.005)");
    assert!((z + 0.005).abs() < 1e-6);
}

/// Computed torque that tracks the reference with the swing knee bent 0.6 rad further, so
/// the swing foot never comes down.
struct FootUp(Box<dyn Controller>);

impl Controller for FootUp {
    fn name(&self) -> &str {
        "foot up (test)"
    }
    fn ndof(&self) -> usize {
        NDOF
    }
    fn state_len(&self) -> usize {
        0
    }
    fn initial_state(&self, _state: &mut [f64]) {}
    fn torque(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        let mut q_d = [0.0; NDOF];
        q_d.copy_from_slice(reference.q);
        q_d[8] += 0.6;
        let shifted = ReferenceSample {
            q: &q_d,
            ..*reference
        };
        self.0.torque(t, q, qd, &shifted, state, u, state_dot)
    }
    fn reset_at_step_start(
        &mut self,
        _t: f64,
        _q: &[f64],
        _qd: &[f64],
        _reference: &ReferenceSample<'_>,
        _state: &mut [f64],
    ) -> Result<(), ControlError> {
        Ok(())
    }
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        self.0.set_mode(mode)
    }
    fn parameter_estimate(&self, _state: &[f64], _out: &mut [f64]) -> bool {
        false
    }
}

#[test]
fn swing_foot_held_up_makes_the_step_too_long() {
    let setup = ct_setup();
    let mut plant = setup.build_plant().unwrap();
    let mut gait = setup.build_gait().unwrap();
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let mut ctrl = FootUp(setup.build_controller().unwrap());
    let config = SimulationConfig {
        steps: 1,
        initial: InitialCondition::on_reference(0.15),
        ..SimulationConfig::default()
    };
    let r = simulate(&mut plant, &mut ctrl, &mut gait, &mut reset, &config).unwrap();
    let t_end = gait.options().phase_range.max * gait.period();
    let f = expect_failure(&r, FailureKind::StepTooLong, (t_end - 1e-12, t_end + 1e-12));
    assert!(f.message.contains("phase"));
}

#[test]
fn rk4_with_a_huge_step_on_arc_diverges() {
    // RK4 at dt = 1e-2 s on the stiff ARC law (h·λ ≈ 1e4): the state grows by orders of
    // magnitude per step. With the default limits the wild state trips the fall guard at once;
    // with the fall/scuff guards out of the way the blow-up itself must be reported as
    // Diverged (before the fix in run.rs it was a ModelFailure: "controller: invalid gain h_s
    // … inf" at |q| ≈ 6e21).
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    setup.simulation.integrator = IntegratorChoice::Rk4 { dt: 1e-2 };
    let r = setup.run().unwrap();
    expect_failure(&r, FailureKind::Fell, (0.06, 0.08));
    setup.simulation.limits.min_hip_height = -1e9;
    setup.simulation.limits.scuff_depth = 1e9;
    setup.gait.options.guard_arm_fraction = 0.99;
    let r = setup.run().unwrap();
    let f = expect_failure(&r, FailureKind::Diverged, (0.06, 0.5));
    let size = f.q.iter().chain(&f.qd).fold(0.0_f64, |m, v| m.max(v.abs()));
    println!("diverged state magnitude {size:.3e}");
    assert!(size > 1e6);
}

#[test]
fn negative_rtol_is_a_setup_error() {
    let mut setup = ct_setup();
    setup.simulation.integrator = IntegratorChoice::Dopri5 {
        rtol: -1e-8,
        atol: 1e-10,
    };
    let err = setup.run().expect_err("negative rtol must be refused");
    println!("Setup::run: {err}");
    assert!(matches!(
        err,
        SetupError::Simulation(SimulationSetupError::Setting(ref e)) if e.path == "simulation.integrator.rtol" && e.message.contains("-1e-8")
    ));
    // and the same through simulate() directly, before anything is integrated
    let mut plant = Plant::new(setup.robot, None, None).unwrap();
    let mut gait = setup.build_gait().unwrap();
    let mut reset = EstimatedImpactMap::new(setup.robot);
    let err = simulate(
        &mut plant,
        &mut ConstantTorque::zero(),
        &mut gait,
        &mut reset,
        &setup.simulation,
    )
    .expect_err("refused");
    println!("simulate: {err}");
    assert!(matches!(
        err,
        SimulationSetupError::Setting(ref e) if e.path == "simulation.integrator.rtol"
    ));
}
