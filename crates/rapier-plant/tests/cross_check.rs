//! rapier against biped-dyn's RK4 (h = 0.25 ms, self-converged to ~5e-12 rad) under the same
//! torque law. The debug-mode tests use 0.1 s; the full step (0.4 s) convergence study is
//! `#[ignore]`d (rapier and arc-core are slow unoptimised): run it with
//! `cargo test --release -p rapier-plant -- --ignored --nocapture`.

mod common;

use biped_dyn::{BipedParams, NDOF, Side};
use rapier_plant::{
    Hold, PlantOptions, RapierPlant, TorqueLaw, Trajectory, compare_with_reference,
    rapier_trajectory, reference_trajectory, symplectic_euler_trajectory,
};

const H_REF: f64 = 2.5e-4;

/// rapier substeps per 1 ms step for the driven comparisons (integration substep 15.6 µs).
const SUBSTEPS: usize = 64;

fn gap(
    options: PlantOptions,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    dt: f64,
    hold: Hold,
    law: &mut TorqueLaw<'_>,
) -> f64 {
    let params = BipedParams::paper();
    compare_with_reference(
        params,
        Side::Left,
        options,
        q0,
        qd0,
        horizon,
        dt,
        H_REF,
        hold,
        law,
    )
    .unwrap()
    .q
}

/// Passive: gravity compensation with biped-dyn's G(q) (the dynamics are M q̈ + C q̇ = 0),
/// from the walk's initial posture with q̇ = 0.5 rad/s on every joint.
#[test]
fn passive_short_horizon_first_order() {
    let rec = common::computed_torque_step();
    let mut law = common::gravity_compensation(Side::Left);
    let qd0 = [0.5; NDOF];
    let e1 = gap(
        PlantOptions::exact(),
        &rec.q0,
        &qd0,
        0.1,
        1e-3,
        Hold::Continuous,
        &mut law,
    );
    let e2 = gap(
        PlantOptions::exact(),
        &rec.q0,
        &qd0,
        0.1,
        5e-4,
        Hold::Continuous,
        &mut law,
    );
    eprintln!(
        "passive 0.1 s: 1 ms {e1:e}, 0.5 ms {e2:e}, ratio {}",
        e1 / e2
    );
    assert!(e1 < 1e-3, "{e1:e}");
    assert!(
        (1.7..2.3).contains(&(e1 / e2)),
        "order {}",
        (e1 / e2).log2()
    );
}

/// Driven: the recorded computed-torque walk's torques replayed open loop.
#[test]
fn driven_short_horizon_first_order() {
    let rec = common::computed_torque_step();
    let history = rec.torque.clone();
    let mut law = |t: f64, _q: &[f64; NDOF], _qd: &[f64; NDOF]| history.at(t);
    let e1 = gap(
        PlantOptions::exact(),
        &rec.q0,
        &rec.qd0,
        0.1,
        1e-3,
        Hold::ZeroOrder,
        &mut law,
    );
    let e2 = gap(
        PlantOptions::exact(),
        &rec.q0,
        &rec.qd0,
        0.1,
        5e-4,
        Hold::ZeroOrder,
        &mut law,
    );
    eprintln!(
        "driven 0.1 s: 1 ms {e1:e}, 0.5 ms {e2:e}, ratio {}",
        e1 / e2
    );
    // Measured 2.37e-3: above the 1e-3 target, the same size as plain symplectic Euler on
    // biped-dyn's own dynamics (full_step_convergence prints both).
    assert!(e1 < 3e-3, "{e1:e}");
    assert!(
        (1.7..2.3).contains(&(e1 / e2)),
        "order {}",
        (e1 / e2).log2()
    );
}

/// The Tier A target over the full recorded step: the walk's torques replayed open loop at a
/// 1 ms rapier step (64 substeps) stay within 1e-3 rad of biped-dyn, and halving the step
/// roughly halves the gap.
#[test]
fn driven_full_step_within_target_at_1ms() {
    let rec = common::computed_torque_step();
    let history = rec.torque.clone();
    let mut law = |t: f64, _q: &[f64; NDOF], _qd: &[f64; NDOF]| history.at(t);
    let options = PlantOptions {
        substeps: SUBSTEPS,
        ..PlantOptions::exact()
    };
    let e1 = gap(
        options,
        &rec.q0,
        &rec.qd0,
        rec.duration,
        1e-3,
        Hold::ZeroOrder,
        &mut law,
    );
    let e2 = gap(
        options,
        &rec.q0,
        &rec.qd0,
        rec.duration,
        2e-3,
        Hold::ZeroOrder,
        &mut law,
    );
    eprintln!("driven full step, {SUBSTEPS} substeps: 1 ms {e1:e}, 2 ms {e2:e}");
    assert!(e1 < 1e-3, "{e1:e}");
    assert!((1.6..2.3).contains(&(e2 / e1)), "ratio {}", e2 / e1);
}

/// Negative control: rapier's default joint damping (0.1 N·m·s/rad per DoF) alone.
#[test]
fn default_damping_widens_the_gap() {
    let rec = common::computed_torque_step();
    let mut law = common::gravity_compensation(Side::Left);
    let qd0 = [0.5; NDOF];
    let damped = PlantOptions {
        joint_damping: 0.1,
        ..PlantOptions::exact()
    };
    let exact = gap(
        PlantOptions::exact(),
        &rec.q0,
        &qd0,
        0.1,
        1e-3,
        Hold::Continuous,
        &mut law,
    );
    let bad = gap(damped, &rec.q0, &qd0, 0.1, 1e-3, Hold::Continuous, &mut law);
    eprintln!(
        "damping 0.1: {bad:e} vs exact {exact:e} (×{:.0})",
        bad / exact
    );
    assert!(bad > 20.0 * exact, "{bad:e} vs {exact:e}");
}

/// Negative control: colliders on the links with self-contacts and joint contacts on
/// (rapier's defaults; damping kept at 0 to isolate the contacts).
#[test]
fn self_contacts_widen_the_gap() {
    let rec = common::computed_torque_step();
    let mut law = common::gravity_compensation(Side::Left);
    let qd0 = [0.5; NDOF];
    let contacts = PlantOptions {
        joint_damping: 0.0,
        ..PlantOptions::rapier_defaults()
    };
    let no_contacts = PlantOptions {
        colliders: true,
        ..PlantOptions::exact()
    };
    let exact = gap(
        no_contacts,
        &rec.q0,
        &qd0,
        0.1,
        1e-3,
        Hold::Continuous,
        &mut law,
    );
    let bad = gap(
        contacts,
        &rec.q0,
        &qd0,
        0.1,
        1e-3,
        Hold::Continuous,
        &mut law,
    );
    eprintln!(
        "self-contacts: {bad:e} vs colliders without contacts {exact:e} (×{:.0})",
        bad / exact
    );
    assert!(bad > 20.0 * exact, "{bad:e} vs {exact:e}");
}

/// The exact rapier plant (paper robot, left stance) with `substeps` per step `dt`, run under
/// `law`.
fn rapier_run(
    dt: f64,
    substeps: usize,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    law: &mut TorqueLaw<'_>,
) -> Trajectory {
    let options = PlantOptions {
        substeps,
        ..PlantOptions::exact()
    };
    let mut plant =
        RapierPlant::with_options(BipedParams::paper(), Side::Left, dt, options).unwrap();
    rapier_trajectory(&mut plant, q0, qd0, horizon, law).unwrap()
}

fn table(
    name: &str,
    substeps: usize,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    hold: Hold,
    law: &mut TorqueLaw<'_>,
) -> Vec<f64> {
    let params = BipedParams::paper();
    let mut gaps = Vec::new();
    let mut line = String::new();
    for dt in [2e-3, 1e-3, 5e-4, 2.5e-4] {
        let reference =
            reference_trajectory(params, Side::Left, q0, qd0, horizon, dt, H_REF, hold, law)
                .unwrap();
        let rapier = rapier_run(dt, substeps, q0, qd0, horizon, law);
        let g = rapier.max_gap(&reference).unwrap();
        line += &format!(
            "\n  dt {:>5.2} ms: rapier−ref {:.3e} (q{} t {:.3} s, q̇ {:.2e})",
            dt * 1e3,
            g.q,
            g.q_joint + 1,
            g.q_time,
            g.qd
        );
        // biped-dyn's dynamics under rapier's one-stage scheme: comparable at one substep only
        if substeps == 1 {
            let se =
                symplectic_euler_trajectory(params, Side::Left, q0, qd0, horizon, dt, law).unwrap();
            line += &format!(
                " | SE(biped-dyn)−ref {:.3e} | rapier−SE {:.3e}",
                se.max_gap(&reference).unwrap().q,
                rapier.max_gap(&se).unwrap().q
            );
        }
        gaps.push(g.q);
    }
    let orders: Vec<String> = gaps
        .windows(2)
        .map(|w| format!("{:.3}", (w[0] / w[1]).log2()))
        .collect();
    eprintln!(
        "{name} ({hold:?}, {horizon} s, {substeps} substeps):{line}\n  observed orders {}",
        orders.join(", ")
    );
    gaps
}

/// Gap at a 1 ms rapier step as the substep count grows (the step, i.e. the torque update and
/// read-out period, stays 1 ms; rapier re-evaluates the multibody dynamics at every substep).
fn substep_table(
    name: &str,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    hold: Hold,
    law: &mut TorqueLaw<'_>,
) -> Vec<f64> {
    let params = BipedParams::paper();
    let dt = 1e-3;
    let reference =
        reference_trajectory(params, Side::Left, q0, qd0, horizon, dt, H_REF, hold, law).unwrap();
    let mut gaps = Vec::new();
    let mut line = String::new();
    for substeps in SUBSTEP_COUNTS {
        let g = rapier_run(dt, substeps, q0, qd0, horizon, law)
            .max_gap(&reference)
            .unwrap();
        line += &format!("\n  {substeps:>3} substeps: rapier−ref {:.3e}", g.q);
        gaps.push(g.q);
    }
    eprintln!("{name} ({hold:?}, {horizon} s, dt 1 ms):{line}");
    gaps
}

const SUBSTEP_COUNTS: [usize; 4] = [1, 4, 16, 64];

/// The full-step study (release: ~15 s; debug: many minutes). At one substep (rapier's step
/// is its integration step) the driven gap at 1 ms is the first-order error of symplectic Euler
/// itself; with [`SUBSTEPS`] substeps of the same 1 ms step it is inside the 1e-3 rad target.
#[test]
#[ignore = "slow in debug; run with --release -- --ignored"]
fn full_step_convergence() {
    let rec = common::computed_torque_step();
    let history = rec.torque.clone();
    let mut replay = |t: f64, _q: &[f64; NDOF], _qd: &[f64; NDOF]| history.at(t);
    for substeps in [1, SUBSTEPS] {
        // With one substep rapier's gravity is evaluated where the compensation is (the start
        // of the step), so they cancel and the continuous reference is the fair one; with
        // substeps rapier's gravity moves within the step while the compensation is held, so
        // the fair reference holds it too.
        let passive_hold = if substeps == 1 {
            Hold::Continuous
        } else {
            Hold::ZeroOrder
        };
        let passive = table(
            "passive (G(q) compensation, q̇0 = 0.5)",
            substeps,
            &rec.q0,
            &[0.5; NDOF],
            0.4,
            passive_hold,
            &mut common::gravity_compensation(Side::Left),
        );
        let driven = table(
            "driven (computed-torque walk torques, open loop)",
            substeps,
            &rec.q0,
            &rec.qd0,
            rec.duration,
            Hold::ZeroOrder,
            &mut replay,
        );
        let sines = table(
            "driven (G(q) + 0.1 sin(4πt + i))",
            substeps,
            &rec.q0,
            &[0.0; NDOF],
            0.4,
            Hold::ZeroOrder,
            &mut common::gravity_plus_sines(Side::Left, 0.1, 2.0),
        );
        for gaps in [&passive, &driven, &sines] {
            for w in gaps.windows(2) {
                let order = (w[0] / w[1]).log2();
                assert!((0.85..1.1).contains(&order), "order {order}");
            }
        }
        assert!(passive[1] < 1e-3, "passive at 1 ms: {:e}", passive[1]);
        if substeps == 1 {
            // The open-loop replay is exponentially unstable near touchdown: a first-order
            // error of the same size as plain symplectic Euler on biped-dyn's own dynamics.
            assert!(
                driven[1] > 1e-2,
                "driven at 1 ms, 1 substep: {:e}",
                driven[1]
            );
        } else {
            assert!(driven[1] < 1e-3, "driven at 1 ms: {:e}", driven[1]);
            assert!(sines[1] < 1e-3, "sines at 1 ms: {:e}", sines[1]);
        }
    }
    for gaps in [
        substep_table(
            "driven (computed-torque walk torques, open loop)",
            &rec.q0,
            &rec.qd0,
            rec.duration,
            Hold::ZeroOrder,
            &mut replay,
        ),
        substep_table(
            "driven (G(q) + 0.1 sin(4πt + i))",
            &rec.q0,
            &[0.0; NDOF],
            0.4,
            Hold::ZeroOrder,
            &mut common::gravity_plus_sines(Side::Left, 0.1, 2.0),
        ),
    ] {
        // Four times the substeps, about a quarter of the gap: the substep is the integration
        // step.
        for w in gaps.windows(2) {
            assert!((3.0..4.5).contains(&(w[0] / w[1])), "ratio {}", w[0] / w[1]);
        }
    }
}
