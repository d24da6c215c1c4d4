//! Leg relabeling at impact (docs/model.md §2.2 steps 4–5) is physically exact: after re-centring on
//! the landing point every body has the same world pose before and after relabeling, and the
//! relabeled rates reproduce every body's world velocity of the extended post-impact state;
//! relabeling twice is the identity; it commutes with the left/right mirror; the ZXY ankle
//! angles and rates round-trip; gimbal lock is a typed error.

mod impact_common;

use arc_core::DynamicsError;
use arc_core::Workspace;
use arc_core::algorithms::{body_angular_velocity_world, body_rotation_world};
use biped_dyn::model::{body, build_model};
use biped_dyn::relabel::{
    GIMBAL_COS_MIN, swing_shank_angular_velocity, swing_shank_rotation, zxy_euler_angles, zxy_rates,
};
use biped_dyn::{
    Biped, BipedParams, MIRROR_SIGNS, NDOF, NDOF_EXTENDED, Side, extended_model, impact_map,
    mirror, relabel_positions, relabel_velocities,
};
use impact_common::{body_state, extended, point, walking_state};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Round-off of a few dozen trig and matrix products on O(1) quantities.
const TOL: f64 = 1e-12;

/// Old body → new body by role swap: old swing shank ↔ new stance shank, old swing thigh ↔ new
/// stance thigh, trunk ↔ trunk, old stance thigh ↔ new swing thigh, old stance shank ↔ new swing
/// shank.
const ROLE_SWAP: [(usize, usize); 5] = [
    (body::SWING_SHANK, body::STANCE_SHANK),
    (body::SWING_THIGH, body::STANCE_THIGH),
    (body::TRUNK, body::TRUNK),
    (body::STANCE_THIGH, body::SWING_THIGH),
    (body::STANCE_SHANK, body::SWING_SHANK),
];

fn max_abs(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn relabeling_preserves_every_body_pose() {
    let params = BipedParams::paper();
    let (l1, w) = (params.lower_limb_length, params.hip_width);
    let mut r = ChaCha8Rng::seed_from_u64(31);
    let mut worst = 0.0_f64;
    for side in [Side::Left, Side::Right] {
        let (old, _) = build_model(&params, side).expect("old");
        let (new, _) = build_model(&params, side.other()).expect("new");
        for case in 0..100 {
            let (q, qd) = walking_state(&mut r, side, 0.15, 0.5);
            let q_plus = relabel_positions(&params, side, &q).expect("relabel");
            let landing = point(&old, &q, body::SWING_SHANK, Vector3::new(0.0, 0.0, -l1));
            let mut gaps = Vec::new();
            for (b_old, b_new) in ROLE_SWAP {
                let (so, sn) = (
                    body_state(&old, &q, &qd, b_old),
                    body_state(&new, &q_plus, &qd, b_new),
                );
                gaps.push((so.rotation - sn.rotation).amax());
                gaps.push((so.com - landing - sn.com).amax());
            }
            // joint points: (old body, local) ↔ (new body, local)
            let s = side.sign();
            let z = Vector3::zeros;
            let pairs = [
                // old stance ankle ↔ new swing foot; landing point ↔ new stance ankle
                (
                    (body::STANCE_SHANK, z()),
                    (body::SWING_SHANK, Vector3::new(0.0, 0.0, -l1)),
                ),
                (
                    (body::SWING_SHANK, Vector3::new(0.0, 0.0, -l1)),
                    (body::STANCE_SHANK, z()),
                ),
                // knees
                ((body::STANCE_THIGH, z()), (body::SWING_SHANK, z())),
                ((body::SWING_SHANK, z()), (body::STANCE_THIGH, z())),
                // hips (the trunk frame sits at the stance hip) and the pelvis centre
                ((body::TRUNK, z()), (body::SWING_THIGH, z())),
                ((body::SWING_THIGH, z()), (body::TRUNK, z())),
                (
                    (body::TRUNK, Vector3::new(0.0, -s * w / 2.0, 0.0)),
                    (body::TRUNK, Vector3::new(0.0, s * w / 2.0, 0.0)),
                ),
            ];
            for ((bo, lo), (bn, ln)) in pairs {
                gaps.push(
                    (point(&old, &q, bo, lo) - landing - point(&new, &q_plus, bn, ln)).amax(),
                );
            }
            let gap = gaps.iter().fold(0.0_f64, |m, g| m.max(*g));
            assert!(gap < TOL, "{side:?} case {case}: pose gap {gap:e}");
            worst = worst.max(gap);
        }
    }
    eprintln!("poses: worst gap {worst:e} (rotation entries / m)");
}

#[test]
fn relabeled_rates_reproduce_every_body_velocity() {
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(32);
    let (mut worst, mut control) = (0.0_f64, f64::INFINITY);
    for side in [Side::Left, Side::Right] {
        let ext = extended_model(&params, side).expect("ext");
        let (new, _) = build_model(&params, side.other()).expect("new");
        for case in 0..100 {
            let (q, qd) = walking_state(&mut r, side, 0.15, 0.5);
            let out = impact_map(&params, side, &q, &qd).expect("impact");
            let q_e = extended(&q);
            let mut gap = 0.0_f64;
            for (b_old, b_new) in ROLE_SWAP {
                let se = body_state(&ext, &q_e, &out.qd_extended_plus, b_old + 3);
                let sn = body_state(&new, &out.q_plus, &out.qd_plus, b_new);
                gap = gap
                    .max((se.omega - sn.omega).amax())
                    .max((se.com_velocity - sn.com_velocity).amax());
            }
            assert!(gap < TOL, "{side:?} case {case}: velocity gap {gap:e}");
            worst = worst.max(gap);
            // negative control: relabeling the pre-impact rates (landing point still moving)
            // cannot reproduce the pre-impact body velocities
            let mut qd_minus = [0.0; NDOF_EXTENDED];
            qd_minus[3..].copy_from_slice(&qd);
            let qd_wrong = relabel_velocities(&params, side, &q, &qd_minus).expect("relabel");
            let se = body_state(&ext, &q_e, &qd_minus, body::TRUNK + 3);
            let sn = body_state(&new, &out.q_plus, &qd_wrong, body::TRUNK);
            control = control.min((se.com_velocity - sn.com_velocity).norm());
        }
    }
    assert!(
        control > 0.04,
        "negative control does not discriminate ({control:e} m/s)"
    );
    eprintln!(
        "velocities: worst gap {worst:e} (rad/s, m/s); negative control min gap {control:.3} m/s"
    );
}

#[test]
fn relabeling_twice_is_the_identity() {
    // left → right → left: the second relabeling makes the original stance leg the stance leg
    // again, with the same angles (principal ZXY branch) and, for a double-support velocity
    // (both feet at rest: q̇ in the null space of the swing foot Jacobian), the same rates.
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(33);
    let mut worst = 0.0_f64;
    for side in [Side::Left, Side::Right] {
        let mut b = Biped::new(params, side).expect("biped");
        let mut jac = DMatrix::zeros(3, NDOF);
        for case in 0..100 {
            let (q, qd) = walking_state(&mut r, side, 0.3, 1.0);
            let q1 = relabel_positions(&params, side, &q).expect("first");
            let q2 = relabel_positions(&params, side.other(), &q1).expect("second");
            b.swing_foot_jacobian_into(&q, &mut jac).expect("J");
            let v = DVector::from_column_slice(&qd);
            let proj = &v
                - jac.transpose()
                    * (&jac * jac.transpose())
                        .lu()
                        .solve(&(&jac * &v))
                        .expect("JJᵀ");
            let qd_ds: [f64; NDOF] = std::array::from_fn(|k| proj[k]);
            let qd1 =
                relabel_velocities(&params, side, &q, &extended(&qd_ds)).expect("first rates");
            let qd2 = relabel_velocities(&params, side.other(), &q1, &extended(&qd1))
                .expect("second rates");
            let gap = max_abs(&q2, &q).max(max_abs(&qd2, &qd_ds));
            assert!(
                gap < TOL,
                "{side:?} case {case}: q {q:?} → {q2:?}, gap {gap:e}"
            );
            worst = worst.max(gap);
        }
    }
    eprintln!("relabel twice: worst gap {worst:e}");
}

#[test]
fn relabeling_commutes_with_the_mirror() {
    // mirror: (side, q, q̇) ↦ (side.other(), D q, D q̇), D = diag(MIRROR_SIGNS); on extended rates
    // D_e = diag(1, −1, 1, D). Then relabel(side.other(), D q) = D relabel(side, q) and likewise
    // for the rates: a left-stance relabel equals the mirror of the mirrored right-stance relabel.
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(34);
    let mut worst = 0.0_f64;
    let mut d_e = vec![1.0, -1.0, 1.0];
    d_e.extend_from_slice(&MIRROR_SIGNS);
    for case in 0..100 {
        let (q, _) = walking_state(&mut r, Side::Left, 0.3, 1.0);
        let qd_e: [f64; NDOF_EXTENDED] = std::array::from_fn(|_| r.random_range(-2.0..2.0));
        let qd_e_mirrored: [f64; NDOF_EXTENDED] = std::array::from_fn(|k| d_e[k] * qd_e[k]);
        let left = relabel_positions(&params, Side::Left, &q).expect("left");
        let right = relabel_positions(&params, Side::Right, &mirror(&q)).expect("right");
        let left_v = relabel_velocities(&params, Side::Left, &q, &qd_e).expect("left rates");
        let right_v = relabel_velocities(&params, Side::Right, &mirror(&q), &qd_e_mirrored)
            .expect("right rates");
        let gap = max_abs(&right, &mirror(&left)).max(max_abs(&right_v, &mirror(&left_v)));
        assert!(gap < TOL, "case {case}: gap {gap:e}");
        worst = worst.max(gap);
    }
    eprintln!("relabel ∘ mirror: worst gap {worst:e}");
}

#[test]
fn zxy_angles_and_rates_round_trip_and_match_the_model() {
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(35);
    let mut worst = 0.0_f64;
    for side in [Side::Left, Side::Right] {
        let (model, _) = build_model(&params, side).expect("model");
        let mut ws = Workspace::new(&model);
        for case in 0..100 {
            let q: [f64; NDOF] = std::array::from_fn(|k| {
                if k == 1 {
                    r.random_range(-1.4..1.4)
                } else {
                    r.random_range(-3.0..3.0)
                }
            });
            let qd: [f64; NDOF] = std::array::from_fn(|_| r.random_range(-3.0..3.0));
            // the stance shank orientation is Rz Rx Ry of (q1, q2, q3): extraction inverts it
            let r_st = body_rotation_world(&model, &mut ws, &q, body::STANCE_SHANK).expect("R");
            let angles = zxy_euler_angles(&r_st).expect("angles");
            let mut gap = max_abs(&angles, &q[..3]);
            // ω of the stance shank from (q̇1, q̇2, q̇3) only: the rate map inverts it
            let mut qd3 = [0.0; NDOF];
            qd3[..3].copy_from_slice(&qd[..3]);
            let w_st = body_angular_velocity_world(&model, &mut ws, &q, &qd3, body::STANCE_SHANK)
                .expect("ω");
            gap = gap.max(max_abs(
                &zxy_rates(&angles, &w_st).expect("rates"),
                &qd[..3],
            ));
            // the analytic swing shank kinematics of `relabel` equal the model's
            let r_sw = body_rotation_world(&model, &mut ws, &q, body::SWING_SHANK).expect("R_sw");
            let w_sw = body_angular_velocity_world(&model, &mut ws, &q, &qd, body::SWING_SHANK)
                .expect("ω_sw");
            gap = gap
                .max((swing_shank_rotation(&q) - r_sw).amax())
                .max((swing_shank_angular_velocity(&q, &qd) - w_sw).amax());
            assert!(gap < TOL, "{side:?} case {case}: gap {gap:e}");
            worst = worst.max(gap);
        }
    }
    eprintln!("ZXY round trip / analytic swing shank: worst gap {worst:e}");
}

#[test]
fn gimbal_lock_and_bad_inputs_are_typed_errors() {
    let params = BipedParams::paper();
    let is_gimbal = |e: &DynamicsError| matches!(e, DynamicsError::InvalidParameter { what, value, .. } if what.contains("cos q2") && *value < GIMBAL_COS_MIN);
    let rx = |t: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, t.cos(), -t.sin(), 0.0, t.sin(), t.cos());
    for angle in [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
        let err = zxy_euler_angles(&rx(angle)).expect_err("gimbal lock");
        assert!(is_gimbal(&err), "{err}");
        let err =
            zxy_rates(&[0.3, angle, 0.1], &Vector3::new(1.0, 2.0, 3.0)).expect_err("gimbal lock");
        assert!(is_gimbal(&err), "{err}");
        // swing hip roll ±π/2 with everything else 0: the swing shank lies along ∓y
        let mut q = [0.0; NDOF];
        q[6] = angle;
        let err = relabel_positions(&params, Side::Left, &q).expect_err("gimbal lock");
        assert!(is_gimbal(&err), "{err}");
        let err = relabel_velocities(&params, Side::Right, &q, &[0.1; NDOF_EXTENDED])
            .expect_err("gimbal lock");
        assert!(is_gimbal(&err), "{err}");
    }
    // just inside the admissible range: finite angles and rates
    let ok = zxy_rates(
        &[0.0, std::f64::consts::FRAC_PI_2 - 1e-5, 0.0],
        &Vector3::new(1.0, 1.0, 1.0),
    )
    .expect("near lock");
    assert!(ok.iter().all(|v| v.is_finite()), "{ok:?}");
    let mut q = [0.0; NDOF];
    q[2] = f64::NAN;
    assert!(matches!(
        relabel_positions(&params, Side::Left, &q),
        Err(DynamicsError::NonFinite { index: 2, .. })
    ));
    let mut qd = [0.0; NDOF_EXTENDED];
    qd[11] = f64::NEG_INFINITY;
    assert!(matches!(
        relabel_velocities(&params, Side::Left, &[0.0; NDOF], &qd),
        Err(DynamicsError::NonFinite { index: 11, .. })
    ));
    let mut m = Matrix3::identity();
    m[(1, 2)] = f64::NAN;
    assert!(matches!(
        zxy_euler_angles(&m),
        Err(DynamicsError::NonFinite { .. })
    ));
}
