//! The closed loop's breakpoints (simulation/closed_loop.rs): the sensor-noise instants
//! t_k = k·Δ and the square wave's switches are the ODE's breakpoints, and inside the piece
//! [t_k, t_{k+1}] entered by the driver the rhs uses sample k — at the piece's end too, where
//! the noise as a function of t already has sample k + 1. Outside a piece the rhs is the
//! function of t (reproducible: the same seed gives the same values).

use arc_core::control::controller::Controller;
use biped_dyn::gait::Gait;
use biped_dyn::integrator::OdeSystem;
use biped_dyn::simulation::{ClosedLoop, ControllerCase, NoiseSpec, Setup};
use biped_dyn::{NDOF, mode_of};

fn noisy_setup() -> Setup {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.noise = Some(NoiseSpec {
        seed: 11,
        period: 1e-3,
        sigma_q: 0.002,
        sigma_qd: 0.02,
        ..NoiseSpec::default()
    });
    setup
}

/// f at (t, x) of a fresh closed loop of `setup` on `gait`, in the piece starting at
/// `piece` if given.
fn rhs_of(setup: &Setup, gait: &Gait, piece: Option<f64>, t: f64, x: &[f64]) -> Vec<f64> {
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let mut cl = ClosedLoop::new(&mut plant, controller.as_mut(), gait);
    cl.enter_piece(piece);
    let mut f = vec![0.0; cl.dim()];
    cl.rhs(t, x, &mut f).expect("rhs");
    f
}

/// The largest |aᵢ − bᵢ| relative to max(1, |bᵢ|): f is continuous in t apart from the
/// jumps (the reference and the baseline term move by round-off between t and its
/// neighbouring float), so equal pieces agree to ~1e-12 while a jump moves f by far more.
fn gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

const SAME: f64 = 1e-9;
const JUMP: f64 = 1e-4;

/// A state near the reference at t: q_d + 0.01, q̇_d, the controller's initial state.
fn state_at(setup: &Setup, gait: &Gait, t: f64) -> Vec<f64> {
    let mut controller = setup.build_controller().expect("controller");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
        .expect("reference");
    let mut x = vec![0.0; 2 * NDOF + controller.state_len()];
    for i in 0..NDOF {
        x[i] = q_d[i] + 0.01;
        x[NDOF + i] = qd_d[i];
    }
    controller.initial_state(&mut x[2 * NDOF..]);
    x
}

#[test]
fn the_noise_instants_are_breakpoints_and_a_piece_holds_its_sample() {
    let setup = noisy_setup();
    let gait = setup.build_gait().expect("gait");
    let t0 = gait.planned_step_start() + 0.3 * gait.period();
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
    // the instants k·Δ as floating-point products, the next one strictly after t
    let k = (t0 / 1e-3).floor() as i64;
    let (t_k, t_next) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
    assert_eq!(cl.next_breakpoint(t0), Some(t_next));
    assert_eq!(cl.next_breakpoint(t_k), Some(t_next));
    assert_eq!(cl.next_breakpoint(t_next.next_down()), Some(t_next));
    drop(cl);

    let x = state_at(&setup, &gait, t_next);
    let in_piece_at_end = rhs_of(&setup, &gait, Some(t_k), t_next, &x);
    let in_piece_inside = rhs_of(&setup, &gait, Some(t_k), t_next.next_down(), &x);
    let of_t_before = rhs_of(&setup, &gait, None, t_next.next_down(), &x);
    let of_t_at = rhs_of(&setup, &gait, None, t_next, &x);
    // the piece [t_k, t_{k+1}] sees sample k up to and including its end
    assert!(gap(&in_piece_at_end, &in_piece_inside) < SAME);
    assert!(gap(&in_piece_inside, &of_t_before) < SAME);
    // the function of t has jumped to sample k + 1 at t_{k+1}
    let jump = gap(&of_t_at, &of_t_before);
    assert!(jump > JUMP, "noise jump {jump:e}");
    // the next piece starts with sample k + 1
    assert_eq!(rhs_of(&setup, &gait, Some(t_next), t_next, &x), of_t_at);
    // reproducible: a fresh plant with the same seed gives the same values
    assert_eq!(rhs_of(&setup, &gait, None, t_next, &x), of_t_at);
}

#[test]
fn the_square_wave_switches_are_breakpoints_held_per_piece() {
    let mut setup = Setup::paper(ControllerCase::Arc);
    setup.unmodeled.square_wave = Some((5.0, 0.1));
    let gait = setup.build_gait().expect("gait");
    let mut plant = setup.build_plant().expect("plant");
    let mut controller = setup.build_controller().expect("controller");
    controller.set_mode(mode_of(gait.side())).expect("mode");
    let cl = ClosedLoop::new(&mut plant, controller.as_mut(), &gait);
    // no noise: the only breakpoints are the switches k·0.1
    let switch = 3.0 * 0.1;
    assert_eq!(cl.next_breakpoint(0.25), Some(switch));
    assert_eq!(cl.next_breakpoint(switch), Some(4.0 * 0.1));
    drop(cl);
    let x = state_at(&setup, &gait, switch);
    let before = rhs_of(&setup, &gait, None, switch.next_down(), &x);
    let at = rhs_of(&setup, &gait, None, switch, &x);
    let jump = gap(&at, &before);
    assert!(jump > JUMP, "the disturbance switches at 3·P: {jump:e}");
    assert!(gap(&rhs_of(&setup, &gait, Some(2.0 * 0.1), switch, &x), &before) < SAME);
    assert_eq!(rhs_of(&setup, &gait, Some(switch), switch, &x), at);
}
