//! The per-step joint reference on a global clock (docs/model.md §3.2).
//!
//! - Planned step starts τ_k = (k − 1) T_s (k = 1, 2, …); step k's reference is
//!   q_d(t) = b_k(s), s = (t − τ_k)/T_s, q̇_d = b_k′(s)/T_s, q̈_d = b_k″(s)/T_s².
//! - The active step index advances **only at actual impacts** ([`Gait::on_impact`]). After an
//!   early impact the new step is evaluated at s < 0, after a late one the old step keeps
//!   running at s > 1 (polynomial extrapolation) inside [`PhaseRange`]; outside it sampling
//!   fails with [`GaitError::PhaseOutOfRange`].
//! - Coefficients α_{k,2..M}: the nominal step of [`NominalPlan`] for the stance side of step k
//!   (left as fitted, right as its exact mirror).
//! - Reset consistency, recomputed at each actual impact ending step k with the supplied
//!   estimate β̂ (floored for planning, below):
//!   α_{k+1,0} = Δ_q(α_{k,M}),
//!   α_{k+1,1} = α_{k+1,0} + (T_s/M) Δ_q̇(b_k(1), b_k′(1)/T_s; β̂),
//!   so that b_{k+1}(0) = Δ_q(b_k(1)) and b_{k+1}′(0)/T_s = Δ_q̇(b_k(1), b_k′(1)/T_s; β̂): the
//!   zero-error pre-impact state at the planned instant maps to zero post-impact error under the
//!   *estimated* planner impact map, Δ_z(τ_{k+1}, 0, β̂) = 0. (b_k(1) = α_{k,M} and
//!   b_k′(1) = M(α_{k,M} − α_{k,M−1}) do not depend on α_{k,0}, α_{k,1}, so the planned
//!   pre-impact state of every step is the nominal one.)
//! - Planning masses: each component of β̂ is floored at `mass_floor` (default 0.05 kg) before
//!   it enters Δ_q̇ (the impact map of a robot with a non-positive mass is meaningless, and β̂ can
//!   leave the physical range); every floor is recorded in the [`ImpactReport`].
//! - **Step 1** has no preceding impact: its α_{1,0}, α_{1,1} come from an *imagined step-0
//!   impact*, i.e. the same formulas applied to the nominal end state of a step on the other
//!   stance side, evaluated with the initial estimate β̂(0) ([`Gait::new`]).
//! - After every re-plan the checks of [`super::planner::check_step`] run on the new step
//!   (swing height ≥ 0 on (0, 1), lift-off ż_sw(0) ≥ 0, touchdown ż_sw(1) < 0, by forward
//!   kinematics of the joint reference); with `strict_checks` a violation is an error and the
//!   gait is left unchanged, otherwise it is recorded in the report.
//! - Touchdown guard: the swing foot starts on the ground (and the nominal lift-off is slow), so
//!   the guard should be armed only after the swing foot has clearly risen:
//!   [`Gait::guard_arm_time`] = T_k + `guard_arm_fraction`·T_s (counted from the actual step
//!   start), and [`Gait::swing_foot_reference`] gives the planned swing-foot position and velocity
//!   at any phase.

use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::bezier::{Bezier, PhaseRange};
use super::planner::{NominalPlan, PlanOptions, StepCheck, check_step, check_violations};
use super::task_space::NominalGaitSpec;
use super::{GaitError, PlanViolation, PlannerImpactMap, check_finite};
use crate::{Biped, BipedParams, NDOF, NPARAMS, Side};

/// Settings of the reference gait (flattened into a setup's `gait` section).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct GaitOptions {
    /// Nominal fit and plan-check settings.
    #[serde(flatten)]
    pub plan: PlanOptions,
    /// Allowed phase range for extrapolation, [min, max]. Default [−0.25, 1.25].
    #[schemars(with = "[f64; 2]")]
    pub phase_range: PhaseRange,
    /// Floor applied to each planning mass (kg, > 0). Default 0.05.
    pub mass_floor: f64,
    /// Fraction of T_s after the actual step start before the touchdown guard is armed
    /// (in [0, 1)). Default 0.2.
    pub guard_arm_fraction: f64,
    /// Whether a failed plan check at an impact is an error (default) or only recorded.
    pub strict_checks: bool,
}

impl Default for GaitOptions {
    fn default() -> Self {
        Self {
            plan: PlanOptions::default(),
            phase_range: PhaseRange::default(),
            mass_floor: 0.05,
            guard_arm_fraction: 0.2,
            strict_checks: true,
        }
    }
}

impl GaitOptions {
    /// Checks the phase range, the mass floor, the guard-arming fraction and the sizes of the
    /// fit and plan check (the rest of the plan settings are checked when the nominal step is
    /// planned).
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] naming the first offending setting.
    pub fn validate(&self) -> Result<(), GaitError> {
        self.phase_range.validate()?;
        self.plan.validate_sizes()?;
        if !(self.mass_floor.is_finite() && self.mass_floor > 0.0) {
            return Err(GaitError::InvalidSpec {
                what: "mass_floor",
                requirement: "positive and finite (kg)",
                value: self.mass_floor,
            });
        }
        if !(self.guard_arm_fraction >= 0.0 && self.guard_arm_fraction < 1.0) {
            return Err(GaitError::InvalidSpec {
                what: "guard_arm_fraction",
                requirement: "in [0, 1)",
                value: self.guard_arm_fraction,
            });
        }
        Ok(())
    }
}

/// What a re-plan at an impact (or the imagined step-0 impact) did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactReport {
    /// Index k of the step that starts (1 for the imagined step-0 impact).
    pub step: usize,
    /// Its stance side.
    pub side: Side,
    /// Actual start T_k (s).
    pub time: f64,
    /// Planned start τ_k = (k − 1) T_s (s).
    pub planned_time: f64,
    /// The supplied estimate β̂ = [m1, m2, mT] (kg).
    pub beta_hat: [f64; NPARAMS],
    /// The masses used for planning (β̂ floored at `mass_floor`, kg).
    pub planning_masses: [f64; NPARAMS],
    /// Which components were floored.
    pub mass_floored: [bool; NPARAMS],
    /// α_{k,0} (9, rad), new stance side coordinates.
    pub alpha0: [f64; NDOF],
    /// α_{k,1} (9, rad).
    pub alpha1: [f64; NDOF],
    /// Swing profile of the new step (forward kinematics of the joint reference).
    pub check: StepCheck,
    /// A failed plan check (only with `strict_checks = false`; otherwise it is an error).
    pub violation: Option<PlanViolation>,
}

/// The reference gait: the active step's Bezier polynomial on the global clock.
#[derive(Clone, Debug)]
pub struct Gait {
    plan: NominalPlan,
    options: GaitOptions,
    bipeds: [Biped; 2],
    step: usize,
    side: Side,
    step_start: f64,
    current: Bezier<NDOF>,
    last_report: ImpactReport,
    floored_replans: usize,
}

fn biped_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn as_array<'a>(what: &'static str, v: &'a mut [f64]) -> Result<&'a mut [f64; NDOF], GaitError> {
    let got = v.len();
    <&mut [f64; NDOF]>::try_from(v).map_err(|_| GaitError::Dimension {
        what,
        expected: NDOF,
        got,
    })
}

impl Gait {
    /// Fits the nominal plan for `params` and `spec` and starts step 1 (stance `first_side`,
    /// τ_1 = T_1 = 0) with α_{1,0}, α_{1,1} from an imagined step-0 impact evaluated with the
    /// initial estimate `beta_hat0` (kg) through `reset`.
    ///
    /// # Errors
    /// Invalid spec or options, IK failure, plan-check failure of the nominal step or (with
    /// `strict_checks`) of step 1, a failing planner impact map, non-finite β̂.
    pub fn new<R: PlannerImpactMap>(
        params: BipedParams,
        spec: NominalGaitSpec,
        options: GaitOptions,
        first_side: Side,
        beta_hat0: [f64; NPARAMS],
        reset: &mut R,
    ) -> Result<Self, GaitError> {
        options.validate()?;
        let plan = NominalPlan::new(params, spec, options.plan)?;
        let bipeds = [
            Biped::new(params, Side::Left)?,
            Biped::new(params, Side::Right)?,
        ];
        let previous = plan.bezier(first_side.other());
        let mut gait = Self {
            current: previous,
            plan,
            options,
            bipeds,
            step: 0,
            side: first_side.other(),
            step_start: 0.0,
            last_report: ImpactReport {
                step: 0,
                side: first_side.other(),
                time: 0.0,
                planned_time: 0.0,
                beta_hat: beta_hat0,
                planning_masses: beta_hat0,
                mass_floored: [false; NPARAMS],
                alpha0: [0.0; NDOF],
                alpha1: [0.0; NDOF],
                check: empty_check(),
                violation: None,
            },
            floored_replans: 0,
        };
        gait.replan(0.0, beta_hat0, reset)?;
        Ok(gait)
    }

    /// Re-plans at an impact ending the active step (stance `side`) at time `t` (s) with the
    /// current estimate `beta_hat` (kg): α_{k+1,0}, α_{k+1,1} as in the module doc, interior
    /// coefficients of the nominal step of the new stance side; then the step index advances,
    /// the stance side toggles and T_{k+1} = t.
    ///
    /// # Errors
    /// [`GaitError::SideMismatch`], [`GaitError::ImpactBeforeStepStart`], non-finite inputs, a
    /// failing planner impact map, and (with `strict_checks`) [`GaitError::PlanCheck`]; on error the gait
    /// is unchanged.
    pub fn on_impact<R: PlannerImpactMap>(
        &mut self,
        t: f64,
        side: Side,
        beta_hat: [f64; NPARAMS],
        reset: &mut R,
    ) -> Result<&ImpactReport, GaitError> {
        check_finite("impact time", &[t])?;
        if side != self.side {
            return Err(GaitError::SideMismatch {
                expected: self.side,
                got: side,
            });
        }
        if t < self.step_start {
            return Err(GaitError::ImpactBeforeStepStart {
                t,
                step_start: self.step_start,
            });
        }
        self.replan(t, beta_hat, reset)?;
        Ok(&self.last_report)
    }

    fn replan<R: PlannerImpactMap>(
        &mut self,
        t: f64,
        beta_hat: [f64; NPARAMS],
        reset: &mut R,
    ) -> Result<(), GaitError> {
        check_finite("beta_hat", &beta_hat)?;
        let floor = self.options.mass_floor;
        let mass_floored = beta_hat.map(|m| m < floor);
        let planning_masses = beta_hat.map(|m| m.max(floor));
        let period = self.plan.period();
        let m = self.current.degree();
        let mf = m as f64;
        // planned pre-impact state of the active step: b_k(1) = α_M, b_k'(1)/T = M(α_M − α_{M−1})/T
        let c = self.current.coefficients();
        let q_minus = c[m];
        let qd_minus: [f64; NDOF] = std::array::from_fn(|i| mf * (c[m][i] - c[m - 1][i]) / period);
        let alpha0 =
            reset
                .positions(self.side, &q_minus)
                .map_err(|e| GaitError::PlannerImpactMap {
                    stage: "positions",
                    source: Box::new(e),
                })?;
        check_finite("reset positions", &alpha0)?;
        let qd_plus = reset
            .velocities(self.side, planning_masses, &q_minus, &qd_minus)
            .map_err(|e| GaitError::PlannerImpactMap {
                stage: "velocities",
                source: Box::new(e),
            })?;
        check_finite("reset velocities", &qd_plus)?;
        let alpha1: [f64; NDOF] = std::array::from_fn(|i| alpha0[i] + period / mf * qd_plus[i]);
        let new_side = self.side.other();
        let mut next = self.plan.bezier(new_side);
        next.set(0, alpha0);
        next.set(1, alpha1);
        let check = check_step(
            &mut self.bipeds[biped_index(new_side)],
            &next,
            period,
            self.options.plan.check_samples,
        )?;
        let violation = check_violations(&check, self.options.plan.min_swing_height);
        let step = self.step + 1;
        if let (true, Some(violation)) = (self.options.strict_checks, violation) {
            return Err(GaitError::PlanCheck { step, violation });
        }
        self.step = step;
        self.side = new_side;
        self.step_start = t;
        self.current = next;
        if mass_floored.iter().any(|&f| f) {
            self.floored_replans += 1;
        }
        self.last_report = ImpactReport {
            step,
            side: new_side,
            time: t,
            planned_time: self.planned_step_start(),
            beta_hat,
            planning_masses,
            mass_floored,
            alpha0,
            alpha1,
            check,
            violation,
        };
        Ok(())
    }

    /// q_d, q̇_d, q̈_d at global time `t` (s) into the caller's buffers (9 each: rad, rad/s,
    /// rad/s²; q order, active stance side coordinates); returns the phase s. Allocation-free.
    ///
    /// # Errors
    /// [`GaitError::Dimension`] for a buffer that is not of length 9, non-finite t,
    /// [`GaitError::PhaseOutOfRange`].
    pub fn sample(
        &self,
        t: f64,
        q_d: &mut [f64],
        qd_d: &mut [f64],
        qdd_d: &mut [f64],
    ) -> Result<f64, GaitError> {
        check_finite("t", &[t])?;
        let s = self.phase(t);
        self.sample_phase(s, q_d, qd_d, qdd_d)?;
        Ok(s)
    }

    /// As [`Gait::sample`] at phase `s` of the active step.
    ///
    /// # Errors
    /// As [`Gait::sample`].
    pub fn sample_phase(
        &self,
        s: f64,
        q_d: &mut [f64],
        qd_d: &mut [f64],
        qdd_d: &mut [f64],
    ) -> Result<(), GaitError> {
        if !self.options.phase_range.contains(s) {
            return Err(GaitError::PhaseOutOfRange {
                step: self.step,
                s,
                min: self.options.phase_range.min,
                max: self.options.phase_range.max,
            });
        }
        let q = as_array("q_d", q_d)?;
        let qd = as_array("qd_d", qd_d)?;
        let qdd = as_array("qdd_d", qdd_d)?;
        self.current.eval_time(s, self.plan.period(), q, qd, qdd);
        Ok(())
    }

    /// The phase s = (t − τ_k)/T_s of the active step k at time `t` (s); not range-checked.
    #[must_use]
    pub fn phase(&self, t: f64) -> f64 {
        (t - self.planned_step_start()) / self.plan.period()
    }

    /// The active step index k (1-based).
    #[must_use]
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// The active step's stance side.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// τ_k = (k − 1) T_s (s).
    #[must_use]
    pub fn planned_step_start(&self) -> f64 {
        (self.step.saturating_sub(1)) as f64 * self.plan.period()
    }

    /// T_k, the actual start (impact time) of the active step (s); 0 for step 1.
    #[must_use]
    pub fn actual_step_start(&self) -> f64 {
        self.step_start
    }

    /// T_k + guard_arm_fraction·T_s: arm the touchdown guard only after this time (s).
    #[must_use]
    pub fn guard_arm_time(&self) -> f64 {
        self.step_start + self.options.guard_arm_fraction * self.plan.period()
    }

    /// The step period T_s (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.plan.period()
    }

    /// The active step's Bezier polynomial.
    #[must_use]
    pub fn bezier(&self) -> &Bezier<NDOF> {
        &self.current
    }

    /// The active step's coefficients α_{k,0..M} (each 9, rad).
    #[must_use]
    pub fn coefficients(&self) -> &[[f64; NDOF]] {
        self.current.coefficients()
    }

    /// The nominal plan.
    #[must_use]
    pub fn plan(&self) -> &NominalPlan {
        &self.plan
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> &GaitOptions {
        &self.options
    }

    /// The report of the last re-plan (the imagined step-0 impact right after construction).
    #[must_use]
    pub fn last_report(&self) -> &ImpactReport {
        &self.last_report
    }

    /// How many re-plans (including the imagined step-0 impact) floored at least one mass.
    #[must_use]
    pub fn floored_replans(&self) -> usize {
        self.floored_replans
    }

    /// The planned swing-foot position (m) and velocity (m/s), world frame of the active step,
    /// at phase `s`, by forward kinematics of the joint reference. The z component of the
    /// position is the planned swing height.
    ///
    /// # Errors
    /// [`GaitError::PhaseOutOfRange`].
    pub fn swing_foot_reference(
        &mut self,
        s: f64,
    ) -> Result<(Vector3<f64>, Vector3<f64>), GaitError> {
        let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        self.sample_phase(s, &mut q, &mut qd, &mut qdd)?;
        let b = &mut self.bipeds[biped_index(self.side)];
        Ok((b.swing_foot_position(&q)?, b.swing_foot_velocity(&q, &qd)?))
    }
}

fn empty_check() -> StepCheck {
    StepCheck {
        min_height: 0.0,
        min_height_phase: 0.0,
        max_height: 0.0,
        max_height_phase: 0.0,
        liftoff_velocity: Vector3::zeros(),
        touchdown_velocity: Vector3::zeros(),
        touchdown_position: Vector3::zeros(),
    }
}
