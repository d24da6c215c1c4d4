//! Theorem 1 certificate on the paper's setup (`Setup::paper(ControllerCase::Arc)`).
//!
//! The debug-mode test uses 2 steps at rtol = 1e-5 and a reduced search to stay fast; the
//! 3-step run at the default tolerance with the full search is `#[ignore]`d (its numbers are in
//! docs/theorem1.md; `cargo run --release -p biped-dyn --example certificate` prints them).

use arc_core::stability::SearchSpace;
use arc_core::stability::search::log_space;
use biped_dyn::certificate::{
    CertificateOptions, RegionSampling, analyze, certify_analysis, gains_with, scan_gains,
};
use biped_dyn::simulation::{ControllerCase, IntegratorChoice, Outcome, Setup};

fn quick_options() -> CertificateOptions {
    CertificateOptions {
        region: RegionSampling {
            stride: 40,
            perturbations: 4,
            ..RegionSampling::default()
        },
        segment_points: 2,
        search: SearchSpace {
            sigma: log_space(1e-3, 1.0, 7),
            ratio: log_space(1e-2, 1e2, 5),
            coupling: vec![-0.6, 0.0, 0.6],
            scale: log_space(1e-4, 1e2, 7),
            refine_iterations: 4,
        },
    }
}

#[test]
fn paper_gains_are_not_certified_and_the_trace_is_checked() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = 2;
    setup.simulation.integrator = IntegratorChoice::Dopri5 {
        rtol: 1e-5,
        atol: 1e-7,
    };
    setup.simulation.record_period = 2e-3;
    let result = setup.run().unwrap();
    assert_eq!(result.outcome, Outcome::Completed);
    let options = quick_options();
    let analysis = analyze(&setup, &result, &options).unwrap();
    let cert = certify_analysis(&setup, &result, &analysis, &options).unwrap();

    // the plan makes Δ_z(τ, 0, β̂_π) = 0; the replayed jump map reproduces the recorded run
    assert!(
        cert.nominal_residual_max < 1e-10,
        "{}",
        cert.nominal_residual_max
    );
    assert!(cert.paper.final_post_impact_mismatch.unwrap() < 1e-9);

    // docs/model.md §6.2 in the paper's coordinates
    assert!((cert.paper_coordinates.k3 - 0.381).abs() < 1e-3);
    assert!(cert.c5);
    // the certificate says plainly that it does not hold for the paper's gains
    assert!(!cert.holds_as_printed() && !cert.holds_corrected());
    assert!(cert.paper.bounds.c6_margin < 0.0 && cert.paper.bounds.delta_max > 1.0);
    assert!(
        cert.paper_coordinates_bounds.c6_margin < cert.paper.bounds.c6_margin,
        "scaling helps"
    );
    // walking-region mass bounds cover the trajectory and are ill-conditioned (k_M/k_m ~ 1e3)
    assert!(
        cert.mass.k_m <= cert.mass.trajectory_range.0
            && cert.mass.k_big_m >= cert.mass.trajectory_range.1
    );
    assert!(cert.mass.k_big_m / cert.mass.k_m > 100.0);

    // (45) checked step by step, violations counted (the b_k term makes it loose)
    for rc in [&cert.paper, &cert.composite] {
        assert_eq!(rc.steps.len(), 2);
        assert_eq!(
            rc.violations_45,
            rc.steps.iter().filter(|s| !s.holds).count()
        );
        assert!(rc.continuous.intervals > 100);
        assert!(rc.post_impact.iter().all(|p| p.1 >= 0.0));
    }
    let md = cert.to_markdown();
    assert!(md.contains("does not hold") && md.contains("(45)"));
    let json = cert.to_json();
    assert!(
        json.starts_with('{') && json.ends_with('}') && json.contains("\"holds_as_printed\":false")
    );

    // why no nearby gain set: the best margin over the searched (ω_c, k_ξ) near the paper's
    // values stays negative and improves only slowly with ω_c
    let mut coarse = options.search.clone();
    coarse.refine_iterations = 2;
    let scan = scan_gains(
        &analysis,
        &setup.controller.gains,
        &[10.0, 20.0, 40.0],
        &[40.0, 160.0],
        &coarse,
    )
    .unwrap();
    assert!(
        scan.iter()
            .all(|p| p.paper_margin < 0.0 && p.composite_margin < 0.0)
    );
    let m10 = scan[0].paper_margin;
    let m40 = scan
        .iter()
        .filter(|p| p.omega == 40.0)
        .map(|p| p.paper_margin)
        .fold(f64::MIN, f64::max);
    assert!(m40 > m10);
    // gains_with reproduces the paper's compensator at ω = 10
    let g = gains_with(&setup.controller.gains, 10.0, 40.0);
    assert_eq!(g, setup.controller.gains);
}

#[test]
#[ignore = "3 steps at rtol 1e-8 with the full search and the far gain set ω_c = 120: run in release"]
fn paper_setup_full_and_far_gains() {
    let setup = Setup::paper(ControllerCase::Arc);
    let result = setup.run().unwrap();
    let options = CertificateOptions::default();
    let analysis = analyze(&setup, &result, &options).unwrap();
    let cert = certify_analysis(&setup, &result, &analysis, &options).unwrap();
    assert!(!cert.holds_as_printed() && !cert.holds_corrected());
    let mut s2 = setup.clone();
    s2.controller.gains = gains_with(&setup.controller.gains, 120.0, 160.0);
    let r2 = s2.run().unwrap();
    assert_eq!(r2.outcome, Outcome::Completed);
    let c2 = certify_analysis(&s2, &r2, &analyze(&s2, &r2, &options).unwrap(), &options).unwrap();
    assert_eq!(c2.paper.violations_45, 0);
}
