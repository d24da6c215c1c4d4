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

/// (b) + (c): one step (the first touchdown) at dt = 5e-5 s (the paper's gains diverge with a
/// 1e-4 s hold on rapier and on biped-dyn's own plant alike), then the impact comparison.
///
/// Expected discrepancy of (c): rapier's impact is a soft contact (2 kHz constraint, a few
/// steps long) followed by the bilateral hold joint, while the map is instantaneous and
/// plastic; with the controller's torques acting through the impact the post-impact rates
/// differ by up to ~1× the size of the post-impact rates and the landing impulse over 1 ms by
/// a factor ~2 (measured at dt = 5e-5: rate gap 1.20 rad/s at a scale of 1.42 rad/s; impulse
/// 0.48 vs 0.23 N·s). The bounds below are those, with margin; they check sign and order of
/// magnitude, not agreement.
#[test]
fn one_step_and_impact_on_rapier() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 1;
    let walk = walk_on_rapier(&setup, &options(5e-5)).expect("setup builds");
    assert!(
        matches!(walk.result.outcome, Outcome::Completed),
        "outcome {:?}",
        walk.result.outcome
    );
    let td = walk.touchdowns.first().expect("a touchdown");
    eprintln!(
        "rate gap {:.3} (window {:.3}) at scale {:.3}; impulse rapier {:?} window {:?} map {:?}",
        td.rate_gap(),
        td.rate_gap_window(),
        td.rate_scale(),
        td.contact_impulse,
        td.impulse_window,
        td.map.impulse
    );
    assert!(td.map.impulse.z > 0.0);
    assert!(td.impulse_window.z > 0.0);
    let ratio = td.impulse_window.z / td.map.impulse.z;
    assert!((0.3..4.0).contains(&ratio), "impulse ratio {ratio}");
    assert!(
        td.rate_gap_window() < 2.0 * td.rate_scale(),
        "rate gap {} vs scale {}",
        td.rate_gap_window(),
        td.rate_scale()
    );
    // the stance foot is held: slip below 1 µm
    assert!(walk.slip.iter().all(|s| *s < 1e-6), "slip {:?}", walk.slip);
}

/// Ten steps at dt = 2e-5 s (release: ~16 s; 10 steps complete, final errors within ~2.1× of
/// biped-dyn's, β̂ close to biped-dyn's). `#[ignore]`d: far too slow unoptimised.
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
    let m = run_metrics(&walk.result, setup.plant.masses);
    let reference = run_metrics(&setup.run().expect("biped-dyn runs"), setup.plant.masses);
    for (a, b) in m.steps.iter().zip(&reference.steps) {
        assert!(
            a.final_error_inf < 3.0 * b.final_error_inf + 5e-3,
            "step {}: {} vs {}",
            a.index,
            a.final_error_inf,
            b.final_error_inf
        );
    }
}
