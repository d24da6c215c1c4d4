//! Breakpoints of the driver (`IntegrateOptions::breakpoints`, `OdeSystem::next_breakpoint`
//! and `enter_piece`): a zero-order-held input u_k on the grid t_k = k·Δ, with a slow and a
//! stiff state,
//!
//!   ẋ = u_k,   ẏ = −λ (y − u_k)   on [t_k, t_{k+1}),  λ = 1e6 s⁻¹,
//!
//! the closed loop's sensor noise in miniature. With breakpoints every step ends on an
//! instant, every evaluation of a piece lies inside it (its end included) and sees that
//! piece's sample, x is exact to round-off (linear in each piece), and the adaptive methods
//! need far fewer evaluations than when the sample jumps inside their steps. Events are
//! located as before.

use std::convert::Infallible;

use biped_dyn::integrator::{
    Direction, Dopri5Options, Event, IntegrateOptions, Method, Observer, OdeSystem, Outcome,
    Radau5Options, integrate_until, integrate_until_observed,
};

const PERIOD: f64 = 0.01;
const LAMBDA: f64 = 1e6;

/// The held sample k (deterministic, jumps of up to 4).
fn sample(k: i64) -> f64 {
    let sign = if k.rem_euclid(2) == 0 { 1.0 } else { -1.0 };
    sign * (1.0 + k.rem_euclid(3) as f64)
}

/// The sample index of t against the instants k·PERIOD (as the sensor noise takes it).
fn index(t: f64) -> i64 {
    let k = (t / PERIOD).floor() as i64;
    if (k + 1) as f64 * PERIOD <= t {
        k + 1
    } else if k as f64 * PERIOD > t {
        k - 1
    } else {
        k
    }
}

#[derive(Default)]
struct Held {
    /// The piece entered by the driver: (its sample index, start, end).
    piece: Option<(i64, f64, f64)>,
    /// Evaluations outside their piece: (t, piece start, piece end).
    outside: Vec<(f64, f64, f64)>,
    pieces_entered: usize,
}

impl OdeSystem for Held {
    type Error = Infallible;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Infallible> {
        let k = match self.piece {
            Some((k, start, end)) => {
                if !(t >= start && t <= end) {
                    self.outside.push((t, start, end));
                }
                k
            }
            None => index(t),
        };
        let u = sample(k);
        dx[0] = u;
        dx[1] = -LAMBDA * (x[1] - u);
        Ok(())
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        Some((index(t) + 1) as f64 * PERIOD)
    }
    fn enter_piece(&mut self, start: Option<f64>) {
        self.piece = start.map(|t| (index(t), t, self.next_breakpoint(t).unwrap_or(t)));
        self.pieces_entered += usize::from(start.is_some());
    }
}

/// x(t) = Σ u_k |[t_k, t_{k+1}) ∩ [0, t]| from x(0) = 0.
fn exact_x(t: f64) -> f64 {
    let last = index(t);
    (0..last).map(|k| sample(k) * PERIOD).sum::<f64>() + sample(last) * (t - last as f64 * PERIOD)
}

#[derive(Default)]
struct StepEnds(Vec<f64>);

impl Observer for StepEnds {
    fn step(&mut self, t: f64, _x: &[f64]) {
        self.0.push(t);
    }
}

fn adaptive() -> [Method; 2] {
    [
        Method::Dopri5(Dopri5Options::with_tol(1e-8, 1e-10)),
        Method::Radau5(Radau5Options::with_tol(1e-8, 1e-10)),
    ]
}

#[test]
fn steps_end_on_every_instant_and_each_piece_sees_its_own_sample() {
    let t_end = 0.2;
    for method in adaptive() {
        // the stiff state starts on its slow manifold of piece 0
        let x0 = [0.0, sample(0)];
        let mut sys = Held::default();
        let mut ends = StepEnds::default();
        let options = IntegrateOptions::new(method.clone());
        let run = integrate_until_observed(&mut sys, 0.0, &x0, t_end, &mut [], &options, &mut ends)
            .expect("valid");
        let Outcome::Reached { t, x } = run.outcome else {
            panic!("{method:?}: {:?}", run.outcome)
        };
        assert_eq!(t, t_end);
        assert!(
            sys.outside.is_empty(),
            "{method:?}: evaluations outside their piece: {:?}",
            &sys.outside[..sys.outside.len().min(5)]
        );
        assert!(
            sys.piece.is_none(),
            "the driver leaves the pieces at its end"
        );
        let instants: Vec<f64> = (1..20).map(|k| k as f64 * PERIOD).collect();
        assert_eq!(sys.pieces_entered, 1 + instants.len(), "{method:?}");
        for ti in &instants {
            assert!(ends.0.contains(ti), "{method:?}: no step ends on {ti}");
        }
        // x is linear in every piece: every method is exact up to round-off
        assert!(
            (x[0] - exact_x(t_end)).abs() < 1e-12,
            "{method:?}: x = {}",
            x[0]
        );
        // y relaxes to the last sample within its 1 µs time constant
        assert!((x[1] - sample(19)).abs() < 1e-6, "{method:?}: y = {}", x[1]);
    }
}

#[test]
fn breakpoints_make_the_stiff_method_cheaper_and_exact() {
    let t_end = 0.2;
    let x0 = [0.0, sample(0)];
    let radau = Method::Radau5(Radau5Options::with_tol(1e-8, 1e-10));
    let mut on = Held::default();
    let with = integrate_until(
        &mut on,
        0.0,
        &x0,
        t_end,
        &mut [],
        &IntegrateOptions::new(radau.clone()),
    )
    .expect("valid");
    let mut off = Held::default();
    let options = IntegrateOptions {
        breakpoints: false,
        ..IntegrateOptions::new(radau)
    };
    let without = integrate_until(&mut off, 0.0, &x0, t_end, &mut [], &options).expect("valid");
    assert_eq!(off.pieces_entered, 0, "breakpoints off: no piece entered");
    let (a, b) = (with.outcome.x()[0], without.outcome.x()[0]);
    assert!(
        (a - exact_x(t_end)).abs() < 1e-12,
        "with breakpoints x = {a}"
    );
    assert!(
        (b - exact_x(t_end)).abs() < 1e-6,
        "without breakpoints x = {b} (the jumps inside the steps cost accuracy)"
    );
    // each jump inside a step costs rejections and a new Jacobian (measured: 639 rejections
    // and 380 Jacobians without, 171 and 39 with; 12 432 against 7 376 evaluations): what is
    // left with breakpoints is resolving the stiff transient after each jump
    let (on, off) = (with.stats, without.stats);
    assert!(
        on.jac_evals * 4 < off.jac_evals,
        "with {on:?}, without {off:?}"
    );
    assert!(
        on.rejected * 2 < off.rejected,
        "with {on:?}, without {off:?}"
    );
    assert!(on.rhs_evals < off.rhs_evals, "with {on:?}, without {off:?}");
}

#[test]
fn events_are_located_as_before_across_instants() {
    // x crosses 0.013 (decreasing to it would need the exact piecewise-linear root)
    let level = 0.013;
    let t_star = {
        // the first t with exact_x(t) = level: scan the pieces
        let mut t = 0.0;
        while exact_x(t + PERIOD) < level {
            t += PERIOD;
        }
        let k = index(t + 0.5 * PERIOD);
        t + (level - exact_x(t)) / sample(k)
    };
    for method in adaptive() {
        let mut sys = Held::default();
        let mut events =
            [Event::new(move |_t, x: &[f64]| x[0] - level).with_direction(Direction::Up)];
        let run = integrate_until(
            &mut sys,
            0.0,
            &[0.0, sample(0)],
            0.2,
            &mut events,
            &IntegrateOptions::new(method.clone()),
        )
        .expect("valid");
        let Outcome::Event { index: 0, t, x } = run.outcome else {
            panic!("{method:?}: {:?}", run.outcome)
        };
        assert!(
            (t - t_star).abs() <= 1e-10,
            "{method:?}: t − t* = {:e}",
            t - t_star
        );
        assert!((x[0] - level).abs() < 1e-10, "{method:?}: x = {}", x[0]);
    }
}
