//! diffsol BDF against RADAU5 on the first continuous phase of the paper's ARC closed loop
//! (t0 → t0 + 0.2 s, before the first touchdown at 0.374 s), Jacobian by forward differences
//! in both (diffsol: one difference per Jacobian-vector product, f(x) cached).
use std::cell::RefCell;
use std::time::Instant;

use arc_core::control::controller::Controller;
use biped_dyn::integrator::{
    Dopri5Options, IntegrateOptions, Method, OdeSystem, Outcome, Radau5Options, integrate_until,
};
use biped_dyn::simulation::{ClosedLoop, ControllerCase, Setup};
use biped_dyn::{NDOF, mode_of};
use diffsol::{
    NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverConfig, OdeSolverMethod, OdeSolverStopReason,
    Vector,
};

pub fn run() {
    let setup = Setup::paper(ControllerCase::Arc);
    let mut plant = setup.build_plant().unwrap();
    let mut controller = setup.build_controller().unwrap();
    let gait = setup.build_gait().unwrap();
    controller.set_mode(mode_of(gait.side())).unwrap();
    let m = controller.state_len();
    let n = 2 * NDOF + m;
    let t0 = gait.planned_step_start() + 0.15 * gait.period();
    let t_end = t0 + 0.2;
    let mut x0 = vec![0.0; n];
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t0, &mut q, &mut qd, &mut qdd).unwrap();
    for i in 0..NDOF {
        x0[i] = q[i] + 0.2;
        x0[NDOF + i] = qd[i] + 0.3;
    }
    controller.initial_state(&mut x0[2 * NDOF..]);
    let mut cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
    println!(
        "\n### closed loop, first phase t ∈ [t0, t0 + 0.2 s] (n = {n}, reference DOPRI5 rtol 1e-12)\n"
    );
    println!(
        "| solver | setting | rhs evals (incl. Jacobians) | Jacobian work | steps | max error at t_end | time [ms] |"
    );
    println!("|---|---|---:|---|---:|---:|---:|");
    let ours = |cl: &mut ClosedLoop, method: Method| {
        let start = Instant::now();
        let r =
            integrate_until(cl, t0, &x0, t_end, &mut [], &IntegrateOptions::new(method)).unwrap();
        let wall = start.elapsed().as_secs_f64() * 1e3;
        let Outcome::Reached { x, .. } = r.outcome else {
            panic!("{:?}", r.outcome)
        };
        (x, r.stats, wall)
    };
    let (reference, _, _) = ours(
        &mut cl,
        Method::Dopri5(Dopri5Options::with_tol(1e-12, 1e-14)),
    );
    let err = |x: &[f64]| {
        x.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    for rtol in [1e-6, 1e-8] {
        let (x, s, wall) = ours(
            &mut cl,
            Method::Radau5(Radau5Options::with_tol(rtol, rtol * 1e-2)),
        );
        println!(
            "| biped-dyn RADAU5 | rtol {rtol:.0e} | {} | {} Jacobians, {} LU | {} | {:.1e} | {wall:.1} |",
            s.rhs_evals,
            s.jac_evals,
            s.lu_decomps,
            s.accepted,
            err(&x)
        );
    }
    let (x, s, wall) = ours(
        &mut cl,
        Method::Dopri5(Dopri5Options::with_tol(1e-8, 1e-10)),
    );
    println!(
        "| biped-dyn DOPRI5 | rtol 1e-8 | {} | – | {} | {:.1e} | {wall:.1} |",
        s.rhs_evals,
        s.accepted,
        err(&x)
    );
    let cell = RefCell::new(cl);
    for rtol in [1e-6, 1e-8] {
        let evals = RefCell::new(0_usize);
        let jvps = RefCell::new(0_usize);
        let cache: RefCell<(f64, Vec<f64>, Vec<f64>)> =
            RefCell::new((f64::NAN, vec![0.0; n], vec![0.0; n]));
        let x0c = x0.clone();
        let problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(t0)
            .rtol(rtol)
            .atol(vec![rtol * 1e-2; n])
            .rhs_implicit(
                |x, _p, t, y| {
                    *evals.borrow_mut() += 1;
                    cell.borrow_mut().rhs(t, x, y).unwrap();
                },
                |x, _p, t, v, y| {
                    *jvps.borrow_mut() += 1;
                    let mut c = cache.borrow_mut();
                    if !(c.0 == t && c.1 == x) {
                        *evals.borrow_mut() += 1;
                        c.0 = t;
                        c.1.copy_from_slice(x);
                        let mut f = vec![0.0; n];
                        cell.borrow_mut().rhs(t, x, &mut f).unwrap();
                        c.2 = f;
                    }
                    let vn = v.iter().map(|a| a * a).sum::<f64>().sqrt();
                    if vn == 0.0 {
                        y.fill(0.0);
                        return;
                    }
                    let xn = x.iter().map(|a| a * a).sum::<f64>().sqrt();
                    let d = (f64::EPSILON * xn.max(1e-5)).sqrt() / vn;
                    let xp: Vec<f64> = x.iter().zip(v).map(|(a, b)| a + d * b).collect();
                    let mut fp = vec![0.0; n];
                    *evals.borrow_mut() += 1;
                    cell.borrow_mut().rhs(t, &xp, &mut fp).unwrap();
                    for i in 0..n {
                        y[i] = (fp[i] - c.2[i]) / d;
                    }
                },
            )
            .init(move |_p, _t, y| y.copy_from_slice(&x0c), n)
            .build()
            .unwrap();
        let start = Instant::now();
        let mut solver = problem.bdf::<NalgebraLU<f64>>().unwrap();
        *solver.config_mut().as_base_mut().maximum_number_timesteps = 100_000_000;
        solver.set_stop_time(t_end).unwrap();
        let result = loop {
            match solver.step() {
                Ok(OdeSolverStopReason::TstopReached) => break Ok(()),
                Ok(_) => {}
                Err(e) => break Err(e),
            }
        };
        let wall = start.elapsed().as_secs_f64() * 1e3;
        let st = solver.get_statistics().clone();
        let y = solver.state().y.clone_as_vec();
        let e = match result {
            Ok(()) => format!("{:.1e}", err(&y)),
            Err(e) => format!("failed at t = {:.4}: {e}", solver.state().t),
        };
        println!(
            "| diffsol BDF | rtol {rtol:.0e} | {} | {} jvp, {} setups | {} | {e} | {wall:.1} |",
            evals.borrow(),
            jvps.borrow(),
            st.number_of_linear_solver_setups,
            st.number_of_steps
        );
    }
}
