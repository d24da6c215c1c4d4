//! Cancellation: a request (`biped_dyn::cancel::request_cancel`, what Ctrl-C does from
//! Python) stops a run in flight at its next right-hand-side evaluation with the outcome
//! `Cancelled`, and a batch started with a cancelled token runs nothing. A request reaches
//! every run of the process, so this test has a binary of its own.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

use std::time::{Duration, Instant};

use biped_dyn::cancel::{CancelToken, request_cancel};
use biped_dyn::simulation::{ControllerCase, FailureKind, Outcome, Setup, run_many_cancellable};

#[test]
fn a_cancelled_run_ends_at_once() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 10_000;
    setup.simulation.record_period = 0.01;
    let token = CancelToken::now();
    let canceller = std::thread::spawn(|| {
        std::thread::sleep(Duration::from_millis(300));
        request_cancel();
        Instant::now()
    });
    let r = setup.run_cancellable(token).unwrap();
    let requested = canceller.join().unwrap();
    let lag = requested.elapsed();
    println!(
        "stopped {lag:?} after the request, {} steps done",
        r.steps.len()
    );
    let Outcome::Failed(f) = &r.outcome else {
        panic!("a 10 000-step walk cannot complete in 0.3 s");
    };
    assert_eq!(f.kind, FailureKind::Cancelled);
    // a batch started with a cancelled token runs nothing
    let summaries = run_many_cancellable(&[setup.clone(), setup], token);
    assert!(summaries.iter().all(|s| s.metrics.outcome == "cancelled"));
}
