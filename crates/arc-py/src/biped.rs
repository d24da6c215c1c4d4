//! `arcbiped.Biped`: the 9-DOF biped's dynamics for one stance side (binding of
//! `biped_dyn::Biped`). Each method converts numpy ↔ Rust, calls the core and maps errors;
//! batched methods release the GIL and run in parallel in `biped_dyn::batch`.

use biped_dyn::batch::{self, BatchError};
use biped_dyn::{Biped, BipedParams, NDOF, NPARAMS, Side, impact_map, to_urdf};
use nalgebra::{DMatrix, DVector};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::sync::MutexExt;
use std::sync::{Mutex, MutexGuard, PoisonError};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, Batch, Values};
use crate::errors::{ErrorKind, OrRaise, dynamics_kind, new_err};

/// Number of inertial parameters of the full regressor (10 per body, 9 bodies).
const NPARAMS_FULL: usize = 90;

fn batch_err(py: Python<'_>, err: &BatchError) -> PyErr {
    new_err(py, dynamics_kind(&err.source), err.to_string())
}

fn parse_side(py: Python<'_>, stance: &str) -> PyResult<Side> {
    Side::from_name(stance).ok_or_else(|| {
        new_err(
            py,
            ErrorKind::InvalidParameter,
            format!("stance: expected 'left' or 'right', got {stance:?}"),
        )
    })
}

/// The paper's 9-DOF fully actuated 3-D biped (Design C), standing on one leg.
///
/// Joint order q = [stance ankle yaw, roll, pitch, stance knee, stance hip pitch, roll,
/// swing hip roll, pitch, swing knee] (docs/conventions.md). Arrays are float64; single-state
/// methods take length-9 vectors, ``*_batch`` methods take (N, 9) arrays (one state per row),
/// release the GIL and run in parallel.
///
/// :param masses: true link masses β = [m1 lower limb, m2 upper limb, mT trunk] in kg
///     (default: the paper's [0.4, 0.8, 4.8]).
/// :param stance: ``"left"`` or ``"right"``, the stance leg.
/// :raises InvalidParameterError: for a non-positive or non-finite mass or an unknown side.
#[pyclass(module = "arcbiped", name = "Biped", frozen)]
pub struct PyBiped {
    state: Mutex<BipedState>,
}

/// The dynamics object and its output buffers, behind the lock that makes a `Biped` shareable
/// by threads: a call locks it with the GIL held and never across a release of the GIL (the
/// batched calls work on a copy), and a call waiting for it detaches from the interpreter
/// (`lock_py_attached`), so Python code run while it is held (an input's `__array__`) cannot
/// deadlock; calls from several threads run one after the other and give the serial results.
struct BipedState {
    inner: Biped,
    matrix: DMatrix<f64>,
    y: DMatrix<f64>,
    f0: DVector<f64>,
    y_full: DMatrix<f64>,
}

impl PyBiped {
    /// The locked state (a panic while it was held cannot leave it half-written: every call
    /// overwrites the buffers it reads).
    fn state(&self, py: Python<'_>) -> MutexGuard<'_, BipedState> {
        self.state
            .lock_py_attached(py)
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// A copy of the dynamics object for a batched call (which releases the GIL).
    fn snapshot(&self, py: Python<'_>) -> Biped {
        self.state(py).inner.clone()
    }

    fn read(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Values> {
        let mut v = Values::new();
        conv::read_vector_into(name, obj, NDOF, &mut v)?;
        conv::ensure_finite(py, name, &v)?;
        Ok(v)
    }

    fn read_state(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; NDOF]> {
        let v = Self::read(py, name, obj)?;
        let mut out = [0.0; NDOF];
        out.copy_from_slice(&v);
        Ok(out)
    }

    fn read_rows<'py>(
        py: Python<'py>,
        name: &str,
        obj: &Bound<'py, PyAny>,
    ) -> PyResult<Batch<'py>> {
        let b = conv::read_batch(name, obj, NDOF)?;
        conv::ensure_finite_rows(py, name, b.as_slice(), NDOF)?;
        Ok(b)
    }

    fn same_rows(py: Python<'_>, batches: &[(&str, &Batch<'_>)]) -> PyResult<usize> {
        let rows = batches[0].1.rows();
        for (name, b) in batches {
            if b.rows() != rows {
                return Err(new_err(
                    py,
                    ErrorKind::Shape,
                    format!(
                        "{name}: expected shape ({rows}, {NDOF}) like {}, got ({}, {NDOF})",
                        batches[0].0,
                        b.rows()
                    ),
                ));
            }
        }
        Ok(rows)
    }
}

#[pymethods]
impl PyBiped {
    #[new]
    #[pyo3(signature = (masses = None, stance = "left"))]
    fn new(py: Python<'_>, masses: Option<&Bound<'_, PyAny>>, stance: &str) -> PyResult<Self> {
        let side = parse_side(py, stance)?;
        let mut params = BipedParams::paper();
        if let Some(m) = masses {
            let m = conv::read_vector("masses", m, NPARAMS)?;
            conv::ensure_finite(py, "masses", m.as_slice())?;
            params.masses.copy_from_slice(m.as_slice());
        }
        let inner = Biped::new(params, side).or_raise(py)?;
        Ok(Self {
            state: Mutex::new(BipedState {
                inner,
                matrix: DMatrix::zeros(NDOF, NDOF),
                y: DMatrix::zeros(NDOF, NPARAMS),
                f0: DVector::zeros(NDOF),
                y_full: DMatrix::zeros(NDOF, NPARAMS_FULL),
            }),
        })
    }

    /// Number of joints (9).
    #[getter]
    fn ndof(&self) -> usize {
        NDOF
    }

    /// The true masses β = [m1, m2, mT] (kg), shape (3,).
    #[getter]
    fn beta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        conv::vector_out(py, &st.inner.beta())
    }

    /// The stance leg, ``"left"`` or ``"right"``.
    #[getter]
    fn stance(&self, py: Python<'_>) -> &'static str {
        let mut guard = self.state(py);
        let st = &mut *guard;
        st.inner.side().name()
    }

    /// The joint names in q order.
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        biped_dyn::model::JOINT_NAMES.to_vec()
    }

    /// M(q), shape (9, 9), symmetric positive definite.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let q = Self::read(py, "q", q)?;
        st.inner.mass_matrix_into(&q, &mut st.matrix).or_raise(py)?;
        conv::matrix_out(py, &st.matrix)
    }

    /// C(q, q̇), shape (9, 9), with Ṁ − 2C skew-symmetric (Christoffel-consistent).
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        st.inner
            .coriolis_matrix_into(&q, &qd, &mut st.matrix)
            .or_raise(py)?;
        conv::matrix_out(py, &st.matrix)
    }

    /// G(q), shape (9,).
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let q = Self::read(py, "q", q)?;
        let mut g = [0.0; NDOF];
        st.inner.gravity_into(&q, &mut g).or_raise(py)?;
        Ok(conv::vector_out(py, &g))
    }

    /// τ = M(q) q̈ + C(q, q̇) q̇ + G(q), shape (9,).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd, qdd) = (
            Self::read(py, "q", q)?,
            Self::read(py, "qd", qd)?,
            Self::read(py, "qdd", qdd)?,
        );
        let mut tau = [0.0; NDOF];
        st.inner
            .inverse_dynamics_into(&q, &qd, &qdd, &mut tau)
            .or_raise(py)?;
        Ok(conv::vector_out(py, &tau))
    }

    /// q̈ = M⁻¹(τ − C q̇ − G), shape (9,).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd, tau) = (
            Self::read(py, "q", q)?,
            Self::read(py, "qd", qd)?,
            Self::read(py, "tau", tau)?,
        );
        let mut qdd = [0.0; NDOF];
        st.inner
            .forward_dynamics_into(&q, &qd, &tau, &mut qdd)
            .or_raise(py)?;
        Ok(conv::vector_out(py, &qdd))
    }

    /// M(q) q̈_r + C(q, q̇) q̇_r + G(q) with the true masses, shape (9,).
    fn slotine_li<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdr: &Bound<'py, PyAny>,
        qddr: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        let (qdr, qddr) = (Self::read(py, "qdr", qdr)?, Self::read(py, "qddr", qddr)?);
        let mut tau = [0.0; NDOF];
        st.inner
            .slotine_li_into(&q, &qd, &qdr, &qddr, &mut tau)
            .or_raise(py)?;
        Ok(conv::vector_out(py, &tau))
    }

    /// The Slotine–Li regressor: (Y, f0) with M q̈_r + C q̇_r + G = f0 + Y β;
    /// Y has shape (9, 3) (columns m1, m2, mT), f0 shape (9,) (identically 0 for this robot).
    #[allow(
        clippy::type_complexity,
        reason = "the (Y, f0) pair the Python API returns"
    )]
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdr: &Bound<'py, PyAny>,
        qddr: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>)> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        let (qdr, qddr) = (Self::read(py, "qdr", qdr)?, Self::read(py, "qddr", qddr)?);
        st.inner
            .regressor_into(&q, &qd, &qdr, &qddr, &mut st.y, &mut st.f0)
            .or_raise(py)?;
        Ok((
            conv::matrix_out(py, &st.y)?,
            conv::vector_out(py, st.f0.as_slice()),
        ))
    }

    /// The full Slotine–Li regressor in the ten inertial parameters of each of the 9 bodies,
    /// shape (9, 90), columns body-major in the order [m, mc_x, mc_y, mc_z, I_xx, I_xy, I_yy,
    /// I_xz, I_yz, I_zz] about the body origin (Pinocchio's order).
    fn full_regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdr: &Bound<'py, PyAny>,
        qddr: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        let (qdr, qddr) = (Self::read(py, "qdr", qdr)?, Self::read(py, "qddr", qddr)?);
        st.inner
            .full_regressor_into(&q, &qd, &qdr, &qddr, &mut st.y_full)
            .or_raise(py)?;
        conv::matrix_out(py, &st.y_full)
    }

    /// The full parameter vector π (90,), so that ``full_regressor(...) @ parameters()`` is
    /// the Slotine–Li torque.
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        conv::vector_out(py, &st.inner.model().params_full())
    }

    /// Kinetic energy ½ q̇ᵀ M(q) q̇ (J).
    fn kinetic_energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        st.inner.kinetic_energy(&q, &qd).or_raise(py)
    }

    /// Potential energy relative to the ground (J).
    fn potential_energy(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let q = Self::read(py, "q", q)?;
        st.inner.potential_energy(&q).or_raise(py)
    }

    /// Swing foot (swing shank tip) position in the world frame (m), shape (3,); [2] is z_sw.
    fn swing_foot_position<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let q = Self::read(py, "q", q)?;
        let p = st.inner.swing_foot_position(&q).or_raise(py)?;
        Ok(conv::vector_out(py, p.as_slice()))
    }

    /// Swing foot velocity in the world frame (m/s), shape (3,); [2] is ż_sw.
    fn swing_foot_velocity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (Self::read(py, "q", q)?, Self::read(py, "qd", qd)?);
        let v = st.inner.swing_foot_velocity(&q, &qd).or_raise(py)?;
        Ok(conv::vector_out(py, v.as_slice()))
    }

    /// A URDF of this robot: root link ``stance_foot``, joint order = q order, links
    /// ``stance_shank``, ``stance_thigh``, ``trunk``, ``swing_thigh``, ``swing_shank`` and the
    /// frame ``swing_foot`` at the swing shank tip.
    fn to_urdf(&self, py: Python<'_>) -> String {
        let mut guard = self.state(py);
        let st = &mut *guard;
        to_urdf(st.inner.params(), st.inner.side())
    }

    /// M(q) for each row of ``qs`` (N, 9): shape (N, 9, 9).
    fn mass_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let qs = Self::read_rows(py, "qs", qs)?;
        let rows = qs.rows();
        let (q, biped) = (qs.as_slice(), &self.snapshot(py));
        let mut out = vec![0.0; rows * NDOF * NDOF];
        py.detach(|| batch::mass_matrix_batch(biped, q, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_matrices_out(py, (rows, NDOF, NDOF), out)
    }

    /// C(q, q̇) for each row: shape (N, 9, 9).
    fn coriolis_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (qs, qds) = (
            Self::read_rows(py, "qs", qs)?,
            Self::read_rows(py, "qds", qds)?,
        );
        let rows = Self::same_rows(py, &[("qs", &qs), ("qds", &qds)])?;
        let (q, qd, biped) = (qs.as_slice(), qds.as_slice(), &self.snapshot(py));
        let mut out = vec![0.0; rows * NDOF * NDOF];
        py.detach(|| batch::coriolis_matrix_batch(biped, q, qd, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_matrices_out(py, (rows, NDOF, NDOF), out)
    }

    /// G(q) for each row: shape (N, 9).
    fn gravity_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let qs = Self::read_rows(py, "qs", qs)?;
        let rows = qs.rows();
        let (q, biped) = (qs.as_slice(), &self.snapshot(py));
        let mut out = vec![0.0; rows * NDOF];
        py.detach(|| batch::gravity_batch(biped, q, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_vectors_out(py, rows, NDOF, out)
    }

    /// τ = M q̈ + C q̇ + G for each row: shape (N, 9).
    fn inverse_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        qdds: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (qs, qds, qdds) = (
            Self::read_rows(py, "qs", qs)?,
            Self::read_rows(py, "qds", qds)?,
            Self::read_rows(py, "qdds", qdds)?,
        );
        let rows = Self::same_rows(py, &[("qs", &qs), ("qds", &qds), ("qdds", &qdds)])?;
        let (q, qd, qdd, biped) = (
            qs.as_slice(),
            qds.as_slice(),
            qdds.as_slice(),
            &self.snapshot(py),
        );
        let mut out = vec![0.0; rows * NDOF];
        py.detach(|| batch::inverse_dynamics_batch(biped, q, qd, qdd, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_vectors_out(py, rows, NDOF, out)
    }

    /// q̈ = M⁻¹(τ − C q̇ − G) for each row: shape (N, 9).
    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        taus: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (qs, qds, taus) = (
            Self::read_rows(py, "qs", qs)?,
            Self::read_rows(py, "qds", qds)?,
            Self::read_rows(py, "taus", taus)?,
        );
        let rows = Self::same_rows(py, &[("qs", &qs), ("qds", &qds), ("taus", &taus)])?;
        let (q, qd, tau, biped) = (
            qs.as_slice(),
            qds.as_slice(),
            taus.as_slice(),
            &self.snapshot(py),
        );
        let mut out = vec![0.0; rows * NDOF];
        py.detach(|| batch::forward_dynamics_batch(biped, q, qd, tau, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_vectors_out(py, rows, NDOF, out)
    }

    /// (Y, f0) for each row, as `regressor`: shapes (N, 9, 3) and (N, 9).
    fn regressor_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        qds: &Bound<'py, PyAny>,
        qdrs: &Bound<'py, PyAny>,
        qddrs: &Bound<'py, PyAny>,
    ) -> PyResult<crate::robot::BatchedRegressor<'py>> {
        let (qs, qds) = (
            Self::read_rows(py, "qs", qs)?,
            Self::read_rows(py, "qds", qds)?,
        );
        let (qdrs, qddrs) = (
            Self::read_rows(py, "qdrs", qdrs)?,
            Self::read_rows(py, "qddrs", qddrs)?,
        );
        let rows = Self::same_rows(
            py,
            &[
                ("qs", &qs),
                ("qds", &qds),
                ("qdrs", &qdrs),
                ("qddrs", &qddrs),
            ],
        )?;
        let (q, qd, qdr, qddr, biped) = (
            qs.as_slice(),
            qds.as_slice(),
            qdrs.as_slice(),
            qddrs.as_slice(),
            &self.snapshot(py),
        );
        let (mut y, mut f0) = (vec![0.0; rows * NDOF * NPARAMS], vec![0.0; rows * NDOF]);
        py.detach(|| batch::regressor_batch(biped, q, qd, qdr, qddr, &mut y, &mut f0))
            .map_err(|e| batch_err(py, &e))?;
        Ok((
            conv::batch_matrices_out(py, (rows, NDOF, NPARAMS), y)?,
            conv::batch_vectors_out(py, rows, NDOF, f0)?,
        ))
    }

    /// Swing foot position (world, m) for each row: shape (N, 3).
    fn swing_foot_position_batch<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let qs = Self::read_rows(py, "qs", qs)?;
        let rows = qs.rows();
        let (q, biped) = (qs.as_slice(), &self.snapshot(py));
        let mut out = vec![0.0; rows * 3];
        py.detach(|| batch::swing_foot_position_batch(biped, q, &mut out))
            .map_err(|e| batch_err(py, &e))?;
        conv::batch_vectors_out(py, rows, 3, out)
    }

    /// The rigid plastic touchdown impact at the swing foot followed by leg relabeling
    /// (docs/model.md §2.2), with this biped's masses, for the pre-impact state (q, q̇) of this
    /// stance side. The returned state belongs to the **other** stance side, with the world
    /// origin moved to the landing point (the new stance ankle, at rest).
    ///
    /// :returns: (q⁺ (9,), q̇⁺ (9,), impulse F (3,) of the ground on the landing foot, N·s, world).
    #[allow(
        clippy::type_complexity,
        reason = "the (q_plus, qd_plus, impulse) triple"
    )]
    fn impact_map<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (
            Self::read_state(py, "q", q)?,
            Self::read_state(py, "qd", qd)?,
        );
        let out = impact_map(st.inner.params(), st.inner.side(), &q, &qd).or_raise(py)?;
        Ok((
            conv::vector_out(py, &out.q_plus),
            conv::vector_out(py, &out.qd_plus),
            conv::vector_out(py, out.impulse.as_slice()),
        ))
    }

    /// Everything the impact map computes (docs/model.md §2.2 step 6), as a dict: ``q_plus``,
    /// ``qd_plus`` (9, new stance side), ``stance_plus``, ``impulse`` (3, N·s, world),
    /// ``qd_extended_plus`` (12: old stance ankle velocity then q̇ before relabeling, old
    /// labels), ``landing_point`` (3, m, pre-impact world frame), ``kinetic_energy_before``,
    /// ``kinetic_energy_after`` (J), ``normal_impulse`` (N·s), ``friction_ratio``
    /// (|F_xy|/F_z, inf if F_z ≤ 0), ``old_stance_foot_velocity`` (3, m/s, lift-off needs
    /// z ≥ 0), ``swing_foot_velocity_before`` (3, m/s), ``consistent`` (F_z > 0, lift-off and
    /// a descending swing foot).
    fn impact_details<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let (q, qd) = (
            Self::read_state(py, "q", q)?,
            Self::read_state(py, "qd", qd)?,
        );
        let out = impact_map(st.inner.params(), st.inner.side(), &q, &qd).or_raise(py)?;
        let v = &out.validity;
        let d = PyDict::new(py);
        d.set_item("q_plus", conv::vector_out(py, &out.q_plus))?;
        d.set_item("qd_plus", conv::vector_out(py, &out.qd_plus))?;
        d.set_item("stance_plus", out.side_plus.name())?;
        d.set_item("impulse", conv::vector_out(py, out.impulse.as_slice()))?;
        d.set_item(
            "qd_extended_plus",
            conv::vector_out(py, &out.qd_extended_plus),
        )?;
        d.set_item(
            "landing_point",
            conv::vector_out(py, out.landing_point.as_slice()),
        )?;
        d.set_item("kinetic_energy_before", out.kinetic_energy_before)?;
        d.set_item("kinetic_energy_after", out.kinetic_energy_after)?;
        d.set_item("normal_impulse", v.normal_impulse)?;
        d.set_item("friction_ratio", v.friction_ratio)?;
        d.set_item(
            "old_stance_foot_velocity",
            conv::vector_out(py, v.old_stance_foot_velocity.as_slice()),
        )?;
        d.set_item(
            "swing_foot_velocity_before",
            conv::vector_out(py, v.swing_foot_velocity_before.as_slice()),
        )?;
        d.set_item("consistent", v.is_consistent())?;
        Ok(d)
    }

    /// World positions (m) of the joint points for configuration ``q``, shape (8, 3), rows in
    /// the order of ``skeleton_names``: stance ankle (the origin), stance knee, stance hip,
    /// pelvis centre, trunk top, swing hip, swing knee, swing foot.
    fn skeleton<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let q = Self::read(py, "q", q)?;
        let pts = biped_dyn::skeleton::skeleton(&mut st.inner, &q).or_raise(py)?;
        let flat: Vec<f64> = pts.iter().flat_map(|p| p.iter().copied()).collect();
        conv::batch_vectors_out(py, pts.len(), 3, flat)
    }

    /// The names of the ``skeleton`` rows.
    #[getter]
    fn skeleton_names(&self) -> Vec<&'static str> {
        biped_dyn::skeleton::POINT_NAMES.to_vec()
    }

    /// The stick-figure segments: pairs of ``skeleton`` row indices.
    #[getter]
    fn skeleton_segments(&self) -> Vec<(usize, usize)> {
        biped_dyn::skeleton::SEGMENTS.to_vec()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let mut guard = self.state(py);
        let st = &mut *guard;
        let [m1, m2, mt] = st.inner.beta();
        format!(
            "Biped(masses=[{m1}, {m2}, {mt}], stance={:?})",
            st.inner.side().name()
        )
    }
}

/// Mirrors joint coordinates, rates or torques between left and right stance: D q with
/// D = diag(−1, −1, 1, 1, 1, −1, −1, 1, 1) (yaw and roll angles flip sign).
#[pyfunction]
pub fn mirror<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q = PyBiped::read(py, "q", q)?;
    let mut arr = [0.0; NDOF];
    arr.copy_from_slice(&q);
    Ok(conv::vector_out(py, &biped_dyn::mirror(&arr)))
}
