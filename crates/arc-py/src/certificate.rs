//! `_native.certify` / `_native.scan_gains`: the Theorem 1 certificate of a setup
//! (`biped_dyn::certificate`, docs/theorem1.md). A setup dict and an options dict in, read and
//! checked by the core (`CertificateOptions::from_tree`, `certifiable`, `read_grid`); the run
//! and the certificate are computed with the GIL released; out, the core's serialized report
//! (`crate::serialize`, floats as computed, possibly infinite or NaN; the Python side maps
//! those to None) with the V_t traces as numpy arrays, plus the Rust report's Markdown and
//! JSON text. A panic inside the core is caught and raised as `ArcError`.

use arc_core::stability::{SearchSpace, StabilityError};
use biped_dyn::cancel::CancelToken;
use biped_dyn::certificate::report::gain_scan_markdown;
use biped_dyn::certificate::{
    Certificate, CertificateError, CertificateOptions, LyapunovTrace, analyze, certifiable,
    certify_analysis, read_grid, report_schema, scan_gains as core_scan, trace_of,
};
use biped_dyn::simulation::{KeyError, Setup, SetupError, SimulationResult};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{
    ErrorKind, Panic, catch_panic, dynamics_kind, gait_kind, new_err, setup_err, setup_kind,
};
use crate::interrupt::detach_interruptible;
use crate::serialize::to_python;
use crate::tree::{read_setup_py, to_py, to_value};

/// A key error of the options, grids or setup preconditions, as its Python exception.
fn key_err(py: Python<'_>, e: KeyError) -> PyErr {
    setup_err(py, &SetupError::Key(e), "")
}

/// Reads the options dict (None or missing/None keys: Rust's defaults) through the core's
/// reader.
fn read_options(
    py: Python<'_>,
    options: Option<&Bound<'_, PyAny>>,
) -> PyResult<CertificateOptions> {
    let tree = match options {
        Some(value) => to_value(value, "options")?,
        None => serde_json::Value::Null,
    };
    CertificateOptions::from_tree(&tree).map_err(|e| key_err(py, e))
}

/// Reads one gain-scan grid through the core's reader.
fn read_grid_py(name: &str, values: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let tree = to_value(values, name)?;
    read_grid(name, &tree).map_err(|e| key_err(values.py(), e))
}

/// Everything that can go wrong inside the detached computation.
enum Failure {
    Setup(SetupError),
    Certificate(CertificateError),
    NoStep(String),
    Panic(Panic),
}

impl From<SetupError> for Failure {
    fn from(e: SetupError) -> Self {
        Self::Setup(e)
    }
}

impl From<CertificateError> for Failure {
    fn from(e: CertificateError) -> Self {
        Self::Certificate(e)
    }
}

fn guarded<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    catch_panic(f).unwrap_or_else(|p| Err(Failure::Panic(p)))
}

/// The exception class of a certificate error.
#[must_use]
pub fn certificate_kind(err: &CertificateError) -> ErrorKind {
    match err {
        CertificateError::Setup(e) => setup_kind(e),
        CertificateError::Gait(e) => gait_kind(e),
        CertificateError::Dynamics(e) => dynamics_kind(e),
        CertificateError::Stability(StabilityError::NotHurwitz { .. }) => {
            ErrorKind::InvalidParameter
        }
        _ => ErrorKind::Arc,
    }
}

fn failure_err(py: Python<'_>, f: &Failure) -> PyErr {
    match f {
        Failure::Setup(e) => setup_err(py, e, ""),
        Failure::Certificate(e) => new_err(py, certificate_kind(e), format!("certificate: {e}")),
        Failure::NoStep(msg) => new_err(py, ErrorKind::Simulation, msg.clone()),
        Failure::Panic(p) => p.to_err(py, "", "the certificate core"),
    }
}

/// Reads the setup and checks, before anything runs, that it can be certified
/// (`biped_dyn::certificate::certifiable`).
fn certifiable_setup(setup: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let s = read_setup_py(setup)?;
    certifiable(&s).map_err(|e| key_err(setup.py(), e))?;
    Ok(s)
}

/// Runs the setup; a run that completed no step cannot be certified.
fn run_with_steps(s: &Setup, cancel: CancelToken) -> Result<SimulationResult, Failure> {
    let r = s.run_cancellable(cancel)?;
    if r.steps.is_empty() {
        let why = match &r.outcome {
            biped_dyn::simulation::Outcome::Completed => "no step was requested".to_owned(),
            biped_dyn::simulation::Outcome::Failed(f) => {
                format!("{} at t = {} s: {}", r.outcome.name(), f.t, f.message)
            }
        };
        return Err(Failure::NoStep(format!(
            "certificate: the run completed no step (no impact to analyse): {why}"
        )));
    }
    Ok(r)
}

fn trace_dict<'py>(py: Python<'py>, t: &LyapunovTrace) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &t.t))?;
    let step: Vec<i64> = t
        .step
        .iter()
        .map(|s| i64::try_from(*s).unwrap_or(i64::MAX))
        .collect();
    d.set_item("step", step.into_pyarray(py))?;
    d.set_item("v_z", PyArray1::from_slice(py, &t.v_z))?;
    d.set_item("v_xi", PyArray1::from_slice(py, &t.v_xi))?;
    d.set_item("v", PyArray1::from_slice(py, &t.v))?;
    let (post_t, post_v): (Vec<f64>, Vec<f64>) = t.post_impact.iter().copied().unzip();
    let (pre_t, pre_v): (Vec<f64>, Vec<f64>) = t.pre_impact.iter().copied().unzip();
    d.set_item("post_impact_t", PyArray1::from_vec(py, post_t))?;
    d.set_item("post_impact_v", PyArray1::from_vec(py, post_v))?;
    d.set_item("pre_impact_t", PyArray1::from_vec(py, pre_t))?;
    d.set_item("pre_impact_v", PyArray1::from_vec(py, pre_v))?;
    Ok(d)
}

/// The certificate's serialized dict, each bound with its V_t trace (numpy arrays) as
/// `trace`, plus the Rust report as `markdown` and `report` (JSON text).
fn certificate_dict<'py>(
    py: Python<'py>,
    c: &Certificate,
    traces: &[LyapunovTrace; 2],
) -> PyResult<Bound<'py, PyDict>> {
    let d = to_python(py, c)?.cast_into::<PyDict>()?;
    for (rate, trace) in ["paper", "composite"].iter().zip(traces) {
        let bound = d
            .get_item(rate)?
            .ok_or_else(|| new_err(py, ErrorKind::Arc, format!("certificate: no {rate} bound")))?;
        bound.set_item("trace", trace_dict(py, trace)?)?;
    }
    d.set_item("markdown", c.to_markdown())?;
    d.set_item("report", c.to_json())?;
    Ok(d)
}

/// Simulates a setup (GIL released) and computes its Theorem 1 certificate
/// (``biped_dyn::certificate::certify``, docs/theorem1.md), with the V_t trace under both
/// continuous-phase bounds.
///
/// :param setup: a setup dict; the controller case must be ``"arc"`` with uniform compensator
///     gains (A_c, B_c, C_c, D_c, K_ξ scalar multiples of I).
/// :param options: sampling and search options (keys ``segment_points``, ``stride``,
///     ``perturbations``, ``envelope_factor``, ``seed``, ``sigma``, ``ratio``, ``coupling``,
///     ``scale``, ``refine_iterations``; missing or None: the Rust defaults).
/// :returns: the certificate as a nested dict (see ``arcbiped.certificate``), with the Rust
///     report as ``markdown`` and ``report`` (JSON text).
/// :raises InvalidParameterError: bad setup or option, another controller case, non-uniform
///     gains.
/// :raises ShapeError: a list or matrix of the wrong length.
/// :raises SimulationError: the run completed no step (nothing to certify).
#[pyfunction]
#[pyo3(signature = (setup, options = None))]
pub fn certify<'py>(
    setup: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let py = setup.py();
    let s = certifiable_setup(setup)?;
    let opts = read_options(py, options)?;
    let out = detach_interruptible(py, |cancel| {
        guarded(|| {
            let r = run_with_steps(&s, cancel)?;
            let analysis = analyze(&s, &r, &opts)?;
            let cert = certify_analysis(&s, &r, &analysis, &opts)?;
            let traces = [
                trace_of(&cert.paper, &s, &r, &analysis)?,
                trace_of(&cert.composite, &s, &r, &analysis)?,
            ];
            Ok((cert, traces))
        })
    })?;
    match out {
        Ok((cert, traces)) => certificate_dict(py, &cert, &traces),
        Err(f) => Err(failure_err(py, &f)),
    }
}

/// Simulates a setup (GIL released) and scans the compensator frequency ω_c (double pole at
/// −ω_c: A_c = 0, B_c = ω_c² I, C_c = I, D_c = 2ω_c I) × K_ξ = k_ξ I
/// (``biped_dyn::certificate::scan_gains``): the best (C6) margins under both bounds, on the
/// impacts and walking region of this run (a candidate must be re-certified on its own run).
///
/// :param setup: a setup dict (as for ``certify``).
/// :param omegas: the ω_c values (rad/s, > 0).
/// :param k_xis: the k_ξ values (> 0).
/// :param options: as for ``certify`` (the search part is the scan's search).
/// :returns: ``{"outcome", "steps", "points": [dict per (ω_c, k_ξ), ω_c-major], "markdown"}``.
/// :raises InvalidParameterError: bad setup, option or grid value.
/// :raises SimulationError: the run completed no step.
#[pyfunction]
#[pyo3(signature = (setup, omegas, k_xis, options = None))]
pub fn scan_gains<'py>(
    setup: &Bound<'py, PyAny>,
    omegas: &Bound<'py, PyAny>,
    k_xis: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let py = setup.py();
    let s = certifiable_setup(setup)?;
    let omegas = read_grid_py("omegas", omegas)?;
    let k_xis = read_grid_py("k_xis", k_xis)?;
    let opts = read_options(py, options)?;
    let search: SearchSpace = opts.search.clone();
    let out = detach_interruptible(py, |cancel| {
        guarded(|| {
            let r = run_with_steps(&s, cancel)?;
            let analysis = analyze(&s, &r, &opts)?;
            let points = core_scan(&analysis, &s.controller.gains, &omegas, &k_xis, &search)?;
            Ok((r.outcome.name().to_owned(), r.steps.len(), points))
        })
    })?;
    match out {
        Ok((outcome, steps, points)) => {
            let d = PyDict::new(py);
            d.set_item("outcome", outcome)?;
            d.set_item("steps", steps)?;
            d.set_item("points", to_python(py, &points)?)?;
            d.set_item("markdown", gain_scan_markdown(&points))?;
            Ok(d)
        }
        Err(f) => Err(failure_err(py, &f)),
    }
}

/// The definitions of the certificate's report types (``biped_dyn::certificate::report_schema``:
/// properties, required keys, the Rust doc comments), by Rust type name.
#[pyfunction]
pub fn certificate_schema(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    to_py(py, &report_schema())
}
