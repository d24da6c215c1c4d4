//! The hybrid loop (`run_hybrid`) owns the step sequence, and what it records:
//! - `simulate` is the rigid plant walked by `run_hybrid`: an observer sees, in order, the
//!   eq. (13) reset, the phase, the touchdown and the impact of every step, and the run equals
//!   `simulate`'s to the last bit;
//! - every impact instant appears twice in the recorded arrays (pre-impact row of step k, then
//!   the post-impact row of step k + 1 at the same time, with the impact map's q⁺), so the
//!   per-step `error_jump` is read at the impact, not at the next 1 ms row;
//! - the per-step peak torque comes from every accepted integrator step, not the 1 ms rows:
//!   it matches the largest |u| of a 10 µs recording of the same run to 1 % (the recording
//!   grid does not change the integration), and in step 2 of the paper run exceeds the 1 ms
//!   grid rows' maximum by more than 0.5 N·m (15.1 N·m there, 15.9 N·m at the peak).
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

use biped_dyn::NDOF;
use biped_dyn::simulation::{
    ControllerCase, LoopObserver, RigidPlant, Setup, SimulationResult, run_hybrid, run_metrics,
    simulate,
};

/// Records the step sequence as (event, step) pairs.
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

fn paper_arc(steps: usize, record_period: f64) -> Setup {
    let mut s = Setup::paper(ControllerCase::Arc);
    s.simulation.steps = steps;
    s.simulation.record_period = record_period;
    s
}

fn observed(setup: &Setup) -> (SimulationResult, Sequence) {
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    let mut gait = setup.build_gait().expect("gait");
    let mut reset = biped_dyn::simulation::EstimatedImpactMap::new(setup.robot);
    let mut sequence = Sequence::default();
    let result = run_hybrid(
        &mut RigidPlant::new(&mut plant),
        controller.as_mut(),
        &mut gait,
        &mut reset,
        &setup.simulation,
        &mut sequence,
    )
    .expect("valid setup");
    (result, sequence)
}

#[test]
fn simulate_is_the_rigid_plant_through_the_one_loop() {
    let setup = paper_arc(2, 1e-3);
    let (result, sequence) = observed(&setup);
    let expected: Vec<(&str, usize)> = vec![
        ("reset", 1),
        ("phase", 1),
        ("touchdown", 1),
        ("impact", 1),
        ("reset", 2),
        ("phase", 2),
        ("touchdown", 2),
        ("impact", 2),
        ("reset", 3),
    ];
    assert_eq!(sequence.0, expected);
    assert_eq!(result.outcome.name(), "completed");
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    let mut gait = setup.build_gait().expect("gait");
    let mut reset = biped_dyn::simulation::EstimatedImpactMap::new(setup.robot);
    let direct = simulate(
        &mut plant,
        controller.as_mut(),
        &mut gait,
        &mut reset,
        &setup.simulation,
    )
    .expect("valid setup");
    assert_eq!(direct, result);
    assert_eq!(setup.run().expect("valid setup"), result);
}

#[test]
fn every_impact_has_its_post_impact_row() {
    let setup = paper_arc(3, 1e-3);
    let r = setup.run().expect("valid setup");
    assert_eq!(r.steps.len(), 3);
    for rec in &r.steps {
        let pre: Vec<usize> = (0..r.t.len())
            .filter(|&i| r.t[i] == rec.end && r.step[i] == rec.index)
            .collect();
        let post: Vec<usize> = (0..r.t.len())
            .filter(|&i| r.t[i] == rec.end && r.step[i] == rec.index + 1)
            .collect();
        assert_eq!(pre.len(), 1, "step {}: one pre-impact row", rec.index);
        assert_eq!(
            post,
            vec![pre[0] + 1],
            "step {}: the post-impact row follows",
            rec.index
        );
        let row = |v: &[f64], i: usize| v[i * NDOF..(i + 1) * NDOF].to_vec();
        assert_eq!(row(&r.q, pre[0]), rec.q_minus.to_vec());
        assert_eq!(row(&r.q, post[0]), rec.q_plus.to_vec());
        assert_eq!(row(&r.qd, post[0]), rec.qd_plus.to_vec());
    }
    // the per-step error jump is read at the impact: ‖q⁺ − q_d(T⁺)‖ of the post-impact row
    let m = run_metrics(&r, setup.robot.masses);
    for (s, rec) in m.steps.iter().zip(&r.steps) {
        let post = (0..r.t.len())
            .find(|&i| r.t[i] == rec.end && r.step[i] == rec.index + 1)
            .expect("post-impact row");
        let e: f64 = (0..NDOF)
            .map(|j| (r.q[post * NDOF + j] - r.q_des[post * NDOF + j]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert_eq!(s.error_jump[1], e, "step {}", s.index);
    }
}

fn row_peak(r: &SimulationResult, step: usize) -> f64 {
    (0..r.t.len())
        .filter(|&i| r.step[i] == step)
        .flat_map(|i| r.u[i * NDOF..(i + 1) * NDOF].iter().map(|u| u.abs()))
        .fold(0.0, f64::max)
}

#[test]
fn per_step_peak_torque_comes_from_the_integrator_steps() {
    let coarse = paper_arc(2, 1e-3);
    let fine = paper_arc(2, 1e-5);
    let rc = coarse.run().expect("valid setup");
    let rf = fine.run().expect("valid setup");
    // the recording grid does not change the integration
    assert_eq!(rc.steps, rf.steps);
    let m = run_metrics(&rc, coarse.robot.masses);
    for s in &m.steps {
        let peak = s.u_peak.iter().copied().fold(0.0, f64::max);
        let (fine_rows, coarse_rows) = (row_peak(&rf, s.index), row_peak(&rc, s.index));
        println!(
            "step {}: peak {peak:.4} N·m (accepted steps), 10 µs rows {fine_rows:.4}, 1 ms rows \
             {coarse_rows:.4}",
            s.index
        );
        assert!(peak >= coarse_rows, "step {}: below its own rows", s.index);
        assert!(
            (peak - fine_rows).abs() <= 0.01 * fine_rows,
            "step {}: {peak} against the 10 µs recording's {fine_rows}",
            s.index
        );
    }
    // step 2 of the paper run: its 1 ms grid rows (impact rows left out) miss the peak
    let impacts: Vec<f64> = rc.steps.iter().map(|s| s.end).collect();
    let grid_peak2 = (0..rc.t.len())
        .filter(|&i| rc.step[i] == 2 && !impacts.contains(&rc.t[i]))
        .flat_map(|i| rc.u[i * NDOF..(i + 1) * NDOF].iter().map(|u| u.abs()))
        .fold(0.0, f64::max);
    let peak2 = m.steps[1].u_peak.iter().copied().fold(0.0, f64::max);
    println!("step 2: 1 ms grid rows {grid_peak2:.4} N·m");
    assert!(peak2 > grid_peak2 + 0.5, "step 2: {peak2} vs {grid_peak2}");
    let run_peak = m.u_peak.iter().copied().fold(0.0, f64::max);
    let steps_peak = m.steps.iter().flat_map(|s| s.u_peak).fold(0.0, f64::max);
    assert!(run_peak >= steps_peak);
}
