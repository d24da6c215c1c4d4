//! Walks the biped with the paper's ARC law and setup (docs/model.md §4.2, baseline f̃) and prints
//! the step table: `cargo run --release -p biped-dyn --example walk_arc [STEPS] [RTOL] [CONTROL_PERIOD]`
//! (a control period in seconds selects sampled-data control with a zero-order hold).

use arc_core::control::AdaptiveRobustControl;
use arc_core::control::uncertainty::BaselineUnmodeled;
use biped_dyn::gait::{Gait, GaitOptions, NominalGaitSpec};
use biped_dyn::simulation::{
    ControlTiming, EstimatedImpactMap, IntegratorChoice, Plant, SimulationConfig, simulate,
};
use biped_dyn::{BipedParams, NDOF, Side, StanceModel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let steps = args.next().map(|s| s.parse()).transpose()?.unwrap_or(3);
    let rtol: f64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1e-8);
    let timing = match args.next().map(|s| s.parse::<f64>()).transpose()? {
        Some(period) => ControlTiming::zoh(period),
        None => ControlTiming::Continuous,
    };
    let params = BipedParams::paper();
    let gains = biped_dyn::simulation::paper::paper_gains();
    let mut reset = EstimatedImpactMap::new(params);
    let mut gait = Gait::new(
        params,
        NominalGaitSpec::default(),
        GaitOptions::default(),
        Side::Left,
        [2.7, 2.1, 10.8],
        &mut reset,
    )?;
    let mut plant = Plant::new(params, Some(Box::new(BaselineUnmodeled::paper(NDOF))), None)?;
    let mut controller = AdaptiveRobustControl::new(StanceModel::new(params, Side::Left)?, &gains)?;
    let config = SimulationConfig {
        steps,
        timing,
        integrator: IntegratorChoice::Dopri5 {
            rtol,
            atol: rtol * 1e-2,
        },
        ..SimulationConfig::default()
    };
    let start = std::time::Instant::now();
    let result = simulate(&mut plant, &mut controller, &mut gait, &mut reset, &config)?;
    let wall = start.elapsed().as_secs_f64();
    let mut out = String::new();
    for s in &result.steps {
        out += &format!(
            "step {:>2} {:?}: {:.6} → {:.6} s (planned {:.3}), Fz = {:.3e}, lift-off vz = {:.4}, beta_hat = {:?}\n",
            s.index,
            s.side,
            s.start,
            s.end,
            s.planned_end,
            s.impulse[2],
            s.old_foot_vertical_velocity,
            s.beta_hat
        );
    }
    let rows = result.t.len();
    let e_last: f64 = (0..NDOF)
        .map(|i| (result.q[(rows - 1) * NDOF + i] - result.q_des[(rows - 1) * NDOF + i]).abs())
        .fold(0.0, f64::max);
    let u_peak = result.u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let sim_time = result.t[rows - 1] - result.t[0];
    out += &format!(
        "outcome {:?}\n|e|_inf at end {e_last:.3e} rad, |u| peak {u_peak:.1} N·m\n{} samples, {} rhs evals ({} accepted, {} rejected), wall {wall:.2} s, simulated {sim_time:.3} s, RTF {:.3}\n",
        result.outcome,
        rows,
        result.stats.rhs_evals,
        result.stats.accepted,
        result.stats.rejected,
        sim_time / wall
    );
    std::io::Write::write_all(&mut std::io::stdout(), out.as_bytes())?;
    Ok(())
}
