//! `_native.certify` / `_native.scan_gains`: the Theorem 1 certificate of a setup
//! (`biped_dyn::certificate`, docs/theorem1.md). A setup dict and an options dict in; the run
//! and the certificate are computed with the GIL released; a nested dict out, with the same
//! structure as `arcbiped.certificate.Certificate.to_dict()` (floats as computed, possibly
//! infinite or NaN; the Python side maps those to None), plus the Rust report's Markdown and
//! JSON text. A panic inside the core is caught and raised as `ArcError`.

use arc_core::stability::{ContinuousRate, SearchSpace, Spread, StabilityError, TheoremBounds};
use biped_dyn::certificate::report::gain_scan_markdown;
use biped_dyn::certificate::{
    Certificate, CertificateError, CertificateOptions, ContinuousCheck, GainPoint, LyapunovTrace,
    MassBounds, RateCertificate, analyze, certify_analysis, check_gains, scan_gains as core_scan,
    trace_of,
};
use biped_dyn::simulation::{ControllerCase, Setup, SetupError, SimulationResult};
use nalgebra::DMatrix;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};

use crate::errors::{
    ErrorKind, Panic, catch_panic, dynamics_kind, gait_kind, new_err, setup_err, setup_kind,
};
use crate::tree::read_setup_py;

/// Keys of the options dict.
const OPTION_KEYS: [&str; 10] = [
    "segment_points",
    "stride",
    "perturbations",
    "envelope_factor",
    "seed",
    "sigma",
    "ratio",
    "coupling",
    "scale",
    "refine_iterations",
];

fn invalid(py: Python<'_>, msg: impl Into<String>) -> PyErr {
    new_err(py, ErrorKind::InvalidParameter, msg)
}

fn repr(value: &Bound<'_, PyAny>) -> String {
    value
        .repr()
        .map_or_else(|_| "<unprintable>".to_owned(), |r| r.to_string())
}

fn read_int(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>, min: u64) -> PyResult<u64> {
    let bad = || {
        invalid(
            py,
            format!(
                "options.{key}: expected an integer >= {min}, got {}",
                repr(value)
            ),
        )
    };
    if value.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    let v: u64 = value.extract().map_err(|_| bad())?;
    if v >= min { Ok(v) } else { Err(bad()) }
}

fn read_usize(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>, min: u64) -> PyResult<usize> {
    let v = read_int(py, key, value, min)?;
    usize::try_from(v).map_err(|_| invalid(py, format!("options.{key}: {v} is too large")))
}

fn read_float(
    py: Python<'_>,
    key: &str,
    value: &Bound<'_, PyAny>,
    ok: fn(f64) -> bool,
    what: &str,
) -> PyResult<f64> {
    let bad = || invalid(py, format!("{key}: expected {what}, got {}", repr(value)));
    if value.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    let v: f64 = value.extract().map_err(|_| bad())?;
    if v.is_finite() && ok(v) {
        Ok(v)
    } else {
        Err(bad())
    }
}

/// A non-empty list of numbers satisfying `ok`.
fn read_list(
    py: Python<'_>,
    key: &str,
    value: &Bound<'_, PyAny>,
    ok: fn(f64) -> bool,
    what: &str,
) -> PyResult<Vec<f64>> {
    let list = value.cast::<PyList>().map_err(|_| {
        invalid(
            py,
            format!(
                "{key}: expected a non-empty list of {what}, got {}",
                repr(value)
            ),
        )
    })?;
    if list.is_empty() {
        return Err(invalid(
            py,
            format!("{key}: expected a non-empty list of {what}, got []"),
        ));
    }
    list.iter()
        .enumerate()
        .map(|(i, item)| read_float(py, &format!("{key}[{i}]"), &item, ok, what))
        .collect()
}

fn positive(v: f64) -> bool {
    v > 0.0
}

fn non_negative(v: f64) -> bool {
    v >= 0.0
}

fn open_unit(v: f64) -> bool {
    v > -1.0 && v < 1.0
}

/// Reads the options dict (None or missing/None keys: Rust's defaults).
fn read_options(
    py: Python<'_>,
    options: Option<&Bound<'_, PyAny>>,
) -> PyResult<CertificateOptions> {
    let mut o = CertificateOptions::default();
    let Some(value) = options.filter(|v| !v.is_none()) else {
        return Ok(o);
    };
    let dict = value
        .cast::<PyDict>()
        .map_err(|_| invalid(py, format!("options: expected a dict, got {}", repr(value))))?;
    for (key, item) in dict.iter() {
        let name: String = key.extract().map_err(|_| {
            invalid(
                py,
                format!("options: keys must be strings, got {}", repr(&key)),
            )
        })?;
        if !OPTION_KEYS.contains(&name.as_str()) {
            return Err(invalid(
                py,
                format!(
                    "options.{name}: unknown key (expected one of: {})",
                    OPTION_KEYS.join(", ")
                ),
            ));
        }
        if item.is_none() {
            continue;
        }
        let key = format!("options.{name}");
        match name.as_str() {
            "segment_points" => o.segment_points = read_usize(py, &name, &item, 1)?,
            "stride" => o.region.stride = read_usize(py, &name, &item, 1)?,
            "perturbations" => o.region.perturbations = read_usize(py, &name, &item, 0)?,
            "envelope_factor" => {
                o.region.envelope_factor =
                    read_float(py, &key, &item, non_negative, "a non-negative number")?;
            }
            "seed" => o.region.seed = read_int(py, &name, &item, 0)?,
            "sigma" => o.search.sigma = read_list(py, &key, &item, positive, "numbers > 0")?,
            "ratio" => o.search.ratio = read_list(py, &key, &item, positive, "numbers > 0")?,
            "coupling" => {
                o.search.coupling = read_list(py, &key, &item, open_unit, "numbers in (-1, 1)")?;
            }
            "scale" => o.search.scale = read_list(py, &key, &item, positive, "numbers > 0")?,
            _ => o.search.refine_iterations = read_usize(py, &name, &item, 0)?,
        }
    }
    Ok(o)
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

/// Reads the setup and checks, before anything runs, that it can be certified: the ARC law
/// with uniform compensator gains.
fn certifiable_setup(setup: &Bound<'_, PyAny>) -> PyResult<Setup> {
    let py = setup.py();
    let s = read_setup_py(setup)?;
    if s.controller.case != ControllerCase::Arc {
        return Err(invalid(
            py,
            format!(
                "controller.case: Theorem 1 is about the ARC law (case \"arc\"), got {:?}",
                s.controller.case.name()
            ),
        ));
    }
    check_gains(&s.controller.gains).map_err(|e| {
        invalid(
            py,
            format!("controller.gains: {e} (the certificate needs A_c, B_c, C_c, D_c, K_xi = scalar · I)"),
        )
    })?;
    Ok(s)
}

/// Runs the setup; a run that completed no step cannot be certified.
fn run_with_steps(s: &Setup) -> Result<SimulationResult, Failure> {
    let r = s.run()?;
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

fn spread_dict<'py>(py: Python<'py>, s: &Spread) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n", s.n)?;
    d.set_item("min", s.min)?;
    d.set_item("max", s.max)?;
    d.set_item("mean", s.mean)?;
    d.set_item("median", s.median)?;
    Ok(d)
}

fn bounds_dict<'py>(py: Python<'py>, b: &TheoremBounds) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match b.rate {
        ContinuousRate::Paper => {
            d.set_item("rate", "paper")?;
            d.set_item("mu", py.None())?;
        }
        ContinuousRate::Composite { mu, .. } => {
            d.set_item("rate", "composite")?;
            d.set_item("mu", mu)?;
        }
    }
    d.set_item("k1", b.lyapunov.k1)?;
    d.set_item("k2", b.lyapunov.k2)?;
    d.set_item("k3", b.lyapunov.k3)?;
    d.set_item("lambda_xi", b.lambda_xi)?;
    d.set_item("kt1", b.kt1)?;
    d.set_item("kt2", b.kt2)?;
    d.set_item("kt3", b.kt3)?;
    d.set_item("eps", b.eps)?;
    d.set_item("l_dx", b.l_dx)?;
    d.set_item("b_parameter", b.b_parameter)?;
    d.set_item("dt_min", b.dt_min)?;
    d.set_item("dt_max", b.dt_max)?;
    d.set_item("delta_max", b.delta_max)?;
    d.set_item("b_max", b.b_max)?;
    d.set_item("c5", b.c5)?;
    d.set_item("c6", b.c6)?;
    d.set_item("c6_margin", b.c6_margin)?;
    d.set_item("required_dt_min", b.required_dt_min)?;
    d.set_item("ultimate_bound", b.ultimate_bound)?;
    Ok(d)
}

fn matrix_rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn continuous_dict<'py>(py: Python<'py>, c: &ContinuousCheck) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("intervals", c.intervals)?;
    d.set_item("violations", c.violations)?;
    d.set_item("worst_excess", c.worst_excess)?;
    d.set_item("worst_time", c.worst_time)?;
    Ok(d)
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

fn rate_dict<'py>(
    py: Python<'py>,
    r: &RateCertificate,
    trace: &LyapunovTrace,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", r.name)?;
    d.set_item("sigma", r.sigma)?;
    d.set_item("q_block", matrix_rows(&r.q_block))?;
    d.set_item("p_block", matrix_rows(&r.p_block))?;
    d.set_item("full_residual", r.full_residual)?;
    d.set_item("lambda_w", r.lambda_w)?;
    d.set_item("l_t", spread_dict(py, &r.jump.l_t)?)?;
    d.set_item("k_t", spread_dict(py, &r.jump.k_t)?)?;
    d.set_item("l_x", spread_dict(py, &r.jump.l_x)?)?;
    d.set_item("l_beta", spread_dict(py, &r.jump.l_beta)?)?;
    d.set_item("bounds", bounds_dict(py, &r.bounds)?)?;
    let profile: Vec<(f64, f64)> = r.sigma_profile.clone();
    d.set_item("sigma_profile", profile)?;
    d.set_item("evaluations", r.evaluations)?;
    let steps = PyList::empty(py);
    for s in &r.steps {
        let sd = PyDict::new(py);
        sd.set_item("k", s.k)?;
        sd.set_item("dt", s.dt)?;
        sd.set_item("v_k", s.v_k)?;
        sd.set_item("v_next", s.v_next)?;
        sd.set_item("delta", s.delta)?;
        sd.set_item("b", s.b)?;
        sd.set_item("rhs", s.rhs)?;
        sd.set_item("holds", s.holds)?;
        sd.set_item("v_pre", s.v_pre)?;
        sd.set_item("v_pre_bound", s.v_pre_bound)?;
        steps.append(sd)?;
    }
    d.set_item("steps_45", steps)?;
    d.set_item("violations_45", r.violations_45)?;
    d.set_item("continuous", continuous_dict(py, &r.continuous)?)?;
    d.set_item(
        "continuous_no_eps",
        continuous_dict(py, &r.continuous_no_eps)?,
    )?;
    d.set_item("final_post_impact_mismatch", r.final_post_impact_mismatch)?;
    d.set_item("trace", trace_dict(py, trace)?)?;
    Ok(d)
}

fn mass_dict<'py>(py: Python<'py>, m: &MassBounds) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("k_m", m.k_m)?;
    d.set_item("k_M", m.k_big_m)?;
    d.set_item("stride", m.sampling.stride)?;
    d.set_item("perturbations", m.sampling.perturbations)?;
    d.set_item("envelope_factor", m.sampling.envelope_factor)?;
    d.set_item("seed", m.sampling.seed)?;
    d.set_item("envelope", m.envelope.to_vec())?;
    d.set_item("reference_points", m.reference_points)?;
    d.set_item("evaluations", m.evaluations)?;
    d.set_item("trajectory_range", m.trajectory_range)?;
    d.set_item("reference_range", m.reference_range)?;
    Ok(d)
}

fn certificate_dict<'py>(
    py: Python<'py>,
    c: &Certificate,
    traces: &[LyapunovTrace; 2],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("outcome", c.outcome.as_str())?;
    d.set_item("steps", c.steps)?;
    d.set_item("integrator", c.integrator.as_str())?;
    d.set_item("omega_c", c.gains_summary.0)?;
    d.set_item("k_xi", c.gains_summary.1)?;
    d.set_item("c5", c.c5)?;
    d.set_item(
        "paper_coordinates",
        bounds_dict(py, &c.paper_coordinates_bounds)?,
    )?;
    d.set_item("mass", mass_dict(py, &c.mass)?)?;
    d.set_item("lambda_xi", c.lambda_xi)?;
    d.set_item("jump_samples", c.jump_samples)?;
    d.set_item("k_t_observed", c.k_t_observed.clone())?;
    d.set_item("nominal_residual_max", c.nominal_residual_max)?;
    d.set_item("beta_errors", c.beta_errors.clone())?;
    d.set_item("durations", c.durations.clone())?;
    d.set_item("dt_min", c.dt.0)?;
    d.set_item("dt_max", c.dt.1)?;
    d.set_item("plan_duration_limits", c.plan_duration_limits)?;
    d.set_item("eps_max", c.eps_max)?;
    d.set_item("beta_m", c.beta_m)?;
    d.set_item("paper", rate_dict(py, &c.paper, &traces[0])?)?;
    d.set_item("composite", rate_dict(py, &c.composite, &traces[1])?)?;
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
    let out = py.detach(|| {
        guarded(|| {
            let r = run_with_steps(&s)?;
            let analysis = analyze(&s, &r, &opts)?;
            let cert = certify_analysis(&s, &r, &analysis, &opts)?;
            let traces = [
                trace_of(&cert.paper, &s, &r, &analysis)?,
                trace_of(&cert.composite, &s, &r, &analysis)?,
            ];
            Ok((cert, traces))
        })
    });
    match out {
        Ok((cert, traces)) => certificate_dict(py, &cert, &traces),
        Err(f) => Err(failure_err(py, &f)),
    }
}

fn point_dict<'py>(py: Python<'py>, p: &GainPoint) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("omega", p.omega)?;
    d.set_item("k_xi", p.k_xi)?;
    d.set_item("paper_margin", p.paper_margin)?;
    d.set_item("paper_sigma", p.paper_sigma)?;
    d.set_item("paper_delta", p.paper_delta)?;
    d.set_item("composite_margin", p.composite_margin)?;
    d.set_item("composite_sigma", p.composite_sigma)?;
    d.set_item("composite_delta", p.composite_delta)?;
    Ok(d)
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
    let omegas = read_list(py, "omegas", omegas, positive, "numbers > 0")?;
    let k_xis = read_list(py, "k_xis", k_xis, positive, "numbers > 0")?;
    let opts = read_options(py, options)?;
    let search: SearchSpace = opts.search.clone();
    let out = py.detach(|| {
        guarded(|| {
            let r = run_with_steps(&s)?;
            let analysis = analyze(&s, &r, &opts)?;
            let points = core_scan(&analysis, &s.controller.gains, &omegas, &k_xis, &search)?;
            Ok((r.outcome.name().to_owned(), r.steps.len(), points))
        })
    });
    match out {
        Ok((outcome, steps, points)) => {
            let d = PyDict::new(py);
            d.set_item("outcome", outcome)?;
            d.set_item("steps", steps)?;
            let list = PyList::empty(py);
            for p in &points {
                list.append(point_dict(py, p)?)?;
            }
            d.set_item("points", list)?;
            d.set_item("markdown", gain_scan_markdown(&points))?;
            Ok(d)
        }
        Err(f) => Err(failure_err(py, &f)),
    }
}
