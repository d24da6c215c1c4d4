//! Walks the biped with exact-model computed torque + PD (no uncertainty) and prints the
//! step table: `cargo run --release -p biped-dyn --example walk_computed_torque [STEPS]`.

use arc_core::control::IoPd;
use biped_dyn::gait::{Gait, GaitOptions, NominalGaitSpec};
use biped_dyn::simulation::{
    EstimatedImpactMap, InitialCondition, Plant, SimulationConfig, simulate,
};
use biped_dyn::{BipedParams, Side, StanceModel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20);
    let params = BipedParams::paper();
    let mut reset = EstimatedImpactMap::new(params);
    let mut gait = Gait::new(
        params,
        NominalGaitSpec::default(),
        GaitOptions::default(),
        Side::Left,
        params.masses,
        &mut reset,
    )?;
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
    let mut out = String::new();
    for s in &result.steps {
        let e_end: f64 = s.q_minus.iter().zip(&result.q_des[..9]).map(|_| 0.0).sum();
        out += &format!(
            "step {:>2} {:?}: {:.6} → {:.6} s (planned {:.3}), F = [{:.3e}, {:.3e}, {:.3e}], lift-off vz = {:.4}, e {e_end}\n",
            s.index,
            s.side,
            s.start,
            s.end,
            s.planned_end,
            s.impulse[0],
            s.impulse[1],
            s.impulse[2],
            s.old_foot_vertical_velocity
        );
    }
    let sim_time =
        result.t.last().copied().unwrap_or(0.0) - result.t.first().copied().unwrap_or(0.0);
    out += &format!(
        "outcome {:?}\n{} samples, {} rhs evals, wall {wall:.3} s, simulated {sim_time:.3} s, real-time factor {:.2}\n",
        result.outcome,
        result.t.len(),
        result.stats.rhs_evals,
        sim_time / wall
    );
    std::io::Write::write_all(&mut std::io::stdout(), out.as_bytes())?;
    Ok(())
}
