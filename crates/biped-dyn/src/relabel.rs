//! Leg relabeling at impact (docs/model.md §2.2 steps 4–5; docs/conventions.md "Relabeling at
//! impact"): the old swing leg becomes the new stance leg, the stance side toggles, and the world
//! frame is re-centred on the new stance ankle (the landing point; translation only).
//!
//! # Positions
//! Knee and hip angles have the same physical meaning on both legs (R_shank = R_thigh·Ry(q_knee),
//! R_thigh = R_pelvis·Rx(q_roll)·Ry(q_pitch)), so they are permuted:
//!
//! new q4 = old q9, new (q5, q6) = old (q8, q7), new (q7, q8) = old (q6, q5), new q9 = old q4,
//!
//! i.e. new q_i = old q_{12−i} for i = 4..9 (1-based): the coordinates 4..9 are reversed. The new
//! ankle angles (q1, q2, q3) are the ZXY Euler angles of the old swing shank's world orientation
//! R (body → world), R = Rz(q1)·Rx(q2)·Ry(q3); the old ankle angles are discarded (massless foot).
//!
//! # ZXY extraction
//! With c_i = cos q_i, s_i = sin q_i,
//!
//! ```text
//!     | c1c3 − s1s2s3   −s1c2   c1s3 + s1s2c3 |
//! R = | s1c3 + c1s2s3    c1c2   s1s3 − c1s2c3 |
//!     | −c2s3            s2     c2c3          |
//! ```
//!
//! so q2 = atan2(R₂₁, hypot(R₂₀, R₂₂)) ∈ [−π/2, π/2], q1 = atan2(−R₀₁, R₁₁), q3 = atan2(−R₂₀, R₂₂)
//! (principal branch, cos q2 ≥ 0, q1, q3 ∈ (−π, π]). The set is singular (gimbal lock: yaw and
//! pitch axes align) at cos q2 = 0; when cos q2 < [`GIMBAL_COS_MIN`] the functions return
//! [`DynamicsError::InvalidParameter`] naming cos q2 instead of a meaningless angle or a NaN rate.
//!
//! # Velocities
//! Knee and hip rates are permuted like the angles. The new ankle rates solve
//! ω = [ẑ, Rz(q1)x̂, Rz(q1)Rx(q2)ŷ]·[q̇1, q̇2, q̇3]ᵀ for the world angular velocity ω of the new
//! stance shank (= the old swing shank):
//!
//! q̇2 = c1 ωx + s1 ωy, q̇3 = (−s1 ωx + c1 ωy)/c2, q̇1 = ωz − s2 q̇3.
//!
//! The relabeled rates reproduce every body's world velocity exactly when the landing point is
//! at rest (as it is right after the plastic impact, `crate::impact`): the new 9-DOF model
//! assumes its stance ankle fixed and drops the three translational rates of the extended model.
//!
//! The relabeling depends on the joint angles only (the same formulas for either stance side and
//! any geometry); `params` and `side` are taken so that callers use one signature for the whole
//! impact map, and the mirror consistency relabel(D q) = D relabel(q) is tested.

use arc_core::DynamicsError;
use arc_core::error::check_vector;
use nalgebra::{Matrix3, Vector3};

use crate::{BipedParams, NDOF, Side};

/// Smallest admissible cos q2 of the ZXY ankle angles. Below it the rate map's condition number
/// (≈ 1/cos q2) exceeds 10⁶, i.e. six digits of the ankle rates would be lost; walking poses have
/// |q2| ≲ 0.3 rad (cos q2 ≳ 0.95).
pub const GIMBAL_COS_MIN: f64 = 1e-6;

/// Number of coordinates of the extended (floating) model, [p_a (3); q (9)].
pub const NDOF_EXTENDED: usize = NDOF + 3;

/// Active rotation about x (body → world coordinates of a frame rotated by θ about x).
fn rx(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Active rotation about y.
fn ry(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Active rotation about z.
fn rz(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Joint axes of the chain in q order as (coordinate index, sign): the same table as
/// `crate::model` (docs/conventions.md "The biped"); the stance knee and hip run against the
/// tree direction, hence the negated axes.
const AXES: [(usize, f64); NDOF] = [
    (2, 1.0),
    (0, 1.0),
    (1, 1.0),
    (1, -1.0),
    (1, -1.0),
    (0, -1.0),
    (0, 1.0),
    (1, 1.0),
    (1, 1.0),
];

fn axis_rotation((index, sign): (usize, f64), theta: f64) -> Matrix3<f64> {
    match index {
        0 => rx(sign * theta),
        1 => ry(sign * theta),
        _ => rz(sign * theta),
    }
}

fn unit((index, sign): (usize, f64)) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    v[index] = sign;
    v
}

/// World orientations R_k (body → world) and world angular velocities ω_k = Σ_{j≤k} R_j a_j q̇_j
/// of the nine bodies of the chain (k in q order) at (q, q̇). Independent of the stance side and
/// the geometry (every joint is a rotation about a coordinate axis of its parent body).
#[must_use]
pub fn chain_kinematics(
    q: &[f64; NDOF],
    qd: &[f64; NDOF],
) -> ([Matrix3<f64>; NDOF], [Vector3<f64>; NDOF]) {
    let mut r = Matrix3::identity();
    let mut omega = Vector3::zeros();
    let mut rotations = [Matrix3::identity(); NDOF];
    let mut rates = [Vector3::zeros(); NDOF];
    for k in 0..NDOF {
        r *= axis_rotation(AXES[k], q[k]);
        omega += r * unit(AXES[k]) * qd[k];
        rotations[k] = r;
        rates[k] = omega;
    }
    (rotations, rates)
}

/// World orientation (body → world) of the swing shank at q: the product of the nine joint
/// rotations.
#[must_use]
pub fn swing_shank_rotation(q: &[f64; NDOF]) -> Matrix3<f64> {
    chain_kinematics(q, &[0.0; NDOF]).0[NDOF - 1]
}

/// World angular velocity (rad/s) of the swing shank at (q, q̇).
#[must_use]
pub fn swing_shank_angular_velocity(q: &[f64; NDOF], qd: &[f64; NDOF]) -> Vector3<f64> {
    chain_kinematics(q, qd).1[NDOF - 1]
}

/// The ankle map A(q1, q2) = [ẑ, Rz(q1)x̂, Rz(q1)Rx(q2)ŷ], ω_shank = A [q̇1, q̇2, q̇3].
#[must_use]
pub fn ankle_rate_map(q1: f64, q2: f64) -> Matrix3<f64> {
    let a2 = rz(q1) * Vector3::x();
    let a3 = rz(q1) * rx(q2) * Vector3::y();
    Matrix3::from_columns(&[Vector3::z(), a2, a3])
}

fn gimbal_error(cos_q2: f64) -> DynamicsError {
    DynamicsError::InvalidParameter {
        what: "cos q2 of the ZXY ankle angles (new stance shank orientation)".into(),
        requirement: "at least GIMBAL_COS_MIN = 1e-6 (gimbal lock of the Rz·Rx·Ry ankle set)",
        value: cos_q2,
    }
}

/// ZXY Euler angles [q1, q2, q3] with R = Rz(q1)·Rx(q2)·Ry(q3), principal branch (see the module
/// doc for the formulas).
///
/// # Errors
/// [`DynamicsError::NonFinite`] for a non-finite R; [`DynamicsError::InvalidParameter`] when
/// cos q2 < [`GIMBAL_COS_MIN`] (gimbal lock).
pub fn zxy_euler_angles(r: &Matrix3<f64>) -> Result<[f64; 3], DynamicsError> {
    check_vector("rotation matrix", r.as_slice(), 9)?;
    let cos_q2 = r[(2, 0)].hypot(r[(2, 2)]);
    if cos_q2 < GIMBAL_COS_MIN {
        return Err(gimbal_error(cos_q2));
    }
    Ok([
        (-r[(0, 1)]).atan2(r[(1, 1)]),
        r[(2, 1)].atan2(cos_q2),
        (-r[(2, 0)]).atan2(r[(2, 2)]),
    ])
}

/// ZXY angle rates [q̇1, q̇2, q̇3] for a world angular velocity ω at the angles [q1, q2, q3]:
/// the solution of ω = [ẑ, Rz(q1)x̂, Rz(q1)Rx(q2)ŷ]·q̇.
///
/// # Errors
/// [`DynamicsError::NonFinite`] for non-finite inputs; [`DynamicsError::InvalidParameter`] when
/// cos q2 < [`GIMBAL_COS_MIN`].
pub fn zxy_rates(angles: &[f64; 3], omega: &Vector3<f64>) -> Result<[f64; 3], DynamicsError> {
    check_vector("ZXY angles", angles, 3)?;
    check_vector("angular velocity", omega.as_slice(), 3)?;
    let (s1, c1) = angles[0].sin_cos();
    let (s2, c2) = angles[1].sin_cos();
    if c2 < GIMBAL_COS_MIN {
        return Err(gimbal_error(c2));
    }
    let qd2 = c1 * omega.x + s1 * omega.y;
    let qd3 = (-s1 * omega.x + c1 * omega.y) / c2;
    Ok([omega.z - s2 * qd3, qd2, qd3])
}

/// Reverses coordinates 4..9 (1-based): new q_i = old q_{12−i}. The knee/hip part of the
/// relabeling, for angles and rates alike.
fn permute_knees_and_hips(old: &[f64], new: &mut [f64; NDOF]) {
    for i in 3..NDOF {
        new[i] = old[NDOF + 2 - i];
    }
}

/// Relabeled positions q⁺ for the pre-impact configuration `q_minus` with stance side `side`
/// (the new stance side is `side.other()`; the new world origin is the landing point). See the
/// module doc; `params` and `side` do not change the result.
///
/// # Errors
/// [`DynamicsError::NonFinite`] for a non-finite q; [`DynamicsError::InvalidParameter`] when the
/// old swing shank's orientation is gimbal-singular for the ZXY ankle set (cos q2 < 1e-6).
pub fn relabel_positions(
    params: &BipedParams,
    side: Side,
    q_minus: &[f64; NDOF],
) -> Result<[f64; NDOF], DynamicsError> {
    let _ = (params, side);
    check_vector("q (pre-impact)", q_minus, NDOF)?;
    let mut q = [0.0; NDOF];
    q[..3].copy_from_slice(&zxy_euler_angles(&swing_shank_rotation(q_minus))?);
    permute_knees_and_hips(q_minus, &mut q);
    Ok(q)
}

/// Relabeled rates q̇⁺ from the post-impact extended rates `qd_extended_plus` = [ṗ_a (3); q̇ (9)]
/// at the (impact-invariant) configuration `q_minus` of stance side `side`. The new ankle rates
/// come from the old swing shank's world angular velocity (which does not depend on ṗ_a); the
/// knee/hip rates are permuted. Exact when the landing point is at rest (module doc).
///
/// # Errors
/// As [`relabel_positions`], plus [`DynamicsError::NonFinite`] for non-finite rates.
pub fn relabel_velocities(
    params: &BipedParams,
    side: Side,
    q_minus: &[f64; NDOF],
    qd_extended_plus: &[f64; NDOF_EXTENDED],
) -> Result<[f64; NDOF], DynamicsError> {
    check_vector(
        "extended post-impact rates",
        qd_extended_plus,
        NDOF_EXTENDED,
    )?;
    let q_plus = relabel_positions(params, side, q_minus)?;
    let mut qd_joint = [0.0; NDOF];
    qd_joint.copy_from_slice(&qd_extended_plus[3..]);
    let omega = swing_shank_angular_velocity(q_minus, &qd_joint);
    let mut qd = [0.0; NDOF];
    qd[..3].copy_from_slice(&zxy_rates(&[q_plus[0], q_plus[1], q_plus[2]], &omega)?);
    permute_knees_and_hips(&qd_joint, &mut qd);
    Ok(qd)
}
