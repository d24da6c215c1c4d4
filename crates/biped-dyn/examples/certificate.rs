//! Theorem 1 certificate on the paper's setup, a gain scan, and (optionally) the certificate of
//! a chosen nearby gain set on its own run:
//! `cargo run --release -p biped-dyn --example certificate [STEPS] [OMEGA KXI]`.

use biped_dyn::certificate::report::gain_scan_markdown;
use biped_dyn::certificate::{
    CertificateOptions, analyze, certify_analysis, gains_with, scan_gains,
};
use biped_dyn::simulation::{ControllerCase, Setup};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let steps: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(3);
    let chosen: Option<(f64, f64)> = match (args.next(), args.next()) {
        (Some(a), Some(b)) => Some((a.parse()?, b.parse()?)),
        _ => None,
    };
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.simulation.steps = steps;
    let options = CertificateOptions::default();
    let t = std::time::Instant::now();
    let result = setup.run()?;
    let analysis = analyze(&setup, &result, &options)?;
    let cert = certify_analysis(&setup, &result, &analysis, &options)?;
    let mut out = cert.to_markdown();
    out += &format!(
        "\n(wall {:.1} s)\n\n### Gain scan on this run's impacts\n\n",
        t.elapsed().as_secs_f64()
    );
    let omegas = [10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0];
    let kxis = [40.0, 160.0, 640.0];
    let mut coarse = options.search.clone();
    coarse.sigma = arc_core::stability::search::log_space(1e-3, 1.0, 10);
    coarse.refine_iterations = 6;
    out += &gain_scan_markdown(&scan_gains(
        &analysis,
        &setup.controller.gains,
        &omegas,
        &kxis,
        &coarse,
    )?);
    if let Some((omega, kxi)) = chosen {
        let mut s2 = setup.clone();
        s2.controller.gains = gains_with(&setup.controller.gains, omega, kxi);
        let r2 = s2.run()?;
        out += &format!(
            "\n## Nearby gains ω_c = {omega}, k_ξ = {kxi}: run {}\n\n",
            r2.outcome.name()
        );
        if !r2.steps.is_empty() {
            let c2 = certify_analysis(&s2, &r2, &analyze(&s2, &r2, &options)?, &options)?;
            out += &c2.to_markdown();
            out += &format!("\nJSON: {}\n", c2.to_json());
        }
    }
    out += &format!("\nJSON: {}\n", cert.to_json());
    std::io::Write::write_all(&mut std::io::stdout(), out.as_bytes())?;
    Ok(())
}
