//! The biped as a rapier3d-f64 multibody, rooted at a fixed body at the stance ankle point.
//!
//! Everything is read from biped-dyn's public model ([`Biped::model`] → `arc_core::Model`):
//! parents, joint axes (with their signs), tree offsets and the inertias about the body
//! origins, converted here to a centre of mass and an inertia about it. See the crate doc for
//! the rapier defaults that are switched off and why.

use arc_core::JointKind;
use arc_core::spatial::Inertia;
use biped_dyn::{Biped, BipedParams, NDOF, Side};
use nalgebra::{DMatrix, Matrix3, Vector3};
use rapier3d_f64::math::{Matrix, Vector};
use rapier3d_f64::na as rna;
use rapier3d_f64::prelude::{
    ColliderBuilder, IntegrationParameters, MassProperties, MultibodyJointHandle, PhysicsWorld,
    RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle,
};

use crate::PlantError;

/// Index of the angular-x slot of a multibody joint's coordinates (`coords()[3]`): rapier's
/// revolute joint rotates about the x axis of its joint frames.
const REVOLUTE_COORD: usize = 3;

/// Settings of the rapier plant. [`PlantOptions::exact`] (the default) turns off every rapier
/// default that would distort a comparison with biped-dyn; [`PlantOptions::rapier_defaults`]
/// keeps them (negative control).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantOptions {
    /// Viscous damping per joint (N·m·s/rad), integrated implicitly by rapier. rapier's default
    /// for every angular multibody DoF is 0.1; exact: 0.
    pub joint_damping: f64,
    /// Per-DoF armature (reflected rotor inertia, kg·m²) added to M's diagonal. Default 0.
    pub armature: f64,
    /// `IntegrationParameters::num_solver_iterations`. rapier splits every step into this many
    /// symplectic-Euler substeps of dt / n, re-evaluating the multibody dynamics at each, with
    /// the torques held over the step. Exact: 1, so `dt` is the integration step; rapier's
    /// default is 4; the Tier A comparisons at a 1 ms step use 64.
    pub substeps: usize,
    /// Attach collision shapes to the limbs and trunk (capsules and a box, density 0 so that
    /// the inertias stay exactly those of the model). Not needed for Tier A.
    pub colliders: bool,
    /// Multibody self-contacts (rapier's default: on). Only matters with colliders.
    pub self_contacts: bool,
    /// Contacts between the two bodies of each joint (rapier's default: on). Only matters with
    /// colliders and self-contacts.
    pub joint_contacts: bool,
    /// Mass (kg) given to biped-dyn's massless virtual links, with an inertia of
    /// `virtual_link_mass · (0.01 m)²` about their origin. rapier accepts massless links in a
    /// multibody (their inverse mass and inertia are 0 and they add nothing to M), so the exact
    /// plant uses 0; a positive value measures the effect of the usual "tiny mass" workaround.
    pub virtual_link_mass: f64,
}

impl Default for PlantOptions {
    fn default() -> Self {
        Self::exact()
    }
}

impl PlantOptions {
    /// The comparison settings: no damping, no armature, one substep, no colliders, no
    /// contacts, massless virtual links.
    #[must_use]
    pub fn exact() -> Self {
        Self {
            joint_damping: 0.0,
            armature: 0.0,
            substeps: 1,
            colliders: false,
            self_contacts: false,
            joint_contacts: false,
            virtual_link_mass: 0.0,
        }
    }

    /// rapier's own defaults for a multibody: damping 0.1 per angular DoF, 4 substeps,
    /// self-contacts and joint contacts on, with colliders on the links (negative control).
    #[must_use]
    pub fn rapier_defaults() -> Self {
        Self {
            joint_damping: 0.1,
            armature: 0.0,
            substeps: 4,
            colliders: true,
            self_contacts: true,
            joint_contacts: true,
            virtual_link_mass: 0.0,
        }
    }

    fn validate(&self) -> Result<(), PlantError> {
        let non_negative = [
            ("joint_damping", self.joint_damping),
            ("armature", self.armature),
            ("virtual_link_mass", self.virtual_link_mass),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlantError::InvalidOption { name, value });
            }
        }
        if self.substeps == 0 {
            return Err(PlantError::InvalidOption {
                name: "substeps",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// One body of the chain as rapier needs it (read from the arc-core model).
#[derive(Clone, Copy, Debug)]
struct LinkData {
    parent: Option<usize>,
    /// Joint axis in the joint (= child body) frame, with its sign.
    axis: Vector3<f64>,
    /// Joint origin in the parent's frame (the tree transforms are pure translations).
    offset: Vector3<f64>,
    mass: f64,
    com: Vector3<f64>,
    inertia_about_com: Matrix3<f64>,
}

/// Mass, centre of mass and inertia about the centre of mass from an inertia about the body
/// origin: c = h / m, Ī_C = Ī_O − m (|c|² 1 − c cᵀ). Massless bodies give (0, 0, 0).
pub(crate) fn com_form(inertia: &Inertia) -> (f64, Vector3<f64>, Matrix3<f64>) {
    match inertia.com() {
        Some(c) => {
            let shift = (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * inertia.mass;
            (inertia.mass, c, inertia.rot_inertia - shift)
        }
        None => (0.0, Vector3::zeros(), inertia.rot_inertia),
    }
}

fn read_links(biped: &Biped) -> Result<Vec<LinkData>, PlantError> {
    let model = biped.model();
    let mut links = Vec::with_capacity(model.nbodies());
    for i in 0..model.nbodies() {
        let joint = model.joints()[i];
        if joint.kind != JointKind::Revolute {
            return Err(PlantError::Unsupported("a non-revolute joint"));
        }
        let x_tree = &model.tree_transforms()[i];
        if (x_tree.rot - Matrix3::identity()).abs().max() > 0.0 {
            return Err(PlantError::Unsupported("a rotated tree transform"));
        }
        let (mass, com, inertia_about_com) = com_form(&model.inertias()[i]);
        links.push(LinkData {
            parent: model.parent(i),
            axis: joint.axis.vector(),
            offset: x_tree.trans,
            mass,
            com,
            inertia_about_com,
        });
    }
    Ok(links)
}

pub(crate) fn vec3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(crate) fn mat3(m: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols(
        Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

/// The 9-DOF biped as a rapier multibody with a fixed root at the stance ankle point.
pub struct RapierPlant {
    world: PhysicsWorld,
    root: RigidBodyHandle,
    bodies: Vec<RigidBodyHandle>,
    joints: Vec<MultibodyJointHandle>,
    links: Vec<LinkData>,
    /// Multibody link id of each body (link 0 is the root).
    link_ids: Vec<usize>,
    /// Offset of each joint's DoF in rapier's generalised velocity vector.
    assembly: Vec<usize>,
    options: PlantOptions,
    dt: f64,
    t: f64,
    params: BipedParams,
    side: Side,
}

impl std::fmt::Debug for RapierPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierPlant")
            .field("side", &self.side)
            .field("dt", &self.dt)
            .field("t", &self.t)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

impl RapierPlant {
    /// The biped with `params` standing on `side`, stepped by `dt` (s), with
    /// [`PlantOptions::exact`], at rest at q = 0.
    ///
    /// # Errors
    /// Invalid robot parameters or a non-positive `dt`.
    pub fn new(params: BipedParams, side: Side, dt: f64) -> Result<Self, PlantError> {
        Self::with_options(params, side, dt, PlantOptions::exact())
    }

    /// As [`RapierPlant::new`] with explicit options.
    ///
    /// # Errors
    /// Invalid robot parameters, options or `dt`.
    pub fn with_options(
        params: BipedParams,
        side: Side,
        dt: f64,
        options: PlantOptions,
    ) -> Result<Self, PlantError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::InvalidOption {
                name: "dt",
                value: dt,
            });
        }
        options.validate()?;
        let biped = Biped::new(params, side)?;
        let links = read_links(&biped)?;
        let gravity = biped.model().gravity();

        let mut world = PhysicsWorld::new();
        // PhysicsWorld's default gravity is −9.81 ŷ (y up); ours is z up.
        world.gravity = vec3(&gravity);
        world.integration_parameters = IntegrationParameters {
            dt,
            num_solver_iterations: options.substeps,
            // No CCD: there is nothing to collide with, and its motion clamping must never act.
            max_ccd_substeps: 0,
            normalized_max_linear_velocity: f64::MAX,
            ..IntegrationParameters::default()
        };

        let root = world.insert_body(RigidBodyBuilder::fixed().build());
        let mut bodies = Vec::with_capacity(links.len());
        for link in &links {
            let (mass, com, inertia) = if link.mass > 0.0 {
                (link.mass, link.com, link.inertia_about_com)
            } else {
                let m = options.virtual_link_mass;
                (m, Vector3::zeros(), Matrix3::identity() * (m * 1e-4))
            };
            let mprops = MassProperties::with_inertia_matrix(vec3(&com), mass, mat3(&inertia));
            let body = RigidBodyBuilder::dynamic()
                .additional_mass_properties(mprops)
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0)
                .gravity_scale(1.0)
                .build();
            bodies.push(world.insert_body(body));
        }
        if options.colliders {
            attach_colliders(&mut world, &bodies, &links, &params, side);
        }
        // `additional_mass_properties` is only stored by the builder; rapier folds it into the
        // body's mass properties when it next recomputes them from the colliders (in the first
        // step's user-change pass). Until then mass and inertia are 0, so M, the CoM shifts of
        // the forward kinematics and gravity would all be wrong before the first step.
        for &b in &bodies {
            world.bodies[b].recompute_mass_properties_from_colliders(&world.colliders);
        }

        let mut joints = Vec::with_capacity(links.len());
        for (i, link) in links.iter().enumerate() {
            let parent = link.parent.map_or(root, |p| bodies[p]);
            // The joint frames on both sides take x to the code axis (sign included), so
            // rapier's coordinate is a rotation by q about that axis: q_rapier = q.
            let joint = RevoluteJointBuilder::new(vec3(&link.axis))
                .local_anchor1(vec3(&link.offset))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(options.joint_contacts)
                .build();
            let handle = world
                .multibody_joints
                .insert(parent, bodies[i], joint, false)
                .ok_or(PlantError::Multibody("joint insertion refused"))?;
            joints.push(handle);
        }

        let mut link_ids = Vec::with_capacity(links.len());
        for &b in &bodies {
            let id = world
                .multibody_joints
                .rigid_body_link(b)
                .ok_or(PlantError::Multibody("body not in the multibody"))?
                .id;
            link_ids.push(id);
        }

        let mut plant = Self {
            world,
            root,
            bodies,
            joints,
            links,
            link_ids,
            assembly: Vec::new(),
            options,
            dt,
            t: 0.0,
            params,
            side,
        };
        {
            let (mb, _) = plant.multibody_mut()?;
            mb.set_self_contacts_enabled(options.self_contacts);
        }
        // The root's type is resolved lazily: until a forward-kinematics pass the multibody has
        // a 6-DoF free root (15 DoFs). Resolve it now, before reading or writing velocities.
        plant.refresh_kinematics()?;
        let assembly = {
            let (mb, _) = plant.multibody()?;
            if mb.ndofs() != NDOF {
                return Err(PlantError::Multibody(
                    "the fixed root did not collapse to 9 DoFs",
                ));
            }
            plant
                .link_ids
                .iter()
                .map(|&id| {
                    mb.link(id)
                        .map(rapier3d_f64::prelude::MultibodyLink::assembly_id)
                })
                .collect::<Option<Vec<_>>>()
                .ok_or(PlantError::Multibody("missing link"))?
        };
        plant.assembly = assembly;
        {
            let (mb, _) = plant.multibody_mut()?;
            mb.damping_mut().fill(options.joint_damping);
            mb.armature_mut().fill(options.armature);
        }
        plant.set_state(&[0.0; NDOF], &[0.0; NDOF])?;
        Ok(plant)
    }

    fn multibody(&self) -> Result<(&rapier3d_f64::prelude::Multibody, usize), PlantError> {
        self.world
            .multibody_joints
            .get(self.joints[0])
            .ok_or(PlantError::Multibody("missing multibody"))
    }

    fn multibody_mut(
        &mut self,
    ) -> Result<(&mut rapier3d_f64::prelude::Multibody, usize), PlantError> {
        self.world
            .multibody_joints
            .get_mut(self.joints[0])
            .ok_or(PlantError::Multibody("missing multibody"))
    }

    /// Forward kinematics from the joint coordinates, then the rigid-body poses and their
    /// world-space mass properties.
    fn refresh_kinematics(&mut self) -> Result<(), PlantError> {
        let world = &mut self.world;
        let (mb, _) = world
            .multibody_joints
            .get_mut(self.joints[0])
            .ok_or(PlantError::Multibody("missing multibody"))?;
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
        Ok(())
    }

    /// The robot's parameters.
    #[must_use]
    pub fn params(&self) -> &BipedParams {
        &self.params
    }

    /// The stance side.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// The options the plant was built with.
    #[must_use]
    pub fn options(&self) -> &PlantOptions {
        &self.options
    }

    /// The step (s).
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time since construction or the last [`RapierPlant::set_state`] (s).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Number of DoFs rapier integrates (9 once the fixed root is resolved).
    ///
    /// # Errors
    /// Never for a plant built by [`RapierPlant::new`].
    pub fn ndofs(&self) -> Result<usize, PlantError> {
        Ok(self.multibody()?.0.ndofs())
    }

    /// Puts the robot at (q, q̇) in arcbiped's joint order and signs and resets the clock.
    ///
    /// # Errors
    /// Non-finite entries.
    pub fn set_state(&mut self, q: &[f64; NDOF], qd: &[f64; NDOF]) -> Result<(), PlantError> {
        if !q.iter().chain(qd).all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite("set_state input"));
        }
        let link_ids = self.link_ids.clone();
        let assembly = self.assembly.clone();
        {
            let (mb, _) = self.multibody_mut()?;
            let mut disp = vec![0.0; mb.ndofs()];
            for i in 0..NDOF {
                let current = mb
                    .link(link_ids[i])
                    .ok_or(PlantError::Multibody("missing link"))?
                    .joint()
                    .coords()[REVOLUTE_COORD];
                disp[assembly[i]] = q[i] - current;
            }
            mb.apply_displacements(&disp);
            let mut v = mb.generalized_velocity_mut();
            for i in 0..NDOF {
                v[assembly[i]] = qd[i];
            }
        }
        self.refresh_kinematics()?;
        for &b in &self.bodies {
            self.world.bodies[b].reset_torques(false);
            self.world.bodies[b].reset_forces(false);
        }
        self.t = 0.0;
        Ok(())
    }

    /// (q, q̇) in arcbiped's joint order and signs.
    ///
    /// # Panics
    /// Never: the multibody exists for the plant's whole life.
    #[must_use]
    pub fn state(&self) -> ([f64; NDOF], [f64; NDOF]) {
        let (mb, _) = self
            .multibody()
            .expect("the plant's multibody exists while the plant does");
        let v = mb.generalized_velocity();
        let mut q = [0.0; NDOF];
        let mut qd = [0.0; NDOF];
        for i in 0..NDOF {
            q[i] = mb
                .link(self.link_ids[i])
                .expect("every body has a link")
                .joint()
                .coords()[REVOLUTE_COORD];
            qd[i] = v[self.assembly[i]];
        }
        (q, qd)
    }

    /// World-frame joint axes at the current configuration: R_world,child · a (a with its sign).
    fn world_axes(&self) -> Result<[Vector; NDOF], PlantError> {
        let (mb, _) = self.multibody()?;
        let mut axes = [Vector::ZERO; NDOF];
        for i in 0..NDOF {
            let pose = mb
                .link(self.link_ids[i])
                .ok_or(PlantError::Multibody("missing link"))?
                .local_to_world();
            axes[i] = pose.rotation * vec3(&self.links[i].axis);
        }
        Ok(axes)
    }

    /// One step of `dt` with joint torques τ (N·m, arcbiped's order and signs) held over it.
    ///
    /// τ_i acts as +τ_i a_world on body i and −τ_i a_world on its parent (rapier has no
    /// generalised-force input; it maps body torques through Jᵀ, which gives exactly τ on
    /// joint i). The user torques are cleared and re-applied every step (rapier keeps them
    /// until reset).
    ///
    /// # Errors
    /// Non-finite torques, or a non-finite state after the step.
    pub fn step(&mut self, tau: &[f64; NDOF]) -> Result<(), PlantError> {
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite("torque"));
        }
        let axes = self.world_axes()?;
        for &b in &self.bodies {
            self.world.bodies[b].reset_torques(false);
        }
        for i in 0..NDOF {
            let torque = axes[i] * tau[i];
            self.world.bodies[self.bodies[i]].add_torque(torque, false);
            if let Some(p) = self.links[i].parent {
                self.world.bodies[self.bodies[p]].add_torque(-torque, false);
            }
        }
        self.world.step();
        self.t += self.dt;
        let (q, qd) = self.state();
        if q.iter().chain(&qd).all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::NonFinite("state after a step"))
        }
    }

    /// World pose of body `body` (arcbiped body index): (R, p) with x_world = R x_body + p.
    ///
    /// # Errors
    /// A bad body index.
    pub fn body_pose(&self, body: usize) -> Result<(Matrix3<f64>, Vector3<f64>), PlantError> {
        let id = *self
            .link_ids
            .get(body)
            .ok_or(PlantError::Multibody("body index out of range"))?;
        let (mb, _) = self.multibody()?;
        let pose = mb
            .link(id)
            .ok_or(PlantError::Multibody("missing link"))?
            .local_to_world();
        let mut r = Matrix3::zeros();
        for j in 0..3 {
            let e = pose.rotation
                * Vector::new(
                    f64::from(u8::from(j == 0)),
                    f64::from(u8::from(j == 1)),
                    f64::from(u8::from(j == 2)),
                );
            r[(0, j)] = e.x;
            r[(1, j)] = e.y;
            r[(2, j)] = e.z;
        }
        let p = pose.translation;
        Ok((r, Vector3::new(p.x, p.y, p.z)))
    }

    /// rapier's joint-space mass matrix at the current configuration, in arcbiped's order
    /// (9 × 9): `Multibody::dof_inverse_inertia` assembles M + armature at dt = 0 (no damping
    /// or Coriolis terms), `inv_augmented_mass` exposes its LU, solved here against the
    /// identity and inverted.
    ///
    /// # Errors
    /// A singular factorisation.
    pub fn mass_matrix(&mut self) -> Result<DMatrix<f64>, PlantError> {
        let minv = self.inverse_mass_matrix()?;
        minv.try_inverse()
            .ok_or(PlantError::Multibody("singular inverse mass matrix"))
    }

    /// M⁻¹ (9 × 9, arcbiped's order) from rapier's factorisation; see
    /// [`RapierPlant::mass_matrix`].
    ///
    /// # Errors
    /// Never for a plant built by [`RapierPlant::new`].
    pub fn inverse_mass_matrix(&mut self) -> Result<DMatrix<f64>, PlantError> {
        let assembly = self.assembly.clone();
        let world = &mut self.world;
        let (mb, _) = world
            .multibody_joints
            .get_mut(self.joints[0])
            .ok_or(PlantError::Multibody("missing multibody"))?;
        let _ = mb.dof_inverse_inertia(&world.bodies);
        let n = mb.ndofs();
        let mut inv = rna::DMatrix::<f64>::identity(n, n);
        if !mb.inv_augmented_mass().solve_mut(&mut inv) {
            return Err(PlantError::Multibody("singular augmented mass"));
        }
        let mut out = DMatrix::zeros(NDOF, NDOF);
        for i in 0..NDOF {
            for j in 0..NDOF {
                out[(i, j)] = inv[(assembly[i], assembly[j])];
            }
        }
        Ok(out)
    }

    /// Handle of the fixed root body (at the stance ankle point, the world origin).
    #[must_use]
    pub fn root_handle(&self) -> RigidBodyHandle {
        self.root
    }
}

/// Capsules on the limbs and a box on the trunk, density 0 (no change to the mass properties).
fn attach_colliders(
    world: &mut PhysicsWorld,
    bodies: &[RigidBodyHandle],
    links: &[LinkData],
    params: &BipedParams,
    side: Side,
) {
    let s = side.sign();
    for (i, link) in links.iter().enumerate() {
        if link.mass <= 0.0 {
            continue;
        }
        let collider = if i == biped_dyn::model::body::TRUNK {
            ColliderBuilder::cuboid(
                0.5 * params.trunk_depth,
                0.5 * params.trunk_width,
                0.5 * params.trunk_length,
            )
            .translation(Vector::new(
                0.0,
                -s * 0.5 * params.hip_width,
                0.5 * params.trunk_length,
            ))
        } else {
            let (length, radius) = if matches!(
                i,
                biped_dyn::model::body::STANCE_SHANK | biped_dyn::model::body::SWING_SHANK
            ) {
                (params.lower_limb_length, params.lower_limb_radius)
            } else {
                (params.upper_limb_length, params.upper_limb_radius)
            };
            ColliderBuilder::capsule_z(0.5 * length, radius).translation(vec3(&link.com))
        }
        .density(0.0)
        .build();
        world
            .colliders
            .insert_with_parent(collider, bodies[i], &mut world.bodies);
    }
}
