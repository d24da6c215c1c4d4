//! Preallocated scratch memory for the recursive algorithms, built once per model; every
//! algorithm overwrites what it uses and allocates nothing. Fields are grouped by the pass that
//! fills them; per-body arrays have one entry per body, in body order.

use nalgebra::{DMatrix, DVector};

use crate::Model;
use crate::spatial::{BodyCoriolis, Force, Inertia, Motion, Transform};

/// Scratch memory for one [`Model`] (see the module doc). Not shared between threads: give
/// each thread its own workspace.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) nbodies: usize,
    // kinematics pass (`algorithms::kinematics`)
    /// X_up[i]: parent frame (or base) → body i.
    pub(crate) x_up: Vec<Transform>,
    /// X_base[i]: base frame → body i.
    pub(crate) x_base: Vec<Transform>,
    // forward pass (`algorithms::recursion::forward_pass`)
    /// v[i]: body velocity from q̇, body coordinates, (ang; lin).
    pub(crate) v: Vec<Motion>,
    /// w[i]: body velocity from the reference rates q̇_r, body coordinates.
    pub(crate) w: Vec<Motion>,
    /// a[i]: X_up a_parent + S q̈_r + v × S q̇_r, with a_base = −g; body coordinates.
    pub(crate) a: Vec<Motion>,
    // backward pass
    /// f[i]: net force transmitted by joint i, body coordinates (accumulated from children).
    pub(crate) f: Vec<Force>,
    // composite-inertia pass (mass matrix)
    /// Ic[i]: composite inertia of the subtree rooted at i, body coordinates.
    pub(crate) ic: Vec<Inertia>,
    // world-frame pass (`algorithms::world`, Coriolis matrix, full regressor)
    /// s_world[i]: joint i's motion subspace X_base[i]⁻¹ S_i, base coordinates.
    pub(crate) s_world: Vec<Motion>,
    /// v_world[i]: body velocity from q̇, base coordinates.
    pub(crate) v_world: Vec<Motion>,
    /// a_world[i] = v_world[i] × s_world[i]: the reference acceleration of q̇_r = e_i.
    pub(crate) a_world: Vec<Motion>,
    /// Composite inertia of the subtree rooted at i, base coordinates.
    pub(crate) ic_world: Vec<Inertia>,
    /// Composite body Coriolis factor Bc of the subtree rooted at i, base coordinates.
    pub(crate) bc_world: Vec<BodyCoriolis>,
    /// Ic_i a_i + Bc_i s_i: the subtree force of column i of C (Coriolis matrix pass).
    pub(crate) column_force: Vec<Force>,
    /// Ic_i s_i (Coriolis matrix pass).
    pub(crate) ic_s: Vec<Force>,
    /// Bc_iᵀ s_i (Coriolis matrix pass).
    pub(crate) bct_s: Vec<Force>,
    // regressor pass
    /// Column forces, body-major: `f_cols[i * ncols + c]` (resized on first use only).
    pub(crate) f_cols: Vec<Force>,
    // solver scratch (n and n × n)
    pub(crate) bias: DVector<f64>,
    pub(crate) zeros: DVector<f64>,
    pub(crate) mass: DMatrix<f64>,
}

impl Workspace {
    /// Scratch memory sized for `model`.
    #[must_use]
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        Self {
            nbodies: nb,
            x_up: vec![Transform::identity(); nb],
            x_base: vec![Transform::identity(); nb],
            v: vec![Motion::zero(); nb],
            w: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            ic: vec![Inertia::zero(); nb],
            s_world: vec![Motion::zero(); nb],
            v_world: vec![Motion::zero(); nb],
            a_world: vec![Motion::zero(); nb],
            ic_world: vec![Inertia::zero(); nb],
            bc_world: vec![BodyCoriolis::default(); nb],
            column_force: vec![Force::zero(); nb],
            ic_s: vec![Force::zero(); nb],
            bct_s: vec![Force::zero(); nb],
            f_cols: Vec::new(),
            bias: DVector::zeros(nb),
            zeros: DVector::zeros(nb),
            mass: DMatrix::zeros(nb, nb),
        }
    }

    /// Number of bodies this workspace was built for.
    #[must_use]
    pub fn nbodies(&self) -> usize {
        self.nbodies
    }

    /// The base → body transforms from the last kinematics pass.
    #[must_use]
    pub fn base_transforms(&self) -> &[Transform] {
        &self.x_base
    }

    /// Body velocities (body coordinates) from the last forward pass.
    #[must_use]
    pub fn body_velocities(&self) -> &[Motion] {
        &self.v
    }
}
