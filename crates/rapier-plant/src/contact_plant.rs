//! Tier B: the biped as a **free-root** rapier multibody with point-like feet on a ground
//! collider, so that touchdown happens through rapier's contact solver.
//!
//! # Model
//! - Root: the trunk, a dynamic body (rapier gives it a free 6-DoF joint), its frame at the
//!   trunk's centre of mass with the pelvis orientation. Each leg: hip roll (massless link,
//!   revolute about +x), hip pitch (thigh, +y), knee (shank, +y): R_thigh = R_pelvis·Rx(roll)·
//!   Ry(pitch), R_shank = R_thigh·Ry(knee), the conventions of `docs/conventions.md`. 6 + 6 DoFs.
//!   Masses, centres of mass and inertias about the centre of mass are read from
//!   `Biped::model()` (exact, `additional_mass_properties`); the feet are spheres of radius r
//!   at the shank tips with density 0, the ground a fixed box whose top is at z = −r, so the
//!   lowest point of a foot sphere touches the ground exactly when its tip is at z = 0.
//! - The stance foot is **held** by a spherical impulse joint between the ground body and the
//!   stance shank at its tip (rapier #906/#908: multibody joints are never inserted or removed
//!   between steps; impulse joints are). The joint has `contacts_enabled(false)`, so the held
//!   foot carries no redundant contact. The three ankle torques act on the stance shank (and,
//!   equal and opposite, on the fixed ground body).
//! - Labels: the plant keeps a stance side; [`ContactPlant::state`] maps rapier's state to
//!   arcbiped's stance-relative coordinates (q1..q3 = ZXY Euler angles of the stance shank's
//!   world orientation, knees and hips from relative link orientations, rates from link angular
//!   velocities), [`ContactPlant::step`] maps arcbiped's torques back to body torques.
//!
//! # Torque mapping
//! A knee or hip torque τ is applied as ±τ a_world on the joint's child/parent bodies (as in
//! Tier A). The ankle torques (τ1, τ2, τ3) are conjugate to the ZXY angles of the shank:
//! ω_shank = A q̇_{1..3}, A = [ẑ, Rz(q1)x̂, Rz(q1)Rx(q2)ŷ], so the torque on the shank is
//! n = A⁻ᵀ τ_{1..3} (power n·ω = τ·q̇).

use biped_dyn::model::body;
use biped_dyn::relabel::{zxy_euler_angles, zxy_rates};
use biped_dyn::{Biped, BipedParams, NDOF, Side};
use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderHandle, ImpulseJointHandle,
    IntegrationParameters, MassProperties, MultibodyJointHandle, PhysicsWorld,
    RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle, SphericalJointBuilder,
    SpringCoefficients,
};

use crate::PlantError;
use crate::plant::{com_form, mat3, vec3};

/// Number of rapier DoFs: 6 (free trunk) + 2 legs × 3.
pub const CONTACT_NDOFS: usize = 12;

/// Leg index of a side (0 = left, 1 = right).
#[must_use]
pub fn leg_index(side: Side) -> usize {
    biped_dyn::mode_of(side)
}

fn side_of_leg(leg: usize) -> Side {
    if leg == 0 { Side::Left } else { Side::Right }
}

/// Settings of the contact plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOptions {
    /// Step (s), also the control period. Default 1e-5: the impact matches the rigid map at
    /// ≤ 2e-5 s, and at 1e-4 s the paper's gains fail (docs/rapier.md).
    pub dt: f64,
    /// `num_solver_iterations` (rapier's substeps per step). Default 1.
    pub substeps: usize,
    /// `num_internal_pgs_iterations` (PGS sweeps per substep). Default 16.
    pub pgs_iterations: usize,
    /// Foot sphere radius (m). Default 5 mm.
    pub foot_radius: f64,
    /// Friction coefficient of feet and ground. Default 1.
    pub friction: f64,
    /// Restitution of feet and ground. Default 0.
    pub restitution: f64,
    /// Contact constraint softness (natural frequency Hz, damping ratio) used for both
    /// `contact_softness` and `static_contact_softness`; `None` keeps rapier's defaults
    /// (30 Hz / 60 Hz against fixed bodies, ζ = 10). Default (2000 Hz, 1).
    pub contact_softness: Option<(f64, f64)>,
    /// `normalized_allowed_linear_error` (m with length unit 1): the penetration the contact
    /// solver does not correct. rapier's default is 5 mm, far larger than the feet move in one
    /// step; default 1e-5.
    pub allowed_penetration: f64,
}

impl Default for ContactOptions {
    fn default() -> Self {
        Self {
            dt: 1e-5,
            substeps: 1,
            pgs_iterations: 16,
            foot_radius: 0.005,
            friction: 1.0,
            restitution: 0.0,
            contact_softness: Some((2000.0, 1.0)),
            allowed_penetration: 1e-5,
        }
    }
}

impl ContactOptions {
    fn validate(&self) -> Result<(), PlantError> {
        let positive = [
            ("dt", self.dt),
            ("foot_radius", self.foot_radius),
            ("allowed_penetration", self.allowed_penetration),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlantError::InvalidOption { name, value });
            }
        }
        for (name, value) in [
            ("friction", self.friction),
            ("restitution", self.restitution),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlantError::InvalidOption { name, value });
            }
        }
        if self.substeps == 0 || self.pgs_iterations == 0 {
            return Err(PlantError::InvalidOption {
                name: "substeps / pgs_iterations",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// The handles of one leg.
#[derive(Clone, Copy, Debug)]
struct Leg {
    roll: RigidBodyHandle,
    thigh: RigidBodyHandle,
    shank: RigidBodyHandle,
    roll_link: usize,
    thigh_link: usize,
    shank_link: usize,
    foot: ColliderHandle,
}

/// The stance-foot hold: which leg, the joint, its anchor on the ground (world).
#[derive(Clone, Copy, Debug)]
struct Pin {
    leg: usize,
    joint: ImpulseJointHandle,
    anchor: Vector3<f64>,
}

/// World pose and angular velocity of one link.
#[derive(Clone, Copy, Debug)]
struct LinkState {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
    omega: Vector3<f64>,
}

/// The free-root biped on the ground (module doc).
pub struct ContactPlant {
    world: PhysicsWorld,
    ground: RigidBodyHandle,
    ground_collider: ColliderHandle,
    trunk: RigidBodyHandle,
    trunk_link: usize,
    legs: [Leg; 2],
    first_joint: MultibodyJointHandle,
    /// Generalised-velocity offset of each leg's (roll, pitch, knee).
    assembly: [[usize; 3]; 2],
    /// Hip positions in the trunk frame (left, right).
    hips: [Vector3<f64>; 2],
    params: BipedParams,
    stance: Side,
    pin: Option<Pin>,
    options: ContactOptions,
    t: f64,
}

impl std::fmt::Debug for ContactPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactPlant")
            .field("stance", &self.stance)
            .field("t", &self.t)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

fn rot_to_na(r: Rotation) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for j in 0..3 {
        let mut e = Vector::ZERO;
        e[j] = 1.0;
        let c = r * e;
        m[(0, j)] = c.x;
        m[(1, j)] = c.y;
        m[(2, j)] = c.z;
    }
    m
}

fn na_vec(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

pub use biped_dyn::relabel::ankle_rate_map;
use biped_dyn::relabel::chain_kinematics;

fn knee_angle(r_thigh: &Matrix3<f64>, r_shank: &Matrix3<f64>) -> f64 {
    let rel = r_thigh.transpose() * r_shank;
    rel[(0, 2)].atan2(rel[(0, 0)])
}

/// (roll, pitch) and their rates from the pelvis and thigh link states.
fn hip_angles(pelvis: &LinkState, thigh: &LinkState) -> ([f64; 2], [f64; 2]) {
    let h = pelvis.rot.transpose() * thigh.rot;
    let roll = h[(2, 1)].atan2(h[(1, 1)]);
    let pitch = h[(0, 2)].atan2(h[(0, 0)]);
    let w = pelvis.rot.transpose() * (thigh.omega - pelvis.omega);
    let (sr, cr) = roll.sin_cos();
    ([roll, pitch], [w.x, cr * w.y + sr * w.z])
}

impl ContactPlant {
    /// The biped with `params` on the ground, with `options`, standing straight on its left
    /// foot at the world origin (call [`ContactPlant::set_state`] next).
    ///
    /// # Errors
    /// Invalid parameters or options, or an unexpected multibody structure.
    #[allow(
        clippy::too_many_lines,
        reason = "the world is built in one readable sequence"
    )]
    pub fn new(params: BipedParams, options: ContactOptions) -> Result<Self, PlantError> {
        options.validate()?;
        let biped = Biped::new(params, Side::Left)?;
        let model = biped.model();
        let inertias = model.inertias();
        let (m_shank, _, i_shank) = com_form(&inertias[body::SWING_SHANK]);
        let (m_thigh, _, i_thigh) = com_form(&inertias[body::SWING_THIGH]);
        let (m_trunk, c_trunk_left, i_trunk) = com_form(&inertias[body::TRUNK]);
        let (l1, l2, w) = (
            params.lower_limb_length,
            params.upper_limb_length,
            params.hip_width,
        );
        // trunk frame of biped-dyn (left stance) is at the left hip; the CoM is at c there
        let hips = [-c_trunk_left, -c_trunk_left - Vector3::new(0.0, w, 0.0)];

        let mut world = PhysicsWorld::new();
        world.gravity = vec3(&model.gravity());
        let mut ip = IntegrationParameters {
            dt: options.dt,
            num_solver_iterations: options.substeps,
            num_internal_pgs_iterations: options.pgs_iterations,
            max_ccd_substeps: 0,
            normalized_max_linear_velocity: f64::MAX,
            normalized_allowed_linear_error: options.allowed_penetration,
            contact_recycling: false,
            ..IntegrationParameters::default()
        };
        if let Some((freq, zeta)) = options.contact_softness {
            ip.contact_softness = SpringCoefficients::new(freq, zeta);
            ip.static_contact_softness = SpringCoefficients::new(freq, zeta);
        }
        world.integration_parameters = ip;

        let ground = world.insert_body(RigidBodyBuilder::fixed().build());
        let half = 0.5;
        let ground_collider = world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(50.0, 50.0, half)
                .translation(Vector::new(0.0, 0.0, -options.foot_radius - half))
                .friction(options.friction)
                .restitution(options.restitution)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .build(),
            ground,
            &mut world.bodies,
        );

        let dynamic = |mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>| {
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    vec3(&com),
                    mass,
                    mat3(&inertia),
                ))
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0)
                .build()
        };
        let trunk = world.insert_body(dynamic(m_trunk, Vector3::zeros(), i_trunk));
        let mut handles = Vec::new();
        for _ in 0..2 {
            let roll = world.insert_body(dynamic(0.0, Vector3::zeros(), Matrix3::zeros()));
            let thigh =
                world.insert_body(dynamic(m_thigh, Vector3::new(0.0, 0.0, -0.5 * l2), i_thigh));
            let shank =
                world.insert_body(dynamic(m_shank, Vector3::new(0.0, 0.0, -0.5 * l1), i_shank));
            let foot = world.colliders.insert_with_parent(
                ColliderBuilder::ball(options.foot_radius)
                    .translation(Vector::new(0.0, 0.0, -l1))
                    .density(0.0)
                    .friction(options.friction)
                    .restitution(options.restitution)
                    .friction_combine_rule(CoefficientCombineRule::Min)
                    .restitution_combine_rule(CoefficientCombineRule::Min)
                    .build(),
                shank,
                &mut world.bodies,
            );
            handles.push((roll, thigh, shank, foot));
        }
        // additional mass properties are applied lazily (crate doc): fold them in now
        let all: Vec<RigidBodyHandle> = std::iter::once(trunk)
            .chain(handles.iter().flat_map(|h| [h.0, h.1, h.2]))
            .collect();
        for &b in &all {
            world.bodies[b].recompute_mass_properties_from_colliders(&world.colliders);
        }

        let revolute = |axis: Vector3<f64>, anchor: Vector3<f64>| {
            RevoluteJointBuilder::new(vec3(&axis))
                .local_anchor1(vec3(&anchor))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false)
                .build()
        };
        let mut first_joint = None;
        for (leg, &(roll, thigh, shank, _)) in handles.iter().enumerate() {
            let joints = [
                (trunk, roll, revolute(Vector3::x(), hips[leg])),
                (roll, thigh, revolute(Vector3::y(), Vector3::zeros())),
                (
                    thigh,
                    shank,
                    revolute(Vector3::y(), Vector3::new(0.0, 0.0, -l2)),
                ),
            ];
            for (parent, child, joint) in joints {
                let h = world
                    .multibody_joints
                    .insert(parent, child, joint, false)
                    .ok_or(PlantError::Multibody("joint insertion refused"))?;
                first_joint.get_or_insert(h);
            }
        }
        let first_joint = first_joint.ok_or(PlantError::Multibody("no joint"))?;
        let link_of = |world: &PhysicsWorld, b: RigidBodyHandle| {
            world
                .multibody_joints
                .rigid_body_link(b)
                .map(|l| l.id)
                .ok_or(PlantError::Multibody("body not in the multibody"))
        };
        let trunk_link = link_of(&world, trunk)?;
        let mut legs = Vec::new();
        for &(roll, thigh, shank, foot) in &handles {
            legs.push(Leg {
                roll,
                thigh,
                shank,
                roll_link: link_of(&world, roll)?,
                thigh_link: link_of(&world, thigh)?,
                shank_link: link_of(&world, shank)?,
                foot,
            });
        }
        let legs = [legs[0], legs[1]];
        let mut plant = Self {
            world,
            ground,
            ground_collider,
            trunk,
            trunk_link,
            legs,
            first_joint,
            assembly: [[0; 3]; 2],
            hips,
            params,
            stance: Side::Left,
            pin: None,
            options,
            t: 0.0,
        };
        {
            let world = &mut plant.world;
            let (mb, _) = world
                .multibody_joints
                .get_mut(first_joint)
                .ok_or(PlantError::Multibody("missing multibody"))?;
            mb.set_self_contacts_enabled(false);
            mb.forward_kinematics(&world.bodies, true);
            if mb.ndofs() != CONTACT_NDOFS {
                return Err(PlantError::Multibody("the free root did not give 12 DoFs"));
            }
            if mb.root().rigid_body_handle() != trunk {
                return Err(PlantError::Multibody("the trunk is not the root"));
            }
            mb.damping_mut().fill(0.0);
            mb.armature_mut().fill(0.0);
            for (leg, l) in plant.legs.iter().enumerate() {
                for (j, id) in [l.roll_link, l.thigh_link, l.shank_link]
                    .into_iter()
                    .enumerate()
                {
                    plant.assembly[leg][j] = mb
                        .link(id)
                        .ok_or(PlantError::Multibody("missing link"))?
                        .assembly_id();
                }
            }
        }
        plant.set_state(Side::Left, &[0.0; NDOF], &[0.0; NDOF], &Vector3::zeros())?;
        Ok(plant)
    }

    fn multibody(&self) -> &rapier3d_f64::prelude::Multibody {
        self.world
            .multibody_joints
            .get(self.first_joint)
            .expect("the plant's multibody exists while the plant does")
            .0
    }

    /// Forward kinematics of the multibody (link poses and body Jacobians from the joint
    /// coordinates).
    fn refresh(&mut self, write_bodies: bool) -> Result<(), PlantError> {
        let world = &mut self.world;
        let (mb, _) = world
            .multibody_joints
            .get_mut(self.first_joint)
            .ok_or(PlantError::Multibody("missing multibody"))?;
        mb.forward_kinematics(&world.bodies, write_bodies);
        if write_bodies {
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
        Ok(())
    }

    /// The robot's parameters.
    #[must_use]
    pub fn params(&self) -> &BipedParams {
        &self.params
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &ContactOptions {
        &self.options
    }

    /// The current stance side (the labels of [`ContactPlant::state`] and `step`).
    #[must_use]
    pub fn stance(&self) -> Side {
        self.stance
    }

    /// Time since the last [`ContactPlant::set_state`] (s).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Number of rapier DoFs (12).
    #[must_use]
    pub fn ndofs(&self) -> usize {
        self.multibody().ndofs()
    }

    /// Puts the robot at the stance-relative state (q, q̇) of stance side `side`, with the
    /// stance ankle (shank tip) at `ankle` (world, m) and at rest, and holds that foot there.
    ///
    /// # Errors
    /// Non-finite input or a failing kinematics evaluation.
    pub fn set_state(
        &mut self,
        side: Side,
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
        ankle: &Vector3<f64>,
    ) -> Result<(), PlantError> {
        if !q
            .iter()
            .chain(qd)
            .chain(ankle.iter())
            .all(|v| v.is_finite())
        {
            return Err(PlantError::NonFinite("set_state input"));
        }
        let mut biped = Biped::new(self.params, side)?;
        let s = side.sign();
        let c_trunk = Vector3::new(
            0.0,
            -s * 0.5 * self.params.hip_width,
            self.params.trunk_com_height,
        );
        let (rs, ws) = chain_kinematics(q, qd);
        let r_trunk = rs[body::TRUNK];
        let p_trunk = ankle + biped.point_position(q, body::TRUNK, &c_trunk)?;
        let mut jac = nalgebra::DMatrix::zeros(3, NDOF);
        let mut wsp = arc_core::Workspace::new(biped.model());
        arc_core::algorithms::point_jacobian_into(
            biped.model(),
            &mut wsp,
            q,
            body::TRUNK,
            &c_trunk,
            &mut jac,
        )?;
        let v_trunk = &jac * nalgebra::DVector::from_column_slice(qd);
        let omega_trunk = ws[body::TRUNK];
        let st = leg_index(side);
        let sw = 1 - st;
        let mut coords = [[0.0; 3]; 2];
        let mut rates = [[0.0; 3]; 2];
        coords[st] = [q[5], q[4], q[3]];
        rates[st] = [qd[5], qd[4], qd[3]];
        coords[sw] = [q[6], q[7], q[8]];
        rates[sw] = [qd[6], qd[7], qd[8]];

        let rot = Rotation::from_mat3(&mat3(&r_trunk)).normalize();
        self.world.bodies[self.trunk].set_position(Pose::from_parts(vec3(&p_trunk), rot), false);
        let legs = self.legs;
        let assembly = self.assembly;
        {
            let world = &mut self.world;
            let (mb, _) = world
                .multibody_joints
                .get_mut(self.first_joint)
                .ok_or(PlantError::Multibody("missing multibody"))?;
            let mut disp = vec![0.0; mb.ndofs()];
            for leg in 0..2 {
                let ids = [
                    legs[leg].roll_link,
                    legs[leg].thigh_link,
                    legs[leg].shank_link,
                ];
                for j in 0..3 {
                    let current = mb
                        .link(ids[j])
                        .ok_or(PlantError::Multibody("missing link"))?
                        .joint()
                        .coords()[3];
                    disp[assembly[leg][j]] = coords[leg][j] - current;
                }
            }
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, true);
            let mut v = mb.generalized_velocity_mut();
            for i in 0..3 {
                v[i] = v_trunk[i];
                v[3 + i] = omega_trunk[i];
            }
            for leg in 0..2 {
                for j in 0..3 {
                    v[assembly[leg][j]] = rates[leg][j];
                }
            }
        }
        // A teleport is not seen by the collision pipeline: the foot colliders would keep their
        // old poses (and give contacts where the feet were) until the bodies next move in a
        // step. Set their world poses explicitly.
        let l1 = self.params.lower_limb_length;
        for leg in legs {
            let pose = *self.world.bodies[leg.shank].position();
            let tip = pose * Pose::from_translation(Vector::new(0.0, 0.0, -l1));
            self.world.colliders[leg.foot].set_position(tip);
        }
        for (b, _) in self.bodies() {
            self.world.bodies[b].reset_torques(false);
            self.world.bodies[b].reset_forces(false);
        }
        self.stance = side;
        self.release();
        self.hold(side)?;
        self.t = 0.0;
        Ok(())
    }

    /// Every body of the robot with its multibody link: the trunk, then per leg roll, thigh and
    /// shank.
    fn bodies(&self) -> [(RigidBodyHandle, usize); 7] {
        let [left, right] = self.legs;
        [
            (self.trunk, self.trunk_link),
            (left.roll, left.roll_link),
            (left.thigh, left.thigh_link),
            (left.shank, left.shank_link),
            (right.roll, right.roll_link),
            (right.thigh, right.thigh_link),
            (right.shank, right.shank_link),
        ]
    }

    /// Three rows of a link's body velocity J·v (world): `offset` 0 gives the linear velocity of
    /// its centre of mass (rapier's body velocity), 3 its angular velocity.
    fn link_velocity_rows(&self, link: usize, offset: usize) -> Vector3<f64> {
        let mb = self.multibody();
        let jac = mb.body_jacobian(link);
        let v = mb.generalized_velocity();
        Vector3::from_fn(|r, _| (0..v.len()).map(|c| jac[(offset + r, c)] * v[c]).sum())
    }

    fn link_state(&self, link: usize) -> LinkState {
        let pose = self
            .multibody()
            .link(link)
            .expect("every body has a link")
            .local_to_world();
        LinkState {
            rot: rot_to_na(pose.rotation),
            pos: na_vec(pose.translation),
            omega: self.link_velocity_rows(link, 3),
        }
    }

    /// World position of the tip (ankle point) of a leg's shank (m).
    #[must_use]
    pub fn foot_position(&self, side: Side) -> Vector3<f64> {
        let s = self.link_state(self.legs[leg_index(side)].shank_link);
        s.pos + s.rot * Vector3::new(0.0, 0.0, -self.params.lower_limb_length)
    }

    /// World velocity of a leg's shank tip (m/s), from the link's spatial velocity.
    #[must_use]
    pub fn foot_velocity(&self, side: Side) -> Vector3<f64> {
        self.shank_point_velocity(side, &self.foot_position(side))
    }

    /// World velocity of the lowest point of a foot sphere (m/s): the material point that
    /// touches a flat ground. It differs from the tip's by ω × (−r ẑ) when the sphere rolls.
    #[must_use]
    pub fn foot_contact_velocity(&self, side: Side) -> Vector3<f64> {
        let bottom = self.foot_position(side) - Vector3::new(0.0, 0.0, self.options.foot_radius);
        self.shank_point_velocity(side, &bottom)
    }

    /// Velocity of a point fixed to a shank, given at its current world position (m/s).
    fn shank_point_velocity(&self, side: Side, point: &Vector3<f64>) -> Vector3<f64> {
        let leg = self.legs[leg_index(side)];
        let pose = self
            .multibody()
            .link(leg.shank_link)
            .expect("every body has a link")
            .local_to_world();
        let rb = &self.world.bodies[leg.shank];
        let com = na_vec(pose * rb.mass_properties().local_mprops.local_com);
        let omega = self.link_velocity_rows(leg.shank_link, 3);
        self.link_velocity_rows(leg.shank_link, 0) + omega.cross(&(point - com))
    }

    /// Total linear momentum of the robot, Σ_i m_i v_com,i (kg·m/s, world), from each link's
    /// Jacobian (rapier's body velocity is that of the centre of mass). Over an interval its
    /// change is the sum of the external impulses: the ground's on the feet and gravity's.
    #[must_use]
    pub fn linear_momentum(&self) -> Vector3<f64> {
        self.bodies()
            .iter()
            .map(|&(body, link)| (self.world.bodies[body].mass(), link))
            .filter(|&(m, _)| m > 0.0)
            .map(|(m, link)| m * self.link_velocity_rows(link, 0))
            .sum()
    }

    /// World position of the trunk's centre of mass (m).
    #[must_use]
    pub fn trunk_position(&self) -> Vector3<f64> {
        self.link_state(self.trunk_link).pos
    }

    /// World position of a hip joint (m).
    #[must_use]
    pub fn hip_position(&self, side: Side) -> Vector3<f64> {
        let s = self.link_state(self.trunk_link);
        s.pos + s.rot * self.hips[leg_index(side)]
    }

    /// rapier's state in arcbiped's stance-relative coordinates for the current stance side
    /// (module doc). The stance ankle's own motion (slip, joint compliance) is not part of q.
    ///
    /// # Errors
    /// A gimbal-singular stance shank orientation.
    pub fn state(&self) -> Result<([f64; NDOF], [f64; NDOF]), PlantError> {
        let st = leg_index(self.stance);
        let sw = 1 - st;
        let pelvis = self.link_state(self.trunk_link);
        let th = [
            self.link_state(self.legs[0].thigh_link),
            self.link_state(self.legs[1].thigh_link),
        ];
        let sh = [
            self.link_state(self.legs[0].shank_link),
            self.link_state(self.legs[1].shank_link),
        ];
        let ankle = zxy_euler_angles(&sh[st].rot)?;
        let ankle_rates = zxy_rates(&ankle, &sh[st].omega)?;
        let knee = |leg: usize| {
            let angle = knee_angle(&th[leg].rot, &sh[leg].rot);
            let rate = (th[leg].rot * Vector3::y()).dot(&(sh[leg].omega - th[leg].omega));
            (angle, rate)
        };
        let (k_st, kd_st) = knee(st);
        let (k_sw, kd_sw) = knee(sw);
        let (h_st, hd_st) = hip_angles(&pelvis, &th[st]);
        let (h_sw, hd_sw) = hip_angles(&pelvis, &th[sw]);
        let q = [
            ankle[0], ankle[1], ankle[2], k_st, h_st[1], h_st[0], h_sw[0], h_sw[1], k_sw,
        ];
        let qd = [
            ankle_rates[0],
            ankle_rates[1],
            ankle_rates[2],
            kd_st,
            hd_st[1],
            hd_st[0],
            hd_sw[0],
            hd_sw[1],
            kd_sw,
        ];
        if q.iter().chain(&qd).all(|v| v.is_finite()) {
            Ok((q, qd))
        } else {
            Err(PlantError::NonFinite("mapped state"))
        }
    }

    /// Relabels: `side` becomes the stance side (no physical change; see [`ContactPlant::hold`]).
    pub fn set_stance(&mut self, side: Side) {
        self.stance = side;
    }

    /// Holds the shank tip of `side` at its current position with a spherical impulse joint to
    /// the ground body (contacts between the two disabled while held). Replaces any hold.
    ///
    /// # Errors
    /// Never for a plant built by [`ContactPlant::new`].
    pub fn hold(&mut self, side: Side) -> Result<(), PlantError> {
        self.release();
        let leg = leg_index(side);
        let anchor = self.foot_position(side);
        let joint = SphericalJointBuilder::new()
            .local_anchor1(vec3(&anchor))
            .local_anchor2(Vector::new(0.0, 0.0, -self.params.lower_limb_length))
            .contacts_enabled(false)
            .build();
        let handle =
            self.world
                .impulse_joints
                .insert(self.ground, self.legs[leg].shank, joint, false);
        self.pin = Some(Pin {
            leg,
            joint: handle,
            anchor,
        });
        Ok(())
    }

    /// Number of impulse joints in the world (1 while a foot is held).
    #[must_use]
    pub fn impulse_joint_count(&self) -> usize {
        self.world.impulse_joints.len()
    }

    /// Removes the stance-foot hold (the foot then only has its contact with the ground).
    pub fn release(&mut self) {
        if let Some(pin) = self.pin.take() {
            self.world.impulse_joints.remove(pin.joint, false);
        }
    }

    /// The held side and the anchor of the hold (world), if any.
    #[must_use]
    pub fn held(&self) -> Option<(Side, Vector3<f64>)> {
        self.pin.map(|p| (side_of_leg(p.leg), p.anchor))
    }

    /// Impulse of the hold joint on the held shank during the last step (N·s, world), from the
    /// joint's accumulated linear impulses (frame 1 = the ground body, world-aligned; the sign
    /// is checked in the tests: quasi-static support gives +m g dt).
    #[must_use]
    pub fn hold_impulse(&self) -> Option<Vector3<f64>> {
        let pin = self.pin?;
        let j = self.world.impulse_joints.get(pin.joint)?;
        // rapier stores the impulse on body 1 (the ground); the shank receives its opposite
        Some(-Vector3::new(j.impulses[0], j.impulses[1], j.impulses[2]))
    }

    /// Contact impulse of the ground on a foot during the last step (N·s, world): its normal
    /// part only (rapier's `total_impulse` leaves friction out).
    #[must_use]
    pub fn contact_impulse(&self, side: Side) -> Vector3<f64> {
        let foot = self.legs[leg_index(side)].foot;
        match self
            .world
            .narrow_phase
            .contact_pair(foot, self.ground_collider)
        {
            // total_impulse pushes collider1 away from collider2 along the normal 1 → 2
            Some(pair) if pair.has_any_active_contact() => {
                let i = na_vec(pair.total_impulse());
                if pair.collider1 == foot { -i } else { i }
            }
            _ => Vector3::zeros(),
        }
    }

    /// One step of `dt` with arcbiped's torques τ (stance labels of [`ContactPlant::stance`])
    /// held over it. The ankle torques τ1..τ3 are applied only while the stance foot is held.
    ///
    /// # Errors
    /// Non-finite torques or state, or a gimbal-singular stance shank orientation.
    pub fn step(&mut self, tau: &[f64; NDOF]) -> Result<(), PlantError> {
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite("torque"));
        }
        let st = leg_index(self.stance);
        let sw = 1 - st;
        let pelvis = self.link_state(self.trunk_link);
        // (roll, pitch, knee) torques per leg
        let mut leg_tau = [[0.0; 3]; 2];
        leg_tau[st] = [tau[5], tau[4], tau[3]];
        leg_tau[sw] = [tau[6], tau[7], tau[8]];
        let mut torques: Vec<(RigidBodyHandle, Vector3<f64>)> = Vec::with_capacity(12);
        for leg in 0..2 {
            let l = self.legs[leg];
            let th = self.link_state(l.thigh_link);
            let roll_axis = pelvis.rot * Vector3::x();
            let pitch_axis = th.rot * Vector3::y();
            let [t_roll, t_pitch, t_knee] = leg_tau[leg];
            torques.push((l.roll, roll_axis * t_roll));
            torques.push((self.trunk, -roll_axis * t_roll));
            torques.push((l.thigh, pitch_axis * t_pitch));
            torques.push((l.roll, -pitch_axis * t_pitch));
            torques.push((l.shank, pitch_axis * t_knee));
            torques.push((l.thigh, -pitch_axis * t_knee));
        }
        if self.pin.is_some_and(|p| p.leg == st) {
            let sh = self.link_state(self.legs[st].shank_link);
            let angles = zxy_euler_angles(&sh.rot)?;
            let a = ankle_rate_map(angles[0], angles[1]);
            let n = a
                .transpose()
                .try_inverse()
                .ok_or(PlantError::Multibody("singular ankle map"))?
                * Vector3::new(tau[0], tau[1], tau[2]);
            torques.push((self.legs[st].shank, n));
        }
        for (b, _) in self.bodies() {
            self.world.bodies[b].reset_torques(false);
        }
        for (b, n) in torques {
            self.world.bodies[b].add_torque(vec3(&n), false);
        }
        self.world.step();
        self.refresh(false)?;
        self.t += self.options.dt;
        let v = self.multibody().generalized_velocity();
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::NonFinite("state after a step"))
        }
    }
}
