//! `arcbiped.Robot`: any robot loaded from a URDF (binding of `arc_core::urdf::Robot` and the
//! arc-core algorithms). Each method converts numpy ↔ Rust, calls the core and maps errors;
//! batched methods release the GIL (`arc_core::algorithms` batch functions).

use arc_core::Workspace;
use arc_core::algorithms::{
    self, coriolis_matrix_into, forward_dynamics_into, gravity_into, mass_matrix_into, rnea_into,
};
use arc_core::urdf::{
    BaseKind, JointType, ParameterSelection, Robot, SelectedRegressor, UncertainParameter,
};
use nalgebra::{DMatrix, Vector3};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::conv::{self, Batch, RowMajor, Values};
use crate::errors::{ErrorKind, OrRaise, new_err};

/// A matrix and a vector returned together: (R, p) of a frame or (Y, f0) of the regressor.
type MatrixAndVector<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// The batched regressor's (Y (N, n, p), f0 (N, n)).
pub(crate) type BatchedRegressor<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray2<f64>>);

/// One entry of ``uncertain``: ``("link", name)``, ``("mass", name)``, ``("payload", frame)`` or
/// ``("payload", frame, (x, y, z))``.
fn read_choice(py: Python<'_>, item: &Bound<'_, PyAny>) -> PyResult<UncertainParameter> {
    let bad = || {
        new_err(
            py,
            ErrorKind::InvalidParameter,
            format!(
                "uncertain: expected (\"link\", name), (\"mass\", name), (\"payload\", frame) \
                 or (\"payload\", frame, (x, y, z)), got {item}"
            ),
        )
    };
    let parts: Vec<Bound<'_, PyAny>> = item
        .try_iter()
        .map_err(|_| bad())?
        .collect::<PyResult<_>>()?;
    let text = |k: usize| -> PyResult<String> {
        parts
            .get(k)
            .ok_or_else(bad)?
            .extract::<String>()
            .map_err(|_| bad())
    };
    match (text(0)?.as_str(), parts.len()) {
        ("link", 2) => Ok(UncertainParameter::Link(text(1)?)),
        ("mass", 2) => Ok(UncertainParameter::LinkMass(text(1)?)),
        ("payload", 2) => Ok(UncertainParameter::Payload {
            frame: text(1)?,
            offset: Vector3::zeros(),
        }),
        ("payload", 3) => {
            let offset = conv::read_vector("payload offset", &parts[2], 3)?;
            conv::ensure_finite(py, "payload offset", offset.as_slice())?;
            Ok(UncertainParameter::Payload {
                frame: text(1)?,
                offset: Vector3::from_column_slice(offset.as_slice()),
            })
        }
        _ => Err(bad()),
    }
}

/// A robot loaded from a URDF: its rigid-body dynamics, frames and Slotine–Li regressor.
///
/// q order is the order of :attr:`joint_names` (depth-first through the URDF, children in the
/// order their joints appear in the file); map by name when comparing with other tools. A
/// floating base puts six coordinates first: q = [x, y, z, yaw, pitch, roll, …] for the root
/// link at p = (x, y, z) with orientation R = R_z(yaw) R_y(pitch) R_x(roll). Fixed joints are
/// merged into their parent body; every link is a frame (:attr:`frame_names`). Arrays are
/// float64; single-state methods take length-``ndof`` vectors, ``*_batch`` methods take
/// (N, ``ndof``) arrays (one state per row) and release the GIL.
///
/// Build with :meth:`from_urdf`.
#[pyclass(module = "arcbiped", name = "Robot", frozen)]
pub struct PyRobot {
    robot: Robot,
    selection: ParameterSelection,
    scratch: Mutex<RobotScratch>,
}

/// The workspace and regressor scratch of the dynamics calls, behind the lock that makes a
/// `Robot` shareable by threads (the robot and its parameter selection never change after
/// loading). A call reads its inputs, locks the scratch for the core computation only (no
/// Python code runs while it is held, and it is never held across a release of the GIL: the
/// batched calls work on a copy) and builds its outputs after unlocking; a call waiting for it
/// detaches from the interpreter (`lock_py_attached`). Calls from several threads run one
/// after the other and give the serial results.
#[derive(Clone)]
struct RobotScratch {
    regressor: SelectedRegressor,
    ws: Workspace,
}

impl PyRobot {
    /// The loaded robot.
    pub(crate) fn core(&self) -> &Robot {
        &self.robot
    }

    /// The locked scratch (a panic while it was held cannot leave it half-written: every call
    /// overwrites the scratch it reads).
    fn scratch(&self, py: Python<'_>) -> MutexGuard<'_, RobotScratch> {
        self.scratch
            .lock_py_attached(py)
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// A copy of the scratch for a batched call (which releases the GIL).
    fn snapshot(&self, py: Python<'_>) -> RobotScratch {
        self.scratch(py).clone()
    }

    fn with_selection(
        py: Python<'_>,
        robot: Robot,
        choices: &[UncertainParameter],
    ) -> PyResult<Self> {
        let selection = robot.select_parameters(choices).or_raise(py)?;
        let scratch = RobotScratch {
            regressor: SelectedRegressor::new(robot.model(), &selection),
            ws: Workspace::new(robot.model()),
        };
        Ok(Self {
            scratch: Mutex::new(scratch),
            robot,
            selection,
        })
    }

    fn read(&self, py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Values> {
        let mut v = Values::new();
        conv::read_vector_into(name, obj, self.robot.ndof(), &mut v)?;
        conv::ensure_finite(py, name, &v)?;
        Ok(v)
    }

    /// Reads K length-n state vectors, each named, into `out` (in place: the hot single-state
    /// calls move no buffers).
    fn read_into<const K: usize>(
        &self,
        py: Python<'_>,
        inputs: [(&str, &Bound<'_, PyAny>); K],
        out: &mut [Values; K],
    ) -> PyResult<()> {
        let n = self.robot.ndof();
        for ((name, obj), values) in inputs.into_iter().zip(out.iter_mut()) {
            conv::read_vector_into(name, obj, n, values)?;
            conv::ensure_finite(py, name, values)?;
        }
        Ok(())
    }

    fn read_rows<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        obj: &Bound<'py, PyAny>,
    ) -> PyResult<Batch<'py>> {
        let n = self.robot.ndof();
        let b = conv::read_batch(name, obj, n)?;
        conv::ensure_finite_rows(py, name, b.as_slice(), n)?;
        Ok(b)
    }

    fn same_rows(&self, py: Python<'_>, batches: &[(&str, &Batch<'_>)]) -> PyResult<usize> {
        let n = self.robot.ndof();
        let rows = batches[0].1.rows();
        for (name, b) in batches {
            if b.rows() != rows {
                return Err(new_err(
                    py,
                    ErrorKind::Shape,
                    format!(
                        "{name}: expected shape ({rows}, {n}) like {}, got ({}, {n})",
                        batches[0].0,
                        b.rows()
                    ),
                ));
            }
        }
        Ok(rows)
    }

    fn read_choices(
        py: Python<'_>,
        uncertain: &Bound<'_, PyAny>,
    ) -> PyResult<Vec<UncertainParameter>> {
        uncertain
            .try_iter()?
            .map(|item| read_choice(py, &item?))
            .collect()
    }
}

#[pymethods]
impl PyRobot {
    /// Loads a robot from a URDF file path or from the URDF's XML text.
    ///
    /// :param path_or_xml: a file path, or the XML itself (recognised by a leading ``<``).
    /// :param base: ``"fixed"`` (the root link is the world) or ``"floating"`` (six coordinates
    ///     x, y, z, yaw, pitch, roll ahead of the tree).
    /// :param uncertain: the uncertain parameters β of :meth:`regressor`, a sequence of
    ///     ``("link", name)`` (the link's ten parameters about its origin in its frame),
    ///     ``("mass", name)`` (its mass at fixed geometry), ``("payload", frame)`` or
    ///     ``("payload", frame, (x, y, z))`` (a point mass at that point of the frame, nominal 0).
    ///     Default: the ten parameters of every moving link with mass.
    /// :raises UrdfError: for a file that is not XML or a URDF that is invalid or unsupported
    ///     (the message names the link or joint and its line and column).
    /// :raises InvalidParameterError: for an unknown base or a bad ``uncertain`` entry.
    #[staticmethod]
    #[pyo3(signature = (path_or_xml, base = "fixed", uncertain = None))]
    fn from_urdf(
        py: Python<'_>,
        path_or_xml: &str,
        base: &str,
        uncertain: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let base = base.parse::<BaseKind>().or_raise(py)?;
        let robot = Robot::from_urdf(path_or_xml, base).or_raise(py)?;
        let choices = match uncertain {
            Some(u) => Self::read_choices(py, u)?,
            None => robot.all_link_parameters(),
        };
        Self::with_selection(py, robot, &choices)
    }

    /// The same robot with another choice of uncertain parameters (see :meth:`from_urdf`).
    fn with_uncertain(&self, py: Python<'_>, uncertain: &Bound<'_, PyAny>) -> PyResult<Self> {
        let choices = Self::read_choices(py, uncertain)?;
        Self::with_selection(py, self.robot.clone(), &choices)
    }

    /// The URDF robot name.
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// ``"fixed"`` or ``"floating"``.
    #[getter]
    fn base(&self) -> &'static str {
        match self.robot.base() {
            BaseKind::Fixed => "fixed",
            BaseKind::Floating => "floating",
        }
    }

    /// Number of degrees of freedom n.
    #[getter]
    fn ndof(&self) -> usize {
        self.robot.ndof()
    }

    /// The joint names in q order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The joint types in q order: ``"revolute"``, ``"continuous"`` or ``"prismatic"``.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.robot
            .joints()
            .iter()
            .map(|j| match j.kind {
                JointType::Revolute => "revolute",
                JointType::Continuous => "continuous",
                JointType::Prismatic => "prismatic",
            })
            .collect()
    }

    /// Joint limits from the URDF, shape (n, 4): rows in q order, columns [lower, upper,
    /// effort, velocity] (rad or m, N·m or N, rad/s or m/s; ±inf where the URDF sets none).
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let values: Vec<f64> = self
            .robot
            .joints()
            .iter()
            .flat_map(|j| {
                [
                    j.limits.lower,
                    j.limits.upper,
                    j.limits.effort,
                    j.limits.velocity,
                ]
            })
            .collect();
        conv::batch_vectors_out(py, self.robot.ndof(), 4, values)
    }

    /// The frame names: every URDF link, root first.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.robot.links().iter().map(|l| l.name.clone()).collect()
    }

    /// Number of uncertain parameters p (length of β).
    #[getter]
    fn nparams(&self) -> usize {
        self.selection.nominal.len()
    }

    /// Names of the entries of β, e.g. ``"forearm_link.m"``, ``"payload@tool0.m"``.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.selection.names.clone()
    }

    /// β of the loaded robot (the URDF's values; 0 for payloads), shape (p,).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::vector_out(py, &self.selection.nominal)
    }

    /// M(q), shape (n, n), symmetric positive definite.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.read(py, "q", q)?;
        let n = self.robot.ndof();
        let mut m = DMatrix::zeros(n, n);
        let done = mass_matrix_into(self.robot.model(), &mut self.scratch(py).ws, &q, &mut m);
        done.or_raise(py)?;
        conv::matrix_out(py, &m)
    }

    /// C(q, q̇), shape (n, n), with Ṁ − 2C skew-symmetric (Christoffel-consistent).
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qd) = (self.read(py, "q", q)?, self.read(py, "qd", qd)?);
        let n = self.robot.ndof();
        let mut c = DMatrix::zeros(n, n);
        let done = coriolis_matrix_into(
            self.robot.model(),
            &mut self.scratch(py).ws,
            &q,
            &qd,
            &mut c,
        );
        done.or_raise(py)?;
        conv::matrix_out(py, &c)
    }

    /// G(q), shape (n,).
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.read(py, "q", q)?;
        let mut g = Values::from_elem(0.0, q.len());
        let done = gravity_into(self.robot.model(), &mut self.scratch(py).ws, &q, &mut g);
        done.or_raise(py)?;
        Ok(conv::vector_out(py, &g))
    }

    /// τ = M q̈ + C q̇ + G (RNEA), shape (n,).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut states: [Values; 3] = Default::default();
        self.read_into(py, [("q", q), ("qd", qd), ("qdd", qdd)], &mut states)?;
        let [q, qd, qdd] = &states;
        let mut tau = Values::from_elem(0.0, q.len());
        let done = rnea_into(
            self.robot.model(),
            &mut self.scratch(py).ws,
            q,
            qd,
            qdd,
            &mut tau,
        );
        done.or_raise(py)?;
        Ok(conv::vector_out(py, &tau))
    }

    /// q̈ = M⁻¹(τ − C q̇ − G), shape (n,).
    ///
    /// :raises NotPositiveDefiniteError: when M(q) is singular.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut states: [Values; 3] = Default::default();
        self.read_into(py, [("q", q), ("qd", qd), ("tau", tau)], &mut states)?;
        let [q, qd, tau] = &states;
        let mut qdd = Values::from_elem(0.0, q.len());
        let done = forward_dynamics_into(
            self.robot.model(),
            &mut self.scratch(py).ws,
            q,
            qd,
            tau,
            &mut qdd,
        );
        done.or_raise(py)?;
        Ok(conv::vector_out(py, &qdd))
    }

    /// The frame's orientation R (3, 3; frame axes as columns, world coordinates) and origin
    /// p (3,; m, world) at q.
    ///
    /// :raises InvalidParameterError: for an unknown frame.
    fn frame_placement<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<MatrixAndVector<'py>> {
        let q = self.read(py, "q", q)?;
        let placement = self
            .robot
            .frame_placement(&mut self.scratch(py).ws, &q, frame);
        let (r, p) = placement.or_raise(py)?;
        Ok((
            conv::matrix_out(py, &r)?,
            conv::vector_out(py, p.as_slice()),
        ))
    }

    /// The frame origin's world position p (3,; m) at q.
    ///
    /// :raises InvalidParameterError: for an unknown frame.
    fn frame_position<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.read(py, "q", q)?;
        let placement = self
            .robot
            .frame_placement(&mut self.scratch(py).ws, &q, frame);
        let (_, p) = placement.or_raise(py)?;
        Ok(conv::vector_out(py, p.as_slice()))
    }

    /// The frame Jacobian, shape (6, n), world coordinates at the frame origin: rows 0–2 the
    /// angular velocity ω, rows 3–5 the origin's velocity ṗ, (ω; ṗ) = J q̇ (Pinocchio's
    /// LOCAL_WORLD_ALIGNED Jacobian with its row blocks swapped).
    ///
    /// :raises InvalidParameterError: for an unknown frame.
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.read(py, "q", q)?;
        let mut jac = DMatrix::zeros(6, self.robot.ndof());
        let done = self
            .robot
            .frame_jacobian_into(&mut self.scratch(py).ws, &q, frame, &mut jac);
        done.or_raise(py)?;
        conv::matrix_out(py, &jac)
    }

    /// The Slotine–Li regressor of the chosen parameters: (Y, f0) with Y shape (n, p) and f0
    /// shape (n,) such that M q̈_r + C(q, q̇) q̇_r + G = Y β + f0 (paper eq. (3)).
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdr: &Bound<'py, PyAny>,
        qddr: &Bound<'py, PyAny>,
    ) -> PyResult<MatrixAndVector<'py>> {
        let mut states: [Values; 4] = Default::default();
        let inputs = [("q", q), ("qd", qd), ("qdr", qdr), ("qddr", qddr)];
        self.read_into(py, inputs, &mut states)?;
        let [q, qd, qdr, qddr] = &states;
        let n = self.robot.ndof();
        let (mut y, mut f0) = (RowMajor::default(), Values::new());
        y.set_zeros(n, self.nparams());
        f0.resize(n, 0.0);
        let done = {
            let mut guard = self.scratch(py);
            let st = &mut *guard;
            st.regressor.regressor_rows_into(
                self.robot.model(),
                &mut st.ws,
                q,
                qd,
                qdr,
                qddr,
                y.as_mut_slice(),
                &mut f0,
            )
        };
        done.or_raise(py)?;
        Ok((y.to_pyarray(py)?, conv::vector_out(py, &f0)))
    }

    /// M(q) for each row: shape (N, n, n).
    fn mass_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let qs = self.read_rows(py, "qs", qs)?;
        let (rows, n) = (qs.rows(), self.robot.ndof());
        let (model, mut scratch, q) = (self.robot.model(), self.snapshot(py), qs.as_slice());
        let ws = &mut scratch.ws;
        let mut out = vec![0.0; rows * n * n];
        py.detach(|| algorithms::mass_matrix_batch(model, ws, q, &mut out))
            .or_raise(py)?;
        conv::batch_matrices_out(py, (rows, n, n), out)
    }

    /// C(q, q̇) for each row: shape (N, n, n).
    fn coriolis_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (qs, qds) = (
            self.read_rows(py, "qs", qs)?,
            self.read_rows(py, "qds", qds)?,
        );
        let rows = self.same_rows(py, &[("qs", &qs), ("qds", &qds)])?;
        let n = self.robot.ndof();
        let (model, mut scratch) = (self.robot.model(), self.snapshot(py));
        let ws = &mut scratch.ws;
        let (q, qd) = (qs.as_slice(), qds.as_slice());
        let mut out = vec![0.0; rows * n * n];
        py.detach(|| algorithms::coriolis_matrix_batch(model, ws, q, qd, &mut out))
            .or_raise(py)?;
        conv::batch_matrices_out(py, (rows, n, n), out)
    }

    /// G(q) for each row: shape (N, n).
    fn gravity_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let qs = self.read_rows(py, "qs", qs)?;
        let (rows, n) = (qs.rows(), self.robot.ndof());
        let (model, mut scratch, q) = (self.robot.model(), self.snapshot(py), qs.as_slice());
        let ws = &mut scratch.ws;
        let mut out = vec![0.0; rows * n];
        py.detach(|| algorithms::gravity_batch(model, ws, q, &mut out))
            .or_raise(py)?;
        conv::batch_vectors_out(py, rows, n, out)
    }

    /// τ = M q̈ + C q̇ + G for each row: shape (N, n).
    fn inverse_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        qdds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (qs, qds) = (
            self.read_rows(py, "qs", qs)?,
            self.read_rows(py, "qds", qds)?,
        );
        let qdds = self.read_rows(py, "qdds", qdds)?;
        let rows = self.same_rows(py, &[("qs", &qs), ("qds", &qds), ("qdds", &qdds)])?;
        let n = self.robot.ndof();
        let (model, mut scratch) = (self.robot.model(), self.snapshot(py));
        let ws = &mut scratch.ws;
        let (q, qd, qdd) = (qs.as_slice(), qds.as_slice(), qdds.as_slice());
        let mut out = vec![0.0; rows * n];
        py.detach(|| algorithms::inverse_dynamics_batch(model, ws, q, qd, qdd, &mut out))
            .or_raise(py)?;
        conv::batch_vectors_out(py, rows, n, out)
    }

    /// q̈ = M⁻¹(τ − C q̇ − G) for each row: shape (N, n).
    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        taus: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (qs, qds) = (
            self.read_rows(py, "qs", qs)?,
            self.read_rows(py, "qds", qds)?,
        );
        let taus = self.read_rows(py, "taus", taus)?;
        let rows = self.same_rows(py, &[("qs", &qs), ("qds", &qds), ("taus", &taus)])?;
        let n = self.robot.ndof();
        let (model, mut scratch) = (self.robot.model(), self.snapshot(py));
        let ws = &mut scratch.ws;
        let (q, qd, tau) = (qs.as_slice(), qds.as_slice(), taus.as_slice());
        let mut out = vec![0.0; rows * n];
        py.detach(|| algorithms::forward_dynamics_batch(model, ws, q, qd, tau, &mut out))
            .or_raise(py)?;
        conv::batch_vectors_out(py, rows, n, out)
    }

    /// (Y, f0) for each row: shapes (N, n, p) and (N, n).
    fn regressor_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        qdrs: &Bound<'py, PyAny>,
        qddrs: &Bound<'py, PyAny>,
    ) -> PyResult<BatchedRegressor<'py>> {
        let (qs, qds) = (
            self.read_rows(py, "qs", qs)?,
            self.read_rows(py, "qds", qds)?,
        );
        let (qdrs, qddrs) = (
            self.read_rows(py, "qdrs", qdrs)?,
            self.read_rows(py, "qddrs", qddrs)?,
        );
        let rows = self.same_rows(
            py,
            &[
                ("qs", &qs),
                ("qds", &qds),
                ("qdrs", &qdrs),
                ("qddrs", &qddrs),
            ],
        )?;
        let (model, mut scratch) = (self.robot.model(), self.snapshot(py));
        let (n, p) = (self.robot.ndof(), scratch.regressor.nparams());
        let (ws, regressor) = (&mut scratch.ws, &mut scratch.regressor);
        let (q, qd, qdr, qddr) = (
            qs.as_slice(),
            qds.as_slice(),
            qdrs.as_slice(),
            qddrs.as_slice(),
        );
        let mut y = vec![0.0; rows * n * p];
        let mut f0 = vec![0.0; rows * n];
        py.detach(|| regressor.regressor_batch(model, ws, q, qd, qdr, qddr, &mut y, &mut f0))
            .or_raise(py)?;
        Ok((
            conv::batch_matrices_out(py, (rows, n, p), y)?,
            conv::batch_vectors_out(py, rows, n, f0)?,
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, ndof={}, base={:?}, nparams={})",
            self.robot.name(),
            self.robot.ndof(),
            self.base(),
            self.selection.nominal.len()
        )
    }
}
