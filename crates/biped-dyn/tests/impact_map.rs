//! The rigid plastic impact at the swing shank tip (docs/model.md §2.2 steps 1–3, 6): on seeded
//! pre-impact states near walking poses the landing point stops, the kinetic energy drops by
//! exactly −½ F·v_sw⁻, M_e Δq̇_e = Jᵀ F, the linear momentum jumps by F and the angular momentum
//! about the landing point is conserved; the map is mirror symmetric and depends on mass ratios
//! only; the validity flags catch crafted bad impacts; bad inputs give typed errors.

mod impact_common;

use arc_core::algorithms::{kinetic_energy, mass_matrix_into, point_jacobian_into, point_velocity};
use arc_core::spatial::Force;
use arc_core::{DynamicsError, Model, Workspace};
use biped_dyn::impact::EXTENDED_SWING_SHANK;
use biped_dyn::model::swing_foot_local;
use biped_dyn::{
    Biped, BipedParams, ImpactOutcome, NDOF, NDOF_EXTENDED, Side, extended_model, impact_map,
    mirror,
};
use impact_common::{
    extended, nominal_state, put_swing_foot_on_ground, set_swing_foot_velocity, walking_state,
};
use nalgebra::{DMatrix, DVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Round-off bound for identities of a few hundred flops on M_e (cond ≲ 1e4), relative to the
/// size of the compared terms (docs/conventions.md "Tolerance policy").
const IDENTITY_TOL: f64 = 1e-10;
/// The landing point's post-impact speed (m/s) must vanish to this (≤ 1e-12 m/s, docs/conventions.md).
const STICK_TOL: f64 = 1e-12;

/// Total spatial momentum (about the world origin, world coordinates) of the extended model.
fn momentum(model: &Model, q_e: &[f64], qd_e: &[f64]) -> Force {
    let mut ws = Workspace::new(model);
    kinetic_energy(model, &mut ws, q_e, qd_e).expect("forward pass");
    let mut h = Force::zero();
    for (i, (x, v)) in ws
        .base_transforms()
        .iter()
        .zip(ws.body_velocities())
        .enumerate()
    {
        h += x.transpose_apply_force(&model.inertias()[i].apply(v));
    }
    h
}

fn mass_and_jacobian(
    model: &Model,
    q_e: &[f64],
    params: &BipedParams,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut ws = Workspace::new(model);
    let mut m = DMatrix::zeros(NDOF_EXTENDED, NDOF_EXTENDED);
    mass_matrix_into(model, &mut ws, q_e, &mut m).expect("M_e");
    let mut j = DMatrix::zeros(3, NDOF_EXTENDED);
    point_jacobian_into(
        model,
        &mut ws,
        q_e,
        EXTENDED_SWING_SHANK,
        &swing_foot_local(params),
        &mut j,
    )
    .expect("J");
    (m, j)
}

#[derive(Default, Debug)]
struct Worst {
    tip_speed: f64,
    energy_increase: f64,
    energy_identity: f64,
    impulse_identity: f64,
    linear_momentum: f64,
    angular_momentum: f64,
    min_relative_loss: f64,
}

#[test]
fn landing_point_sticks_energy_drops_and_impulse_balances() {
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(2024);
    let mut w = Worst {
        min_relative_loss: f64::INFINITY,
        ..Worst::default()
    };
    let cases = 150;
    for side in [Side::Left, Side::Right] {
        let ext = extended_model(&params, side).expect("extended model");
        for case in 0..cases {
            let (q, qd) = walking_state(&mut r, side, 0.1, 0.5);
            let out = impact_map(&params, side, &q, &qd).expect("impact");
            let q_e = extended(&q);
            let mut qd_minus = [0.0; NDOF_EXTENDED];
            qd_minus[3..].copy_from_slice(&qd);
            let qd_plus = out.qd_extended_plus;
            let mut ws = Workspace::new(&ext);
            let foot = swing_foot_local(&params);

            // the landing point stops (independent velocity computation)
            let tip = point_velocity(&ext, &mut ws, &q_e, &qd_plus, EXTENDED_SWING_SHANK, &foot)
                .expect("tip velocity");
            assert!(
                tip.norm() <= STICK_TOL,
                "{side:?} case {case}: tip speed {:e}",
                tip.norm()
            );
            w.tip_speed = w.tip_speed.max(tip.norm());
            // the reported old stance foot velocity is that of the old stance ankle point
            let ankle = point_velocity(
                &ext,
                &mut ws,
                &q_e,
                &qd_plus,
                biped_dyn::model::body::STANCE_SHANK + 3,
                &Vector3::zeros(),
            )
            .expect("ankle velocity");
            assert!(
                (ankle - out.validity.old_stance_foot_velocity).amax() < 1e-15,
                "{side:?} case {case}: old foot velocity {ankle} vs {}",
                out.validity.old_stance_foot_velocity
            );

            // energy: never up, strictly down for a real impact, and ΔT = ½ F·v_sw⁻
            let (m, j) = mass_and_jacobian(&ext, &q_e, &params);
            let (vm, vp) = (
                DVector::from_column_slice(&qd_minus),
                DVector::from_column_slice(&qd_plus),
            );
            let t_minus = 0.5 * vm.dot(&(&m * &vm));
            let t_plus = 0.5 * vp.dot(&(&m * &vp));
            assert!(
                (t_minus - out.kinetic_energy_before).abs() <= IDENTITY_TOL * t_minus,
                "{side:?} case {case}: T⁻"
            );
            assert!(
                (t_plus - out.kinetic_energy_after).abs() <= IDENTITY_TOL * t_minus,
                "{side:?} case {case}: T⁺"
            );
            let v_sw = out.validity.swing_foot_velocity_before;
            assert!(
                v_sw.z < -0.04,
                "{side:?} case {case}: sampler gave ż_sw⁻ = {}",
                v_sw.z
            );
            let loss = out.energy_loss();
            assert!(
                loss > 0.0,
                "{side:?} case {case}: energy loss {loss:e} (T⁻ = {t_minus})"
            );
            w.energy_increase = w.energy_increase.max(-loss / t_minus);
            w.min_relative_loss = w.min_relative_loss.min(loss / t_minus);
            let predicted = -0.5 * out.impulse.dot(&v_sw);
            let e_err = (loss - predicted).abs() / t_minus;
            assert!(
                e_err <= IDENTITY_TOL,
                "{side:?} case {case}: ΔT {loss:e} vs −½F·v {predicted:e}"
            );
            w.energy_identity = w.energy_identity.max(e_err);

            // M_e (q̇⁺ − q̇⁻) = Jᵀ F
            let f = DVector::from_column_slice(out.impulse.as_slice());
            let lhs = &m * (&vp - &vm);
            let rhs = j.transpose() * &f;
            let scale = (&m * &vm).norm().max(rhs.norm());
            let i_err = (&lhs - &rhs).norm() / scale;
            assert!(
                i_err <= IDENTITY_TOL,
                "{side:?} case {case}: |M_eΔq̇ − JᵀF|/scale = {i_err:e}"
            );
            w.impulse_identity = w.impulse_identity.max(i_err);

            // momentum: Δp = F; angular momentum about the landing point conserved
            let (h_m, h_p) = (
                momentum(&ext, &q_e, &qd_minus),
                momentum(&ext, &q_e, &qd_plus),
            );
            let p = out.landing_point;
            let lin_err = (h_p.lin - h_m.lin - out.impulse).norm() / h_m.lin.norm();
            let ang_m = h_m.ang - p.cross(&h_m.lin);
            let ang_p = h_p.ang - p.cross(&h_p.lin);
            let ang_err = (ang_p - ang_m).norm() / ang_m.norm();
            assert!(
                lin_err <= IDENTITY_TOL,
                "{side:?} case {case}: Δp − F = {lin_err:e}"
            );
            assert!(
                ang_err <= IDENTITY_TOL,
                "{side:?} case {case}: ΔH_sw = {ang_err:e}"
            );
            w.linear_momentum = w.linear_momentum.max(lin_err);
            w.angular_momentum = w.angular_momentum.max(ang_err);
            assert_eq!(out.side_plus, side.other());
        }
    }
    eprintln!("worst over {} cases: {w:?}", 2 * cases);
}

#[test]
fn impact_map_is_mirror_symmetric() {
    // (Left, q, q̇) and (Right, Dq, Dq̇) are mirror images (y → −y); so must their impacts be:
    // q⁺, q̇⁺ → D·, F → diag(1, −1, 1) F, q̇_e⁺ → diag(1, −1, 1, D) q̇_e⁺, same energies.
    let params = BipedParams::paper();
    let mut r = ChaCha8Rng::seed_from_u64(7);
    let mut worst = 0.0_f64;
    for case in 0..50 {
        let (q, qd) = walking_state(&mut r, Side::Left, 0.15, 0.5);
        let left = impact_map(&params, Side::Left, &q, &qd).expect("left");
        let right = impact_map(&params, Side::Right, &mirror(&q), &mirror(&qd)).expect("right");
        assert_eq!((left.side_plus, right.side_plus), (Side::Right, Side::Left));
        let flip = Vector3::new(1.0, -1.0, 1.0);
        let mut gaps = vec![
            (right.impulse - left.impulse.component_mul(&flip)).amax(),
            (right.landing_point - left.landing_point.component_mul(&flip)).amax(),
            (right.kinetic_energy_after - left.kinetic_energy_after).abs(),
        ];
        for (a, b) in right.q_plus.iter().zip(mirror(&left.q_plus)) {
            gaps.push((a - b).abs());
        }
        for (a, b) in right.qd_plus.iter().zip(mirror(&left.qd_plus)) {
            gaps.push((a - b).abs());
        }
        let mut d_e = [1.0, -1.0, 1.0].to_vec();
        d_e.extend_from_slice(&biped_dyn::MIRROR_SIGNS);
        for k in 0..NDOF_EXTENDED {
            gaps.push((right.qd_extended_plus[k] - d_e[k] * left.qd_extended_plus[k]).abs());
        }
        let gap = gaps.iter().fold(0.0_f64, |m, g| m.max(*g));
        assert!(gap < 1e-12, "case {case}: mirror gap {gap:e}");
        worst = worst.max(gap);
    }
    eprintln!("mirror: worst gap {worst:e}");
}

#[test]
fn impact_depends_on_mass_ratios_only() {
    let base = BipedParams::paper();
    let scaled = base.with_masses(base.masses.map(|m| 3.7 * m));
    let other = base.with_masses([0.4, 1.6, 4.8]);
    let mut r = ChaCha8Rng::seed_from_u64(8);
    let (q, qd) = walking_state(&mut r, Side::Left, 0.1, 0.5);
    let a = impact_map(&base, Side::Left, &q, &qd).expect("base");
    let b = impact_map(&scaled, Side::Left, &q, &qd).expect("scaled");
    let c = impact_map(&other, Side::Left, &q, &qd).expect("other");
    let gap = a
        .qd_plus
        .iter()
        .zip(&b.qd_plus)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(gap < 1e-12, "scaling all masses changed q̇⁺ by {gap:e}");
    let f_gap = (b.impulse - a.impulse * 3.7).norm() / b.impulse.norm();
    assert!(
        f_gap < 1e-12,
        "impulse does not scale with the masses: {f_gap:e}"
    );
    // negative control: a different mass ratio does change the result
    let ratio_gap = a
        .qd_plus
        .iter()
        .zip(&c.qd_plus)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(ratio_gap > 1e-4, "mass ratio has no effect? {ratio_gap:e}");
}

fn impact_with_foot_velocity(
    q0: [f64; NDOF],
    v: Vector3<f64>,
) -> (ImpactOutcome, [f64; NDOF], [f64; NDOF]) {
    let params = BipedParams::paper();
    let mut b = Biped::new(params, Side::Left).expect("biped");
    let mut q = q0;
    put_swing_foot_on_ground(&mut b, &mut q);
    let mut qd = [0.0; NDOF];
    set_swing_foot_velocity(&mut b, &q, &mut qd, v);
    (
        impact_map(&params, Side::Left, &q, &qd).expect("impact"),
        q,
        qd,
    )
}

#[test]
fn validity_flags_on_crafted_states() {
    let (nominal_q, _) = nominal_state(-0.15);
    // 1. nominal touchdown: everything consistent
    let (good, _, _) = impact_with_foot_velocity(nominal_q, Vector3::new(0.0, 0.0, -0.15));
    let v = good.validity;
    assert!(v.is_valid(0.6), "nominal impact flagged: {v:?}");
    // 2. swing foot moving up: the ground would have to pull (F_z ≤ 0), flagged
    let (up, _, _) = impact_with_foot_velocity(nominal_q, Vector3::new(0.0, 0.0, 0.15));
    let v = up.validity;
    assert!(
        v.normal_impulse <= 0.0 && !v.normal_impulse_positive(),
        "F_z = {}",
        v.normal_impulse
    );
    assert!(
        !v.swing_foot_descending() && !v.is_consistent() && !v.friction_within(10.0),
        "{v:?}"
    );
    assert_eq!(v.friction_ratio, f64::INFINITY);
    // 3. touchdown while the swing foot slides outward (−y for a right swing foot): F_z > 0 and
    //    ż_sw⁻ < 0, but the inward impulse rolls the robot and pulls the old stance foot down
    let (pulled, _, _) = impact_with_foot_velocity(nominal_q, Vector3::new(0.0, -0.5, -0.05));
    let v = pulled.validity;
    assert!(
        v.normal_impulse_positive() && v.swing_foot_descending(),
        "{v:?}"
    );
    assert!(
        v.old_stance_foot_velocity.z < 0.0 && !v.old_foot_lifts_off() && !v.is_consistent(),
        "old stance foot vz⁺ = {} should be < 0",
        v.old_stance_foot_velocity.z
    );
    eprintln!(
        "crafted: nominal F {:?} ratio {:.4} old vz⁺ {:.4}; upward F_z {:.4}; outward slide F {:?} old vz⁺ {:.5}",
        good.impulse.as_slice(),
        good.validity.friction_ratio,
        good.validity.old_stance_foot_velocity.z,
        up.validity.normal_impulse,
        pulled.impulse.as_slice(),
        pulled.validity.old_stance_foot_velocity.z
    );
}

#[test]
fn friction_ratio_matches_hand_computations() {
    let params = BipedParams::paper();
    // (a) symmetric case: straight standing pose q = 0 (every body symmetric under x → −x) with
    // a purely vertical swing foot velocity: the problem is fore–aft symmetric, so F_x = 0 and
    // the friction ratio is |F_y|/F_z with F = Δp (total linear momentum, from body velocities).
    let (out, q, qd) = impact_with_foot_velocity([0.0; NDOF], Vector3::new(0.0, 0.0, -0.1));
    let ext = extended_model(&params, Side::Left).expect("ext");
    let mut qd_minus = [0.0; NDOF_EXTENDED];
    qd_minus[3..].copy_from_slice(&qd);
    let dp = momentum(&ext, &extended(&q), &out.qd_extended_plus).lin
        - momentum(&ext, &extended(&q), &qd_minus).lin;
    let hand = dp.y.abs() / dp.z;
    let symmetric_fx = out.impulse.x;
    assert!(
        out.impulse.x.abs() < 1e-14,
        "F_x = {:e} should vanish by symmetry",
        out.impulse.x
    );
    assert!(
        (out.validity.friction_ratio - hand).abs() < 1e-12 && hand > 0.0,
        "ratio {} vs |Δp_y|/Δp_z = {hand}",
        out.validity.friction_ratio
    );
    // (b) inverse problem with a hand-chosen impulse F = (0.03, −0.04, 0.5) N·s (ratio exactly
    // 0.05/0.5 = 0.1): pick q̇_e⁺ with J q̇_e⁺ = 0 and ṗ_a⁺ = (M_e⁻¹JᵀF)_{1..3}, so that
    // q̇_e⁻ = q̇_e⁺ − M_e⁻¹JᵀF has ṗ_a⁻ = 0; the map applied to q̇⁻ must return this F.
    let (q, _) = nominal_state(-0.15);
    let q_e = extended(&q);
    let (m, j) = mass_and_jacobian(&ext, &q_e, &params);
    let f = DVector::from_column_slice(&[0.03, -0.04, 0.5]);
    let dqd = m
        .clone()
        .cholesky()
        .expect("M_e SPD")
        .solve(&(j.transpose() * &f));
    let d = dqd.rows(0, 3).into_owned();
    let j_q = j.columns(3, NDOF).into_owned();
    let joint_plus = j_q.transpose()
        * (&j_q * j_q.transpose())
            .lu()
            .solve(&(-&d))
            .expect("J_q full rank");
    let mut qd_plus = DVector::zeros(NDOF_EXTENDED);
    qd_plus.rows_mut(0, 3).copy_from(&d);
    qd_plus.rows_mut(3, NDOF).copy_from(&joint_plus);
    let qd_minus = &qd_plus - &dqd;
    assert!(qd_minus.rows(0, 3).amax() < 1e-15);
    let qd9: [f64; NDOF] = std::array::from_fn(|k| qd_minus[k + 3]);
    let out = impact_map(&params, Side::Left, &q, &qd9).expect("impact");
    let f_err = (out.impulse - Vector3::new(0.03, -0.04, 0.5)).norm();
    let ratio_err = (out.validity.friction_ratio - 0.1).abs();
    assert!(
        f_err < 1e-12 && ratio_err < 1e-12,
        "F {:?} (err {f_err:e}), ratio err {ratio_err:e}",
        out.impulse.as_slice()
    );
    let v_err = out
        .qd_extended_plus
        .iter()
        .zip(qd_plus.iter())
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(
        v_err < 1e-12,
        "q̇_e⁺ differs from the constructed one by {v_err:e}"
    );
    assert!(out.validity.friction_within(0.1 + 1e-9) && !out.validity.friction_within(0.099));
    eprintln!(
        "friction: symmetric ratio {hand:.6} (F_x {symmetric_fx:e}); inverse problem F err {f_err:e}, ratio err {ratio_err:e}"
    );
}

#[test]
fn nominal_impacts_lift_the_old_stance_foot() {
    // docs/model.md §3.2 claims the nominal impacts are gentle and the old stance foot lifts off at
    // millimetres per second. Measure it on the nominal pose and on perturbed walking states.
    let params = BipedParams::paper();
    for vz in [-0.1, -0.15, -0.2] {
        let (q, qd) = nominal_state(vz);
        let out = impact_map(&params, Side::Left, &q, &qd).expect("impact");
        let lift = out.validity.old_stance_foot_velocity;
        assert!(
            out.validity.is_valid(0.6),
            "nominal vz {vz}: {:?}",
            out.validity
        );
        eprintln!(
            "nominal ż_sw⁻ = {vz}: old foot v⁺ = {:?} m/s, F = {:?} N·s, ratio {:.4}, ΔT = {:.5} J of {:.4}",
            lift.as_slice(),
            out.impulse.as_slice(),
            out.validity.friction_ratio,
            out.energy_loss(),
            out.kinetic_energy_before
        );
    }
    let mut r = ChaCha8Rng::seed_from_u64(99);
    let (mut lifted, mut vz_min, mut vz_max, n) = (0, f64::INFINITY, f64::NEG_INFINITY, 400);
    for _ in 0..n {
        let (q, qd) = walking_state(&mut r, Side::Left, 0.05, 0.2);
        let out = impact_map(&params, Side::Left, &q, &qd).expect("impact");
        let vz = out.validity.old_stance_foot_velocity.z;
        lifted += usize::from(out.validity.old_foot_lifts_off());
        vz_min = vz_min.min(vz);
        vz_max = vz_max.max(vz);
    }
    eprintln!(
        "perturbed (±0.05 rad, ±0.2 rad/s): {lifted}/{n} lift off, old foot vz⁺ in [{vz_min:.5}, {vz_max:.5}] m/s"
    );
    assert_eq!(
        lifted, n,
        "some near-nominal impacts pull the old stance foot down (min vz⁺ {vz_min})"
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let params = BipedParams::paper();
    let (q, qd) = nominal_state(-0.15);
    let mut bad_q = q;
    bad_q[4] = f64::NAN;
    assert!(matches!(
        impact_map(&params, Side::Left, &bad_q, &qd),
        Err(DynamicsError::NonFinite { index: 4, .. })
    ));
    let mut bad_qd = qd;
    bad_qd[8] = f64::INFINITY;
    assert!(matches!(
        impact_map(&params, Side::Left, &q, &bad_qd),
        Err(DynamicsError::NonFinite { index: 8, .. })
    ));
    let neg = params.with_masses([0.4, -0.1, 4.8]);
    assert!(matches!(
        impact_map(&neg, Side::Left, &q, &qd),
        Err(DynamicsError::InvalidParameter { .. })
    ));
    // swing hip roll of π/2 makes the swing shank horizontal along y: R = Rx(π/2), cos q2⁺ = 0
    let mut singular = [0.0; NDOF];
    singular[6] = std::f64::consts::FRAC_PI_2;
    let err = impact_map(&params, Side::Left, &singular, &qd).expect_err("gimbal lock");
    assert!(
        matches!(err, DynamicsError::InvalidParameter { ref what, .. } if what.contains("cos q2")),
        "{err}"
    );
}
