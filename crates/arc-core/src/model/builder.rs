//! Building a [`Model`] body by body, with validation.

use nalgebra::Vector3;

use super::{Joint, Model};
use crate::DynamicsError;
use crate::spatial::{Inertia, Transform};

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Accumulates bodies in topological order and checks them in [`ModelBuilder::build`].
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
}

impl Default for ModelBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ModelBuilder {
    /// An empty tree under gravity (0, 0, −9.81) m/s².
    #[must_use]
    pub fn new() -> Self {
        Self {
            model: Model {
                names: Vec::new(),
                parents: Vec::new(),
                joints: Vec::new(),
                x_tree: Vec::new(),
                inertias: Vec::new(),
                gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
                tree_is_translation: Vec::new(),
                massless: Vec::new(),
                up_structure: Vec::new(),
            },
        }
    }

    /// Sets the gravity vector in base coordinates.
    #[must_use]
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.model.gravity = g;
        self
    }

    /// Adds a body moved by `joint` relative to `parent` (`None`: the base); `x_tree` goes from
    /// the parent's frame to the joint frame. Returns the new body's index.
    pub fn add_body(
        &mut self,
        name: &str,
        parent: Option<usize>,
        joint: Joint,
        x_tree: Transform,
        inertia: Inertia,
    ) -> usize {
        let m = &mut self.model;
        m.names.push(name.to_owned());
        m.parents.push(parent);
        m.joints.push(joint);
        m.x_tree.push(x_tree);
        m.inertias.push(inertia);
        m.joints.len() - 1
    }

    /// Checks the tree and returns the model.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidTree`] when a parent does not precede its child,
    /// [`DynamicsError::InvalidParameter`] for a negative or non-finite mass, a non-finite
    /// transform or inertia, or an empty tree.
    pub fn build(self) -> Result<Model, DynamicsError> {
        let m = self.model;
        if m.joints.is_empty() {
            return Err(DynamicsError::InvalidParameter {
                what: "number of bodies".into(),
                requirement: "at least 1",
                value: 0.0,
            });
        }
        for (i, p) in m.parents.iter().enumerate() {
            if let Some(p) = *p {
                if p >= i {
                    return Err(DynamicsError::InvalidTree { body: i, parent: p });
                }
            }
        }
        for (i, inertia) in m.inertias.iter().enumerate() {
            if !(inertia.mass.is_finite() && inertia.mass >= 0.0) {
                return Err(DynamicsError::InvalidParameter {
                    what: format!("mass of body {i} ({})", m.names[i]),
                    requirement: "finite and non-negative",
                    value: inertia.mass,
                });
            }
            let finite = inertia
                .first_moment
                .iter()
                .chain(inertia.rot_inertia.iter())
                .all(|v| v.is_finite());
            let x = &m.x_tree[i];
            let finite_x = x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite());
            if !(finite && finite_x) {
                return Err(DynamicsError::InvalidParameter {
                    what: format!("inertia or tree transform of body {i} ({})", m.names[i]),
                    requirement: "finite",
                    value: f64::NAN,
                });
            }
        }
        Ok(m.with_derived_flags())
    }
}
