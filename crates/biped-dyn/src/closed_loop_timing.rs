//! The closed loop's right-hand side (simulation/closed_loop.rs: gait reference, ARC law,
//! plant forward dynamics) on one fixed set of states of the paper's ARC setup, so the criterion
//! bench, the timing example and callgrind measure exactly the same work.
//!
//! The states lie in the first step of `Setup::paper(Arc)`: phase s in [0.15, 0.95], joint
//! errors up to ±0.2 rad and ±0.5 rad/s about the reference, the compensator state reset so that
//! ξ = 0 and then offset by up to ±0.3 (so the boundary layer, the transition and the switching
//! region of eq. (12) all occur), and β̂ inside the box.

use arc_core::control::{Controller, ReferenceSample};

use crate::NDOF;
use crate::gait::Gait;
use crate::integrator::OdeSystem;
use crate::simulation::{ClosedLoop, ControllerCase, Plant, Setup, SetupError};

/// One fixed evaluation point: time t (s) and state x = [q (9); q̇ (9); x_ctrl].
#[derive(Clone, Debug)]
pub struct RhsPoint {
    /// Global time t (s).
    pub t: f64,
    /// The closed-loop state (18 + controller state).
    pub x: Vec<f64>,
}

/// The paper's ARC closed loop and its fixed evaluation points.
pub struct PaperClosedLoop {
    plant: Plant,
    controller: Box<dyn Controller>,
    gait: Gait,
    points: Vec<RhsPoint>,
}

impl PaperClosedLoop {
    /// The paper's ARC setup at its first step with `count` deterministic states (a fixed
    /// linear congruential sequence, so every run and every tool uses the same inputs).
    ///
    /// # Errors
    /// The paper setup could not be built, or the controller reset failed.
    pub fn new(count: usize) -> Result<Self, SetupError> {
        let setup = Setup::paper(ControllerCase::Arc);
        let plant = setup.build_plant()?;
        let mut controller = setup.build_controller()?;
        let gait = setup.build_gait()?;
        let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let m = controller.state_len();
        let mut points = Vec::with_capacity(count);
        let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        for _ in 0..count {
            let s = 0.55 + 0.4 * next();
            let t = gait.planned_step_start() + s * gait.period();
            gait.sample(t, &mut q_d, &mut qd_d, &mut qdd_d)?;
            let mut x = vec![0.0; 2 * NDOF + m];
            for i in 0..NDOF {
                x[i] = q_d[i] + 0.2 * next();
                x[NDOF + i] = qd_d[i] + 0.5 * next();
            }
            let (q, rest) = x.split_at_mut(NDOF);
            let (qd, xc) = rest.split_at_mut(NDOF);
            controller.initial_state(xc);
            let reference = ReferenceSample {
                q: &q_d,
                qd: &qd_d,
                qdd: &qdd_d,
            };
            controller.reset_at_step_start(t, q, qd, &reference, xc)?;
            for v in &mut xc[..NDOF] {
                *v += 0.3 * next();
            }
            for v in &mut xc[NDOF..] {
                *v *= 1.0 + 0.2 * next();
            }
            points.push(RhsPoint { t, x });
        }
        Ok(Self {
            plant,
            controller,
            gait,
            points,
        })
    }

    /// The fixed evaluation points.
    #[must_use]
    pub fn points(&self) -> &[RhsPoint] {
        &self.points
    }

    /// Evaluates the right-hand side `calls` times, cycling through the points; returns the
    /// sum of every derivative's entries so the optimiser cannot drop the work.
    ///
    /// # Errors
    /// An evaluation failed (never for the points of [`Self::new`]).
    pub fn evaluate(&mut self, calls: usize) -> Result<f64, crate::simulation::ClosedLoopError> {
        let mut cl = ClosedLoop::new(&mut self.plant, self.controller.as_mut(), &self.gait);
        let mut dx = vec![0.0; cl.state_len()];
        let mut acc = 0.0;
        for k in 0..calls {
            let p = &self.points[k % self.points.len()];
            cl.rhs(p.t, std::hint::black_box(&p.x), &mut dx)?;
            acc += dx.iter().sum::<f64>();
        }
        Ok(acc)
    }

    /// The right-hand side at every point, concatenated (for comparing implementations).
    ///
    /// # Errors
    /// An evaluation failed.
    pub fn derivatives(&mut self) -> Result<Vec<f64>, crate::simulation::ClosedLoopError> {
        let mut cl = ClosedLoop::new(&mut self.plant, self.controller.as_mut(), &self.gait);
        let mut out = Vec::new();
        let mut dx = vec![0.0; cl.state_len()];
        for p in &self.points {
            cl.rhs(p.t, &p.x, &mut dx)?;
            out.extend_from_slice(&dx);
        }
        Ok(out)
    }
}
