//! Native work that Ctrl-C can stop: [`detach_interruptible`] runs a computation with the GIL
//! released on a scoped worker thread while the calling thread wakes every
//! [`POLL_INTERVAL`] to run Python's signal handlers (`Python::check_signals`, which only
//! the main thread can do). When a handler raises (SIGINT → `KeyboardInterrupt`), every run
//! in flight is asked to stop (`biped_dyn::cancel::request_cancel`: the right-hand side of
//! each run checks its token), the worker is joined — it returns within one right-hand-side
//! evaluation — and the handler's exception is raised. Work whose token was cancelled by a
//! request from another call raises `KeyboardInterrupt` as well, so a cancelled run is never
//! returned as a result.

use std::time::Duration;

use biped_dyn::cancel::{CancelToken, request_cancel};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;

use crate::errors::{ErrorKind, new_err};

/// How often the calling thread runs the signal handlers while native work is running.
pub const POLL_INTERVAL: Duration = Duration::from_millis(50);

/// Runs `work` with a fresh [`CancelToken`] and the GIL released (module doc).
///
/// # Errors
/// The exception a signal handler raised (`KeyboardInterrupt` for Ctrl-C), or
/// `KeyboardInterrupt` when the token was cancelled by another call's request; `ArcError` if
/// the worker panicked outside the core's own panic guard.
pub fn detach_interruptible<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(CancelToken) -> T + Send,
{
    let token = CancelToken::now();
    let caller = std::thread::current();
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let out = work(token);
            // read at once: a request after this point finds the work complete
            let cancelled = token.is_cancelled();
            caller.unpark();
            (out, cancelled)
        });
        let mut interrupted = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(POLL_INTERVAL));
            if interrupted.is_none() && !worker.is_finished() {
                if let Err(e) = py.check_signals() {
                    request_cancel();
                    interrupted = Some(e);
                }
            }
        }
        let (out, cancelled) = worker.join().map_err(|_| {
            new_err(
                py,
                ErrorKind::Arc,
                "internal error: the native worker panicked",
            )
        })?;
        match interrupted {
            Some(e) => Err(e),
            None if cancelled => Err(PyKeyboardInterrupt::new_err(
                "native run cancelled by an interrupt",
            )),
            None => Ok(out),
        }
    })
}
