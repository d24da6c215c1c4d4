//! Runs the exact-model computed-torque walk of `walk_computed_torque` (20 steps from the
//! reference at phase 0, DOPRI5 rtol 1e-8, atol 1e-10) and prints, as JSON, what a peer
//! implementation needs to simulate the same thing: the gait's period, guard arming and phase
//! range, the Bezier coefficients α_{k,0..M} of every step (re-planned at the actual impacts,
//! as the simulation does), and arcbiped's impact times and wall time.
//! `cargo run --release -p biped-dyn --example dump_gait [STEPS]` (used by bench/peer_walk.py).

use arc_core::control::IoPd;
use biped_dyn::gait::{Gait, GaitOptions, NominalGaitSpec};
use biped_dyn::simulation::{
    EstimatedImpactMap, InitialCondition, Plant, SimulationConfig, simulate,
};
use biped_dyn::{BipedParams, Side, StanceModel};

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(", "))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20);
    let params = BipedParams::paper();
    let options = GaitOptions::default();
    let new_gait = |reset: &mut EstimatedImpactMap| {
        Gait::new(
            params,
            NominalGaitSpec::default(),
            options,
            Side::Left,
            params.masses,
            reset,
        )
    };
    let mut reset = EstimatedImpactMap::new(params);
    let mut gait = new_gait(&mut reset)?;
    let mut plant = Plant::new(params, None, None)?;
    let mut controller =
        IoPd::with_default_gains(StanceModel::new(params, Side::Left)?, &params.masses)?;
    let config = SimulationConfig {
        steps,
        initial: InitialCondition::on_reference(0.0),
        ..SimulationConfig::default()
    };
    let start = std::time::Instant::now();
    let result = simulate(&mut plant, &mut controller, &mut gait, &mut reset, &config)?;
    let wall = start.elapsed().as_secs_f64();
    // the coefficients of every step, re-planned at the actual impacts
    let mut gait = new_gait(&mut reset)?;
    let mut coeffs = Vec::new();
    for s in &result.steps {
        let rows: Vec<String> = gait.coefficients().iter().map(|c| list(c)).collect();
        coeffs.push(format!(
            "{{\"side\": \"{}\", \"alpha\": [{}]}}",
            gait.side().name(),
            rows.join(", ")
        ));
        gait.on_impact(s.end, s.side, params.masses, &mut reset)?;
    }
    let ends: Vec<f64> = result.steps.iter().map(|s| s.end).collect();
    let sim_time = result.t.last().copied().unwrap_or(0.0);
    let out = format!(
        "{{\"period\": {:e}, \"guard_arm_fraction\": {:e}, \"phase_max\": {:e}, \"kp\": 100.0, \"kd\": 20.0, \"steps\": [{}], \"arcbiped\": {{\"outcome\": \"{}\", \"step_ends\": {}, \"wall\": {wall:e}, \"simulated\": {sim_time:e}, \"rhs_evals\": {}, \"integrator\": \"{}\"}}}}\n",
        gait.period(),
        options.guard_arm_fraction,
        options.phase_range.max,
        coeffs.join(", "),
        result.outcome.name(),
        list(&ends),
        result.stats.rhs_evals,
        result.integrator
    );
    std::io::Write::write_all(&mut std::io::stdout(), out.as_bytes())?;
    Ok(())
}
