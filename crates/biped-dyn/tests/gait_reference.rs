//! The per-step joint reference (gait::reference) with test-only planner impact maps that are exactly
//! mirror-consistent: `Relabel` is the pure leg relabeling of docs/model.md §2.2 (steps 4–5: knee and
//! hip permutation, new ankle angles = ZXY Euler angles of the old swing shank, new ankle rates
//! from its angular velocity) with zero impact loss; `MassScaled` multiplies the relabeled rates
//! by c(β) = mT/(mT + (m1 + m2)/2) (mass-ratio dependent, like a real impact map) to show the
//! recomputation uses the supplied estimate; `Reversing` flips the rates (the new swing foot
//! then starts downward) to exercise the plan checks.
//!
//! Shown: reset consistency at planned impacts (≤ 1e-9), β̂ dependence of α_{k+1,1}, mass
//! flooring, C² within a step, swing height ≥ 0 and ż_sw(1) < 0 on the joint reference by
//! forward kinematics, left/right symmetry, early/late impacts and typed errors.

use arc_core::algorithms::{body_angular_velocity_world, body_rotation_world};
use arc_core::{DynamicsError, Workspace};
use biped_dyn::gait::{
    Gait, GaitError, GaitOptions, NominalGaitSpec, NominalPlan, PlanOptions, PlanViolation,
    PlannerImpactMap,
};
use biped_dyn::model::body;
use biped_dyn::{Biped, BipedParams, NDOF, NPARAMS, PAPER_MASSES, Side, mirror};
use nalgebra::{Matrix3, Vector3};

/// Reset-consistency tolerance of the reference (docs/conventions.md, tolerance policy).
const RESET_TOL: f64 = 1e-9;
/// β̂(0) of docs/model.md §4.2.
const BETA_HAT0: [f64; NPARAMS] = [2.7, 2.1, 10.8];

#[derive(Clone, Copy, PartialEq)]
enum Rates {
    Relabel,
    MassScaled,
    Reversing,
}

struct StandIn {
    bipeds: [Biped; 2],
    ws: [Workspace; 2],
    rates: Rates,
}

impl StandIn {
    fn new(rates: Rates) -> Self {
        let p = BipedParams::paper();
        let bipeds = [
            Biped::new(p, Side::Left).expect("left"),
            Biped::new(p, Side::Right).expect("right"),
        ];
        let ws = [
            Workspace::new(bipeds[0].model()),
            Workspace::new(bipeds[1].model()),
        ];
        Self { bipeds, ws, rates }
    }

    fn factor(&self, m: [f64; NPARAMS]) -> f64 {
        match self.rates {
            Rates::Relabel => 1.0,
            Rates::MassScaled => m[2] / (m[2] + 0.5 * (m[0] + m[1])),
            Rates::Reversing => -1.0,
        }
    }
}

fn idx(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// ZXY Euler angles (yaw, roll, pitch) of R = Rz(a) Rx(b) Ry(c).
fn zxy(r: &Matrix3<f64>) -> [f64; 3] {
    [
        (-r[(0, 1)]).atan2(r[(1, 1)]),
        r[(2, 1)].clamp(-1.0, 1.0).asin(),
        (-r[(2, 0)]).atan2(r[(2, 2)]),
    ]
}

impl PlannerImpactMap for StandIn {
    type Error = DynamicsError;

    fn positions(&mut self, side: Side, q: &[f64; NDOF]) -> Result<[f64; NDOF], DynamicsError> {
        let i = idx(side);
        let r = body_rotation_world(
            self.bipeds[i].model(),
            &mut self.ws[i],
            q,
            body::SWING_SHANK,
        )?;
        let [a, b, c] = zxy(&r);
        Ok([a, b, c, q[8], q[7], q[6], q[5], q[4], q[3]])
    }

    fn velocities(
        &mut self,
        side: Side,
        masses: [f64; NPARAMS],
        q: &[f64; NDOF],
        qd: &[f64; NDOF],
    ) -> Result<[f64; NDOF], DynamicsError> {
        let qp = self.positions(side, q)?;
        let i = idx(side);
        let w = body_angular_velocity_world(
            self.bipeds[i].model(),
            &mut self.ws[i],
            q,
            qd,
            body::SWING_SHANK,
        )?;
        let (sa, ca) = qp[0].sin_cos();
        let (sb, cb) = qp[1].sin_cos();
        // ω = [ẑ, Rz(q1) x̂, Rz(q1) Rx(q2) ŷ] [q̇1, q̇2, q̇3]
        let e = Matrix3::from_columns(&[
            Vector3::z(),
            Vector3::new(ca, sa, 0.0),
            Vector3::new(-sa * cb, ca * cb, sb),
        ]);
        let ankle = e.lu().solve(&w).ok_or(DynamicsError::InvalidParameter {
            what: "ankle Euler set".into(),
            requirement: "non-singular",
            value: cb,
        })?;
        let f = self.factor(masses);
        Ok([
            ankle[0], ankle[1], ankle[2], qd[8], qd[7], qd[6], qd[5], qd[4], qd[3],
        ]
        .map(|v| f * v))
    }
}

fn gait(rates: Rates, first: Side, beta: [f64; NPARAMS]) -> (Gait, StandIn) {
    let mut reset = StandIn::new(rates);
    let g = Gait::new(
        BipedParams::paper(),
        NominalGaitSpec::default(),
        GaitOptions::default(),
        first,
        beta,
        &mut reset,
    )
    .expect("gait");
    (g, reset)
}

fn sample(g: &Gait, t: f64) -> ([f64; NDOF], [f64; NDOF], [f64; NDOF]) {
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    g.sample(t, &mut q, &mut qd, &mut qdd).expect("sample");
    (q, qd, qdd)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn nominal_gait_is_periodic_up_to_the_mirror() {
    // relabeling the planned final pose of a left step gives the planned start of a right step
    let plan = NominalPlan::new(
        BipedParams::paper(),
        NominalGaitSpec::default(),
        PlanOptions::default(),
    )
    .expect("plan");
    let mut reset = StandIn::new(Rates::Relabel);
    let left = plan.bezier(Side::Left);
    let right = plan.bezier(Side::Right);
    let m = left.degree();
    let relabeled = reset
        .positions(Side::Left, &left.coefficients()[m])
        .expect("relabel");
    let d = max_diff(&relabeled, &right.coefficients()[0]);
    eprintln!("|Δ_q(α_L,M) − D α_L,0| = {d:e} rad");
    assert!(
        d < 1e-10,
        "relabeled end pose differs from the mirrored start by {d:e}"
    );
}

#[test]
fn reset_consistent_at_planned_impacts() {
    for rates in [Rates::Relabel, Rates::MassScaled] {
        let (mut g, mut reset) = gait(rates, Side::Left, BETA_HAT0);
        let period = g.period();
        let betas = [BETA_HAT0, [0.5, 0.9, 5.0], [1.0, 1.0, 1.0], PAPER_MASSES];
        let mut worst = (0.0_f64, 0.0_f64);
        for (k, beta) in betas.iter().enumerate() {
            let tau = (k + 1) as f64 * period; // τ_{k+2}, end of step k+1
            let side = g.side();
            let (qm, qdm, _) = sample(&g, tau);
            assert!((g.phase(tau) - 1.0).abs() < 1e-15);
            g.on_impact(tau, side, *beta, &mut reset).expect("impact");
            assert_eq!(g.step_index(), k + 2);
            assert!(
                (g.phase(tau)).abs() < 1e-15,
                "phase after impact {}",
                g.phase(tau)
            );
            let (qp, qdp, _) = sample(&g, tau);
            let want_q = reset.positions(side, &qm).expect("positions");
            let want_qd = reset
                .velocities(side, *beta, &qm, &qdm)
                .expect("velocities");
            let (dq, dqd) = (max_diff(&want_q, &qp), max_diff(&want_qd, &qdp));
            worst = (worst.0.max(dq), worst.1.max(dqd));
            assert!(
                dq <= RESET_TOL && dqd <= RESET_TOL,
                "step {}: |Δ_q(q_d⁻) − q_d⁺| = {dq:e}, |Δ_q̇(q_d⁻, q̇_d⁻; β̂) − q̇_d⁺| = {dqd:e}",
                k + 2
            );
        }
        eprintln!(
            "reset consistency ({}): max position mismatch {:e} rad, velocity {:e} rad/s",
            if rates == Rates::Relabel {
                "relabel"
            } else {
                "mass-scaled"
            },
            worst.0,
            worst.1
        );
    }
}

#[test]
fn step_one_comes_from_an_imagined_step_zero_impact() {
    let (g, mut reset) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    assert_eq!((g.step_index(), g.side()), (1, Side::Left));
    let right = g.plan().bezier(Side::Right);
    let m = right.degree();
    let c = right.coefficients();
    let qm = c[m];
    let qdm: [f64; NDOF] = std::array::from_fn(|i| m as f64 * (c[m][i] - c[m - 1][i]) / g.period());
    let (q0, qd0, _) = sample(&g, 0.0);
    let want_q = reset.positions(Side::Right, &qm).expect("positions");
    let want_qd = reset
        .velocities(Side::Right, BETA_HAT0, &qm, &qdm)
        .expect("velocities");
    assert!(
        max_diff(&want_q, &q0) <= RESET_TOL && max_diff(&want_qd, &qd0) <= RESET_TOL,
        "step 1 start: {:e} / {:e}",
        max_diff(&want_q, &q0),
        max_diff(&want_qd, &qd0)
    );
    assert_eq!(g.last_report().beta_hat, BETA_HAT0);
    assert_eq!(g.last_report().step, 1);
}

#[test]
fn the_estimate_enters_alpha_one() {
    let (g_a, _) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    let (g_b, _) = gait(Rates::MassScaled, Side::Left, PAPER_MASSES);
    let scaled: [f64; 3] = PAPER_MASSES.map(|m| 3.0 * m);
    let (g_c, _) = gait(Rates::MassScaled, Side::Left, scaled);
    let (a, b, c) = (g_a.coefficients(), g_b.coefficients(), g_c.coefficients());
    // α0 is mass independent, α1 is not
    assert_eq!(a[0], b[0]);
    let d1 = max_diff(&a[1], &b[1]);
    assert!(d1 > 1e-4, "α_1,1 barely changed with β̂: {d1:e}");
    // the stand-in depends on mass ratios only: scaling β̂ leaves α1 unchanged
    assert!(max_diff(&b[1], &c[1]) < 1e-15);
    // and exactly through c(β̂): (α1 − α0)_a / (α1 − α0)_b = c(β̂_a)/c(β̂_b)
    let f = |m: [f64; 3]| m[2] / (m[2] + 0.5 * (m[0] + m[1]));
    let ratio = f(BETA_HAT0) / f(PAPER_MASSES);
    for i in 0..NDOF {
        let (da, db) = (a[1][i] - a[0][i], b[1][i] - b[0][i]);
        assert!(
            (da - ratio * db).abs() < 1e-14,
            "joint {i}: {da} vs {ratio}·{db}"
        );
    }
    // interior coefficients are the nominal ones
    assert_eq!(&a[2..], &b[2..]);
    eprintln!(
        "max |α_1,1(β̂0) − α_1,1(β)| = {d1:e} rad (c(β̂0) = {:.4}, c(β) = {:.4})",
        f(BETA_HAT0),
        f(PAPER_MASSES)
    );
    // the same at a later impact
    let (mut g, mut reset) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    let mut g2 = g.clone();
    g.on_impact(0.4, Side::Left, BETA_HAT0, &mut reset)
        .expect("a");
    g2.on_impact(0.4, Side::Left, PAPER_MASSES, &mut reset)
        .expect("b");
    assert_eq!(g.coefficients()[0], g2.coefficients()[0]);
    assert!(max_diff(&g.coefficients()[1], &g2.coefficients()[1]) > 1e-4);
}

#[test]
fn negative_estimates_are_floored_and_recorded() {
    let beta = [-0.5, 0.8, 0.01];
    let (g, _) = gait(Rates::MassScaled, Side::Left, beta);
    let r = g.last_report();
    assert_eq!(r.mass_floored, [true, false, true]);
    assert_eq!(r.planning_masses, [0.05, 0.8, 0.05]);
    assert_eq!(r.beta_hat, beta);
    assert_eq!(g.floored_replans(), 1);
    let (g, _) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    assert_eq!(g.last_report().mass_floored, [false; 3]);
    assert_eq!(g.floored_replans(), 0);
}

#[test]
fn reference_is_c2_within_a_step() {
    let (mut g, mut reset) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    g.on_impact(0.4, Side::Left, PAPER_MASSES, &mut reset)
        .expect("impact");
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for t in [0.41, 0.5, 0.63, 0.79] {
        let (_, qd, qdd) = sample(&g, t);
        let (qp, qdp, _) = sample(&g, t + h);
        let (qm, qdm, _) = sample(&g, t - h);
        for i in 0..NDOF {
            let fd1 = (qp[i] - qm[i]) / (2.0 * h);
            let fd2 = (qdp[i] - qdm[i]) / (2.0 * h);
            let e1 = (fd1 - qd[i]).abs() / (1.0 + qd[i].abs());
            let e2 = (fd2 - qdd[i]).abs() / (1.0 + qdd[i].abs());
            worst = worst.max(e1).max(e2);
            assert!(e1 < 1e-6 && e2 < 1e-6, "t = {t}, joint {i}: {e1:e}, {e2:e}");
        }
    }
    eprintln!("C² check: worst relative FD mismatch {worst:e}");
}

#[test]
fn swing_height_and_touchdown_on_the_joint_reference() {
    let p = BipedParams::paper();
    for rates in [Rates::Relabel, Rates::MassScaled] {
        let (mut g, mut reset) = gait(rates, Side::Left, BETA_HAT0);
        let mut bipeds = [
            Biped::new(p, Side::Left).expect("l"),
            Biped::new(p, Side::Right).expect("r"),
        ];
        for k in 1..=4 {
            let b = &mut bipeds[idx(g.side())];
            let (mut min_z, mut max_z, mut min_s) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
            let n = 2000;
            for j in 1..n {
                let s = j as f64 / n as f64;
                let (q, _, _) = sample(&g, g.planned_step_start() + s * g.period());
                let z = b.swing_foot_position(&q).expect("fk").z;
                if z < min_z {
                    (min_z, min_s) = (z, s);
                }
                max_z = max_z.max(z);
            }
            let (q, qd, _) = sample(&g, g.planned_step_start() + g.period());
            let v = b.swing_foot_velocity(&q, &qd).expect("v");
            let tip = b.swing_foot_position(&q).expect("tip");
            eprintln!(
                "step {k} ({:?}): swing z min {min_z:.3e} m at s = {min_s}, max {max_z:.5} m, touchdown v = ({:.2e}, {:.2e}, {:.6}) m/s at ({:.6}, {:.6}, {:.1e})",
                g.side(),
                v.x,
                v.y,
                v.z,
                tip.x,
                tip.y,
                tip.z
            );
            assert!(
                min_z >= 0.0,
                "step {k}: swing height {min_z:e} at s = {min_s}"
            );
            assert!(
                v.z < -0.1 && v.z > -0.2,
                "step {k}: touchdown ż_sw = {}",
                v.z
            );
            assert!(
                v.x.abs() < 1e-6 && tip.z.abs() < 1e-10,
                "step {k}: {v}, {tip}"
            );
            assert!(max_z > 0.035, "step {k}: clearance {max_z}");
            let side = g.side();
            let t = g.planned_step_start() + g.period();
            g.on_impact(t, side, BETA_HAT0, &mut reset).expect("impact");
        }
    }
}

#[test]
fn left_and_mirrored_right_steps_are_equal() {
    let (mut g, mut reset) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    let step1 = g.coefficients().to_vec();
    g.on_impact(0.4, Side::Left, BETA_HAT0, &mut reset)
        .expect("impact");
    assert_eq!(g.side(), Side::Right);
    let step2 = g.coefficients().to_vec();
    let mut worst = 0.0_f64;
    for (a, b) in step1.iter().zip(&step2) {
        worst = worst.max(max_diff(&mirror(a), b));
    }
    // starting on the right foot gives the mirror image of starting on the left
    let (gr, _) = gait(Rates::MassScaled, Side::Right, BETA_HAT0);
    for (a, b) in step1.iter().zip(gr.coefficients()) {
        worst = worst.max(max_diff(&mirror(a), b));
    }
    eprintln!("left step vs mirrored right step: max coefficient difference {worst:e}");
    assert!(worst < 1e-12, "left and right steps differ by {worst:e}");
}

#[test]
fn early_and_late_impacts_extrapolate() {
    let (mut g, mut reset) = gait(Rates::MassScaled, Side::Left, BETA_HAT0);
    // late: step 1 keeps running past s = 1, inside the range
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    let s = g.sample(0.48, &mut q, &mut qd, &mut qdd).expect("late");
    assert!((s - 1.2).abs() < 1e-12 && g.step_index() == 1);
    match g.sample(0.51, &mut q, &mut qd, &mut qdd) {
        Err(GaitError::PhaseOutOfRange { step: 1, s, .. }) => assert!(s > 1.25),
        other => panic!("expected PhaseOutOfRange, got {other:?}"),
    }
    // early impact: step 2 is evaluated at s < 0
    g.on_impact(0.35, Side::Left, BETA_HAT0, &mut reset)
        .expect("early");
    assert_eq!(g.actual_step_start(), 0.35);
    assert!((g.planned_step_start() - 0.4).abs() < 1e-15);
    let s = g
        .sample(0.35, &mut q, &mut qd, &mut qdd)
        .expect("early sample");
    assert!((s + 0.125).abs() < 1e-12, "s = {s}");
    let r = g.last_report();
    assert!((r.time - 0.35).abs() < 1e-15 && (r.planned_time - 0.4).abs() < 1e-15);
    assert!((g.guard_arm_time() - (0.35 + 0.2 * 0.4)).abs() < 1e-15);
    // the planned swing foot: on the ground at s = 0 and 1, clearly risen at the arm time
    let arm_s = g.phase(g.guard_arm_time());
    let (p_arm, _) = g.swing_foot_reference(arm_s).expect("arm");
    let (p_end, v_end) = g.swing_foot_reference(1.0).expect("end");
    eprintln!(
        "planned swing height at the guard arm time (s = {arm_s:.3}): {:.4} m; touchdown at ({:.4}, {:.4}, {:.1e}) with ż = {:.4} m/s",
        p_arm.z, p_end.x, p_end.y, p_end.z, v_end.z
    );
    assert!(p_arm.z > 0.005, "swing height at arming {}", p_arm.z);
    assert!(p_end.z.abs() < 1e-10 && v_end.z < 0.0);
    assert!(
        (p_end.y - 0.15).abs() < 1e-10,
        "right stance: swing foot on the left line"
    );
}

#[test]
fn typed_errors() {
    let (mut g, mut reset) = gait(Rates::Relabel, Side::Left, BETA_HAT0);
    assert!(matches!(
        g.on_impact(0.4, Side::Right, BETA_HAT0, &mut reset),
        Err(GaitError::SideMismatch {
            expected: Side::Left,
            got: Side::Right
        })
    ));
    assert!(matches!(
        g.on_impact(-0.1, Side::Left, BETA_HAT0, &mut reset),
        Err(GaitError::ImpactBeforeStepStart { .. })
    ));
    assert!(matches!(
        g.on_impact(0.4, Side::Left, [f64::NAN, 1.0, 1.0], &mut reset),
        Err(GaitError::NonFiniteInput {
            what: "beta_hat",
            ..
        })
    ));
    assert_eq!(g.step_index(), 1, "failed impacts leave the gait unchanged");
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; 8]);
    assert!(matches!(
        g.sample(0.1, &mut q, &mut qd, &mut qdd),
        Err(GaitError::Dimension {
            what: "qdd_d",
            expected: 9,
            got: 8
        })
    ));
    let mut qdd = [0.0; NDOF];
    assert!(matches!(
        g.sample(f64::INFINITY, &mut q, &mut qd, &mut qdd),
        Err(GaitError::NonFiniteInput { .. })
    ));
}

#[test]
fn plan_checks_catch_a_downward_lift_off() {
    let mut reset = StandIn::new(Rates::Reversing);
    let build = |strict: bool, reset: &mut StandIn| {
        Gait::new(
            BipedParams::paper(),
            NominalGaitSpec::default(),
            GaitOptions {
                strict_checks: strict,
                ..GaitOptions::default()
            },
            Side::Left,
            BETA_HAT0,
            reset,
        )
    };
    match build(true, &mut reset) {
        Err(GaitError::PlanCheck { step: 1, violation }) => {
            eprintln!("reversed-rate stand-in: {violation}");
            assert!(matches!(
                violation,
                PlanViolation::SwingBelowGround { .. } | PlanViolation::LiftOffDownward { .. }
            ));
        }
        other => panic!("expected a plan-check failure, got {other:?}"),
    }
    let g = build(false, &mut reset).expect("lenient");
    assert!(g.last_report().violation.is_some());
    assert!(g.last_report().check.liftoff_velocity.z < 0.0);
}

#[test]
fn spec_validation_errors() {
    let p = BipedParams::paper();
    let plan = |spec: NominalGaitSpec, options: PlanOptions| NominalPlan::new(p, spec, options);
    let d = NominalGaitSpec::default();
    let o = PlanOptions::default();
    let bad_specs = [
        (
            NominalGaitSpec {
                step_period: -0.4,
                ..d
            },
            "step_period",
        ),
        (
            NominalGaitSpec {
                step_period: f64::NAN,
                ..d
            },
            "step_period",
        ),
        (
            NominalGaitSpec {
                step_length: -0.1,
                ..d
            },
            "step_length",
        ),
        (
            NominalGaitSpec {
                step_width: Some(-0.1),
                ..d
            },
            "step_width",
        ),
        (
            NominalGaitSpec {
                pelvis_height: 0.0,
                ..d
            },
            "pelvis_height",
        ),
        (
            NominalGaitSpec {
                pelvis_sway: 0.2,
                ..d
            },
            "pelvis_sway",
        ),
        (
            NominalGaitSpec {
                swing_clearance: 0.0,
                ..d
            },
            "swing_clearance",
        ),
        (
            NominalGaitSpec {
                touchdown_vertical_speed: 0.1,
                ..d
            },
            "touchdown_vertical_speed",
        ),
    ];
    for (spec, name) in bad_specs {
        match plan(spec, o) {
            Err(GaitError::InvalidSpec { what, .. }) => assert_eq!(what, name),
            other => panic!("{name}: expected InvalidSpec, got {other:?}"),
        }
    }
    // pelvis too high for the leg → the IK failure is reported with its phase
    match plan(
        NominalGaitSpec {
            pelvis_height: 0.52,
            ..d
        },
        o,
    ) {
        Err(GaitError::Ik { s, source }) => {
            eprintln!("pelvis 0.52 m: at s = {s}: {source}");
        }
        other => panic!("expected an IK failure, got {other:?}"),
    }
    // step too long for the leg
    assert!(matches!(
        plan(
            NominalGaitSpec {
                step_length: 0.8,
                ..d
            },
            o
        ),
        Err(GaitError::Ik { .. })
    ));
    // options
    assert!(matches!(
        plan(d, PlanOptions { degree: 3, ..o }),
        Err(GaitError::InvalidSpec { what: "degree", .. })
    ));
    assert!(matches!(
        plan(
            d,
            PlanOptions {
                fit_samples: 5,
                ..o
            }
        ),
        Err(GaitError::InvalidSpec {
            what: "fit_samples",
            ..
        })
    ));
    let mut reset = StandIn::new(Rates::Relabel);
    for (options, name) in [
        (
            GaitOptions {
                mass_floor: 0.0,
                ..GaitOptions::default()
            },
            "mass_floor",
        ),
        (
            GaitOptions {
                guard_arm_fraction: 1.0,
                ..GaitOptions::default()
            },
            "guard_arm_fraction",
        ),
    ] {
        match Gait::new(p, d, options, Side::Left, BETA_HAT0, &mut reset) {
            Err(GaitError::InvalidSpec { what, .. }) => assert_eq!(what, name),
            other => panic!("{name}: expected InvalidSpec, got {other:?}"),
        }
    }
}
