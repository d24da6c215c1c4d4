//! Tier B (b), (c): ARC (the paper's setup) walking on the rapier contact plant.

use biped_dyn::simulation::{ControllerCase, Outcome, Setup, run_metrics};
use rapier_plant::{ContactOptions, WalkOptions, walk_on_rapier};

fn options(dt: f64) -> WalkOptions {
    WalkOptions {
        contact: ContactOptions {
            dt,
            ..ContactOptions::default()
        },
        ..WalkOptions::default()
    }
}

/// (b) + (c): one step (the first touchdown) at dt = 2e-5 s (at 5e-5 the loop still walks but
/// its impact is far from the map's), then the impact comparison.
///
/// rapier's impact is its soft contact (2 kHz constraint) stopping the landing foot within a
/// few steps, the controller's output held meanwhile; the map is instantaneous and plastic.
/// Measured here: contact over 3 steps, post-impact rate gap 0.171 rad/s at the end of the
/// contact (a small rebound, +2 cm/s) and 0.108 rad/s once the hold has acted, at a rate scale
/// of 1.33 rad/s; landing impulse 0.193 N·s against the map's 0.173 N·s (vertical). The bounds
/// are those with margin; they fail on the first protocol (hold created after one contact
/// step, controller running through the impact: rate gap 1.2 rad/s, impulse ×2).
#[test]
fn one_step_and_impact_on_rapier() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    let walk = walk_on_rapier(&setup, &options(2e-5)).expect("setup builds");
    assert!(
        matches!(walk.result.outcome, Outcome::Completed),
        "outcome {:?}",
        walk.result.outcome
    );
    let td = walk.touchdowns.first().expect("a touchdown");
    eprintln!(
        "contact steps {}; rate gap {:.3} (window {:.3}) at scale {:.3}; impulse rapier {:?} \
         (solver's normal part {:?}) window {:?} map {:?}",
        td.contact_steps,
        td.rate_gap(),
        td.rate_gap_window(),
        td.rate_scale(),
        td.contact_impulse,
        td.contact_normal_impulse,
        td.impulse_window,
        td.map.impulse
    );
    // the momentum balance and rapier's own normal impulse agree (flat ground: normal = z)
    let normal_gap = (td.contact_impulse.z - td.contact_normal_impulse.z).abs();
    assert!(
        normal_gap < 0.02 * td.contact_normal_impulse.z,
        "{normal_gap:e}"
    );
    let ratio = td.contact_impulse.z / td.map.impulse.z;
    assert!((0.8..1.3).contains(&ratio), "impulse ratio {ratio}");
    assert!(
        td.rate_gap() < 0.15 * td.rate_scale() && td.rate_gap_window() < 0.1 * td.rate_scale(),
        "rate gap {} ({} later) vs scale {}",
        td.rate_gap(),
        td.rate_gap_window(),
        td.rate_scale()
    );
    // the contact has done the impact: the landing tip barely moves afterwards
    assert!(
        td.landing_velocity[1].norm() < 0.05,
        "{:?}",
        td.landing_velocity
    );
    // the stance foot is held: slip below 1 µm
    assert!(walk.slip.iter().all(|s| *s < 1e-6), "slip {:?}", walk.slip);
}

/// Ten steps at dt = 2e-5 s (release: ~12 s; 10 steps complete, step-end errors within 20 % of
/// biped-dyn's, post-impact rate gaps once the hold has acted 4–9 % of the rate scale).
/// `#[ignore]`d: slow unoptimised.
#[test]
#[ignore = "slow in debug: cargo test --release -p rapier-plant -- --ignored"]
fn ten_steps_on_rapier() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 10;
    let walk = walk_on_rapier(&setup, &options(2e-5)).expect("setup builds");
    assert!(
        matches!(walk.result.outcome, Outcome::Completed),
        "outcome {:?}",
        walk.result.outcome
    );
    let gaps: Vec<f64> = walk
        .touchdowns
        .iter()
        .map(|td| td.rate_gap_window() / td.rate_scale())
        .collect();
    assert!(
        gaps.iter().all(|g| *g < 0.12),
        "relative rate gaps {gaps:?}"
    );
    let m = run_metrics(&walk.result, setup.robot.masses);
    let reference = run_metrics(&setup.run().expect("biped-dyn runs"), setup.robot.masses);
    for (a, b) in m.steps.iter().zip(&reference.steps) {
        assert!(
            (a.final_error_inf - b.final_error_inf).abs() < 0.25 * b.final_error_inf,
            "step {}: {} vs {}",
            a.index,
            a.final_error_inf,
            b.final_error_inf
        );
    }
}
