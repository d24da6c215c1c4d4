//! `_native.simulate` / `_native.simulate_batch`: a setup dict in ([`crate::tree`]), the
//! hybrid walking simulation of `biped_dyn::simulation::Setup::run` with the GIL released
//! (Ctrl-C stops it: [`crate::interrupt`]), a dict of numpy arrays out. A physical failure (fall, scuff, …) is the result's `outcome`,
//! never an exception; invalid inputs raise before anything runs. A panic inside the core is
//! caught and raised as `ArcError` (it never unwinds into Python).

use biped_dyn::cancel::CancelToken;
use biped_dyn::simulation::{
    Outcome, Setup, SetupError, SimulationResult, StepRecord, plan_all_cancellable, run_metrics,
};
use biped_dyn::{NDOF, NPARAMS, Side};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use crate::conv;
use crate::errors::{Panic, catch_panic, setup_err};
use crate::interrupt::detach_interruptible;
use crate::metrics::{metrics_dict, read_setups};
use crate::tree::read_setup_py;

/// 0 for a left stance leg, 1 for right (the `side` column of a result).
fn side_code(side: Side) -> i8 {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn step_dict<'py>(py: Python<'py>, s: &StepRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", s.index)?;
    d.set_item("side", s.side.name())?;
    d.set_item("start", s.start)?;
    d.set_item("planned_start", s.planned_start)?;
    d.set_item("end", s.end)?;
    d.set_item("planned_end", s.planned_end)?;
    d.set_item("q_minus", conv::vector_out(py, &s.q_minus))?;
    d.set_item("qd_minus", conv::vector_out(py, &s.qd_minus))?;
    d.set_item("q_plus", conv::vector_out(py, &s.q_plus))?;
    d.set_item("qd_plus", conv::vector_out(py, &s.qd_plus))?;
    d.set_item("impulse", conv::vector_out(py, &s.impulse))?;
    d.set_item("friction_ratio", s.friction_ratio)?;
    d.set_item("old_foot_vertical_velocity", s.old_foot_vertical_velocity)?;
    d.set_item(
        "touchdown_velocity",
        conv::vector_out(py, &s.touchdown_velocity),
    )?;
    d.set_item("kinetic_energy", conv::vector_out(py, &s.kinetic_energy))?;
    d.set_item("beta_hat", conv::vector_out(py, &s.beta_hat))?;
    d.set_item("planning_mass_floored", s.planning_mass_floored)?;
    Ok(d)
}

/// The outcome dict: kind, t, step, q, qd, message. A completed run reports its last sample
/// (t, q, qd) and the number of completed steps, with an empty message.
fn outcome_dict<'py>(py: Python<'py>, r: &SimulationResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", r.outcome.name())?;
    match &r.outcome {
        Outcome::Completed => {
            let rows = r.t.len();
            let last = |v: &[f64]| -> Vec<f64> {
                if rows == 0 {
                    vec![f64::NAN; NDOF]
                } else {
                    v[(rows - 1) * NDOF..rows * NDOF].to_vec()
                }
            };
            d.set_item("t", r.t.last().copied().unwrap_or(f64::NAN))?;
            d.set_item("step", r.steps.len())?;
            d.set_item("q", conv::vector_out(py, &last(&r.q)))?;
            d.set_item("qd", conv::vector_out(py, &last(&r.qd)))?;
            d.set_item("message", "")?;
        }
        Outcome::Failed(f) => {
            d.set_item("t", f.t)?;
            d.set_item("step", f.step)?;
            d.set_item("q", conv::vector_out(py, &f.q))?;
            d.set_item("qd", conv::vector_out(py, &f.qd))?;
            d.set_item("message", f.message.as_str())?;
        }
    }
    Ok(d)
}

/// The result dict (arrays documented in `python/arcbiped/simulation.py`).
fn result_dict(py: Python<'_>, r: SimulationResult) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let rows = r.t.len();
    d.set_item("outcome", outcome_dict(py, &r)?)?;
    let steps = PyList::empty(py);
    for s in &r.steps {
        steps.append(step_dict(py, s)?)?;
    }
    d.set_item("steps", steps)?;
    let stats = PyDict::new(py);
    stats.set_item("accepted", r.stats.accepted)?;
    stats.set_item("rejected", r.stats.rejected)?;
    stats.set_item("rhs_evals", r.stats.rhs_evals)?;
    stats.set_item("event_evals", r.stats.event_evals)?;
    stats.set_item("jac_evals", r.stats.jac_evals)?;
    stats.set_item("lu_decomps", r.stats.lu_decomps)?;
    stats.set_item("linear_solves", r.stats.linear_solves)?;
    d.set_item("stats", stats)?;
    d.set_item("integrator", r.integrator.as_str())?;
    let side: Vec<i8> = r.side.iter().map(|s| side_code(*s)).collect();
    d.set_item("side", side.into_pyarray(py))?;
    let step: Vec<i64> = r
        .step
        .iter()
        .map(|s| i64::try_from(*s).unwrap_or(i64::MAX))
        .collect();
    d.set_item("step", step.into_pyarray(py))?;
    d.set_item("t", PyArray1::from_vec(py, r.t))?;
    d.set_item("unmodeled_norm", PyArray1::from_vec(py, r.unmodeled_norm))?;
    d.set_item("q", conv::batch_vectors_out(py, rows, NDOF, r.q)?)?;
    d.set_item("qd", conv::batch_vectors_out(py, rows, NDOF, r.qd)?)?;
    d.set_item("q_des", conv::batch_vectors_out(py, rows, NDOF, r.q_des)?)?;
    d.set_item("qd_des", conv::batch_vectors_out(py, rows, NDOF, r.qd_des)?)?;
    d.set_item("u", conv::batch_vectors_out(py, rows, NDOF, r.u)?)?;
    d.set_item(
        "controller_state",
        conv::batch_vectors_out(py, rows, r.controller_state_len, r.controller_state)?,
    )?;
    d.set_item(
        "beta_hat",
        conv::batch_vectors_out(py, rows, NPARAMS, r.beta_hat)?,
    )?;
    Ok(d)
}

/// The outcome of one guarded run: the result, a setup error, or a caught panic.
enum RunError {
    Setup(SetupError),
    Panic(Panic),
}

fn run_guarded(setup: &Setup, cancel: CancelToken) -> Result<SimulationResult, RunError> {
    match catch_panic(|| setup.run_cancellable(cancel)) {
        Ok(Ok(r)) => Ok(r),
        Ok(Err(e)) => Err(RunError::Setup(e)),
        Err(p) => Err(RunError::Panic(p)),
    }
}

fn run_err(py: Python<'_>, err: RunError, prefix: &str) -> PyErr {
    match err {
        RunError::Setup(e) => setup_err(py, &e, prefix),
        RunError::Panic(p) => p.to_err(py, prefix, "the simulation core"),
    }
}

/// The result dict with its `metrics` (computed against the true masses `beta`).
pub(crate) fn with_metrics(
    py: Python<'_>,
    r: SimulationResult,
    beta: [f64; NPARAMS],
) -> PyResult<Bound<'_, PyDict>> {
    let metrics = run_metrics(&r, beta);
    let d = result_dict(py, r)?;
    d.set_item("metrics", metrics_dict(py, &metrics)?)?;
    Ok(d)
}

/// Runs one hybrid walking simulation (GIL released).
///
/// :param setup: a setup dict (see ``arcbiped.config``; missing keys take the paper's values
///     for its ``controller.case``).
/// :returns: a dict of numpy arrays ``t`` (N,), ``q``, ``qd``, ``q_des``, ``qd_des``, ``u``
///     (N, 9), ``controller_state`` (N, m), ``beta_hat`` (N, 3), ``unmodeled_norm`` (N,),
///     ``side`` (N,) int8 (0 left, 1 right), ``step`` (N,) int64, plus ``steps`` (list of
///     dicts), ``outcome`` (dict), ``stats`` (dict), ``integrator`` (str) and ``metrics``
///     (dict, as ``run_summaries`` returns them).
/// :raises InvalidParameterError: unknown key, bad value, unbuildable gains or gait.
/// :raises ShapeError: a list or matrix of the wrong length.
#[pyfunction]
pub fn simulate<'py>(setup: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let py = setup.py();
    let s = read_setup_py(setup)?;
    let result = detach_interruptible(py, |cancel| run_guarded(&s, cancel))?;
    match result {
        Ok(r) => with_metrics(py, r, s.robot.masses),
        Err(e) => Err(run_err(py, e, "")),
    }
}

/// Runs several simulations in parallel (rayon, GIL released). Every setup is read, checked
/// and its gait planned first (``plan_all`` in Rust, as for ``run_summaries``), so an invalid
/// setup or an unplannable gait raises before anything runs, naming its index; a physical
/// failure is that run's own ``outcome``.
///
/// :param setups: a list of setup dicts.
/// :returns: the result dicts, in order.
#[pyfunction]
pub fn simulate_batch<'py>(setups: &Bound<'py, PyList>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let py = setups.py();
    let parsed = read_setups(setups)?;
    if let Err((i, e)) = detach_interruptible(py, |cancel| plan_all_cancellable(&parsed, cancel))? {
        return Err(setup_err(py, &e, &format!("setups[{i}]: ")));
    }
    let results: Vec<Result<SimulationResult, RunError>> = detach_interruptible(py, |cancel| {
        parsed.par_iter().map(|s| run_guarded(s, cancel)).collect()
    })?;
    let mut out = Vec::with_capacity(results.len());
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(r) => out.push(with_metrics(py, r, parsed[i].robot.masses)?),
            Err(e) => return Err(run_err(py, e, &format!("setups[{i}]: "))),
        }
    }
    Ok(out)
}
