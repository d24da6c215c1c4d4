//! A hand-checkable case: the planar two-link arm (joints about z, gravity along −y), whose
//! M, Christoffel C and G are known in closed form (Spong, Hutchinson & Vidyasagar, *Robot
//! Modeling and Control*, §7.4). Our recursions must reproduce them to round-off, including
//! the Christoffel C itself (not just C q̇), and the regressor must recover the link masses.

use arc_core::algorithms::{
    coriolis_matrix_into, grouped_regressor_into, mass_matrix_into, rnea_into,
};
use arc_core::spatial::{Inertia, Transform};
use arc_core::{Joint, JointAxis, Model, ModelBuilder, ParameterGrouping, Workspace};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector2, Vector3};

const G: f64 = 9.81;
const L1: f64 = 0.7;
const LC1: f64 = 0.3;
const LC2: f64 = 0.25;
const M1: f64 = 1.3;
const M2: f64 = 0.9;
const I1: f64 = 0.05;
const I2: f64 = 0.03;

fn arm() -> Model {
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, -G, 0.0));
    let rod = |m: f64, lc: f64, izz: f64| {
        Inertia::from_com(
            m,
            Vector3::new(lc, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.01, izz, izz)),
        )
    };
    let b0 = b.add_body(
        "link1",
        None,
        Joint::revolute(JointAxis::Z),
        Transform::identity(),
        rod(M1, LC1, I1),
    );
    b.add_body(
        "link2",
        Some(b0),
        Joint::revolute(JointAxis::Z),
        Transform::translation(Vector3::new(L1, 0.0, 0.0)),
        rod(M2, LC2, I2),
    );
    b.build().expect("arm")
}

fn closed_form(q: [f64; 2], qd: [f64; 2]) -> (Matrix2<f64>, Matrix2<f64>, Vector2<f64>) {
    let c2 = q[1].cos();
    let m11 = I1 + I2 + M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2);
    let m12 = I2 + M2 * (LC2 * LC2 + L1 * LC2 * c2);
    let m22 = I2 + M2 * LC2 * LC2;
    let h = -M2 * L1 * LC2 * q[1].sin();
    let c = Matrix2::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0);
    let g1 = (M1 * LC1 + M2 * L1) * G * q[0].cos() + M2 * LC2 * G * (q[0] + q[1]).cos();
    let g2 = M2 * LC2 * G * (q[0] + q[1]).cos();
    (Matrix2::new(m11, m12, m12, m22), c, Vector2::new(g1, g2))
}

#[test]
fn mass_coriolis_gravity_match_closed_form() {
    let model = arm();
    let mut ws = Workspace::new(&model);
    for (q, qd) in [
        ([0.3, -0.8], [1.1, -0.4]),
        ([-1.2, 2.0], [-0.3, 2.5]),
        ([0.0, 0.0], [0.0, 1.0]),
    ] {
        let (m_ref, c_ref, g_ref) = closed_form(q, qd);
        let mut m = DMatrix::zeros(2, 2);
        mass_matrix_into(&model, &mut ws, &q, &mut m).expect("M");
        let mut c = DMatrix::zeros(2, 2);
        coriolis_matrix_into(&model, &mut ws, &q, &qd, &mut c).expect("C");
        let mut g = [0.0; 2];
        rnea_into(&model, &mut ws, &q, &[0.0; 2], &[0.0; 2], &mut g).expect("G");
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (m[(i, j)] - m_ref[(i, j)]).abs() < 1e-13,
                    "M[{i},{j}] = {} vs {}",
                    m[(i, j)],
                    m_ref[(i, j)]
                );
                assert!(
                    (c[(i, j)] - c_ref[(i, j)]).abs() < 1e-13,
                    "C[{i},{j}] = {} vs {} at q = {q:?}",
                    c[(i, j)],
                    c_ref[(i, j)]
                );
            }
            assert!(
                (g[i] - g_ref[i]).abs() < 1e-12,
                "G[{i}] = {} vs {}",
                g[i],
                g_ref[i]
            );
        }
    }
}

#[test]
fn mass_grouping_recovers_the_link_masses() {
    let model = arm();
    let mut ws = Workspace::new(&model);
    let grouping = ParameterGrouping::by_mass(&model, &[Some(0), Some(1)], 2).expect("grouping");
    assert!(!grouping.has_base());
    let (q, qd, qdr, qddr) = ([0.4, 0.9], [0.2, -1.0], [0.5, 0.1], [-2.0, 3.0]);
    let mut y = DMatrix::zeros(2, 2);
    let mut f0 = DVector::zeros(2);
    grouped_regressor_into(
        &model, &mut ws, &grouping, &q, &qd, &qdr, &qddr, &mut y, &mut f0,
    )
    .expect("Y");
    let (m, c, g) = closed_form(q, qd);
    let expected = m * Vector2::from(qddr) + c * Vector2::from(qdr) + g;
    let got = &y * DVector::from_column_slice(&[M1, M2]) + &f0;
    assert!(
        (got[0] - expected[0]).abs() < 1e-12 && (got[1] - expected[1]).abs() < 1e-12,
        "{got} vs {expected}"
    );
    assert_eq!(
        f0.amax(),
        0.0,
        "f0 must vanish when every massive body is grouped"
    );
    // negative control: wrong masses give a different torque
    let wrong = &y * DVector::from_column_slice(&[M1 * 1.1, M2]);
    assert!((wrong[0] - expected[0]).abs() > 1e-3);
}
