//! The biped model: its geometry at hand-checkable poses, the left/right mirror symmetry
//! (M_right(Dq) = D M_left(q) D, G_right(Dq) = D G_left(q), mirrored swing foot), exact
//! linearity in β = [m1, m2, mT] (Y depends on geometry only, f0 = 0, Yβ = Slotine–Li torque),
//! and clear errors for bad parameters.

use biped_dyn::{Biped, BipedParams, MIRROR_SIGNS, NDOF, Side, mirror};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_state(r: &mut ChaCha8Rng, scale: f64) -> [f64; NDOF] {
    std::array::from_fn(|_| r.random_range(-scale..scale))
}

fn mass(b: &mut Biped, q: &[f64]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(NDOF, NDOF);
    b.mass_matrix_into(q, &mut m).expect("M");
    m
}

#[test]
fn straight_pose_geometry() {
    let p = BipedParams::paper();
    for side in [Side::Left, Side::Right] {
        let mut b = Biped::new(p, side).expect("biped");
        let foot = b.swing_foot_position(&[0.0; NDOF]).expect("foot");
        // standing straight: the swing foot is on the ground, one hip width to the side
        let expected_y = -side.sign() * p.hip_width;
        assert!(
            foot.x.abs() < 1e-15 && (foot.y - expected_y).abs() < 1e-15 && foot.z.abs() < 1e-15,
            "{side:?}: {foot}"
        );
        // gravity only loads the joints that can tip the robot: at q = 0 all vanish but the
        // trunk's lateral CoM offset loads the stance roll joints
        let mut g = [0.0; NDOF];
        b.gravity_into(&[0.0; NDOF], &mut g).expect("G");
        for i in [0, 2, 3, 4, 6, 7, 8] {
            assert!(g[i].abs() < 1e-12, "{side:?}: G[{i}] = {}", g[i]);
        }
        // G = ∂V/∂q: a roll θ about +x raises a point at lateral offset y by y·θ, so
        // G[1] = g Σ m_i y_i, with the trunk CoM at y = −s·w/2 and the swing leg at y = −s·w
        let [m1, m2, mt] = p.masses;
        let lateral_moment =
            p.gravity * (-side.sign()) * (0.5 * p.hip_width * mt + p.hip_width * (m1 + m2));
        assert!(
            (g[1] - lateral_moment).abs() < 1e-12,
            "{side:?}: G[1] = {} vs {}",
            g[1],
            lateral_moment
        );
    }
}

#[test]
fn knee_flexion_moves_the_swing_foot_back_and_up() {
    let mut b = Biped::new(BipedParams::paper(), Side::Left).expect("biped");
    let mut q = [0.0; NDOF];
    q[8] = std::f64::consts::FRAC_PI_2;
    let foot = b.swing_foot_position(&q).expect("foot");
    let l1 = 0.25;
    assert!(
        (foot.x + l1).abs() < 1e-14 && (foot.z - l1).abs() < 1e-14,
        "{foot}"
    );
    // a negative (forward) swing hip pitch moves the foot forward
    let mut q = [0.0; NDOF];
    q[7] = -0.3;
    assert!(b.swing_foot_position(&q).expect("foot").x > 0.0);
}

#[test]
fn left_and_right_are_mirror_images() {
    let p = BipedParams::paper();
    let mut left = Biped::new(p, Side::Left).expect("left");
    let mut right = Biped::new(p, Side::Right).expect("right");
    let d = DMatrix::from_diagonal(&DVector::from_column_slice(&MIRROR_SIGNS));
    let mut r = ChaCha8Rng::seed_from_u64(3);
    for case in 0..20 {
        let q = random_state(&mut r, 0.8);
        let qm = mirror(&q);
        let m_l = mass(&mut left, &q);
        let m_r = mass(&mut right, &qm);
        assert!((&m_r - &d * &m_l * &d).amax() < 1e-13, "case {case}: M");
        let (mut g_l, mut g_r) = ([0.0; NDOF], [0.0; NDOF]);
        left.gravity_into(&q, &mut g_l).expect("G");
        right.gravity_into(&qm, &mut g_r).expect("G");
        let g_mirrored = mirror(&g_l);
        assert!(
            g_r.iter()
                .zip(&g_mirrored)
                .all(|(a, b)| (a - b).abs() < 1e-12),
            "case {case}: G"
        );
        let f_l = left.swing_foot_position(&q).expect("foot");
        let f_r = right.swing_foot_position(&qm).expect("foot");
        assert!(
            (f_r.x - f_l.x).abs() < 1e-14
                && (f_r.y + f_l.y).abs() < 1e-14
                && (f_r.z - f_l.z).abs() < 1e-14,
            "case {case}: foot"
        );
    }
    // negative control: the right model at the un-mirrored q is not the mirror image
    let q = random_state(&mut r, 0.8);
    let gap = (mass(&mut right, &q) - &d * mass(&mut left, &q) * &d).amax();
    assert!(gap > 1e-6, "mirror test would not discriminate ({gap:e})");
}

#[test]
fn dynamics_are_linear_in_the_three_masses() {
    let mut r = ChaCha8Rng::seed_from_u64(11);
    let p = BipedParams::paper();
    let other = p.with_masses([1.3, 0.2, 9.0]);
    for side in [Side::Left, Side::Right] {
        let mut true_robot = Biped::new(p, side).expect("biped");
        let mut other_robot = Biped::new(other, side).expect("biped");
        for case in 0..20 {
            let (q, qd, qdr, qddr) = (
                random_state(&mut r, 1.0),
                random_state(&mut r, 2.0),
                random_state(&mut r, 2.0),
                random_state(&mut r, 5.0),
            );
            let (mut y, mut f0) = (DMatrix::zeros(NDOF, 3), DVector::zeros(NDOF));
            true_robot
                .regressor_into(&q, &qd, &qdr, &qddr, &mut y, &mut f0)
                .expect("Y");
            let (mut y2, mut f02) = (DMatrix::zeros(NDOF, 3), DVector::zeros(NDOF));
            other_robot
                .regressor_into(&q, &qd, &qdr, &qddr, &mut y2, &mut f02)
                .expect("Y");
            assert!(
                (&y - &y2).amax() <= 1e-12 * y.amax(),
                "{side:?} case {case}: Y depends on the masses"
            );
            assert_eq!(f0.amax(), 0.0, "f0 ≡ 0 for this robot");
            for (robot, beta) in [
                (&mut true_robot, p.masses),
                (&mut other_robot, other.masses),
            ] {
                let mut tau = [0.0; NDOF];
                robot
                    .slotine_li_into(&q, &qd, &qdr, &qddr, &mut tau)
                    .expect("SL");
                let y_beta = &y * DVector::from_column_slice(&beta);
                let err = y_beta
                    .iter()
                    .zip(&tau)
                    .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
                let scale = tau.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                assert!(
                    err / scale < 1e-12,
                    "{side:?} case {case}: Yβ vs SL {err:e}"
                );
            }
        }
    }
}

#[test]
fn bad_parameters_and_inputs_are_reported() {
    let mut p = BipedParams::paper();
    p.masses[1] = -0.8;
    let err = Biped::new(p, Side::Left).expect_err("negative mass");
    assert!(err.to_string().contains("upper limb mass m2"), "{err}");
    let mut p = BipedParams::paper();
    p.hip_width = f64::NAN;
    assert!(Biped::new(p, Side::Left).is_err());
    let mut b = Biped::new(BipedParams::paper(), Side::Left).expect("biped");
    let err = b.swing_foot_position(&[0.0; 8]).expect_err("short q");
    assert!(err.to_string().contains("expected 9, got 8"), "{err}");
}

#[test]
fn batches_equal_single_calls_and_name_the_bad_row() {
    use biped_dyn::batch::{mass_matrix_batch, regressor_batch};
    let mut r = ChaCha8Rng::seed_from_u64(5);
    let mut b = Biped::new(BipedParams::paper(), Side::Right).expect("biped");
    let rows = 37;
    let gen_rows =
        |r: &mut ChaCha8Rng| -> Vec<f64> { (0..rows).flat_map(|_| random_state(r, 1.0)).collect() };
    let (q, qd, qdr, qddr) = (
        gen_rows(&mut r),
        gen_rows(&mut r),
        gen_rows(&mut r),
        gen_rows(&mut r),
    );
    let (mut y_batch, mut f0_batch) = (vec![0.0; rows * NDOF * 3], vec![1.0; rows * NDOF]);
    regressor_batch(&b, &q, &qd, &qdr, &qddr, &mut y_batch, &mut f0_batch).expect("batch");
    let mut m_batch = vec![0.0; rows * NDOF * NDOF];
    mass_matrix_batch(&b, &q, &mut m_batch).expect("batch");
    for row in 0..rows {
        let s = |v: &Vec<f64>| v[row * NDOF..(row + 1) * NDOF].to_vec();
        let (mut y, mut f0) = (DMatrix::zeros(NDOF, 3), DVector::zeros(NDOF));
        b.regressor_into(&s(&q), &s(&qd), &s(&qdr), &s(&qddr), &mut y, &mut f0)
            .expect("Y");
        let m = mass(&mut b, &s(&q));
        for i in 0..NDOF {
            for c in 0..3 {
                assert_eq!(
                    y_batch[row * 27 + i * 3 + c],
                    y[(i, c)],
                    "row {row} Y[{i},{c}]"
                );
            }
            assert_eq!(f0_batch[row * NDOF + i], f0[i], "row {row} f0[{i}]");
            for j in 0..NDOF {
                assert_eq!(
                    m_batch[row * 81 + i * 9 + j],
                    m[(i, j)],
                    "row {row} M[{i},{j}]"
                );
            }
        }
    }
    let mut bad = q.clone();
    bad[20 * NDOF + 4] = f64::NAN;
    let err = mass_matrix_batch(&b, &bad, &mut m_batch).expect_err("nan row");
    assert_eq!(err.row, 20, "{err}");
    let err = mass_matrix_batch(&b, &q[..NDOF * 3], &mut m_batch).expect_err("short input");
    assert!(err.to_string().contains("37x9"), "{err}");
}
