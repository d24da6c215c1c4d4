//! Tier B: ARC (the paper's setup) walking on the rapier contact plant, against biped-dyn.
//!
//! `cargo run --release -p rapier-plant --example walk_on_rapier -- [steps] [dt] [contact_hz]`
//!
//! `contact_hz`: the contact constraint's natural frequency (Hz, damping ratio 1); default that
//! of `ContactOptions::default()`.

#![allow(clippy::print_stdout)] // a report printer

use biped_dyn::NDOF;
use biped_dyn::simulation::{ControlTiming, ControllerCase, Setup, run_metrics};
use rapier_plant::{ContactOptions, WalkOptions, walk_on_rapier};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let dt: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1e-5);
    let softness = args
        .get(3)
        .and_then(|s| s.parse::<f64>().ok())
        .map(|hz| (hz, 1.0))
        .or(ContactOptions::default().contact_softness);
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = steps;
    let beta = setup.robot.masses;
    let options = WalkOptions {
        contact: ContactOptions {
            dt,
            contact_softness: softness,
            ..ContactOptions::default()
        },
        ..WalkOptions::default()
    };
    let clock = std::time::Instant::now();
    let walk = walk_on_rapier(&setup, &options).expect("setup builds");
    let wall = clock.elapsed().as_secs_f64();
    let m = run_metrics(&walk.result, beta);
    println!(
        "rapier: outcome {} ({:?}), steps {}, {} rapier steps in {wall:.2} s, missed anticipations {}, scuff impulse max {:.3e}",
        m.outcome,
        match &walk.result.outcome {
            biped_dyn::simulation::Outcome::Failed(f) => f.message.clone(),
            biped_dyn::simulation::Outcome::Completed => String::new(),
        },
        m.steps_completed,
        walk.rapier_steps,
        walk.missed_anticipations,
        walk.scuff_impulse_max
    );
    println!(
        "step | slip (mm) | sink (mm) | contact steps | |dqd+| (rad/s) | window | scale | J_rapier (N s) | J_window | J_map | old foot J_z | old foot vz"
    );
    for (i, td) in walk.touchdowns.iter().enumerate() {
        println!(
            "{:>3} | {:.4} | {:.4} | {} | {:.4} | {:.4} | {:.3} | [{:.4} {:.4} {:.4}] | [{:.4} {:.4} {:.4}] | [{:.4} {:.4} {:.4}] | {:.4} | {:.4}",
            td.step,
            walk.slip.get(i).copied().unwrap_or(f64::NAN) * 1e3,
            walk.sink.get(i).copied().unwrap_or(f64::NAN) * 1e3,
            td.contact_steps,
            td.rate_gap(),
            td.rate_gap_window(),
            td.rate_scale(),
            td.contact_impulse.x,
            td.contact_impulse.y,
            td.contact_impulse.z,
            td.impulse_window.x,
            td.impulse_window.y,
            td.impulse_window.z,
            td.map.impulse.x,
            td.map.impulse.y,
            td.map.impulse.z,
            td.old_foot_impulse.z,
            td.old_foot_vertical_velocity,
        );
    }
    let runs = [
        ("biped-dyn continuous", ControlTiming::Continuous),
        ("biped-dyn ZOH dt", ControlTiming::zoh(dt)),
    ];
    let mut reference = Vec::new();
    for (name, timing) in runs {
        let mut s = setup.clone();
        s.simulation.timing = timing;
        let r = s.run().expect("biped-dyn runs");
        reference.push((name, run_metrics(&r, beta)));
    }
    println!(
        "\nstep | final ‖e‖∞ rapier | {} | {}",
        reference[0].0, reference[1].0
    );
    for (i, st) in m.steps.iter().enumerate() {
        let other = |j: usize| {
            reference[j]
                .1
                .steps
                .get(i)
                .map_or(f64::NAN, |s| s.final_error_inf)
        };
        println!(
            "{:>3} | {:.3e} | {:.3e} | {:.3e}   (durations {:.4} / {:.4} s)",
            st.index,
            st.final_error_inf,
            other(0),
            other(1),
            st.duration,
            reference[0].1.steps.get(i).map_or(f64::NAN, |s| s.duration)
        );
    }
    let peak = |u: &[f64; NDOF]| u.iter().fold(0.0_f64, |a, b| a.max(*b));
    println!(
        "peak |u| (N m): rapier {:.2}  {} {:.2}  {} {:.2}",
        peak(&m.u_peak),
        reference[0].0,
        peak(&reference[0].1.u_peak),
        reference[1].0,
        peak(&reference[1].1.u_peak)
    );
    println!(
        "peak |u_i| rapier   {:?}",
        m.u_peak.map(|x| (x * 100.0).round() / 100.0)
    );
    println!(
        "peak |u_i| biped-dyn {:?}",
        reference[0].1.u_peak.map(|x| (x * 100.0).round() / 100.0)
    );
    println!(
        "beta_hat final: rapier {:?}  {} {:?}  {} {:?}  (true {:?})",
        m.beta_hat_final,
        reference[0].0,
        reference[0].1.beta_hat_final,
        reference[1].0,
        reference[1].1.beta_hat_final,
        beta
    );
    println!(
        "max slip over the run {:.4e} m; max sink {:.4e} m",
        walk.slip.iter().fold(0.0_f64, |a, b| a.max(*b)),
        walk.sink.iter().fold(0.0_f64, |a, b| a.max(*b))
    );
}
