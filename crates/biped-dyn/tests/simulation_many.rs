//! Many runs in parallel give exactly the summaries of the same runs one by one (the runs are
//! deterministic, so parallelism and order cannot change a bit), in input order; an invalid
//! setup is caught up front with its index; a gait that cannot be planned is a model-failure
//! row, not an aborted batch.

use biped_dyn::simulation::{
    ControllerCase, InitialCondition, Setup, UnmodeledSpec, run_many, run_summary, validate_all,
};

fn quick(case: ControllerCase, error: f64) -> Setup {
    let mut s = Setup::paper(case);
    s.unmodeled = UnmodeledSpec::default();
    s.simulation.steps = 1;
    s.simulation.initial = InitialCondition {
        start_phase: 0.15,
        position_error: [error; 9],
        velocity_error: [0.0; 9],
    };
    s
}

#[test]
fn parallel_summaries_equal_sequential_ones() {
    let setups: Vec<Setup> = [0.0, 0.01, 0.02, 0.03]
        .iter()
        .map(|&e| quick(ControllerCase::ComputedTorque, e))
        .collect();
    let parallel = run_many(&setups);
    for (i, s) in setups.iter().enumerate() {
        let single = run_summary(s);
        // Debug prints every f64 in its shortest round-trip form, so equal text is equal bits
        // (and NaN, for "no failure time", compares equal to itself here)
        assert_eq!(
            format!("{:?}", parallel[i]),
            format!("{single:?}"),
            "run {i} differs between the batch and a single call"
        );
        assert_eq!(
            single.metrics.outcome, "completed",
            "run {i}: {}",
            single.message
        );
    }
    // different inputs give different metrics (the comparison above is not vacuous)
    assert_ne!(
        parallel[0].metrics.steps[0].rms_error,
        parallel[3].metrics.steps[0].rms_error
    );
}

#[test]
fn invalid_setups_are_named_and_unplannable_gaits_are_rows() {
    let mut bad = quick(ControllerCase::Arc, 0.0);
    bad.controller.gains.phi = -1.0;
    let setups = vec![quick(ControllerCase::Arc, 0.0), bad];
    let (index, err) = validate_all(&setups).expect_err("negative phi");
    assert_eq!(index, 1);
    assert!(err.to_string().contains("phi"), "{err}");
    let mut unreachable = quick(ControllerCase::ComputedTorque, 0.0);
    unreachable.gait.spec.pelvis_height = 0.52; // the leg is 0.50 m long
    let summary = run_summary(&unreachable);
    assert_eq!(summary.metrics.outcome, "model_failure");
    assert!(summary.message.contains("gait"), "{}", summary.message);
}
