//! Task-space inverse kinematics (gait::inverse_kinematics): FK(IK(task)) = task along the
//! nominal step for both stance sides, IK of the mirrored task = mirror of IK, phase rates
//! against finite differences of IK solutions, and the typed failures (unreachable pose,
//! singular Jacobian, no convergence).

use biped_dyn::gait::{
    IkError, IkOptions, InverseKinematics, NominalGaitSpec, NominalTaskGait, TaskPose,
};
use biped_dyn::{BipedParams, NDOF, Side, mirror};
use nalgebra::{Matrix3, Vector3};

/// Round-trip tolerance (IK converges to 1e-12; FK re-evaluation adds round-off).
const ROUND_TRIP_TOL: f64 = 1e-10;

fn setup() -> (InverseKinematics, NominalTaskGait) {
    let p = BipedParams::paper();
    (
        InverseKinematics::new(p, IkOptions::default()).expect("ik"),
        NominalTaskGait::new(NominalGaitSpec::default(), &p).expect("task"),
    )
}

fn pose_error(a: &TaskPose, b: &TaskPose) -> f64 {
    (a.pelvis - b.pelvis)
        .amax()
        .max((a.pelvis_rotation - b.pelvis_rotation).amax())
        .max((a.swing_tip - b.swing_tip).amax())
}

#[test]
fn round_trip_along_the_step_both_sides() {
    let (mut ik, task) = setup();
    for side in [Side::Left, Side::Right] {
        let mut guess = mirror_if(side, &InverseKinematics::default_guess());
        let (mut worst, mut worst_res, mut iters) = (0.0_f64, 0.0_f64, 0);
        for j in 0..=80 {
            let s = j as f64 / 80.0;
            let target = task.pose(side, s);
            let sol = ik.solve(side, &target, &guess).expect("ik");
            let back = ik.forward(side, &sol.q).expect("fk");
            let err = pose_error(&back, &target);
            worst = worst.max(err);
            worst_res = worst_res.max(sol.residual);
            iters = iters.max(sol.iterations);
            assert!(
                err <= ROUND_TRIP_TOL && sol.residual <= 1e-12,
                "{side:?} s = {s}: |FK(IK) − task| = {err:e}, residual {:e}",
                sol.residual
            );
            guess = sol.q;
        }
        eprintln!(
            "{side:?}: max |FK(IK(task)) − task| = {worst:e}, max residual {worst_res:e}, max iterations {iters}"
        );
    }
}

fn mirror_if(side: Side, q: &[f64; NDOF]) -> [f64; NDOF] {
    match side {
        Side::Left => *q,
        Side::Right => mirror(q),
    }
}

#[test]
fn ik_of_the_mirrored_task_is_the_mirrored_ik() {
    let (mut ik, task) = setup();
    let reflect = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let mut guess = InverseKinematics::default_guess();
    let mut worst = 0.0_f64;
    for j in 0..=20 {
        let s = j as f64 / 20.0;
        let left = task.pose(Side::Left, s);
        let right = task.pose(Side::Right, s);
        // the task of a right step is the reflection y → −y of the left one
        let mirrored = TaskPose {
            pelvis: reflect * left.pelvis,
            pelvis_rotation: reflect * left.pelvis_rotation * reflect,
            swing_tip: reflect * left.swing_tip,
        };
        assert!(
            pose_error(&mirrored, &right) < 1e-15,
            "s = {s}: task not mirrored"
        );
        let ql = ik.solve(Side::Left, &left, &guess).expect("left").q;
        let qr = ik
            .solve(Side::Right, &right, &mirror(&guess))
            .expect("right")
            .q;
        let dq = mirror(&ql)
            .iter()
            .zip(&qr)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        worst = worst.max(dq);
        assert!(dq <= ROUND_TRIP_TOL, "s = {s}: |D IK_L − IK_R| = {dq:e}");
        guess = ql;
    }
    eprintln!("mirror: max |D·IK_left(task) − IK_right(mirrored task)| = {worst:e}");
}

#[test]
fn phase_rate_matches_finite_differences_of_ik() {
    let (mut ik, task) = setup();
    let h = 1e-5;
    let mut guess = InverseKinematics::default_guess();
    for s in [0.0, 0.3, 0.5, 0.9, 1.0] {
        let side = Side::Left;
        let q = ik.solve(side, &task.pose(side, s), &guess).expect("q").q;
        let qp = ik.solve(side, &task.pose(side, s + h), &q).expect("q+").q;
        let qm = ik.solve(side, &task.pose(side, s - h), &q).expect("q-").q;
        let rate = ik
            .joint_rate(side, &q, &task.pose(side, s), &task.rate(side, s))
            .expect("rate");
        for i in 0..NDOF {
            let fd = (qp[i] - qm[i]) / (2.0 * h);
            assert!(
                (fd - rate[i]).abs() < 1e-6 * (1.0 + rate[i].abs()),
                "s = {s}, joint {i}: q' = {} vs fd {fd}",
                rate[i]
            );
        }
        guess = q;
    }
}

#[test]
fn standing_straight_forward_kinematics() {
    let (mut ik, _) = setup();
    let p = BipedParams::paper();
    for side in [Side::Left, Side::Right] {
        let pose = ik.forward(side, &[0.0; NDOF]).expect("fk");
        let sg = side.sign();
        let want_pelvis = Vector3::new(0.0, -sg * 0.5 * p.hip_width, p.leg_length());
        let want_tip = Vector3::new(0.0, -sg * p.hip_width, 0.0);
        assert!(
            (pose.pelvis - want_pelvis).amax() < 1e-15
                && (pose.swing_tip - want_tip).amax() < 1e-15
                && (pose.pelvis_rotation - Matrix3::identity()).amax() < 1e-15,
            "{side:?}: {pose:?}"
        );
    }
}

#[test]
fn failures_are_typed() {
    let (mut ik, task) = setup();
    let guess = InverseKinematics::default_guess();
    // pelvis too high for the leg (leg length 0.5 m)
    let mut target = task.pose(Side::Left, 0.5);
    target.pelvis.z = 0.6;
    match ik.solve(Side::Left, &target, &guess) {
        Err(IkError::Unreachable {
            leg, distance, max, ..
        }) => {
            assert!(
                leg == "stance" && distance > max,
                "{leg}: {distance} vs {max}"
            );
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // swing tip out of reach
    let mut target = task.pose(Side::Left, 0.5);
    target.swing_tip.x = 0.6;
    assert!(matches!(
        ik.solve(Side::Left, &target, &guess),
        Err(IkError::Unreachable { leg: "swing", .. })
    ));
    // non-convergence within one iteration from a cold guess
    let mut one = InverseKinematics::new(
        BipedParams::paper(),
        IkOptions {
            max_iterations: 1,
            ..IkOptions::default()
        },
    )
    .expect("ik");
    assert!(matches!(
        one.solve(Side::Left, &task.pose(Side::Left, 0.0), &guess),
        Err(IkError::NotConverged { iterations: 1, .. })
    ));
    // singular Jacobian: the standing-straight pose (knees straight) has sigma_min ≈ 0
    let straight = ik.forward(Side::Left, &[0.0; NDOF]).expect("fk");
    let mut target = straight;
    target.pelvis.z -= 1e-9; // reachable, but the knees are (nearly) straight
    match ik.solve(Side::Left, &target, &[0.0; NDOF]) {
        Err(IkError::Singular { sigma_min, .. }) => assert!(sigma_min < 1e-4, "{sigma_min}"),
        other => panic!("expected Singular, got {other:?}"),
    }
    // non-finite target
    let mut target = task.pose(Side::Left, 0.5);
    target.pelvis.x = f64::NAN;
    assert!(matches!(
        ik.solve(Side::Left, &target, &guess),
        Err(IkError::NonFinite { what: "target" })
    ));
    // bad options
    assert!(matches!(
        InverseKinematics::new(
            BipedParams::paper(),
            IkOptions {
                tolerance: -1.0,
                ..IkOptions::default()
            }
        ),
        Err(IkError::InvalidOption {
            what: "tolerance",
            ..
        })
    ));
}
