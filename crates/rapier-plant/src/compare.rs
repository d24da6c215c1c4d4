//! Torque-history comparison: the rapier plant against biped-dyn's own integration of the same
//! tree (`Biped::forward_dynamics_into`, classic RK4 at a small fixed step).
//!
//! A torque law is `FnMut(t, q, q̇) -> τ`: a pure history ignores the state ([`TorqueHistory`]),
//! a feedback term (e.g. gravity compensation with biped-dyn's G(q)) reads it. rapier applies
//! τ(t_k, x_k) held over each step (zero-order hold, as a digital controller would); the
//! reference evaluates the law at every RK4 stage (continuous time).

use biped_dyn::integrator::{OdeSystem, Rk4};
use biped_dyn::{Biped, BipedParams, NDOF, Side};

use crate::{PlantError, PlantOptions, RapierPlant};

/// A torque law τ(t, q, q̇) in arcbiped's joint order.
pub type TorqueLaw<'a> = dyn FnMut(f64, &[f64; NDOF], &[f64; NDOF]) -> [f64; NDOF] + 'a;

/// A sampled torque history with linear interpolation (held constant outside its span).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueHistory {
    /// Sample times (s), strictly increasing.
    pub t: Vec<f64>,
    /// Torques at those times (N·m).
    pub tau: Vec<[f64; NDOF]>,
}

impl TorqueHistory {
    /// A history from samples.
    ///
    /// # Errors
    /// Empty, mismatched, unsorted or non-finite samples.
    pub fn new(t: Vec<f64>, tau: Vec<[f64; NDOF]>) -> Result<Self, PlantError> {
        if t.is_empty() || t.len() != tau.len() {
            return Err(PlantError::InvalidHistory("empty or length mismatch"));
        }
        if !t.windows(2).all(|w| w[1] > w[0]) {
            return Err(PlantError::InvalidHistory("times not strictly increasing"));
        }
        if !t.iter().all(|v| v.is_finite()) || !tau.iter().flatten().all(|v| v.is_finite()) {
            return Err(PlantError::InvalidHistory("non-finite sample"));
        }
        Ok(Self { t, tau })
    }

    /// τ(t) by linear interpolation.
    #[must_use]
    pub fn at(&self, t: f64) -> [f64; NDOF] {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.tau[0];
        }
        if t >= self.t[n - 1] {
            return self.tau[n - 1];
        }
        let k = self.t.partition_point(|&s| s <= t) - 1;
        let w = (t - self.t[k]) / (self.t[k + 1] - self.t[k]);
        std::array::from_fn(|i| (1.0 - w) * self.tau[k][i] + w * self.tau[k + 1][i])
    }

    /// The span [t_first, t_last] (s).
    #[must_use]
    pub fn span(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }
}

/// Samples of a run at equally spaced times k·period, k = 0..=n.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The sample period (s).
    pub period: f64,
    /// q at each sample.
    pub q: Vec<[f64; NDOF]>,
    /// q̇ at each sample.
    pub qd: Vec<[f64; NDOF]>,
}

impl Trajectory {
    /// max over the common samples and joints of |q_self − q_other| and |q̇_self − q̇_other|
    /// (rad, rad/s). `other.period` must divide `self.period` (the finer trajectory is
    /// sub-sampled).
    ///
    /// # Errors
    /// Periods that are not integer multiples.
    pub fn max_gap(&self, other: &Trajectory) -> Result<Gap, PlantError> {
        let ratio = self.period / other.period;
        let stride = ratio.round();
        if !(stride >= 1.0 && (ratio - stride).abs() < 1e-9) {
            return Err(PlantError::InvalidOption {
                name: "period ratio",
                value: ratio,
            });
        }
        let stride = stride as usize;
        let mut gap = Gap::default();
        for (k, (q, qd)) in self.q.iter().zip(&self.qd).enumerate() {
            let j = k * stride;
            if j >= other.q.len() {
                break;
            }
            for i in 0..NDOF {
                let e = (q[i] - other.q[j][i]).abs();
                if e > gap.q {
                    gap.q = e;
                    gap.q_joint = i;
                    gap.q_time = k as f64 * self.period;
                }
                gap.q_per_joint[i] = gap.q_per_joint[i].max(e);
                gap.qd = gap.qd.max((qd[i] - other.qd[j][i]).abs());
            }
            gap.compared = k + 1;
        }
        Ok(gap)
    }
}

/// The largest differences between two trajectories.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gap {
    /// max |Δq| (rad).
    pub q: f64,
    /// The joint where it occurs (0-based).
    pub q_joint: usize,
    /// The time where it occurs (s).
    pub q_time: f64,
    /// max |Δq_i| per joint (rad).
    pub q_per_joint: [f64; NDOF],
    /// max |Δq̇| (rad/s).
    pub qd: f64,
    /// Number of samples compared.
    pub compared: usize,
}

/// How the reference sees the torque law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hold {
    /// τ(t_k, x_k) held over each sample interval [t_k, t_k + period), exactly the input the
    /// rapier plant receives: the gap is then rapier's integration error alone.
    ZeroOrder,
    /// τ(t, x) evaluated at every RK4 stage (continuous time): the gap also contains the
    /// zero-order-hold error of rapier's input, O(dt) too.
    Continuous,
}

struct ClosedLoop<'a, 'b> {
    biped: Biped,
    law: &'a mut TorqueLaw<'b>,
    held: Option<[f64; NDOF]>,
}

impl OdeSystem for ClosedLoop<'_, '_> {
    type Error = arc_core::DynamicsError;

    fn dim(&self) -> usize {
        2 * NDOF
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Self::Error> {
        let q: [f64; NDOF] = std::array::from_fn(|i| x[i]);
        let qd: [f64; NDOF] = std::array::from_fn(|i| x[NDOF + i]);
        let tau = match self.held {
            Some(tau) => tau,
            None => (self.law)(t, &q, &qd),
        };
        dx[..NDOF].copy_from_slice(&qd);
        self.biped
            .forward_dynamics_into(&q, &qd, &tau, &mut dx[NDOF..])
    }
}

/// biped-dyn's integration of the closed loop: RK4 with step `h`, sampled every `period`
/// (an integer multiple of `h`) over `horizon`, the law seen through `hold`.
///
/// # Errors
/// Invalid parameters or steps, or a failing right-hand side.
#[allow(
    clippy::too_many_arguments,
    reason = "robot, side, initial state, horizon, sampling, step and law of one run"
)]
pub fn reference_trajectory(
    params: BipedParams,
    side: Side,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    period: f64,
    h: f64,
    hold: Hold,
    law: &mut TorqueLaw<'_>,
) -> Result<Trajectory, PlantError> {
    let stride = steps_per(period, h)?;
    let samples = steps_per_horizon(horizon, period)?;
    let mut sys = ClosedLoop {
        biped: Biped::new(params, side)?,
        law,
        held: None,
    };
    let mut rk4 = Rk4::new(2 * NDOF);
    let mut x: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let mut traj = Trajectory {
        period,
        q: vec![*q0],
        qd: vec![*qd0],
    };
    let mut step = 0_usize;
    for k in 0..samples {
        if hold == Hold::ZeroOrder {
            let q: [f64; NDOF] = std::array::from_fn(|i| x[i]);
            let qd: [f64; NDOF] = std::array::from_fn(|i| x[NDOF + i]);
            sys.held = Some((sys.law)(k as f64 * period, &q, &qd));
        }
        for _ in 0..stride {
            let t = step as f64 * h;
            rk4.step(&mut sys, t, h, &mut x)
                .map_err(|e| PlantError::Reference(e.to_string()))?;
            step += 1;
        }
        traj.q.push(std::array::from_fn(|i| x[i]));
        traj.qd.push(std::array::from_fn(|i| x[NDOF + i]));
    }
    Ok(traj)
}

/// The rapier plant's run from (q0, q̇0) over `horizon` with its own step.
///
/// # Errors
/// Bad inputs or a non-finite state.
pub fn rapier_trajectory(
    plant: &mut RapierPlant,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    law: &mut TorqueLaw<'_>,
) -> Result<Trajectory, PlantError> {
    let dt = plant.dt();
    let steps = steps_per_horizon(horizon, dt)?;
    plant.set_state(q0, qd0)?;
    let mut traj = Trajectory {
        period: dt,
        q: vec![*q0],
        qd: vec![*qd0],
    };
    let (mut q, mut qd) = (*q0, *qd0);
    for k in 0..steps {
        let tau = law(k as f64 * dt, &q, &qd);
        plant.step(&tau)?;
        (q, qd) = plant.state();
        traj.q.push(q);
        traj.qd.push(qd);
    }
    Ok(traj)
}

/// One comparison: the rapier plant (step `dt`, `options`) against biped-dyn's RK4 (step
/// `h_ref`, which must divide `dt`, the law seen through `hold`) under the same law, from
/// (q0, q̇0) over `horizon`.
/// Returns the gap (max |q_rapier − q_ref| over the samples k·dt, and the same for q̇).
///
/// # Errors
/// Bad inputs, or a failure of either run.
#[allow(
    clippy::too_many_arguments,
    reason = "robot, side, options, initial state, horizon, both steps and the law"
)]
pub fn compare_with_reference(
    params: BipedParams,
    side: Side,
    options: PlantOptions,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    dt: f64,
    h_ref: f64,
    hold: Hold,
    law: &mut TorqueLaw<'_>,
) -> Result<Gap, PlantError> {
    let reference = reference_trajectory(params, side, q0, qd0, horizon, dt, h_ref, hold, law)?;
    let mut plant = RapierPlant::with_options(params, side, dt, options)?;
    let rapier = rapier_trajectory(&mut plant, q0, qd0, horizon, law)?;
    rapier.max_gap(&reference)
}

fn steps_per(outer: f64, inner: f64) -> Result<usize, PlantError> {
    let ratio = outer / inner;
    let n = ratio.round();
    if inner > 0.0 && n >= 1.0 && (ratio - n).abs() < 1e-9 {
        Ok(n as usize)
    } else {
        Err(PlantError::InvalidOption {
            name: "step ratio (must be an integer)",
            value: ratio,
        })
    }
}

fn steps_per_horizon(horizon: f64, step: f64) -> Result<usize, PlantError> {
    if !(horizon.is_finite() && horizon >= 0.0 && step.is_finite() && step > 0.0) {
        return Err(PlantError::InvalidOption {
            name: "horizon",
            value: horizon,
        });
    }
    Ok((horizon / step + 1e-9).floor() as usize)
}

/// biped-dyn's dynamics stepped by rapier's own scheme: symplectic (semi-implicit) Euler,
/// v⁺ = v + dt M⁻¹(τ − C v − G), q⁺ = q + dt v⁺, with the law sampled at the start of each
/// step. The same discretisation as the rapier plant (up to its semi-implicit Coriolis term), so
/// the gap to it isolates the model (M, C, G, torque mapping) from the integrator.
///
/// # Errors
/// Bad inputs or a failing dynamics evaluation.
pub fn symplectic_euler_trajectory(
    params: BipedParams,
    side: Side,
    q0: &[f64; NDOF],
    qd0: &[f64; NDOF],
    horizon: f64,
    dt: f64,
    law: &mut TorqueLaw<'_>,
) -> Result<Trajectory, PlantError> {
    let steps = steps_per_horizon(horizon, dt)?;
    let mut biped = Biped::new(params, side)?;
    let (mut q, mut qd) = (*q0, *qd0);
    let mut traj = Trajectory {
        period: dt,
        q: vec![q],
        qd: vec![qd],
    };
    let mut qdd = [0.0; NDOF];
    for k in 0..steps {
        let tau = law(k as f64 * dt, &q, &qd);
        biped.forward_dynamics_into(&q, &qd, &tau, &mut qdd)?;
        for i in 0..NDOF {
            qd[i] += dt * qdd[i];
            q[i] += dt * qd[i];
        }
        traj.q.push(q);
        traj.qd.push(qd);
    }
    Ok(traj)
}
