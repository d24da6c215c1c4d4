//! Shared test support: seeded random kinematic trees and states.

#![allow(
    dead_code,
    reason = "each test file uses a different subset of the helpers"
)]

use arc_core::control::ScalarGains;
use arc_core::spatial::{Inertia, Transform};
use arc_core::{Joint, JointAxis, Model, ModelBuilder};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Scalar ARC gains of the paper's size (docs/model.md §4.2: A_c = 0, B_c = 100 I, C_c = I,
/// D_c = 20 I, K_ξ = 40 I, K_s = 20 I, φ = 30, ε1 = 1, ε2 = 0.5, Γ = 40 I, ε_β = 0.01, h_f = 30),
/// for the control tests' small robots.
pub(crate) const PAPER_SIZED_GAINS: ScalarGains = ScalarGains {
    a_c: 0.0,
    b_c: 100.0,
    c_c: 1.0,
    d_c: 20.0,
    k_xi: 40.0,
    k_s: 20.0,
    phi: 30.0,
    eps1: 1.0,
    eps2: 0.5,
    gamma: 40.0,
    eps_beta: 0.01,
    h_f: 30.0,
};

/// A seeded generator, so every failure is reproducible from the printed seed.
pub(crate) fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub(crate) fn vector3(rng: &mut ChaCha8Rng, scale: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

pub(crate) fn rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let q = nalgebra::Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    UnitQuaternion::from_quaternion(q)
        .to_rotation_matrix()
        .into_inner()
}

pub(crate) fn transform(rng: &mut ChaCha8Rng) -> Transform {
    Transform::new(rotation(rng), vector3(rng, 0.5))
}

/// A physically valid inertia: positive mass, any centre of mass, PD inertia about the CoM.
pub(crate) fn inertia(rng: &mut ChaCha8Rng) -> Inertia {
    let mass = rng.random_range(0.1..5.0);
    let a = Matrix3::from_fn(|_, _| rng.random_range(-0.3..0.3));
    let ic = a * a.transpose() + Matrix3::identity() * 0.01;
    Inertia::from_com(mass, vector3(rng, 0.3), ic)
}

pub(crate) fn axis(rng: &mut ChaCha8Rng) -> JointAxis {
    match rng.random_range(0..4) {
        0 => JointAxis::X,
        1 => JointAxis::NEG_Y,
        2 => JointAxis::Z,
        _ => JointAxis::new(vector3(rng, 1.0) + Vector3::new(0.0, 0.0, 0.1)).expect("nonzero axis"),
    }
}

/// A random tree of `nb` bodies: random parents, mostly revolute joints (some prismatic),
/// random tree transforms and inertias.
pub(crate) fn random_tree(rng: &mut ChaCha8Rng, nb: usize) -> Model {
    let mut b = ModelBuilder::new();
    for i in 0..nb {
        let parent = if i == 0 || rng.random_range(0..5) == 0 {
            None
        } else {
            Some(rng.random_range(0..i))
        };
        let joint = if rng.random_range(0..6) == 0 {
            Joint::prismatic(axis(rng))
        } else {
            Joint::revolute(axis(rng))
        };
        b.add_body(
            &format!("b{i}"),
            parent,
            joint,
            transform(rng),
            inertia(rng),
        );
    }
    b.build().expect("valid random tree")
}

pub(crate) fn state(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-scale..scale)).collect()
}

/// max |a − b| / max(1, max |b|): the relative comparison of the tolerance policy.
pub(crate) fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Identities in f64 on random well-conditioned states (docs/conventions.md).
pub(crate) const IDENTITY_TOL: f64 = 1e-10;
/// Central finite differences with h = 1e-6.
pub(crate) const FD_STEP: f64 = 1e-6;
pub(crate) const FD_TOL: f64 = 1e-6;
