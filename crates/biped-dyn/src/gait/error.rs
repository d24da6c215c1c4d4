//! Typed errors of the reference-gait layer (no panics on user input).

use arc_core::DynamicsError;
use thiserror::Error;

use super::inverse_kinematics::IkError;
use crate::Side;

/// A violated plan-time check (docs/model.md §3.2), evaluated on the joint reference by forward
/// kinematics.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum PlanViolation {
    /// The desired swing-foot height is below the minimum inside the step.
    #[error("desired swing height {height:e} m < {min_height:e} m at s = {s}")]
    SwingBelowGround {
        /// Phase of the worst sample.
        s: f64,
        /// Height there (m).
        height: f64,
        /// Required minimum (m).
        min_height: f64,
    },
    /// The desired swing foot starts downward right after the impact (it must lift off).
    #[error("desired swing foot starts downward, ż_sw(0) = {vz:e} m/s")]
    LiftOffDownward {
        /// Vertical speed at s = 0 (m/s).
        vz: f64,
    },
    /// The desired swing foot does not move down at touchdown (ż_sw(1) ≥ 0: the guard
    /// crossing would not be transversal).
    #[error("desired touchdown vertical speed ż_sw(1) = {vz} m/s is not negative")]
    TouchdownNotDescending {
        /// Vertical speed at s = 1 (m/s).
        vz: f64,
    },
}

/// What went wrong while planning or sampling the reference gait.
#[non_exhaustive]
#[derive(Debug, Error)]
pub enum GaitError {
    /// A spec or option value is outside its admissible range.
    #[error("invalid gait setting {what} = {value}: must be {requirement}")]
    InvalidSpec {
        /// Which setting.
        what: &'static str,
        /// The requirement.
        requirement: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input array had the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length that came.
        got: usize,
    },
    /// An input held NaN or an infinite value.
    #[error("{what}: entry {index} is not finite ({value})")]
    NonFiniteInput {
        /// Which argument.
        what: &'static str,
        /// First offending index.
        index: usize,
        /// Offending value.
        value: f64,
    },
    /// The phase s of the active step left the allowed extrapolation range (the simulator
    /// should report this as a failure: the impact came far too early or too late).
    #[error("step {step}: phase s = {s} outside the allowed range [{min}, {max}]")]
    PhaseOutOfRange {
        /// Active step index k (1-based).
        step: usize,
        /// The phase.
        s: f64,
        /// Lower end of the allowed range.
        min: f64,
        /// Upper end of the allowed range.
        max: f64,
    },
    /// Inverse kinematics failed at phase `s` of the nominal step.
    #[error("inverse kinematics failed at phase s = {s}: {source}")]
    Ik {
        /// Phase of the nominal step.
        s: f64,
        /// The IK failure.
        #[source]
        source: IkError,
    },
    /// The dynamics layer (forward kinematics) rejected an input.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The planner impact map failed.
    #[error("planner impact map ({stage}) failed: {source}")]
    PlannerImpactMap {
        /// "positions" or "velocities".
        stage: &'static str,
        /// The implementation's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A plan-time check of docs/model.md §3.2 failed for step `step` (0 = the nominal plan).
    #[error("step {step}: plan check failed: {violation}")]
    PlanCheck {
        /// Step index.
        step: usize,
        /// What failed.
        violation: PlanViolation,
    },
    /// `on_impact` was told a stance side different from the active step's.
    #[error("impact reported for stance side {got:?}, but the active step has stance {expected:?}")]
    SideMismatch {
        /// The active step's stance side.
        expected: Side,
        /// The side passed in.
        got: Side,
    },
    /// An impact time earlier than the start of the active step.
    #[error("impact at t = {t} s precedes the active step's start {step_start} s")]
    ImpactBeforeStepStart {
        /// Impact time (s).
        t: f64,
        /// Actual start of the active step (s).
        step_start: f64,
    },
}
