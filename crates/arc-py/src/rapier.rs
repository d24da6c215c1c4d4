//! `_native.simulate_rapier`: the same setup on the independent rapier plant (Tier B of
//! `rapier_plant`: free-root multibody, contact impacts, a held stance foot), the controller
//! computing torques from arcbiped's own model. Returns the `simulate` dict plus a `plant`
//! dict with what only a contact plant has (foot slip, per-touchdown impulses and rates next
//! to arcbiped's impact map at rapier's pre-impact state).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rapier_plant::{ContactOptions, WalkError, WalkOptions, WalkResult, walk_on_rapier};

use crate::errors::{ErrorKind, catch_panic, new_err, setup_err};
use crate::interrupt::detach_interruptible;
use crate::simulation::with_metrics;
use crate::tree::read_setup_py;

fn walk_err(py: Python<'_>, err: &WalkError) -> PyErr {
    match err {
        WalkError::Setup(e) => setup_err(py, e, ""),
        other => new_err(py, ErrorKind::InvalidParameter, other.to_string()),
    }
}

fn plant_dict<'py>(py: Python<'py>, w: &WalkResult, dt: f64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", "rapier")?;
    d.set_item("dt", dt)?;
    d.set_item("slip", w.slip.clone())?;
    d.set_item("sink", w.sink.clone())?;
    d.set_item("rapier_steps", w.rapier_steps)?;
    d.set_item("missed_anticipations", w.missed_anticipations)?;
    d.set_item("scuff_impulse_max", w.scuff_impulse_max)?;
    let touchdowns = PyList::empty(py);
    for t in &w.touchdowns {
        let td = PyDict::new(py);
        td.set_item("step", t.step)?;
        td.set_item("t", t.t)?;
        td.set_item("contact_steps", t.contact_steps)?;
        td.set_item(
            "contact_normal_impulse",
            t.contact_normal_impulse.as_slice().to_vec(),
        )?;
        td.set_item(
            "landing_velocity_before",
            t.landing_velocity[0].as_slice().to_vec(),
        )?;
        td.set_item(
            "landing_velocity_after",
            t.landing_velocity[1].as_slice().to_vec(),
        )?;
        td.set_item("qd_plus", t.qd_plus.to_vec())?;
        td.set_item("qd_plus_window", t.qd_plus_window.to_vec())?;
        td.set_item("map_qd_plus", t.map.qd_plus.to_vec())?;
        td.set_item("contact_impulse", t.contact_impulse.as_slice().to_vec())?;
        td.set_item("impulse_window", t.impulse_window.as_slice().to_vec())?;
        td.set_item("map_impulse", t.map.impulse.as_slice().to_vec())?;
        td.set_item("old_foot_vertical_velocity", t.old_foot_vertical_velocity)?;
        touchdowns.append(td)?;
    }
    d.set_item("touchdowns", touchdowns)?;
    Ok(d)
}

/// Runs the setup on the rapier plant (GIL released): the controller and gait of the setup,
/// the true masses in rapier, rapier and the controller stepping every ``dt`` seconds.
///
/// :param setup: a setup dict (as for ``simulate``).
/// :param dt: rapier's time step and the control period (s); the paper's gains need
///     ``dt`` ≤ 2e-5 for an impact close to the rigid map (at 5e-5 it still walks, with
///     post-impact rates off by up to 4 rad/s; at 1e-4 it fails, as on the ideal plant).
/// :returns: the ``simulate`` dict plus ``plant`` (``name``, ``dt``, ``slip`` and ``sink`` per
///     step in m, ``touchdowns``: rapier's post-impact rates and landing impulse (over the
///     ``contact_steps`` its contact took to complete the impact) next to arcbiped's impact
///     map at rapier's pre-impact state).
/// :raises InvalidParameterError: an invalid setup or a non-positive ``dt``.
#[pyfunction]
#[pyo3(signature = (setup, dt = 1e-5))]
pub fn simulate_rapier<'py>(setup: &Bound<'py, PyAny>, dt: f64) -> PyResult<Bound<'py, PyDict>> {
    let py = setup.py();
    if !(dt.is_finite() && dt > 0.0) {
        return Err(new_err(
            py,
            ErrorKind::InvalidParameter,
            format!("dt: expected a positive time step (s), got {dt}"),
        ));
    }
    let s = read_setup_py(setup)?;
    let run = detach_interruptible(py, |cancel| {
        let options = WalkOptions {
            contact: ContactOptions {
                dt,
                ..ContactOptions::default()
            },
            cancel: Some(cancel),
            ..WalkOptions::default()
        };
        catch_panic(|| walk_on_rapier(&s, &options))
    })?;
    let walk = match run {
        Ok(Ok(w)) => w,
        Ok(Err(e)) => return Err(walk_err(py, &e)),
        Err(p) => return Err(p.to_err(py, "", "the rapier plant")),
    };
    let plant = plant_dict(py, &walk, dt)?;
    let d = with_metrics(py, walk.result, s.robot.masses)?;
    d.set_item("plant", plant)?;
    Ok(d)
}
