//! The nominal joint-space step and the plan-time checks (docs/model.md §3.2).
//!
//! # Fit
//! The nominal left-stance task step ([`NominalTaskGait`]) is solved by IK at N phases
//! s_j = j/(N − 1) (warm-started along the step), giving q(s_j), and the phase rates q′(0),
//! q′(1) from J q′ = task rate. The degree-M Bezier (M ≥ 4) has
//! - α_0 = q(0), α_1 = α_0 + q′(0)/M: the nominal start (a placeholder: both are replaced at
//!   every actual impact by the reset-consistent values, see [`super::reference`]);
//! - α_M = q(1) (IK of the final pose) and α_{M−1} = α_M − q′(1)/M, so the planned pre-impact
//!   state (b(1), b′(1)/T_s) is exactly the IK state of the task-space touchdown (zero horizontal
//!   swing speed, vertical speed v_td);
//! - α_2..α_{M−2}: linear least squares Σ_j ‖b(s_j) − q(s_j)‖² with the other coefficients fixed
//!   (nalgebra SVD; one design matrix for all nine joints).
//!
//! The right-stance step is the exact mirror: α^R_i = D α^L_i.
//!
//! # Checks ([`check_step`])
//! On the joint reference itself, by forward kinematics of b(s) (not of the task spline): the
//! desired swing height z_sw(b(s)) ≥ min_height on (0, 1) (sampled), the lift-off speed
//! ż_sw(0) ≥ 0, and the touchdown speed ż_sw(1) < 0. IK convergence (residual ≤ tolerance) and
//! the Jacobian's conditioning are checked by every IK solve.

use arc_core::singular_values::SVD_ITERATIONS_PER_DIMENSION;
use nalgebra::{DMatrix, SVD, Vector3};

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::bezier::{Bezier, bernstein};
use super::inverse_kinematics::{IkOptions, InverseKinematics};
use super::task_space::{NominalGaitSpec, NominalTaskGait};
use super::{GaitError, PlanViolation, check_finite};
use crate::{Biped, BipedParams, NDOF, Side, mirror};

/// Settings of the nominal fit and the plan checks (flattened into a setup's `gait` section;
/// the IK's Newton settings are not part of a setup).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlanOptions {
    /// Bezier degree M, in [4, 20]. Default 6 (docs/model.md §3.2).
    #[serde(rename = "bezier_degree")]
    pub degree: usize,
    /// Number N of IK samples of the nominal step, s_j = j/(N − 1), in [M + 1, 10000].
    /// Default 41.
    pub fit_samples: usize,
    /// Newton settings of the IK.
    #[serde(skip)]
    pub ik: IkOptions,
    /// Number of phase samples of the swing-height check on (0, 1), in [1, 100000]. Default
    /// 400.
    pub check_samples: usize,
    /// Smallest admissible desired swing height inside the step (m). Default 0.
    pub min_swing_height: f64,
}

/// Largest Bezier degree (`bezier_degree`): beyond it the fit is ill-conditioned and slow.
pub const MAX_BEZIER_DEGREE: usize = 20;
/// Most IK samples of the nominal step (`fit_samples`).
pub const MAX_FIT_SAMPLES: usize = 10_000;
/// Most phase samples of the swing-height check (`check_samples`).
pub const MAX_CHECK_SAMPLES: usize = 100_000;

impl PlanOptions {
    /// Checks the sizes before anything is allocated: degree in [4, 20], fit samples in
    /// [degree + 1, 10000], check samples in [1, 100000].
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] naming the first size out of range.
    pub fn validate_sizes(&self) -> Result<(), GaitError> {
        let bad = |what, requirement, value: usize| {
            Err(GaitError::InvalidSpec {
                what,
                requirement,
                value: value as f64,
            })
        };
        if !(4..=MAX_BEZIER_DEGREE).contains(&self.degree) {
            return bad("bezier_degree", "an integer in [4, 20]", self.degree);
        }
        if !(self.degree + 1..=MAX_FIT_SAMPLES).contains(&self.fit_samples) {
            return bad(
                "fit_samples",
                "an integer in [bezier_degree + 1, 10000]",
                self.fit_samples,
            );
        }
        if !(1..=MAX_CHECK_SAMPLES).contains(&self.check_samples) {
            return bad(
                "check_samples",
                "an integer in [1, 100000]",
                self.check_samples,
            );
        }
        Ok(())
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            degree: 6,
            fit_samples: 41,
            ik: IkOptions::default(),
            check_samples: 400,
            min_swing_height: 0.0,
        }
    }
}

/// The swing-foot profile of one planned step, by forward kinematics of the joint reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCheck {
    /// Smallest desired swing height on the interior samples (m) and its phase.
    pub min_height: f64,
    /// Phase of `min_height`.
    pub min_height_phase: f64,
    /// Largest desired swing height (m) and its phase.
    pub max_height: f64,
    /// Phase of `max_height`.
    pub max_height_phase: f64,
    /// Desired swing-foot velocity at s = 0 (world, m/s).
    pub liftoff_velocity: Vector3<f64>,
    /// Desired swing-foot velocity at s = 1 (world, m/s).
    pub touchdown_velocity: Vector3<f64>,
    /// Desired swing-foot position at s = 1 (world, m).
    pub touchdown_position: Vector3<f64>,
}

/// Measured quantities of the nominal plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanStats {
    /// Largest final IK residual over the samples (‖r‖_∞, m / rad).
    pub max_ik_residual: f64,
    /// Most Newton iterations of one (warm-started) sample.
    pub max_ik_iterations: usize,
    /// Smallest task-Jacobian singular value over the samples.
    pub min_singular_value: f64,
    /// Largest |b(s_j) − q_IK(s_j)| over samples and joints (rad): the least-squares fit error.
    pub max_fit_error: f64,
    /// Largest task-space position error of the joint reference, max over the samples of
    /// ‖FK(b(s_j)) − task(s_j)‖ for pelvis and swing tip (m).
    pub max_task_position_error: f64,
    /// Per-joint minimum of b(s) over the step (9, rad), left stance.
    pub joint_min: [f64; NDOF],
    /// Per-joint maximum of b(s) over the step (9, rad), left stance.
    pub joint_max: [f64; NDOF],
    /// Largest |q̇_d| per joint over the step (9, rad/s), left stance.
    pub joint_rate_max: [f64; NDOF],
    /// The swing profile of the nominal step.
    pub check: StepCheck,
}

/// The fitted nominal step (left stance; right stance by the mirror map).
#[derive(Clone, Debug, PartialEq)]
pub struct NominalPlan {
    task: NominalTaskGait,
    options: PlanOptions,
    left: Bezier<NDOF>,
    samples: Vec<(f64, [f64; NDOF])>,
    stats: PlanStats,
}

fn invalid(what: &'static str, requirement: &'static str, value: f64) -> GaitError {
    GaitError::InvalidSpec {
        what,
        requirement,
        value,
    }
}

impl NominalPlan {
    /// Validates the spec and options, solves the IK along the nominal left step and fits the
    /// Bezier coefficients.
    ///
    /// # Errors
    /// [`GaitError::InvalidSpec`] for bad settings, [`GaitError::Ik`] when a sample pose is not
    /// reachable or the IK fails, plan-check errors for the nominal
    /// step ([`GaitError::PlanCheck`]: swing height, touchdown speed).
    pub fn new(
        params: BipedParams,
        spec: NominalGaitSpec,
        options: PlanOptions,
    ) -> Result<Self, GaitError> {
        let task = NominalTaskGait::new(spec, &params)?;
        let m = options.degree;
        if m < 4 {
            return Err(invalid("degree", ">= 4", m as f64));
        }
        let n = options.fit_samples;
        if n < m + 1 {
            return Err(invalid("fit_samples", ">= degree + 1", n as f64));
        }
        if options.check_samples < 2 {
            return Err(invalid(
                "check_samples",
                ">= 2",
                options.check_samples as f64,
            ));
        }
        if !options.min_swing_height.is_finite() {
            return Err(invalid(
                "min_swing_height",
                "finite (m)",
                options.min_swing_height,
            ));
        }
        let mut ik = InverseKinematics::new(params, options.ik)
            .map_err(|source| GaitError::Ik { s: 0.0, source })?;
        let side = Side::Left;

        // IK samples along the step, warm-started
        let mut samples = Vec::with_capacity(n);
        let mut guess = InverseKinematics::default_guess();
        let (mut max_res, mut max_it, mut min_sigma) = (0.0_f64, 0_usize, f64::INFINITY);
        for j in 0..n {
            let s = j as f64 / (n - 1) as f64;
            let sol = ik
                .solve(side, &task.pose(side, s), &guess)
                .map_err(|source| GaitError::Ik { s, source })?;
            max_res = max_res.max(sol.residual);
            max_it = max_it.max(sol.iterations);
            min_sigma = min_sigma.min(sol.min_singular_value);
            guess = sol.q;
            samples.push((s, sol.q));
        }
        let (q0, q1) = (samples[0].1, samples[n - 1].1);
        let rate0 = ik
            .joint_rate(side, &q0, &task.pose(side, 0.0), &task.rate(side, 0.0))
            .map_err(|source| GaitError::Ik { s: 0.0, source })?;
        let rate1 = ik
            .joint_rate(side, &q1, &task.pose(side, 1.0), &task.rate(side, 1.0))
            .map_err(|source| GaitError::Ik { s: 1.0, source })?;

        // fixed coefficients
        let mf = m as f64;
        let mut coeffs = vec![[0.0; NDOF]; m + 1];
        coeffs[0] = q0;
        coeffs[1] = std::array::from_fn(|i| q0[i] + rate0[i] / mf);
        coeffs[m] = q1;
        coeffs[m - 1] = std::array::from_fn(|i| q1[i] - rate1[i] / mf);
        let fixed = [0, 1, m - 1, m];

        // least squares for α_2..α_{M−2}
        let free: Vec<usize> = (2..=m - 2).collect();
        let mut a = DMatrix::zeros(n, free.len());
        let mut rhs = DMatrix::zeros(n, NDOF);
        for (j, (s, q)) in samples.iter().enumerate() {
            for (c, &i) in free.iter().enumerate() {
                a[(j, c)] = bernstein(m, i, *s);
            }
            for k in 0..NDOF {
                let known: f64 = fixed
                    .iter()
                    .map(|&i| bernstein(m, i, *s) * coeffs[i][k])
                    .sum();
                rhs[(j, k)] = q[k] - known;
            }
        }
        let limit = SVD_ITERATIONS_PER_DIMENSION * n.max(free.len());
        let x = SVD::try_new(a, true, true, f64::EPSILON, limit)
            .ok_or_else(|| invalid("least-squares fit", "converged SVD", n as f64))?
            .solve(&rhs, 1e-14)
            .map_err(|_| invalid("least-squares fit", "solvable", n as f64))?;
        for (c, &i) in free.iter().enumerate() {
            coeffs[i] = std::array::from_fn(|k| x[(c, k)]);
        }
        let left = Bezier::new(coeffs)?;

        // measured quantities
        let mut max_fit = 0.0_f64;
        let mut max_task = 0.0_f64;
        for (s, q) in &samples {
            let b = left.value(*s);
            for k in 0..NDOF {
                max_fit = max_fit.max((b[k] - q[k]).abs());
            }
            let pose = ik
                .forward(side, &b)
                .map_err(|source| GaitError::Ik { s: *s, source })?;
            let target = task.pose(side, *s);
            max_task = max_task
                .max((pose.pelvis - target.pelvis).norm())
                .max((pose.swing_tip - target.swing_tip).norm());
        }
        let period = spec.step_period;
        let (mut jmin, mut jmax, mut rmax) = (
            [f64::INFINITY; NDOF],
            [f64::NEG_INFINITY; NDOF],
            [0.0; NDOF],
        );
        let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
        let dense = options.check_samples;
        for j in 0..=dense {
            left.eval_time(j as f64 / dense as f64, period, &mut q, &mut qd, &mut qdd);
            for k in 0..NDOF {
                jmin[k] = jmin[k].min(q[k]);
                jmax[k] = jmax[k].max(q[k]);
                rmax[k] = f64::max(rmax[k], qd[k].abs());
            }
        }
        let mut biped = Biped::new(params, side)?;
        let check = check_step(&mut biped, &left, period, dense)?;
        // the nominal α_0, α_1 are placeholders (replaced at every impact), so only the height
        // and touchdown checks apply to the nominal step
        if let Some(violation) = height_and_touchdown(&check, options.min_swing_height) {
            return Err(GaitError::PlanCheck { step: 0, violation });
        }
        let stats = PlanStats {
            max_ik_residual: max_res,
            max_ik_iterations: max_it,
            min_singular_value: min_sigma,
            max_fit_error: max_fit,
            max_task_position_error: max_task,
            joint_min: jmin,
            joint_max: jmax,
            joint_rate_max: rmax,
            check,
        };
        Ok(Self {
            task,
            options,
            left,
            samples,
            stats,
        })
    }

    /// The nominal step's Bezier polynomial for stance side `side` (left as fitted, right as
    /// its exact mirror D α_i).
    #[must_use]
    pub fn bezier(&self, side: Side) -> Bezier<NDOF> {
        match side {
            Side::Left => self.left.clone(),
            Side::Right => {
                let mut b = self.left.clone();
                for i in 0..=b.degree() {
                    b.set(i, mirror(&self.left.coefficients()[i]));
                }
                b
            }
        }
    }

    /// The task-space gait the plan was fitted to.
    #[must_use]
    pub fn task(&self) -> &NominalTaskGait {
        &self.task
    }

    /// The options used.
    #[must_use]
    pub fn options(&self) -> &PlanOptions {
        &self.options
    }

    /// The IK samples (s_j, q(s_j)) of the left step (rad).
    #[must_use]
    pub fn ik_samples(&self) -> &[(f64, [f64; NDOF])] {
        &self.samples
    }

    /// Measured quantities of the plan.
    #[must_use]
    pub fn stats(&self) -> &PlanStats {
        &self.stats
    }

    /// T_s (s).
    #[must_use]
    pub fn period(&self) -> f64 {
        self.task.spec().step_period
    }
}

/// The swing-foot profile of the joint reference `bezier` (period `period`, s) for the stance
/// side of `biped`, by forward kinematics at `samples` + 1 evenly spaced phases in [0, 1]
/// (extremes over the interior ones).
///
/// # Errors
/// [`GaitError::Dynamics`] for a non-finite reference.
pub fn check_step(
    biped: &mut Biped,
    bezier: &Bezier<NDOF>,
    period: f64,
    samples: usize,
) -> Result<StepCheck, GaitError> {
    let (mut q, mut qd, mut qdd) = ([0.0; NDOF], [0.0; NDOF], [0.0; NDOF]);
    let (mut min_h, mut min_s, mut max_h, mut max_s) = (f64::INFINITY, 0.0, f64::NEG_INFINITY, 0.0);
    let samples = samples.max(2);
    for j in 1..samples {
        let s = j as f64 / samples as f64;
        let z = biped.swing_foot_position(&bezier.value(s))?.z;
        if z < min_h {
            (min_h, min_s) = (z, s);
        }
        if z > max_h {
            (max_h, max_s) = (z, s);
        }
    }
    bezier.eval_time(0.0, period, &mut q, &mut qd, &mut qdd);
    check_finite("reference at s = 0", &q)?;
    let liftoff_velocity = biped.swing_foot_velocity(&q, &qd)?;
    bezier.eval_time(1.0, period, &mut q, &mut qd, &mut qdd);
    let touchdown_velocity = biped.swing_foot_velocity(&q, &qd)?;
    let touchdown_position = biped.swing_foot_position(&q)?;
    Ok(StepCheck {
        min_height: min_h,
        min_height_phase: min_s,
        max_height: max_h,
        max_height_phase: max_s,
        liftoff_velocity,
        touchdown_velocity,
        touchdown_position,
    })
}

fn height_and_touchdown(check: &StepCheck, min_height: f64) -> Option<PlanViolation> {
    if check.min_height.is_nan() || check.min_height < min_height {
        return Some(PlanViolation::SwingBelowGround {
            s: check.min_height_phase,
            height: check.min_height,
            min_height,
        });
    }
    if check.touchdown_velocity.z.is_nan() || check.touchdown_velocity.z >= 0.0 {
        return Some(PlanViolation::TouchdownNotDescending {
            vz: check.touchdown_velocity.z,
        });
    }
    None
}

/// The plan checks of docs/model.md §3.2 on a step profile: swing height ≥ `min_height` on (0, 1),
/// touchdown ż_sw(1) < 0, lift-off ż_sw(0) ≥ 0; the first violation, if any.
#[must_use]
pub fn check_violations(check: &StepCheck, min_height: f64) -> Option<PlanViolation> {
    height_and_touchdown(check, min_height).or_else(|| {
        (check.liftoff_velocity.z.is_nan() || check.liftoff_velocity.z < 0.0).then_some(
            PlanViolation::LiftOffDownward {
                vz: check.liftoff_velocity.z,
            },
        )
    })
}
