//! Criterion benchmarks of the biped dynamics: RNEA, mass matrix, Coriolis matrix, Slotine–Li
//! torque, the 9×3 and the full 9×90 regressor, forward dynamics.

#![allow(
    missing_docs,
    reason = "criterion_group! generates an undocumented public function"
)]

use std::hint::black_box;

use biped_dyn::timing::{BenchBuffers, OPERATIONS, bench_states, run_operation};
use biped_dyn::{Biped, BipedParams, Side};
use criterion::{Criterion, criterion_group, criterion_main};

fn dynamics(c: &mut Criterion) {
    let mut biped = Biped::new(BipedParams::paper(), Side::Left).expect("paper biped");
    let states = bench_states(256);
    let mut out = BenchBuffers::default();
    let mut group = c.benchmark_group("biped");
    for (op, name) in OPERATIONS.iter().enumerate() {
        let mut k = 0;
        group.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                run_operation(op, &mut biped, black_box(&states[k]), &mut out)
            });
        });
    }
    group.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
