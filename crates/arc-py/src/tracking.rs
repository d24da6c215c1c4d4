//! `_native.track` / `_native.track_batch` / `_native.tracking_setup`: a tracking setup dict
//! in ([`crate::tree`]), `biped_dyn::tracking::track` on a loaded `Robot` with the GIL
//! released, the result as a dict of plain values out ([`crate::serialize`]). A run that stops
//! early is the result's `completed = False`, never an exception; an invalid setup raises
//! before anything runs.

use biped_dyn::simulation::KeyProblem;
use biped_dyn::tracking::{TrackingError, TrackingProblem, TrackingSetup, track_cancellable};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::errors::{ErrorKind, catch_panic, dynamics_kind, new_err, urdf_err};
use crate::interrupt::detach_interruptible;
use crate::robot::PyRobot;
use crate::serialize::to_python;
use crate::tree::{to_py, to_value};

fn tracking_err(py: Python<'_>, err: &TrackingError, prefix: &str) -> PyErr {
    let kind = match err {
        TrackingError::Key(e) if e.problem == KeyProblem::Shape => ErrorKind::Shape,
        TrackingError::Urdf(e) => return urdf_err(py, e),
        TrackingError::Dynamics(e) => dynamics_kind(e),
        _ => ErrorKind::InvalidParameter,
    };
    new_err(py, kind, format!("{prefix}{err}"))
}

/// Reads a setup (None: every default); `prefix` names it in errors (e.g. `"setups[2]: "`).
fn read(py: Python<'_>, setup: Option<&Bound<'_, PyAny>>, prefix: &str) -> PyResult<TrackingSetup> {
    let tree = match setup {
        Some(obj) if !obj.is_none() => to_value(obj, "")?,
        _ => serde_json::Value::Object(serde_json::Map::new()),
    };
    TrackingSetup::from_value(tree).map_err(|e| tracking_err(py, &e.into(), prefix))
}

/// The setup with every default filled in (a dict), after validation.
#[pyfunction]
#[pyo3(signature = (setup=None))]
pub fn tracking_setup<'py>(
    py: Python<'py>,
    setup: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &read(py, setup, "")?.to_value())
}

/// Runs one tracking experiment of `robot` (GIL released); returns the result dict.
#[pyfunction]
#[pyo3(signature = (robot, setup=None))]
pub fn track<'py>(
    py: Python<'py>,
    robot: PyRef<'py, PyRobot>,
    setup: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let setup = read(py, setup, "")?;
    let problem =
        TrackingProblem::new(robot.core(), &setup).map_err(|e| tracking_err(py, &e, ""))?;
    let result = detach_interruptible(py, |cancel| {
        catch_panic(|| track_cancellable(&problem, cancel))
    })?
    .map_err(|p| p.to_err(py, "", "track"))?
    .map_err(|e| tracking_err(py, &e, ""))?;
    to_python(py, &result)
}

/// Runs many setups of `robot` in parallel (GIL released); a list of result dicts.
#[pyfunction]
pub fn track_batch<'py>(
    py: Python<'py>,
    robot: PyRef<'py, PyRobot>,
    setups: &Bound<'py, PyAny>,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let mut problems = Vec::new();
    for (i, item) in setups.try_iter()?.enumerate() {
        let prefix = format!("setups[{i}]: ");
        let item = item?;
        let setup = read(py, Some(&item), &prefix)?;
        problems.push(
            TrackingProblem::new(robot.core(), &setup)
                .map_err(|e| tracking_err(py, &e, &prefix))?,
        );
    }
    let results = detach_interruptible(py, |cancel| {
        problems
            .par_iter()
            .map(|p| catch_panic(|| track_cancellable(p, cancel)))
            .collect::<Vec<_>>()
    })?;
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            let prefix = format!("setups[{i}]: ");
            let result = r
                .map_err(|p| p.to_err(py, &prefix, "track"))?
                .map_err(|e| tracking_err(py, &e, &prefix))?;
            to_python(py, &result)
        })
        .collect()
}
