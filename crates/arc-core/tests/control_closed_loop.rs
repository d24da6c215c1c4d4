//! Closed-loop Lyapunov checks of the AC and ARC laws on a test-only model with closed-form
//! dynamics: a planar 2-link arm with point masses β = [m1, m2] at the link ends (n = 2,
//! p = 2), constant reference, no disturbance (f̃ = 0), fixed-step RK4.
//!
//! With B_u = I the closed loop is M ξ̇ + (C + K_ξ) ξ = u_r + Y β̃_π (docs/model.md §4.1), and for
//! V = ½ξᵀMξ + ½β̃ᵀΓ⁻¹β̃ (β̃ = β̂ − β, raw estimate), Ṁ − 2C skew and β̂̇ = −ΓYᵀξ:
//! - AC (no projection, u_r = 0): V̇ = −ξᵀK_ξξ exactly;
//! - ARC while β̂ stays in [β_min, β_max] (π = identity): V̇ = −ξᵀK_ξξ + ξᵀu_r ≤ 0, and in the
//!   switching region also V̇_ξ = ξᵀ(Yβ̃_π − K_ξξ − h_s ξ/‖ξ‖) ≤ −ξᵀK_ξξ − h_f‖ξ‖ < 0;
//! - AC with the adaptation sign flipped: V̇ = −ξᵀK_ξξ + 2ξᵀYβ̃, which grows (negative control).
//!
//! The dissipation D(t) = ∫ (ξᵀK_ξξ − ξᵀu_r) dt is integrated by the same RK4 as an extra
//! state, so V(t) + D(t) = V(0) is an identity of the exact flow and holds to integration
//! error only.

mod common;

use arc_core::control::{
    AdaptiveControl, AdaptiveRobustControl, ArcGains, ControlError, Controller, ReferenceSample,
    RobustRegion,
};
use arc_core::error::check_vector;
use arc_core::{DynamicsError, LinearInParameters};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const L1: f64 = 1.0;
const L2: f64 = 0.8;
const G: f64 = 9.81;
/// True masses (kg).
const BETA: [f64; 2] = [1.0, 0.5];
/// Wrong initial estimate β̂(0) (kg), inside the box below.
const BETA0: [f64; 2] = [1.6, 0.9];
const BETA_MIN: [f64; 2] = [0.1, 0.05];
const BETA_MAX: [f64; 2] = [6.0, 6.0];
const Q_REF: [f64; 2] = [0.3, -0.2];
const ZERO2: [f64; 2] = [0.0, 0.0];

/// M(q; β) of the arm (angles from the horizontal, gravity along −y).
fn mass_matrix(q: &[f64], b: &[f64; 2]) -> Matrix2<f64> {
    let c2 = q[1].cos();
    let m11 = (b[0] + b[1]) * L1 * L1 + b[1] * (L2 * L2 + 2.0 * L1 * L2 * c2);
    let m12 = b[1] * (L2 * L2 + L1 * L2 * c2);
    let m22 = b[1] * L2 * L2;
    Matrix2::new(m11, m12, m12, m22)
}

/// Christoffel-consistent C(q, q̇; β): Ṁ − 2C is skew-symmetric.
fn coriolis(q: &[f64], qd: &[f64], b: &[f64; 2]) -> Matrix2<f64> {
    let h = b[1] * L1 * L2 * q[1].sin();
    Matrix2::new(-h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0.0)
}

fn gravity(q: &[f64], b: &[f64; 2]) -> Vector2<f64> {
    let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
    Vector2::new(
        (b[0] + b[1]) * G * L1 * c1 + b[1] * G * L2 * c12,
        b[1] * G * L2 * c12,
    )
}

/// The test model: Y column j = M̄_j q̈_r + C̄_j q̇_r + Ḡ_j with unit mass j, f0 = 0.
#[derive(Debug, Clone, Copy)]
struct TwoLinkArm;

impl LinearInParameters for TwoLinkArm {
    fn ndof(&self) -> usize {
        2
    }
    fn nparams(&self) -> usize {
        2
    }
    fn regressor_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qd_r: &[f64],
        qdd_r: &[f64],
        y: &mut DMatrix<f64>,
        f0: &mut DVector<f64>,
    ) -> Result<(), DynamicsError> {
        check_vector("q", q, 2)?;
        check_vector("qd", qd, 2)?;
        check_vector("qd_r", qd_r, 2)?;
        check_vector("qdd_r", qdd_r, 2)?;
        let (a, v) = (
            Vector2::new(qdd_r[0], qdd_r[1]),
            Vector2::new(qd_r[0], qd_r[1]),
        );
        for (j, unit) in [[1.0, 0.0], [0.0, 1.0]].iter().enumerate() {
            let col = mass_matrix(q, unit) * a + coriolis(q, qd, unit) * v + gravity(q, unit);
            y[(0, j)] = col[0];
            y[(1, j)] = col[1];
        }
        f0.fill(0.0);
        Ok(())
    }
}

#[test]
fn test_model_is_consistent() {
    // Y β = M q̈_r + C q̇_r + G, and Ṁ − 2C skew (Ṁ by central differences along q̇).
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut model = TwoLinkArm;
    let mut y = DMatrix::zeros(2, 2);
    let mut f0 = DVector::zeros(2);
    for _ in 0..50 {
        let r = |rng: &mut ChaCha8Rng| [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
        let (q, qd, qdr, qddr) = (r(&mut rng), r(&mut rng), r(&mut rng), r(&mut rng));
        model
            .regressor_into(&q, &qd, &qdr, &qddr, &mut y, &mut f0)
            .unwrap();
        let yb = &y * DVector::from_row_slice(&BETA);
        let direct = mass_matrix(&q, &BETA) * Vector2::from(qddr)
            + coriolis(&q, &qd, &BETA) * Vector2::from(qdr)
            + gravity(&q, &BETA);
        assert!((yb[0] - direct[0]).abs() < 1e-12 && (yb[1] - direct[1]).abs() < 1e-12);
        let h = 1e-6;
        let qp = [q[0] + h * qd[0], q[1] + h * qd[1]];
        let qm = [q[0] - h * qd[0], q[1] - h * qd[1]];
        let mdot = (mass_matrix(&qp, &BETA) - mass_matrix(&qm, &BETA)) / (2.0 * h);
        let n = mdot - 2.0 * coriolis(&q, &qd, &BETA);
        assert!((n + n.transpose()).amax() < 1e-8, "{n}");
    }
}

/// Plant + controller state: [q (2); q̇ (2); x_ctrl (m); D (1)].
struct Run {
    /// Samples (t, V, V_ξ, D, region at the sample, β̂ raw).
    t: Vec<f64>,
    v: Vec<f64>,
    v_xi: Vec<f64>,
    d: Vec<f64>,
    region: Vec<Option<RobustRegion>>,
    /// Per step k → k+1: all four RK4 stages evaluated in the switching region.
    step_switching: Vec<bool>,
    beta_raw: Vec<[f64; 2]>,
}

/// ξ = ė + C_c x_c + D_c e with the paper's compensator (C_c = I, D_c = 20 I), recomputed
/// here independently of the library.
fn xi_of(x: &[f64]) -> [f64; 2] {
    let (q, qd, xc) = (&x[0..2], &x[2..4], &x[4..6]);
    [
        qd[0] + xc[0] + 20.0 * (q[0] - Q_REF[0]),
        qd[1] + xc[1] + 20.0 * (q[1] - Q_REF[1]),
    ]
}

/// V = ½ξᵀM(q; β)ξ + ½β̃ᵀΓ⁻¹β̃ with Γ = γ I, and V_ξ = ½ξᵀMξ.
fn lyapunov(x: &[f64], gamma: f64) -> (f64, f64) {
    let xi = Vector2::from(xi_of(x));
    let v_xi = 0.5 * xi.dot(&(mass_matrix(&x[0..2], &BETA) * xi));
    let bt = [x[6] - BETA[0], x[7] - BETA[1]];
    (v_xi + 0.5 * (bt[0] * bt[0] + bt[1] * bt[1]) / gamma, v_xi)
}

/// Integrates the closed loop with RK4. `dissipation(ctrl, ξ)` gives the rate of D after a
/// torque call; `region(ctrl)` the active region of eq. (12) after a torque call.
#[allow(clippy::too_many_arguments, reason = "test driver, all inputs named")]
fn simulate<C: Controller>(
    ctrl: &mut C,
    x0: &[f64],
    dt: f64,
    steps: usize,
    gamma: f64,
    dissipation: &dyn Fn(&C, &[f64; 2]) -> f64,
    region: &dyn Fn(&C) -> Option<RobustRegion>,
) -> Run {
    let m = ctrl.state_len();
    let len = 4 + m + 1;
    assert_eq!(x0.len(), len);
    let qdd_ref = ZERO2;
    let reference = ReferenceSample {
        q: &Q_REF,
        qd: &ZERO2,
        qdd: &qdd_ref,
    };
    let f = |ctrl: &mut C, t: f64, x: &[f64], dx: &mut [f64]| -> Option<RobustRegion> {
        let mut u = [0.0; 2];
        let (q, qd) = (&x[0..2], &x[2..4]);
        ctrl.torque(
            t,
            q,
            qd,
            &reference,
            &x[4..4 + m],
            &mut u,
            &mut dx[4..4 + m],
        )
        .unwrap();
        let rhs = Vector2::from(u)
            - coriolis(q, qd, &BETA) * Vector2::new(qd[0], qd[1])
            - gravity(q, &BETA);
        let qdd = mass_matrix(q, &BETA).lu().solve(&rhs).unwrap();
        dx[0] = qd[0];
        dx[1] = qd[1];
        dx[2] = qdd[0];
        dx[3] = qdd[1];
        dx[4 + m] = dissipation(ctrl, &xi_of(x));
        region(ctrl)
    };
    let mut run = Run {
        t: vec![],
        v: vec![],
        v_xi: vec![],
        d: vec![],
        region: vec![],
        step_switching: vec![],
        beta_raw: vec![],
    };
    let mut x = x0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; len],
        vec![0.0; len],
        vec![0.0; len],
        vec![0.0; len],
        vec![0.0; len],
    );
    for s in 0..=steps {
        let t = s as f64 * dt;
        let reg = f(ctrl, t, &x, &mut k1);
        let (v, v_xi) = lyapunov(&x, gamma);
        run.t.push(t);
        run.v.push(v);
        run.v_xi.push(v_xi);
        run.d.push(x[len - 1]);
        run.region.push(reg);
        run.beta_raw.push([x[6], x[7]]);
        if s == steps {
            break;
        }
        for i in 0..len {
            tmp[i] = x[i] + 0.5 * dt * k1[i];
        }
        let r2 = f(ctrl, t + 0.5 * dt, &tmp, &mut k2);
        for i in 0..len {
            tmp[i] = x[i] + 0.5 * dt * k2[i];
        }
        let r3 = f(ctrl, t + 0.5 * dt, &tmp, &mut k3);
        for i in 0..len {
            tmp[i] = x[i] + dt * k3[i];
        }
        let r4 = f(ctrl, t + dt, &tmp, &mut k4);
        run.step_switching.push(
            [reg, r2, r3, r4]
                .iter()
                .all(|r| *r == Some(RobustRegion::Switching)),
        );
        for i in 0..len {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    run
}

/// Initial plant state: every joint 0.2 rad and 0.3 rad/s off the reference (docs/model.md §3.2),
/// x_c = 0 (no step-start reset, so ξ(0) = ė + 20 e = 4.3 per joint: far outside the
/// boundary layer), β̂ = β̂(0), D = 0.
fn x0() -> Vec<f64> {
    vec![
        Q_REF[0] + 0.2,
        Q_REF[1] + 0.2,
        0.3,
        0.3,
        0.0,
        0.0,
        BETA0[0],
        BETA0[1],
        0.0,
    ]
}

/// The paper's adaptation gain Γ = 40 I.
const GAMMA: f64 = 40.0;

/// Paper scalar gains (docs/model.md §4.2) for n = 2 with the test box, Γ = γ I.
fn gains(gamma: f64) -> ArcGains {
    let mut g = ArcGains::from_scalars(2, &common::PAPER_SIZED_GAINS, &BETA_MIN, &BETA_MAX, &BETA0);
    g.gamma = DMatrix::identity(2, 2) * gamma;
    g
}

/// Box of the ARC tests (narrower than the AC box so that β_M, hence h_s, stays moderate).
const ARC_BETA_MIN: [f64; 2] = [0.5, 0.25];
const ARC_BETA_MAX: [f64; 2] = [2.0, 1.5];

/// ARC gains that fixed-step RK4 can resolve in a debug-mode test: the paper's K_ξ, K_s, ε1,
/// ε2, compensator, with φ = 300 (10× the paper's, widening the boundary layer), h_f = 5
/// (f̃ = 0 here) and the box above. With the paper's φ = 30, h_f = 30 and the wide box the
/// transition zone of eq. (12) has a slope h_s(h_s + ε1)/(ε2 φ λmin(M)) ≈ 1e6 s⁻¹ on this arm
/// (h_s reaches ≈ 2500 during the transient) and RK4 at dt = 1e-5 s produces numerical
/// chattering (ξ jumps across the layer between stages, V + D drifts by 25 % of V0).
fn arc_gains(gamma: f64) -> ArcGains {
    let mut g = ArcGains::from_scalars(
        2,
        &common::PAPER_SIZED_GAINS,
        &ARC_BETA_MIN,
        &ARC_BETA_MAX,
        &BETA0,
    );
    g.gamma = DMatrix::identity(2, 2) * gamma;
    g.phi = 300.0;
    g.h_f = 5.0;
    g
}

/// x0 after the library's step-start reset (ξ(0) = 0, only the parameter error in V).
fn x0_reset(ctrl: &mut dyn Controller) -> Vec<f64> {
    let mut x = x0();
    let reference = ReferenceSample {
        q: &Q_REF,
        qd: &ZERO2,
        qdd: &ZERO2,
    };
    let (q, qd) = ([x[0], x[1]], [x[2], x[3]]);
    ctrl.reset_at_step_start(0.0, &q, &qd, &reference, &mut x[4..8])
        .unwrap();
    x
}

/// max_t |V(t) + D(t) − V(0)| / V(0).
fn energy_balance(run: &Run) -> f64 {
    let v0 = run.v[0];
    run.v
        .iter()
        .zip(&run.d)
        .map(|(v, d)| (v + d - v0).abs())
        .fold(0.0, f64::max)
        / v0
}

/// ARC dissipation rate ξᵀK_ξξ − ξᵀu_r (u_r of the last torque call).
fn arc_dissipation(k_xi: f64) -> impl Fn(&AdaptiveRobustControl<TwoLinkArm>, &[f64; 2]) -> f64 {
    move |c, xi| {
        let u_r = c.last_evaluation().u_r;
        xi_k_xi(k_xi, xi) - (xi[0] * u_r[0] + xi[1] * u_r[1])
    }
}

fn arc_region(c: &AdaptiveRobustControl<TwoLinkArm>) -> Option<RobustRegion> {
    c.last_evaluation().robust.map(|r| r.region)
}

fn xi_k_xi(k: f64, xi: &[f64; 2]) -> f64 {
    k * (xi[0] * xi[0] + xi[1] * xi[1])
}

/// Largest one-step increase of V, relative to V(0).
fn max_rel_increase(v: &[f64]) -> f64 {
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max)
        / v[0]
}

/// Wrapper that flips the sign of the adaptation law (β̂̇ = +ΓYᵀξ): the negative control.
struct FlippedAdaptation<C>(C);

impl<C: Controller> Controller for FlippedAdaptation<C> {
    fn name(&self) -> &str {
        "AC flipped"
    }
    fn ndof(&self) -> usize {
        self.0.ndof()
    }
    fn state_len(&self) -> usize {
        self.0.state_len()
    }
    fn initial_state(&self, state: &mut [f64]) {
        self.0.initial_state(state);
    }
    fn torque(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &[f64],
        u: &mut [f64],
        state_dot: &mut [f64],
    ) -> Result<(), ControlError> {
        self.0.torque(t, q, qd, reference, state, u, state_dot)?;
        let n = self.0.ndof();
        for v in &mut state_dot[n..] {
            *v = -*v;
        }
        Ok(())
    }
    fn reset_at_step_start(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        reference: &ReferenceSample<'_>,
        state: &mut [f64],
    ) -> Result<(), ControlError> {
        self.0.reset_at_step_start(t, q, qd, reference, state)
    }
    fn set_mode(&mut self, mode: usize) -> Result<(), ControlError> {
        self.0.set_mode(mode)
    }
    fn parameter_estimate(&self, state: &[f64], out: &mut [f64]) -> bool {
        self.0.parameter_estimate(state, out)
    }
}

#[test]
fn ac_lyapunov_function_is_non_increasing() {
    let k_xi = AdaptiveControl::<TwoLinkArm>::DEFAULT_K_XI;
    let g = gains(GAMMA).with_k_xi(k_xi);
    let diss = |_: &AdaptiveControl<TwoLinkArm>, xi: &[f64; 2]| xi_k_xi(k_xi, xi);
    // 1 s at dt = 1e-4 from ξ(0) = 4.3 per joint (no reset): a rich transient in which the
    // raw estimate moves by O(1) kg.
    let mut ac = AdaptiveControl::new(TwoLinkArm, &g).unwrap();
    let run = simulate(&mut ac, &x0(), 1e-4, 10_000, GAMMA, &diss, &|_| None);
    let v0 = run.v[0];
    let last = run.v.len() - 1;
    let rise = max_rel_increase(&run.v);
    let balance = energy_balance(&run);
    // Convergence check of the balance over the fast first 0.1 s (where its error is made):
    // halving dt must shrink it by ≈ 2⁴ (RK4), i.e. it is truncation error, not a model term.
    let mut ac2 = AdaptiveControl::new(TwoLinkArm, &g).unwrap();
    let coarse = energy_balance(&simulate(&mut ac2, &x0(), 2e-4, 500, GAMMA, &diss, &|_| {
        None
    }));
    let mut ac3 = AdaptiveControl::new(TwoLinkArm, &g).unwrap();
    let fine = energy_balance(&simulate(
        &mut ac3,
        &x0(),
        1e-4,
        1000,
        GAMMA,
        &diss,
        &|_| None,
    ));
    eprintln!(
        "AC: V0 = {v0:.4e}, V(T) = {:.4e}, max one-step rise/V0 = {rise:.3e}, \
         max |V + D − V0|/V0 = {balance:.3e} (0.1 s: dt 2e-4 {coarse:.3e}, dt 1e-4 {fine:.3e})",
        run.v[last]
    );
    // V never rises by more than round-off (ε_mach·V0 times a few hundred flops).
    assert!(rise <= 1e-12, "V rose by {rise:e}·V0 in one step");
    // V + D = V0 up to RK4 truncation (the fast adaptation mode, ω ≈ √(λ(ΓYᵀM⁻¹Y)) ≈ 1e3
    // rad/s at the start, has ω dt ≈ 0.1 → local error ≈ 1e-7 relative).
    assert!(balance <= 1e-4, "energy balance off by {balance:e}·V0");
    assert!(
        coarse > 8.0 * fine,
        "balance error does not converge like RK4: {coarse:e} vs {fine:e}"
    );
    // And V actually decreased substantially (the loop converges).
    assert!(run.v[last] < 1e-3 * v0);
}

#[test]
fn flipped_adaptation_sign_makes_v_grow() {
    // From the reset state (ξ(0) = 0, V(0) = ½β̃ᵀΓ⁻¹β̃) over 0.03 s: with the correct sign V
    // decreases, with the flipped sign β̂̇ = +ΓYᵀξ it grows by orders of magnitude.
    let k_xi = AdaptiveControl::<TwoLinkArm>::DEFAULT_K_XI;
    let g = gains(GAMMA).with_k_xi(k_xi);
    let diss =
        |_: &FlippedAdaptation<AdaptiveControl<TwoLinkArm>>, xi: &[f64; 2]| xi_k_xi(k_xi, xi);
    let mut bad = FlippedAdaptation(AdaptiveControl::new(TwoLinkArm, &g).unwrap());
    let x = x0_reset(&mut bad);
    assert!(xi_of(&x).iter().all(|v| v.abs() < 1e-12));
    let run = simulate(&mut bad, &x, 1e-4, 300, GAMMA, &diss, &|_| None);
    let mut good = AdaptiveControl::new(TwoLinkArm, &g).unwrap();
    let ok = simulate(
        &mut good,
        &x,
        1e-4,
        300,
        GAMMA,
        &|_: &AdaptiveControl<TwoLinkArm>, xi: &[f64; 2]| xi_k_xi(k_xi, xi),
        &|_| None,
    );
    let last = run.v.len() - 1;
    eprintln!(
        "flipped: V0 = {:.4e}, V(0.03 s) = {:.4e} (correct sign: {:.4e}), max rise/V0 = {:.3e}",
        run.v[0],
        run.v[last],
        ok.v[last],
        max_rel_increase(&run.v)
    );
    assert!(max_rel_increase(&ok.v) <= 1e-12);
    assert!(ok.v[last] < ok.v[0]);
    assert!(
        run.v[last] > 100.0 * run.v[0],
        "V did not grow: {:e} → {:e}",
        run.v[0],
        run.v[last]
    );
    assert!(max_rel_increase(&run.v) > 1e-3);
}

#[test]
fn arc_v_xi_decreases_in_switching_region() {
    // Γ = 40 I (the paper's) with the resolvable gains above, from ξ(0) = 4.3 per joint, far outside the boundary layer. In
    // the switching region u_r = −h_s ξ/‖ξ‖ with h_s ≥ ‖Y‖_F β_M ≥ ‖Y β̃_π‖, so
    // V̇_ξ ≤ −ξᵀK_ξξ − h_f ‖ξ‖ < 0 whatever the estimate does (here the raw estimate leaves
    // the box within milliseconds, so the full V is not a Lyapunov function of ARC).
    let g = arc_gains(GAMMA);
    let k_xi = g.k_xi[(0, 0)];
    let mut arc = AdaptiveRobustControl::new(TwoLinkArm, &g).unwrap();
    let dt = 2e-5;
    let run = simulate(
        &mut arc,
        &x0(),
        dt,
        5000,
        GAMMA,
        &arc_dissipation(k_xi),
        &arc_region,
    );
    assert_eq!(
        run.region[0],
        Some(RobustRegion::Switching),
        "start outside the layer"
    );
    let mut switching_steps = 0;
    for k in 0..run.v.len() - 1 {
        if run.step_switching[k] {
            switching_steps += 1;
            assert!(
                run.v_xi[k + 1] < run.v_xi[k],
                "V_xi rose at t = {}",
                run.t[k]
            );
        }
    }
    let left_box = run
        .beta_raw
        .iter()
        .any(|b| (0..2).any(|i| b[i] < ARC_BETA_MIN[i] || b[i] > ARC_BETA_MAX[i]));
    let last = run.v.len() - 1;
    eprintln!(
        "ARC (Γ = 40): V_xi {:.4e} → {:.4e}, switching steps {switching_steps}, raw β̂ left the \
         box: {left_box}, β̂ raw at T = {:?}",
        run.v_xi[0], run.v_xi[last], run.beta_raw[last]
    );
    assert!(
        switching_steps > 100,
        "only {switching_steps} steps in the switching region"
    );
    // Bounded, not convergent: with the raw estimate far outside the box β̂_π sits at the
    // enlarged box's corners and ξ settles at O(0.1) (measured V_ξ(T)/V_ξ(0) ≈ 0.009).
    assert!(run.v_xi[last] < 0.05 * run.v_xi[0]);
}

#[test]
fn arc_lyapunov_function_decreases_while_estimate_in_box() {
    // Slow adaptation (Γ = 0.05 I; ‖Y‖_F reaches ≈ 300 in the transient) so that the raw
    // estimate stays inside [β_min, β_max] (checked): π is then the identity and
    // V̇ = −ξᵀK_ξξ + ξᵀu_r ≤ 0, strictly outside the layer. (With Γ = 0.5 I the estimate
    // leaves the box and V + D drifts from V(0) by 22 % at any dt: not a Lyapunov function.)
    let gamma = 0.05;
    let g = arc_gains(gamma);
    let k_xi = g.k_xi[(0, 0)];
    let mut arc = AdaptiveRobustControl::new(TwoLinkArm, &g).unwrap();
    // Even with φ = 300 the transition zone of eq. (12) is stiff (h_s up to ≈ 500, slope
    // h_s(h_s + 1)/(ε2 φ λmin(M)) ≈ 2e4 s⁻¹), so dt = 2e-5 (halving it changes V(T) by 1e-8
    // relative, measured).
    let dt = 2e-5;
    let run = simulate(
        &mut arc,
        &x0(),
        dt,
        15_000,
        gamma,
        &arc_dissipation(k_xi),
        &arc_region,
    );
    let v0 = run.v[0];
    assert_eq!(
        run.region[0],
        Some(RobustRegion::Switching),
        "start outside the layer"
    );
    for b in &run.beta_raw {
        assert!(
            (0..2).all(|i| ARC_BETA_MIN[i] <= b[i] && b[i] <= ARC_BETA_MAX[i]),
            "{b:?}"
        );
    }
    let mut outside_steps = 0;
    for k in 0..run.v.len() - 1 {
        if run.step_switching[k] {
            outside_steps += 1;
            assert!(run.v[k + 1] < run.v[k], "V rose at t = {}", run.t[k]);
        }
    }
    let rise = max_rel_increase(&run.v);
    let balance = energy_balance(&run);
    let dissipation_min = run
        .d
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let reached_layer = run.region.contains(&Some(RobustRegion::BoundaryLayer));
    let last = run.v.len() - 1;
    eprintln!(
        "ARC (Γ = 0.05): V0 = {v0:.4e}, V(T) = {:.4e}, switching steps {outside_steps}, max rise/V0 \
         = {rise:.3e}, balance {balance:.3e}, min dD = {dissipation_min:.3e}, layer reached \
         {reached_layer}",
        run.v[last]
    );
    assert!(
        outside_steps > 100,
        "only {outside_steps} steps in the switching region"
    );
    assert!(reached_layer, "ξ never entered the boundary layer");
    assert!(dissipation_min >= 0.0, "ξᵀK_ξξ − ξᵀu_r < 0 somewhere");
    assert!(rise <= 1e-12, "V rose by {rise:e}·V0 in one step");
    // V + D = V0 to RK4 truncation (measured 1e-11 at dt = 2e-5, 6e-13 at 1e-5).
    assert!(balance <= 1e-8, "energy balance off by {balance:e}·V0");
    assert!(run.v[last] < 0.1 * v0);
}

#[test]
#[ignore = "convergence check of arc_v_xi_decreases_in_switching_region (run by hand)"]
fn arc_gamma_40_is_dt_converged() {
    let g = arc_gains(GAMMA);
    let k_xi = g.k_xi[(0, 0)];
    let mut out = vec![];
    for (dt, steps) in [(2e-5, 5000), (1e-5, 10_000)] {
        let mut arc = AdaptiveRobustControl::new(TwoLinkArm, &g).unwrap();
        let run = simulate(
            &mut arc,
            &x0(),
            dt,
            steps,
            GAMMA,
            &arc_dissipation(k_xi),
            &arc_region,
        );
        out.push((run.v_xi[steps], run.beta_raw[steps]));
    }
    eprintln!("{out:?}");
    assert!((out[0].0 - out[1].0).abs() < 1e-3 * out[1].0);
}
