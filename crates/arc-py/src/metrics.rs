//! Run metrics as Python dicts, and `_native.run_summaries`: many runs in parallel (rayon, GIL
//! released) reduced to their metrics in Rust (`biped_dyn::simulation::run_many`), for sweeps
//! where whole trajectories would not fit in memory.

use biped_dyn::simulation::{
    RunMetrics, RunSummary, Setup, plan_all_cancellable, run_summary_cancellable,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use crate::errors::{Panic, catch_panic, setup_err};
use crate::interrupt::detach_interruptible;
use crate::tree::read_setup_py;

/// Reads every setup dict of a batch; an error names the setup's index (`setups[3]: …`).
///
/// # Errors
/// The first unreadable setup's error, its message prefixed with its index.
pub fn read_setups(setups: &Bound<'_, PyList>) -> PyResult<Vec<Setup>> {
    let py = setups.py();
    setups
        .iter()
        .enumerate()
        .map(|(i, item)| {
            read_setup_py(&item).map_err(|e| {
                let out = PyErr::from_type(e.get_type(py), format!("setups[{i}]: {}", e.value(py)));
                out.set_cause(py, Some(e));
                out
            })
        })
        .collect()
}

/// The metrics of one run as a dict (keys as the fields of `RunMetrics`; `steps` a list).
///
/// # Errors
/// Only if Python cannot allocate.
pub fn metrics_dict<'py>(py: Python<'py>, m: &RunMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("outcome", m.outcome)?;
    d.set_item("steps_completed", m.steps_completed)?;
    d.set_item("time_to_threshold", m.time_to_threshold)?;
    d.set_item("settling_time", m.settling_time)?;
    d.set_item("final_error_inf", m.final_error_inf)?;
    d.set_item("u_peak", m.u_peak.to_vec())?;
    d.set_item("u_rms", m.u_rms.to_vec())?;
    d.set_item("chattering", m.chattering.to_vec())?;
    d.set_item("beta_hat_final", m.beta_hat_final.to_vec())?;
    d.set_item("beta_error_final", m.beta_error_final)?;
    d.set_item("unmodeled_norm_max", m.unmodeled_norm_max)?;
    d.set_item("duration", m.duration)?;
    let steps = PyList::empty(py);
    for s in &m.steps {
        let sd = PyDict::new(py);
        sd.set_item("index", s.index)?;
        sd.set_item("rms_error", s.rms_error.to_vec())?;
        sd.set_item("final_error_inf", s.final_error_inf)?;
        sd.set_item("duration", s.duration)?;
        sd.set_item("planned_duration", s.planned_duration)?;
        sd.set_item("error_jump", s.error_jump.to_vec())?;
        sd.set_item("rate_error_jump", s.rate_error_jump.to_vec())?;
        sd.set_item("u_peak", s.u_peak.to_vec())?;
        steps.append(sd)?;
    }
    d.set_item("steps", steps)?;
    Ok(d)
}

fn summary_dict<'py>(py: Python<'py>, s: &RunSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = metrics_dict(py, &s.metrics)?;
    d.set_item("failure_t", s.failure_t)?;
    d.set_item("message", &s.message)?;
    d.set_item("rhs_evals", s.stats.rhs_evals)?;
    Ok(d)
}

/// Runs many simulations in parallel and returns one metrics dict per run, in order.
///
/// Every setup is read, checked and its gait planned first (``plan_all`` in Rust, as for
/// ``simulate_batch``), so an invalid setup or an unplannable gait raises before anything
/// runs, naming its index; a physical failure is that run's own ``outcome``, with
/// ``failure_t`` and ``message``.
///
/// :param setups: a list of setup dicts (see ``arcbiped.config``).
/// :returns: dicts with ``outcome``, ``steps_completed``, ``failure_t``, ``message``,
///     ``time_to_threshold``, ``settling_time``, ``final_error_inf``, ``u_peak``, ``u_rms``,
///     ``chattering`` (9 each), ``beta_hat_final`` (3), ``beta_error_final``,
///     ``unmodeled_norm_max``, ``duration``, ``rhs_evals`` and ``steps`` (per-step dicts).
/// :raises InvalidParameterError: an invalid setup (``setups[i]: …``).
#[pyfunction]
pub fn run_summaries<'py>(setups: &Bound<'py, PyList>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let py = setups.py();
    let parsed = read_setups(setups)?;
    if let Err((i, e)) = detach_interruptible(py, |cancel| plan_all_cancellable(&parsed, cancel))? {
        return Err(setup_err(py, &e, &format!("setups[{i}]: ")));
    }
    let results: Vec<Result<RunSummary, Panic>> = detach_interruptible(py, |cancel| {
        parsed
            .par_iter()
            .map(|s| catch_panic(|| run_summary_cancellable(s, cancel)))
            .collect()
    })?;
    let mut out = Vec::with_capacity(results.len());
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(s) => out.push(summary_dict(py, &s)?),
            Err(p) => return Err(p.to_err(py, &format!("setups[{i}]: "), "the simulation core")),
        }
    }
    Ok(out)
}
