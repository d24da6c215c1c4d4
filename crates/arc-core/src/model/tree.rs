//! The kinematic tree (Featherstone §4.1–4.2): body i has one joint i connecting it to
//! `parent(i)` (a previous body, or the fixed base), a tree transform and an inertia.

use nalgebra::Vector3;

use super::{Joint, UpStructure};
use crate::spatial::{Inertia, PARAMS_PER_BODY, Transform};

/// An immutable kinematic tree with one single-DOF joint per body, so nq = nv = n = bodies.
///
/// Built by [`super::ModelBuilder`], which checks the topological order.
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) names: Vec<String>,
    pub(crate) parents: Vec<Option<usize>>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) x_tree: Vec<Transform>,
    pub(crate) inertias: Vec<Inertia>,
    pub(crate) gravity: Vector3<f64>,
    /// Whether x_tree[i] is a pure translation (identity rotation): X_up then needs no 3×3
    /// product. Derived from `x_tree` by [`Model::with_derived_flags`].
    pub(crate) tree_is_translation: Vec<bool>,
    /// Whether body i's inertia is exactly zero (a virtual link): its body force vanishes and
    /// the recursions skip it. Derived from `inertias` by [`Model::with_derived_flags`].
    pub(crate) massless: Vec<bool>,
    /// What joint i and its tree transform fix of X_up's structure (the recursions' fast
    /// paths). Derived by [`Model::with_derived_flags`].
    pub(crate) up_structure: Vec<UpStructure>,
}

impl Model {
    /// Number of degrees of freedom n (= number of bodies).
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.joints.len()
    }

    /// Number of bodies (= n).
    #[must_use]
    pub fn nbodies(&self) -> usize {
        self.joints.len()
    }

    /// Length of the full inertial parameter vector, 10 per body.
    #[must_use]
    pub fn nparams_full(&self) -> usize {
        PARAMS_PER_BODY * self.nbodies()
    }

    /// Body names, in body order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Index of the body called `name`.
    #[must_use]
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// parent(i), `None` for a child of the base.
    #[must_use]
    pub fn parent(&self, body: usize) -> Option<usize> {
        self.parents[body]
    }

    /// All parents, in body order.
    #[must_use]
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// The joints, in body order.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Tree transforms: from the parent's frame (or the base) to joint frame i.
    #[must_use]
    pub fn tree_transforms(&self) -> &[Transform] {
        &self.x_tree
    }

    /// The body inertias about their frame origins, body coordinates.
    #[must_use]
    pub fn inertias(&self) -> &[Inertia] {
        &self.inertias
    }

    /// The gravity vector in base coordinates (m/s²), e.g. (0, 0, −9.81).
    #[must_use]
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The full parameter vector π (10·n), body 0 first, each body in the order of
    /// [`crate::spatial::Inertia`].
    #[must_use]
    pub fn params_full(&self) -> Vec<f64> {
        self.inertias.iter().flat_map(Inertia::to_params).collect()
    }

    /// A copy of this model with every body's inertia replaced (same order as the bodies).
    ///
    /// # Errors
    /// [`crate::DynamicsError::DimensionMismatch`] when the count differs from the bodies.
    pub fn with_inertias(&self, inertias: Vec<Inertia>) -> Result<Model, crate::DynamicsError> {
        if inertias.len() != self.nbodies() {
            return Err(crate::DynamicsError::DimensionMismatch {
                what: "inertias",
                expected: self.nbodies().to_string(),
                got: inertias.len().to_string(),
            });
        }
        Ok(Model {
            inertias,
            ..self.clone()
        }
        .with_derived_flags())
    }

    /// A copy of this model whose base can translate freely: three prismatic joints along the
    /// base x, y, z axes (massless bodies 0, 1, 2, named `base_x`, `base_y`, `base_z`) are put
    /// ahead of the tree; body i of this model becomes body i + 3, q_e = [p (3); q (n)].
    #[must_use]
    pub fn with_floating_translation(&self) -> Model {
        let axes = [
            super::JointAxis::X,
            super::JointAxis::Y,
            super::JointAxis::Z,
        ];
        let mut names: Vec<String> = ["base_x", "base_y", "base_z"].map(String::from).to_vec();
        let mut parents = vec![None, Some(0), Some(1)];
        let mut joints: Vec<Joint> = axes.iter().map(|&a| Joint::prismatic(a)).collect();
        let mut x_tree = vec![Transform::identity(); 3];
        let mut inertias = vec![Inertia::zero(); 3];
        names.extend(self.names.iter().cloned());
        parents.extend(self.parents.iter().map(|p| Some(p.map_or(2, |p| p + 3))));
        joints.extend_from_slice(&self.joints);
        x_tree.extend_from_slice(&self.x_tree);
        inertias.extend_from_slice(&self.inertias);
        Model {
            names,
            parents,
            joints,
            x_tree,
            inertias,
            gravity: self.gravity,
            tree_is_translation: Vec::new(),
            massless: Vec::new(),
            up_structure: Vec::new(),
        }
        .with_derived_flags()
    }

    /// Recomputes the fields derived from the tree transforms and the inertias.
    pub(crate) fn with_derived_flags(mut self) -> Model {
        self.tree_is_translation = self
            .x_tree
            .iter()
            .map(|x| x.rot == nalgebra::Matrix3::identity())
            .collect();
        self.massless = self
            .inertias
            .iter()
            .map(|inertia| *inertia == Inertia::zero())
            .collect();
        self.up_structure = self
            .joints
            .iter()
            .zip(&self.x_tree)
            .map(|(joint, x_tree)| UpStructure::of(joint, x_tree))
            .collect();
        self
    }
}
