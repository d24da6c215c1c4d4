//! Prints the wall time of one right-hand-side evaluation of the paper's ARC closed loop as JSON
//! (ns per evaluation, the median over batches of calls on 64 fixed states,
//! `biped_dyn::closed_loop_timing`). Run in release:
//! `cargo run --release -p biped-dyn --example closed_loop_rhs_timing [batches calls]`.
//! For repeatable instruction counts run it under callgrind with small counts (e.g. `1 1000`)
//! and divide the inclusive cost of `ClosedLoop::rhs` by its call count. `--derivatives` prints
//! the right-hand side at every state instead (17 significant digits), for comparing builds.
//! `--runs REPEATS` instead times the whole 3-step paper ARC run with DOPRI5 and RADAU5 (rtol
//! 1e-8, atol 1e-10; median wall of REPEATS runs) and prints each run's rhs evaluations and end
//! times.

use std::time::Instant;

use biped_dyn::closed_loop_timing::PaperClosedLoop;
use biped_dyn::simulation::{ControllerCase, IntegratorChoice, Setup};

const STATES: usize = 64;
const DEFAULT_BATCHES: usize = 51;
const DEFAULT_CALLS_PER_BATCH: usize = 4096;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut bench = PaperClosedLoop::new(STATES)?;
    if args.first().is_some_and(|a| a == "--derivatives") {
        let mut out = String::new();
        for v in bench.derivatives()? {
            out += &format!("{v:.16e}\n");
        }
        std::io::Write::write_all(&mut std::io::stdout(), out.as_bytes())?;
        return Ok(());
    }
    if args.first().is_some_and(|a| a == "--runs") {
        let repeats = args
            .get(1)
            .map(|a| a.parse::<usize>())
            .transpose()?
            .unwrap_or(3);
        return time_runs(repeats.max(1));
    }
    let mut numbers = args.iter().map(|a| a.parse::<usize>());
    let batches = numbers
        .next()
        .transpose()?
        .unwrap_or(DEFAULT_BATCHES)
        .max(1);
    let calls = numbers
        .next()
        .transpose()?
        .unwrap_or(DEFAULT_CALLS_PER_BATCH)
        .max(1);
    let mut per_call = Vec::with_capacity(batches);
    let mut acc = 0.0;
    for batch in 0..=batches {
        let start = Instant::now();
        acc += bench.evaluate(calls)?;
        if batch > 0 {
            per_call.push(start.elapsed().as_nanos() as f64 / calls as f64);
        }
    }
    per_call.sort_by(f64::total_cmp);
    let json = format!(
        "{{\n  \"unit\": \"ns per rhs evaluation (median of {batches} batches of {calls})\",\n  \
         \"closed_loop_rhs\": {:.1},\n  \"checksum\": {acc:.6e}\n}}\n",
        per_call[per_call.len() / 2]
    );
    std::io::Write::write_all(&mut std::io::stdout(), json.as_bytes())?;
    Ok(())
}

/// The 3-step paper ARC run with each integrator: median wall over `repeats` runs, rhs
/// evaluations, step end times.
fn time_runs(repeats: usize) -> Result<(), Box<dyn std::error::Error>> {
    let (rtol, atol) = (1e-8, 1e-10);
    for (name, integrator) in [
        ("DOPRI5", IntegratorChoice::Dopri5 { rtol, atol }),
        ("RADAU5", IntegratorChoice::Radau5 { rtol, atol }),
    ] {
        let mut setup = Setup::paper(ControllerCase::Arc);
        setup.simulation.steps = 3;
        setup.simulation.integrator = integrator;
        let mut walls = Vec::with_capacity(repeats);
        let mut result = None;
        for _ in 0..repeats {
            let start = Instant::now();
            let r = setup.run()?;
            walls.push(start.elapsed().as_secs_f64());
            result = Some(r);
        }
        walls.sort_by(f64::total_cmp);
        let r = result.ok_or("no run")?;
        let ends: Vec<String> = r.steps.iter().map(|s| format!("{:.15}", s.end)).collect();
        let line = format!(
            "{name} rtol {rtol:e}: wall {:.3} s (median of {repeats}), {} rhs evals, {:.0} ns per rhs, step ends [{}]\n",
            walls[walls.len() / 2],
            r.stats.rhs_evals,
            walls[walls.len() / 2] * 1e9 / r.stats.rhs_evals as f64,
            ends.join(", ")
        );
        std::io::Write::write_all(&mut std::io::stdout(), line.as_bytes())?;
    }
    Ok(())
}
