//! The ranges of a setup's gains, uncertainty, noise and recording size, checked before any
//! work (docs/conventions.md "Setting ranges"): every magnitude that sets a time scale, an
//! allocation or a stiffness is bounded, so a setup that validates cannot allocate without
//! limit or make a run crawl (1e-300 boundary layers, K_ξ = 1e9, a 1e-9 s recording period
//! over 10 000 steps). The checks that need the robot's model (Hurwitz A_z, SPD gains) are
//! those of `ArcGains::validate`; these are the plain ranges, each error naming its key.

use arc_core::control::ArcGains;
use nalgebra::DMatrix;

use super::key_error::{KeyError, check_range};
use super::setup::{ControllerCase, Setup};

/// Largest magnitude of a gain-matrix entry, of K_p, K_d, h_f and of torque amplitudes.
pub const MAX_GAIN: f64 = 1e6;
/// Smallest boundary-layer width φ (the robust term's stiffness is ~1/φ).
pub const MIN_PHI: f64 = 1e-6;
/// Smallest ε1, ε2 of the robust term.
pub const MIN_EPS: f64 = 1e-9;
/// Smallest time scale of an uncertainty or noise signal (s), and smallest friction
/// velocity scale (rad/s).
pub const MIN_SIGNAL_SCALE: f64 = 1e-4;
/// Most recorded rows a run may produce (≈ 0.5 kB each).
pub const MAX_RECORDED_ROWS: f64 = 2e6;

fn check_matrix(key: &str, m: &DMatrix<f64>) -> Result<(), KeyError> {
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            let v = m[(i, j)];
            let path = format!("controller.gains.{key}[{i}][{j}]");
            check_range(&path, v, v.abs() <= MAX_GAIN, "an entry in [-1e6, 1e6]")?;
        }
    }
    Ok(())
}

fn check_gains(g: &ArcGains, case: ControllerCase) -> Result<(), KeyError> {
    for (key, m) in [
        ("a_c", &g.a_c),
        ("b_c", &g.b_c),
        ("c_c", &g.c_c),
        ("d_c", &g.d_c),
        ("k_xi", &g.k_xi),
        ("k_s", &g.k_s),
        ("gamma", &g.gamma),
    ] {
        check_matrix(key, m)?;
    }
    let within = |v: f64, lo: f64| v >= lo && v <= MAX_GAIN;
    check_range(
        "controller.gains.phi",
        g.phi,
        within(g.phi, MIN_PHI),
        "a width in [1e-6, 1e6]",
    )?;
    for (key, v) in [("eps1", g.eps1), ("eps2", g.eps2)] {
        let path = format!("controller.gains.{key}");
        check_range(&path, v, within(v, MIN_EPS), "a number in [1e-9, 1e6]")?;
    }
    check_range(
        "controller.gains.h_f",
        g.h_f,
        within(g.h_f, 0.0),
        "a bound in [0, 1e6]",
    )?;
    for (key, v) in [
        ("beta_min", &g.beta_min),
        ("beta_max", &g.beta_max),
        ("eps_beta", &g.eps_beta),
        ("beta_hat0", &g.beta_hat0),
    ] {
        for (i, x) in v.iter().enumerate() {
            let path = format!("controller.gains.{key}[{i}]");
            check_range(&path, *x, x.abs() <= MAX_GAIN, "a mass in [-1e6, 1e6] kg")?;
        }
    }
    // the box is used by the projection (ARC) and by the robust bound β_M (ARC, RC): an
    // estimate outside it would start where the law's guarantees do not hold
    if matches!(case, ControllerCase::Arc | ControllerCase::Robust) {
        let n = g
            .beta_hat0
            .len()
            .min(g.beta_min.len())
            .min(g.beta_max.len());
        for i in 0..n {
            let (b, lo, hi) = (g.beta_hat0[i], g.beta_min[i], g.beta_max[i]);
            if !(lo..=hi).contains(&b) {
                return Err(KeyError::range(
                    format!("controller.gains.beta_hat0[{i}]"),
                    &format!("an estimate in [beta_min[{i}], beta_max[{i}]] = [{lo}, {hi}] kg"),
                    b,
                ));
            }
        }
    }
    Ok(())
}

/// Checks the plain ranges of `setup` (module doc); errors name the key path.
///
/// # Errors
/// The first value out of range.
pub fn check_setup_ranges(setup: &Setup) -> Result<(), KeyError> {
    let spec = &setup.controller;
    check_gains(&spec.gains, spec.case)?;
    for (key, v) in [("controller.kp", spec.kp), ("controller.kd", spec.kd)] {
        check_range(key, v, v <= MAX_GAIN, "a gain in (0, 1e6]")?;
    }
    let u = &setup.unmodeled;
    if let Some((amplitude, period)) = u.square_wave {
        let path = "uncertainty.square_wave";
        let r = "an amplitude in [0, 1e6] N·m";
        check_range(&format!("{path}[0]"), amplitude, amplitude <= MAX_GAIN, r)?;
        let r = "a period in [1e-4, 1e6] s";
        let ok = (MIN_SIGNAL_SCALE..=MAX_GAIN).contains(&period);
        check_range(&format!("{path}[1]"), period, ok, r)?;
    }
    if let Some((coulomb, scale, viscous)) = u.friction {
        let path = "uncertainty.friction";
        let r = "a number in [0, 1e6]";
        check_range(&format!("{path}[0]"), coulomb, coulomb <= MAX_GAIN, r)?;
        let ok = (MIN_SIGNAL_SCALE..=MAX_GAIN).contains(&scale);
        check_range(
            &format!("{path}[1]"),
            scale,
            ok,
            "a scale in [1e-4, 1e6] rad/s",
        )?;
        check_range(&format!("{path}[2]"), viscous, viscous <= MAX_GAIN, r)?;
    }
    if let Some(n) = &setup.noise {
        let ok = (1e-6..=1.0).contains(&n.period);
        check_range("noise.period", n.period, ok, "a period in [1e-6, 1] s")?;
    }
    let sim = &setup.simulation;
    let duration = sim.steps as f64
        * setup.gait.spec.step_period
        * setup.gait.options.phase_range.max.max(1.0);
    let rows = duration / sim.record_period;
    if rows.is_nan() || rows > MAX_RECORDED_ROWS {
        return Err(KeyError::range(
            "simulation.record_period",
            &format!(
                "a period giving at most 2e6 recorded rows over {} steps (≥ {:.3e} s)",
                sim.steps,
                duration / MAX_RECORDED_ROWS
            ),
            sim.record_period,
        ));
    }
    Ok(())
}
