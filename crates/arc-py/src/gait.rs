//! `arcbiped._native.Gait`: the reference gait of a setup (binding of `biped_dyn::gait::Gait`
//! with the real impact map `EstimatedImpactMap` of the setup's robot geometry).

use biped_dyn::NDOF;
use biped_dyn::gait::{Gait, GaitError};
use biped_dyn::simulation::{EstimatedImpactMap, Setup};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use pyo3::types::PyDict;
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::conv;
use crate::errors::{ErrorKind, gait_kind, new_err, setup_err};
use crate::tree::read_setup_py;

fn gait_err(py: Python<'_>, err: &GaitError) -> PyErr {
    new_err(py, gait_kind(err), err.to_string())
}

/// The planned reference gait q_d(t) of a setup (docs/model.md §3.2): one Bezier polynomial per
/// step on the global clock, replanned at every impact from a mass estimate.
///
/// :param setup: a setup dict (None: the paper's); its robot, gait and the initial estimate
///     (β̂(0), or the true masses for ``computed_torque``) are used.
/// :raises InvalidParameterError: invalid setup or an unrealisable gait.
#[pyclass(module = "arcbiped._native", name = "Gait", frozen)]
pub struct PyGait {
    state: Mutex<GaitState>,
}

/// The gait and its impact map, behind the lock that makes a `Gait` shareable by threads: a
/// call reads its inputs, locks the state for the core computation only (no Python code runs
/// while it is held, and the GIL is never released while it is) and builds its outputs after
/// unlocking; a call waiting for it detaches from the interpreter (`lock_py_attached`). Calls
/// from several threads run one after the other and give the serial results.
struct GaitState {
    gait: Gait,
    reset: EstimatedImpactMap,
}

impl PyGait {
    /// The locked state (taken back after a panic, which reaches Python as a PanicException:
    /// the gait is then as the core left it; on an error the core leaves it unchanged).
    fn state(&self, py: Python<'_>) -> MutexGuard<'_, GaitState> {
        self.state
            .lock_py_attached(py)
            .unwrap_or_else(PoisonError::into_inner)
    }
}

#[pymethods]
impl PyGait {
    #[new]
    #[pyo3(signature = (setup = None))]
    fn new(py: Python<'_>, setup: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let s = match setup {
            None => Setup::paper(biped_dyn::simulation::ControllerCase::Arc),
            Some(d) => read_setup_py(d)?,
        };
        let gait = s.build_gait().map_err(|e| setup_err(py, &e, ""))?;
        Ok(Self {
            state: Mutex::new(GaitState {
                gait,
                reset: EstimatedImpactMap::new(s.robot),
            }),
        })
    }

    /// (q_d, q̇_d, q̈_d) at global time ``t`` (s), each shape (9,), in the active step's
    /// stance coordinates.
    ///
    /// :raises InvalidParameterError: if the phase leaves the allowed range.
    #[allow(clippy::type_complexity, reason = "the (q_d, qd_d, qdd_d) triple")]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        let sampled = self.state(py).gait.sample(t, &mut q, &mut qd, &mut qdd);
        sampled.map_err(|e| gait_err(py, &e))?;
        Ok((
            conv::vector_out(py, &q),
            conv::vector_out(py, &qd),
            conv::vector_out(py, &qdd),
        ))
    }

    /// The phase s = (t − τ_k)/T_s of the active step at time ``t`` (s).
    fn phase(&self, py: Python<'_>, t: f64) -> f64 {
        self.state(py).gait.phase(t)
    }

    /// The active step index k (1-based).
    #[getter]
    fn step_index(&self, py: Python<'_>) -> usize {
        self.state(py).gait.step_index()
    }

    /// The active step's stance leg, ``"left"`` or ``"right"``.
    #[getter]
    fn stance(&self, py: Python<'_>) -> &'static str {
        self.state(py).gait.side().name()
    }

    /// The step period T_s (s).
    #[getter]
    fn period(&self, py: Python<'_>) -> f64 {
        self.state(py).gait.period()
    }

    /// τ_k = (k − 1) T_s, the planned start of the active step (s).
    #[getter]
    fn planned_step_start(&self, py: Python<'_>) -> f64 {
        self.state(py).gait.planned_step_start()
    }

    /// T_k, the actual start of the active step (s).
    #[getter]
    fn actual_step_start(&self, py: Python<'_>) -> f64 {
        self.state(py).gait.actual_step_start()
    }

    /// The time after which the touchdown guard is armed (s).
    #[getter]
    fn guard_arm_time(&self, py: Python<'_>) -> f64 {
        self.state(py).gait.guard_arm_time()
    }

    /// The active step's Bezier coefficients α_{k,0..M}, shape (M + 1, 9) (rad).
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (rows, flat) = {
            let st = self.state(py);
            let c = st.gait.coefficients();
            let flat: Vec<f64> = c.iter().flat_map(|row| row.iter().copied()).collect();
            (c.len(), flat)
        };
        conv::batch_vectors_out(py, rows, NDOF, flat)
    }

    /// Replans at an impact ending the active step at time ``t`` (s) with the estimate
    /// ``beta_hat`` = [m1, m2, mT] (kg): the next step's first two coefficients make the
    /// planned pre-impact state map, under the real impact map with these masses (floored at
    /// the gait's mass floor), to the planned post-impact state. Advances the step.
    ///
    /// :returns: the re-plan report (dict).
    /// :raises InvalidParameterError: a plan check fails (strict checks) or t precedes the step.
    fn on_impact<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        beta_hat: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = conv::read_vector("beta_hat", beta_hat, 3)?;
        conv::ensure_finite(py, "beta_hat", b.as_slice())?;
        let beta = [b.as_slice()[0], b.as_slice()[1], b.as_slice()[2]];
        let replanned = {
            let mut guard = self.state(py);
            let st = &mut *guard;
            let side = st.gait.side();
            st.gait.on_impact(t, side, beta, &mut st.reset).copied()
        };
        let r = replanned.map_err(|e| gait_err(py, &e))?;
        let d = PyDict::new(py);
        d.set_item("step", r.step)?;
        d.set_item("stance", r.side.name())?;
        d.set_item("time", r.time)?;
        d.set_item("planned_time", r.planned_time)?;
        d.set_item("beta_hat", conv::vector_out(py, &r.beta_hat))?;
        d.set_item("planning_masses", conv::vector_out(py, &r.planning_masses))?;
        d.set_item("mass_floored", r.mass_floored.to_vec())?;
        d.set_item("alpha0", conv::vector_out(py, &r.alpha0))?;
        d.set_item("alpha1", conv::vector_out(py, &r.alpha1))?;
        d.set_item("min_swing_height", r.check.min_height)?;
        d.set_item("max_swing_height", r.check.max_height)?;
        d.set_item(
            "liftoff_velocity",
            conv::vector_out(py, r.check.liftoff_velocity.as_slice()),
        )?;
        d.set_item(
            "touchdown_velocity",
            conv::vector_out(py, r.check.touchdown_velocity.as_slice()),
        )?;
        d.set_item(
            "touchdown_position",
            conv::vector_out(py, r.check.touchdown_position.as_slice()),
        )?;
        d.set_item("violation", r.violation.map(|v| v.to_string()))?;
        Ok(d)
    }

    /// The planned swing-foot position (m) and velocity (m/s), world frame of the active
    /// step, at phase ``s``; each shape (3,).
    #[allow(clippy::type_complexity, reason = "the (position, velocity) pair")]
    fn swing_foot_reference<'py>(
        &self,
        py: Python<'py>,
        s: f64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        if !s.is_finite() {
            return Err(new_err(
                py,
                ErrorKind::NonFinite,
                format!("s: not finite ({s})"),
            ));
        }
        let reference = self.state(py).gait.swing_foot_reference(s);
        let (p, v) = reference.map_err(|e| gait_err(py, &e))?;
        Ok((
            conv::vector_out(py, p.as_slice()),
            conv::vector_out(py, v.as_slice()),
        ))
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let st = self.state(py);
        format!(
            "Gait(step_index={}, stance={:?}, period={})",
            st.gait.step_index(),
            st.gait.side().name(),
            st.gait.period()
        )
    }
}
