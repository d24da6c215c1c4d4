//! Prints the per-call time of each biped dynamics operation as JSON (ns per call, the median
//! over repeated batches of calls on 256 fixed states). Run in release:
//! `cargo run --release -p biped-dyn --example dynamics_timings [batches calls]`.
//! For repeatable instruction counts run it under callgrind with small counts (e.g. `1 1000`)
//! and read the inclusive cost of each operation's function.

use std::hint::black_box;
use std::time::Instant;

use biped_dyn::timing::{BenchBuffers, OPERATIONS, bench_states, run_operation};
use biped_dyn::{Biped, BipedParams, Side};

const DEFAULT_BATCHES: usize = 101;
const DEFAULT_CALLS_PER_BATCH: usize = 2048;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>());
    let batches = args.next().transpose()?.unwrap_or(DEFAULT_BATCHES).max(1);
    let calls = args
        .next()
        .transpose()?
        .unwrap_or(DEFAULT_CALLS_PER_BATCH)
        .max(1);
    let mut biped = Biped::new(BipedParams::paper(), Side::Left)?;
    let states = bench_states(256);
    let mut out = BenchBuffers::default();
    let mut entries = Vec::new();
    for (op, name) in OPERATIONS.iter().enumerate() {
        let mut per_call = Vec::with_capacity(batches);
        for batch in 0..=batches {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..calls {
                acc += run_operation(
                    op,
                    &mut biped,
                    black_box(&states[k % states.len()]),
                    &mut out,
                );
            }
            black_box(acc);
            if batch > 0 {
                per_call.push(start.elapsed().as_nanos() as f64 / calls as f64);
            }
        }
        per_call.sort_by(f64::total_cmp);
        entries.push(format!(
            "    \"{name}\": {:.1}",
            per_call[per_call.len() / 2]
        ));
    }
    let json = format!(
        "{{\n  \"unit\": \"ns per call (median of {batches} batches of {calls})\",\n  \"timings\": {{\n{}\n  }}\n}}",
        entries.join(",\n")
    );
    std::io::Write::write_all(&mut std::io::stdout(), json.as_bytes())?;
    std::io::Write::write_all(&mut std::io::stdout(), b"\n")?;
    Ok(())
}
