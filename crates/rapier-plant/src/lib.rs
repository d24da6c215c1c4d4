//! rapier-plant: the 9-DOF biped as a rapier3d-f64 (0.36.1) multibody, an independent plant
//! for cross-checking biped-dyn (Tier A of "An independent plant": continuous phase, stance
//! foot welded to the ground, no contacts). Nothing in arc-core or biped-dyn depends on this
//! crate and no controller calls it.
//!
//! - [`RapierPlant`]: the multibody rooted at a fixed body at the stance ankle point, built from
//!   `Biped::model()` (parents, signed joint axes, tree offsets, inertias about the body origins
//!   converted to CoM + inertia about the CoM); `set_state`, `step(τ)`, `state()` in arcbiped's
//!   joint order and signs; rapier's M via `mass_matrix()`.
//! - [`compare_with_reference`], [`reference_trajectory`] (biped-dyn's
//!   `forward_dynamics_into` with RK4), [`rapier_trajectory`], [`symplectic_euler_trajectory`]
//!   (biped-dyn's dynamics under rapier's own scheme), [`TorqueHistory`].
//!
//! rapier 0.36's public math types are glam (`DVec3`, `DQuat`, `DMat3` through `glamx`);
//! nalgebra 0.35 only appears in the multibody's `DVector`/`DMatrix`/`LU` (the workspace uses
//! nalgebra 0.34, so values are copied element by element, never shared by type).
//!
//! # Pitfalls met, and how each is handled
//! - **f32 by default**: the `rapier3d-f64` crate is used.
//! - **Gravity along −y**: `PhysicsWorld`'s default gravity is (0, −9.81, 0); it is set from
//!   the model, (0, 0, −g).
//! - **`additional_mass_properties` is applied lazily**: the builder only stores it, and the
//!   body's mass properties are recomputed in the first step's user-change pass. Before that
//!   every mass and inertia is 0 (`dof_inverse_inertia` then factors a zero matrix). Handled by
//!   calling `recompute_mass_properties_from_colliders` right after inserting the bodies.
//! - **Massless links**: rapier accepts them in a multibody (inverse mass and inertia 0, so
//!   effective mass and inertia 0, no NaN), so biped-dyn's virtual links stay exactly massless;
//!   M matches to ~1e-15 relative. `PlantOptions::virtual_link_mass` measures the usual tiny-mass
//!   workaround instead: max |ΔM| ≈ 0.52·m (m in kg), e.g. 5e-7 for 1e-6 kg.
//! - **The root type is resolved lazily**: a new multibody has a 6-DoF free root (15 DoFs)
//!   until a forward-kinematics pass finds the root body fixed and collapses it (9 DoFs).
//!   `new` runs `forward_kinematics` before touching velocities, checks `ndofs() == 9` and
//!   reads each joint's `assembly_id` afterwards.
//! - **Default joint damping 0.1 per angular DoF** (implicit): zeroed with `damping_mut`;
//!   armature zeroed too. Negative control: damping 0.1 alone widens the 0.1 s passive gap
//!   165-fold (1.7e-2 vs 1.05e-4 rad).
//! - **Self-contacts and joint contacts on by default**: both off (`set_self_contacts_enabled`,
//!   `contacts_enabled(false)`); there are no colliders unless asked. Negative control with
//!   capsule/box colliders (density 0) and rapier's contact defaults: 0.44 rad vs 1.05e-4 rad.
//! - **`num_solver_iterations` is a substep count**: each step is split into that many
//!   symplectic-Euler substeps of dt/n (default 4), and rapier 0.36 re-evaluates the
//!   multibody's mass matrix and accelerations at every substep
//!   (`staged_island_solver/helpers.rs`) with the user torques held over the whole step.
//!   `PlantOptions::exact()` uses 1, so `dt` is the integration step; the Tier A comparisons at
//!   a 1 ms step use 64 (`PlantOptions::substeps`): the plant still takes its torques and
//!   gives its state every 1 ms, and integrates with a 15.6 µs substep.
//! - **Contact impulses are normal-only**: a contact pair's `total_impulse` leaves friction
//!   out; Tier B takes the landing impulse from the robot's momentum balance instead.
//! - **The impulse joint's impulse is on body 1**: the hold's `impulses` act on the ground
//!   body; the held shank gets the opposite (checked against quasi-static support, +m g dt).
//! - **Sleeping, CCD, velocity clamp**: `can_sleep(false)` on every body, `max_ccd_substeps = 0`
//!   (its motion clamping must never act), `normalized_max_linear_velocity = f64::MAX`
//!   (default 400 m/s), body linear/angular damping 0.
//! - **No generalised-force input; motors are PD constraints**: τ_i is applied as
//!   +τ_i a_world on body i and −τ_i a_world on its parent, with a_world = R_world,i · a_i and a_i
//!   the *signed* code axis (q4, q5, q6 have −y, −y, −x). The revolute joints are built with
//!   that signed axis on both joint frames, so rapier's coordinate equals q and no sign flip is
//!   needed on read-back. Checked by kinematics against biped-dyn and by one step from rest
//!   (q̇₁ = dt·M⁻¹(τ − G) to 1e-9).
//! - **User torques persist until reset**: `reset_torques` on every body before each step.
//! - **The augmented mass has dt terms** (damping·dt, gyroscopic and Coriolis dt terms):
//!   `mass_matrix()` goes through `dof_inverse_inertia`, which assembles at dt = 0.
//! - **rapier is first order**: symplectic Euler with a semi-implicit Coriolis term (and an
//!   energy guard that falls back to the plain mass matrix). Gaps shrink linearly with the
//!   substep; on the open-loop replay of the computed-torque walk (exponentially unstable near
//!   touchdown) the error constant is large: 3.2e-2 rad at a 1 ms step with one substep over
//!   the 0.4 s step, equal to plain symplectic Euler on biped-dyn's own dynamics (3.15e-2), so
//!   the gap is the integrator's, not a model mismatch; 4.6e-4 rad with 64 substeps.
//! - **Torque sampling**: rapier holds τ over each step, and the reference holds it the same
//!   way ([`Hold::ZeroOrder`]): both plants receive the same piecewise-constant torques. The
//!   one exception is a feedback law cancelling gravity at one substep: rapier then evaluates
//!   gravity where the law is evaluated, so the continuous reference ([`Hold::Continuous`]) is
//!   the fair one.
//! - **Debug-mode speed**: unoptimised rapier takes ~6 ms per multibody substep, so the
//!   workspace's test profile compiles rapier3d-f64 and parry3d-f64 (only those) at
//!   opt-level 3; the full-step study over every step size and substep count stays `#[ignore]`d
//!   (release: 15 s), its 1 ms headline is a regular test.

mod closed_loop;
mod compare;
mod contact_plant;
mod plant;

pub use compare::{
    Gap, Hold, TorqueHistory, TorqueLaw, Trajectory, compare_with_reference, rapier_trajectory,
    reference_trajectory, symplectic_euler_trajectory,
};

pub use closed_loop::{
    TouchdownRecord, WalkError, WalkOptions, WalkResult, walk_on_rapier, walk_on_rapier_observed,
};
pub use contact_plant::{CONTACT_NDOFS, ContactOptions, ContactPlant, ankle_rate_map, leg_index};
pub use plant::{PlantOptions, RapierPlant};

/// Why a plant could not be built or stepped.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// Invalid robot parameters or a failing biped-dyn evaluation.
    #[error(transparent)]
    Dynamics(#[from] arc_core::DynamicsError),
    /// An option or argument outside its admissible range.
    #[error("invalid option {name} = {value}")]
    InvalidOption {
        /// Which option.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A NaN or ±∞ where a finite value is required.
    #[error("non-finite {0}")]
    NonFinite(&'static str),
    /// The model has a feature this plant does not translate.
    #[error("unsupported model: {0}")]
    Unsupported(&'static str),
    /// rapier's multibody did not behave as expected.
    #[error("multibody: {0}")]
    Multibody(&'static str),
    /// A bad torque history.
    #[error("torque history: {0}")]
    InvalidHistory(&'static str),
    /// The reference integration failed.
    #[error("reference integration: {0}")]
    Reference(String),
}
