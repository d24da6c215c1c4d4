//! The rapier contact plant walks through biped-dyn's hybrid loop (`run_hybrid`), not a step
//! sequence of its own: the loop's observer sees the eq. (13) reset, the phase, the touchdown
//! and the impact; the setup's recording period and sensor noise apply; and the settings the
//! contact plant cannot honour are errors naming their key path.

use biped_dyn::simulation::{
    ControlTiming, ControllerCase, IntegratorChoice, LoopObserver, NoiseSpec, Outcome, Setup,
    SimulationSetupError,
};
use rapier_plant::{
    ContactOptions, WalkError, WalkOptions, walk_on_rapier, walk_on_rapier_observed,
};

const DT: f64 = 2e-5;

fn options() -> WalkOptions {
    WalkOptions {
        contact: ContactOptions {
            dt: DT,
            ..ContactOptions::default()
        },
        ..WalkOptions::default()
    }
}

#[derive(Default)]
struct Sequence(Vec<(&'static str, usize)>);

impl LoopObserver for Sequence {
    fn controller_reset(&mut self, step: usize, _t: f64) {
        self.0.push(("reset", step));
    }
    fn phase_started(&mut self, step: usize, _t: f64) {
        self.0.push(("phase", step));
    }
    fn touchdown(&mut self, step: usize, _t: f64) {
        self.0.push(("touchdown", step));
    }
    fn impact(&mut self, step: usize, _t: f64) {
        self.0.push(("impact", step));
    }
}

/// One step with sensor noise and a 2 ms recording period, observed.
#[test]
fn one_step_through_the_hybrid_loop() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    setup.simulation.record_period = 2e-3;
    setup.noise = Some(NoiseSpec {
        seed: 7,
        period: 1e-3,
        sigma_q: 1e-4,
        sigma_qd: 1e-3,
        ..NoiseSpec::default()
    });
    let mut sequence = Sequence::default();
    let walk = walk_on_rapier_observed(&setup, &options(), &mut sequence).expect("setup builds");
    assert!(
        matches!(walk.result.outcome, Outcome::Completed),
        "outcome {:?}",
        walk.result.outcome
    );
    assert_eq!(
        sequence.0,
        vec![
            ("reset", 1),
            ("phase", 1),
            ("touchdown", 1),
            ("impact", 1),
            ("reset", 2)
        ]
    );
    let r = &walk.result;
    let rec = &r.steps[0];
    // both rows of the impact instant, then rows of step 2 during the impulse window
    let at_impact: Vec<usize> = (0..r.t.len()).filter(|&i| r.t[i] == rec.end).collect();
    assert_eq!(at_impact.len(), 2);
    assert_eq!((r.step[at_impact[0]], r.step[at_impact[1]]), (1, 2));
    // the grid rows of step 1 are 2 ms apart (to the rapier step nearest each grid time)
    let grid: Vec<f64> = (0..r.t.len())
        .filter(|&i| r.step[i] == 1)
        .map(|i| r.t[i])
        .collect();
    let inner = &grid[1..grid.len() - 1];
    for w in inner.windows(2) {
        assert!((w[1] - w[0] - 2e-3).abs() <= DT, "{w:?}");
    }
}

fn unsupported(setup: &Setup) -> &'static str {
    match walk_on_rapier(setup, &options()) {
        Err(WalkError::Simulation(SimulationSetupError::Unsupported { key, .. })) => key,
        other => panic!(
            "expected an unsupported setting, got {:?}",
            other.map(|w| w.result.outcome)
        ),
    }
}

#[test]
fn settings_the_contact_plant_cannot_honour_are_errors() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.integrator = IntegratorChoice::Rk4 { dt: 1e-4 };
    assert_eq!(unsupported(&setup), "simulation.integrator");
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.timing = ControlTiming::zoh(1.5 * DT);
    assert_eq!(unsupported(&setup), "simulation.timing.control_period");
    let message = walk_on_rapier(&setup, &options())
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        message.starts_with("simulation.timing.control_period: "),
        "{message}"
    );
}
