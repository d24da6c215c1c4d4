//! Shared helpers of the impact tests: seeded pre-impact states near walking poses and world
//! body data of a model.

#![allow(dead_code, reason = "each test file uses a subset of the helpers")]

use arc_core::algorithms::{
    body_angular_velocity_world, body_rotation_world, point_position, point_velocity,
};
use arc_core::{Model, Workspace};
use biped_dyn::{Biped, BipedParams, NDOF, Side, mirror};
use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Nominal end-of-step pose, left stance: stance leg leaning forward (ankle pitch 0.35), knees
/// bent 0.3, pelvis upright (stance hip pitch 0.05 > 0), swing hip pitch −0.35 < 0 puts the swing
/// foot ≈ 0.2 m ahead at about ground height.
pub(crate) const NOMINAL_Q: [f64; NDOF] = [0.0, 0.0, 0.35, 0.3, 0.05, 0.0, 0.0, -0.35, 0.3];

/// Nominal rates: the stance leg rotating forward at ≈ 0.5 m/s of the hip, the swing leg
/// finishing its forward swing.
pub(crate) const NOMINAL_QD: [f64; NDOF] = [0.0, 0.0, 1.2, 0.0, 1.2, 0.0, 0.0, 0.3, 0.0];

/// Moves the swing hip pitch q8 until the swing foot is on the ground (Newton).
pub(crate) fn put_swing_foot_on_ground(b: &mut Biped, q: &mut [f64; NDOF]) {
    let mut jac = DMatrix::zeros(3, NDOF);
    for _ in 0..30 {
        let z = b.swing_foot_position(q).expect("foot").z;
        if z.abs() < 1e-15 {
            break;
        }
        b.swing_foot_jacobian_into(q, &mut jac).expect("J");
        q[7] -= z / jac[(2, 7)];
    }
}

/// Adds the minimum-norm rate change that gives the swing foot the world velocity `v`.
pub(crate) fn set_swing_foot_velocity(
    b: &mut Biped,
    q: &[f64; NDOF],
    qd: &mut [f64; NDOF],
    v: Vector3<f64>,
) {
    let mut jac = DMatrix::zeros(3, NDOF);
    b.swing_foot_jacobian_into(q, &mut jac).expect("J");
    let now = &jac * nalgebra::DVector::from_column_slice(qd);
    let gap = nalgebra::DVector::from_column_slice(v.as_slice()) - now;
    let jjt = &jac * jac.transpose();
    let step = jac.transpose() * jjt.lu().solve(&gap).expect("J Jᵀ regular");
    for k in 0..NDOF {
        qd[k] += step[k];
    }
}

/// A seeded pre-impact state near the nominal walking pose for `side`: every joint perturbed by
/// up to ±`dq` rad and ±`dqd` rad/s, the swing foot put on the ground and given the velocity
/// (vx ∈ ±0.1, vy ∈ ±0.05, vz ∈ [−0.4, −0.05]) m/s (touchdown with small horizontal speed,
/// docs/model.md §3.2). Right-stance states are mirror images of left-stance samples.
pub(crate) fn walking_state(
    r: &mut ChaCha8Rng,
    side: Side,
    dq: f64,
    dqd: f64,
) -> ([f64; NDOF], [f64; NDOF]) {
    let mut b = Biped::new(BipedParams::paper(), Side::Left).expect("biped");
    let mut q: [f64; NDOF] = std::array::from_fn(|i| NOMINAL_Q[i] + r.random_range(-dq..=dq));
    let mut qd: [f64; NDOF] = std::array::from_fn(|i| NOMINAL_QD[i] + r.random_range(-dqd..=dqd));
    put_swing_foot_on_ground(&mut b, &mut q);
    let v = Vector3::new(
        r.random_range(-0.1..=0.1),
        r.random_range(-0.05..=0.05),
        r.random_range(-0.4..-0.05),
    );
    set_swing_foot_velocity(&mut b, &q, &mut qd, v);
    match side {
        Side::Left => (q, qd),
        Side::Right => (mirror(&q), mirror(&qd)),
    }
}

/// The nominal pre-impact state (left stance): [`NOMINAL_Q`] with the swing foot on the ground,
/// [`NOMINAL_QD`] corrected to the swing foot velocity (0, 0, `vz`).
pub(crate) fn nominal_state(vz: f64) -> ([f64; NDOF], [f64; NDOF]) {
    let mut b = Biped::new(BipedParams::paper(), Side::Left).expect("biped");
    let (mut q, mut qd) = (NOMINAL_Q, NOMINAL_QD);
    put_swing_foot_on_ground(&mut b, &mut q);
    set_swing_foot_velocity(&mut b, &q, &mut qd, Vector3::new(0.0, 0.0, vz));
    (q, qd)
}

/// World pose and velocity of one massive body: orientation, CoM position, angular velocity, CoM
/// velocity.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyState {
    pub(crate) rotation: Matrix3<f64>,
    pub(crate) com: Vector3<f64>,
    pub(crate) omega: Vector3<f64>,
    pub(crate) com_velocity: Vector3<f64>,
}

/// World data of body `body` of `model` at (q, q̇).
pub(crate) fn body_state(model: &Model, q: &[f64], qd: &[f64], body: usize) -> BodyState {
    let mut ws = Workspace::new(model);
    let com = model.inertias()[body].com().expect("massive body");
    BodyState {
        rotation: body_rotation_world(model, &mut ws, q, body).expect("R"),
        com: point_position(model, &mut ws, q, body, &com).expect("c"),
        omega: body_angular_velocity_world(model, &mut ws, q, qd, body).expect("w"),
        com_velocity: point_velocity(model, &mut ws, q, qd, body, &com).expect("v"),
    }
}

/// World position of the point `local` of `body`.
pub(crate) fn point(model: &Model, q: &[f64], body: usize, local: Vector3<f64>) -> Vector3<f64> {
    let mut ws = Workspace::new(model);
    point_position(model, &mut ws, q, body, &local).expect("point")
}

/// Extended coordinates [0; q] (world origin at the old stance ankle).
pub(crate) fn extended(q: &[f64; NDOF]) -> [f64; NDOF + 3] {
    let mut e = [0.0; NDOF + 3];
    e[3..].copy_from_slice(q);
    e
}
