//! How a run ended and what it recorded. A failure is a result, never a panic or an exception
//! in the middle of a batch: it says what happened, when, and in what state.

use crate::integrator::Stats;
use crate::{NDOF, Side};

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FailureKind {
    /// The stance hip dropped below `FailureLimits::min_hip_height`.
    Fell,
    /// The swing foot went below the ground before the touchdown guard was armed.
    Scuffed,
    /// The step reached the end of the allowed phase range without touchdown.
    StepTooLong,
    /// Touchdown came earlier than `FailureLimits::min_step_fraction` of the period.
    StepTooShort,
    /// The impact map gave a non-positive normal impulse (the foot would be pulled down).
    InvalidImpact,
    /// The state became non-finite or the step size underflowed (divergence).
    Diverged,
    /// The controller, reference or plant failed to evaluate.
    ModelFailure,
    /// The run used up its work budget (`simulation.budget`: accepted steps or rhs
    /// evaluations of a walking step).
    BudgetExceeded,
    /// The adaptive step fell below `simulation.budget.min_step` (a blow-up or a phase
    /// stiffer than the integrator can follow).
    StepSizeUnderflow,
    /// The run was cancelled (Ctrl-C); the binding raises `KeyboardInterrupt`.
    Cancelled,
}

impl FailureKind {
    /// Every kind, in declaration order.
    pub const ALL: [FailureKind; 10] = [
        FailureKind::Fell,
        FailureKind::Scuffed,
        FailureKind::StepTooLong,
        FailureKind::StepTooShort,
        FailureKind::InvalidImpact,
        FailureKind::Diverged,
        FailureKind::ModelFailure,
        FailureKind::BudgetExceeded,
        FailureKind::StepSizeUnderflow,
        FailureKind::Cancelled,
    ];

    /// Lower-case name used in reports ("fell", "scuffed", …).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::Fell => "fell",
            FailureKind::Scuffed => "scuffed",
            FailureKind::StepTooLong => "step_too_long",
            FailureKind::StepTooShort => "step_too_short",
            FailureKind::InvalidImpact => "invalid_impact",
            FailureKind::Diverged => "diverged",
            FailureKind::ModelFailure => "model_failure",
            FailureKind::BudgetExceeded => "budget_exceeded",
            FailureKind::StepSizeUnderflow => "step_size_underflow",
            FailureKind::Cancelled => "cancelled",
        }
    }
}

/// A failed run: what, when, where.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationFailure {
    /// What went wrong.
    pub kind: FailureKind,
    /// When (s).
    pub t: f64,
    /// The step during which it happened (1-based).
    pub step: usize,
    /// The state then: q (rad).
    pub q: [f64; NDOF],
    /// The state then: q̇ (rad/s).
    pub qd: [f64; NDOF],
    /// Details (the underlying error message or the measured value against its limit).
    pub message: String,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// All requested steps were completed.
    Completed,
    /// The run failed.
    Failed(SimulationFailure),
}

impl Outcome {
    /// "completed" or the failure kind's name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Failed(f) => f.kind.name(),
        }
    }
}

/// One completed step (ended by an impact).
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Step index k (1-based).
    pub index: usize,
    /// Its stance side.
    pub side: Side,
    /// Actual start T_k (s).
    pub start: f64,
    /// Planned start τ_k (s).
    pub planned_start: f64,
    /// Touchdown time T_{k+1} (s).
    pub end: f64,
    /// Planned end τ_{k+1} (s).
    pub planned_end: f64,
    /// Pre-impact state q⁻, q̇⁻ (this step's coordinates).
    pub q_minus: [f64; NDOF],
    /// Pre-impact rates.
    pub qd_minus: [f64; NDOF],
    /// Post-impact state (next step's coordinates).
    pub q_plus: [f64; NDOF],
    /// Post-impact rates.
    pub qd_plus: [f64; NDOF],
    /// Contact impulse on the landing foot (N·s, world).
    pub impulse: [f64; 3],
    /// |F_xy| / F_z.
    pub friction_ratio: f64,
    /// Post-impact vertical velocity of the old stance foot (m/s; ≥ 0 means lift-off).
    pub old_foot_vertical_velocity: f64,
    /// Swing foot velocity just before touchdown (m/s, world).
    pub touchdown_velocity: [f64; 3],
    /// Kinetic energy before and after the impact (J).
    pub kinetic_energy: [f64; 2],
    /// The estimate β̂_π handed to the planner at the impact (kg).
    pub beta_hat: [f64; 3],
    /// Whether any planning mass was floored.
    pub planning_mass_floored: bool,
}

/// The extremes of one step over every instant the plant computed (each accepted integrator
/// step's end, each rapier step, the impact instants and the recorded rows) and, on biped-dyn's
/// plant, inside the integrator's steps on the dense output (`simulation::step_peaks`), not only
/// the recording grid.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct StepExtremes {
    /// max |u_i| per joint (N·m, 9).
    pub u_peak: [f64; NDOF],
    /// max ‖f̃‖ (N·m).
    pub unmodeled_norm_max: f64,
}

/// Everything a run produced. Sample arrays are row-major with one row per recorded time.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationResult {
    /// Sample times (s), every `record_period` on the global clock, plus each impact instant
    /// twice (the pre-impact row, labeled with the step the impact ends, and the post-impact
    /// row after the controller's step-start reset, labeled with the next step).
    pub t: Vec<f64>,
    /// q (rad), rows of 9.
    pub q: Vec<f64>,
    /// q̇ (rad/s), rows of 9.
    pub qd: Vec<f64>,
    /// q_d (rad), rows of 9.
    pub q_des: Vec<f64>,
    /// q̇_d (rad/s), rows of 9.
    pub qd_des: Vec<f64>,
    /// The torque applied (N·m), rows of 9.
    pub u: Vec<f64>,
    /// The controller's internal state, rows of `controller_state_len`.
    pub controller_state: Vec<f64>,
    /// Length of one controller-state row.
    pub controller_state_len: usize,
    /// The parameter estimate β̂_π the controller reports (kg), rows of 3 (NaN if none).
    pub beta_hat: Vec<f64>,
    /// ‖f̃‖ seen by the plant, one per sample.
    pub unmodeled_norm: Vec<f64>,
    /// Stance side of each sample.
    pub side: Vec<Side>,
    /// Step index (1-based) of each sample.
    pub step: Vec<usize>,
    /// The completed steps.
    pub steps: Vec<StepRecord>,
    /// Per step label k (entry k − 1): the extremes over the step's computed instants, for
    /// every step that has a row (the last completed step's successor holds its post-impact
    /// row).
    pub extremes: Vec<StepExtremes>,
    /// How the run ended.
    pub outcome: Outcome,
    /// Integrator statistics summed over all phases.
    pub stats: Stats,
    /// The integrator and tolerance used, e.g. "RADAU5 rtol=1e-8 atol=1e-10".
    pub integrator: String,
}

impl SimulationResult {
    /// The result of a run cancelled before it started: no rows, outcome `cancelled` at
    /// t = NaN in step 1 with a NaN state.
    #[must_use]
    pub fn cancelled_before_start(integrator: String) -> Self {
        let mut r = Self::empty(0, integrator);
        r.outcome = Outcome::Failed(SimulationFailure {
            kind: FailureKind::Cancelled,
            t: f64::NAN,
            step: 1,
            q: [f64::NAN; NDOF],
            qd: [f64::NAN; NDOF],
            message: "cancelled before the run started".to_owned(),
        });
        r
    }

    /// A result with no samples yet, for a controller state of `controller_state_len` and the
    /// integrator description `integrator` (the outcome starts as completed).
    #[must_use]
    pub fn empty(controller_state_len: usize, integrator: String) -> Self {
        Self {
            t: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            q_des: Vec::new(),
            qd_des: Vec::new(),
            u: Vec::new(),
            controller_state: Vec::new(),
            controller_state_len,
            beta_hat: Vec::new(),
            unmodeled_norm: Vec::new(),
            side: Vec::new(),
            step: Vec::new(),
            steps: Vec::new(),
            extremes: Vec::new(),
            outcome: Outcome::Completed,
            stats: Stats::default(),
            integrator,
        }
    }
}
