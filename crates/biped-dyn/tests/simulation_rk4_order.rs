//! Fixed-step RK4 on the passive biped (zero torque, a smooth non-stiff ODE) is a
//! fourth-order method: its global error at a fixed end time scales as dt⁴, so halving dt
//! divides the error by 16. Errors of the final state at dt, dt/2, dt/4 against a DOPRI5
//! reference at rtol 1e-13 give an observed order log2(e(dt)/e(dt/2)) in [3.8, 4.2]. The
//! step sizes are chosen so the smallest error (~1e-9) stays three orders of magnitude above
//! the reference's own error (~1e-12) and the largest is still in the asymptotic range.
#![allow(clippy::print_stdout, reason = "tests print the measured values")]

mod simulation_common;

use biped_dyn::integrator::Method;
use simulation_common::{
    ConstantTorque, dopri, integrate_phase, max_abs_diff, reference_state, sci, wide_gait,
};

#[test]
fn rk4_is_fourth_order_on_the_passive_biped() {
    let gait = wide_gait(biped_dyn::BipedParams::paper());
    let (t0, x0) = reference_state(&gait, 0.5);
    let t1 = t0 + 0.25;
    let mut ctrl = ConstantTorque::zero();
    let (x_ref, _, _) = integrate_phase(&mut ctrl, t0, &x0, t1, dopri(1e-13, 1e-15));
    let (x_ref12, _, _) = integrate_phase(&mut ctrl, t0, &x0, t1, dopri(1e-12, 1e-14));
    let ref_err = max_abs_diff(&x_ref, &x_ref12);
    let dts = [1e-2 / 4.0, 1e-2 / 8.0, 1e-2 / 16.0];
    let errs: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let (x, _, _) = integrate_phase(&mut ctrl, t0, &x0, t1, Method::Rk4 { dt });
            max_abs_diff(&x, &x_ref)
        })
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "RK4 errors at dt = {dts:?}: {}; observed orders {orders:.3?}; reference error estimate (1e-12 vs 1e-13) {ref_err:.1e}",
        sci(&errs)
    );
    assert!(
        errs[2] > 100.0 * ref_err,
        "smallest RK4 error {:.2e} too close to the reference error {ref_err:.1e}",
        errs[2]
    );
    for p in &orders {
        assert!(
            (3.8..=4.2).contains(p),
            "observed order {p:.3} outside [3.8, 4.2]"
        );
    }
}
