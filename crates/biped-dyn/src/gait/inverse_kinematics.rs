//! Inverse kinematics from a task pose (pelvis centre, pelvis orientation, swing tip; see
//! [`TaskPose`]) to the joint angles q (9, rad) of either stance side, by Newton's method.
//!
//! Forward kinematics (world frame, origin at the stance ankle): the pelvis centre is the point
//! (0, −σ w/2, 0) of the trunk body (model.rs: the trunk frame sits at the stance hip with the
//! pelvis orientation), the pelvis orientation is the trunk body's rotation R (arc-core
//! `body_rotation_world`), the swing tip is `Biped::swing_foot_position`.
//!
//! Residual (9): r(q) = [p(q) − p_d; ½ vee(R_dᵀR(q) − R(q)ᵀR_d); t(q) − t_d], zero iff the pose is
//! reached (the middle block is the rotation-vector error for rotations below π; in rad).
//! Newton step: J δ = −r, with J = ∂r/∂q by **central finite differences** of the forward
//! kinematics (step h = 1e-6 rad by default; truncation O(h²) ≈ 1e-12 relative, which only
//! slows the quadratic convergence slightly and does not limit the attainable residual, since
//! the residual itself is evaluated exactly), a backtracking line search on ‖r‖₂, and stop at
//! ‖r‖_∞ ≤ tolerance (default 1e-12, metres and radians mixed: the legs are O(0.5 m)).
//!
//! Errors: unreachable hip–foot distances are reported before iterating; a Jacobian whose
//! smallest singular value falls below `min_singular_value` (e.g. a straight knee) is reported as
//! singular; no convergence within `max_iterations` is reported with the last residual.
//!
//! Phase rates: along a task path, J q′ = [p_d′; R_dᵀ ω_d′; t_d′] (′ = d/ds), see
//! [`InverseKinematics::joint_rate`].

use arc_core::algorithms::body_rotation_world;
use arc_core::singular_values::SVD_ITERATIONS_PER_DIMENSION;
use arc_core::{DynamicsError, Workspace};
use nalgebra::{Matrix3, SMatrix, SVD, SVector, Vector3};
use thiserror::Error;

use super::task_space::{TaskPose, TaskRate};
use crate::model::body;
use crate::{Biped, BipedParams, NDOF, Side};

type Mat9 = SMatrix<f64, NDOF, NDOF>;
type Vec9 = SVector<f64, NDOF>;

/// Why an IK solve failed.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IkError {
    /// A hip–foot distance exceeds the leg's reach (or is below |l1 − l2|).
    #[error("{leg} leg cannot reach: hip-foot distance {distance} m outside [{min}, {max}] m")]
    Unreachable {
        /// "stance" or "swing".
        leg: &'static str,
        /// Required hip–foot distance (m).
        distance: f64,
        /// Minimum reach |l1 − l2| (m).
        min: f64,
        /// Maximum reach l1 + l2 (m).
        max: f64,
    },
    /// The task Jacobian is (nearly) singular.
    #[error("singular task Jacobian at iteration {iteration}: sigma_min = {sigma_min:e}")]
    Singular {
        /// Newton iteration (0 = initial guess).
        iteration: usize,
        /// Smallest singular value.
        sigma_min: f64,
    },
    /// Newton's method did not reach the tolerance.
    #[error("IK did not converge in {iterations} iterations: residual {residual:e}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last residual ‖r‖_∞.
        residual: f64,
    },
    /// An IK option is not positive and finite.
    #[error("IK option {what} = {value} must be positive and finite")]
    InvalidOption {
        /// Which option.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A non-finite target or guess.
    #[error("non-finite IK input {what}")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// Forward kinematics rejected the input.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Stop when ‖r‖_∞ ≤ tolerance (m and rad). Default 1e-12.
    pub tolerance: f64,
    /// Maximum Newton iterations. Default 50.
    pub max_iterations: usize,
    /// Central-difference step for the Jacobian (rad). Default 1e-6.
    pub fd_step: f64,
    /// Smallest admissible singular value of the task Jacobian. Default 1e-4.
    pub min_singular_value: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 50,
            fd_step: 1e-6,
            min_singular_value: 1e-4,
        }
    }
}

/// A converged IK solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// Joint angles (9, rad, q order, for the requested stance side).
    pub q: [f64; NDOF],
    /// Final ‖r‖_∞ (m / rad).
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Smallest singular value of the task Jacobian at the solution.
    pub min_singular_value: f64,
}

fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// Forward and inverse task kinematics for both stance sides (owns its workspaces: one per
/// thread).
#[derive(Clone, Debug)]
pub struct InverseKinematics {
    params: BipedParams,
    options: IkOptions,
    bipeds: [Biped; 2],
    workspaces: [Workspace; 2],
}

impl InverseKinematics {
    /// IK for the robot `params` with Newton settings `options`.
    ///
    /// # Errors
    /// [`IkError::InvalidOption`], or invalid robot parameters.
    pub fn new(params: BipedParams, options: IkOptions) -> Result<Self, IkError> {
        for (what, v) in [
            ("tolerance", options.tolerance),
            ("fd_step", options.fd_step),
            ("min_singular_value", options.min_singular_value),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(IkError::InvalidOption { what, value: v });
            }
        }
        let left = Biped::new(params, Side::Left)?;
        let right = Biped::new(params, Side::Right)?;
        let workspaces = [Workspace::new(left.model()), Workspace::new(right.model())];
        Ok(Self {
            params,
            options,
            bipeds: [left, right],
            workspaces,
        })
    }

    /// The Newton settings.
    #[must_use]
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// The robot.
    #[must_use]
    pub fn params(&self) -> &BipedParams {
        &self.params
    }

    /// A knees-bent standing guess: ankle pitch 0.3, knees 0.6, hip pitches −0.3 rad.
    #[must_use]
    pub fn default_guess() -> [f64; NDOF] {
        [0.0, 0.0, 0.3, 0.6, -0.3, 0.0, 0.0, -0.3, 0.6]
    }

    /// Forward kinematics: the task pose of q (9, rad) on stance side `side`.
    ///
    /// # Errors
    /// Non-finite q.
    pub fn forward(&mut self, side: Side, q: &[f64; NDOF]) -> Result<TaskPose, IkError> {
        let i = side_index(side);
        let pelvis_local = Vector3::new(0.0, -side.sign() * 0.5 * self.params.hip_width, 0.0);
        let b = &mut self.bipeds[i];
        let pelvis = b.point_position(q, body::TRUNK, &pelvis_local)?;
        let swing_tip = b.swing_foot_position(q)?;
        let pelvis_rotation =
            body_rotation_world(b.model(), &mut self.workspaces[i], q, body::TRUNK)?;
        Ok(TaskPose {
            pelvis,
            pelvis_rotation,
            swing_tip,
        })
    }

    /// The residual r(q) (9; m, rad, m) against `target`.
    ///
    /// # Errors
    /// Non-finite q.
    pub fn residual(
        &mut self,
        side: Side,
        q: &[f64; NDOF],
        target: &TaskPose,
    ) -> Result<[f64; NDOF], IkError> {
        let pose = self.forward(side, q)?;
        Ok(residual_of(&pose, target))
    }

    /// The task Jacobian ∂r/∂q (9 × 9) at q by central finite differences.
    ///
    /// # Errors
    /// Non-finite q.
    pub fn task_jacobian(
        &mut self,
        side: Side,
        q: &[f64; NDOF],
    ) -> Result<SMatrix<f64, NDOF, NDOF>, IkError> {
        // the target cancels in the differences; use the pose at q as the reference
        let reference = self.forward(side, q)?;
        let h = self.options.fd_step;
        let mut jac = Mat9::zeros();
        for j in 0..NDOF {
            let mut qp = *q;
            let mut qm = *q;
            qp[j] += h;
            qm[j] -= h;
            let rp = self.residual(side, &qp, &reference)?;
            let rm = self.residual(side, &qm, &reference)?;
            for i in 0..NDOF {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        Ok(jac)
    }

    fn check_reach(&self, side: Side, target: &TaskPose) -> Result<(), IkError> {
        let sg = side.sign();
        let half = 0.5 * self.params.hip_width;
        let r = &target.pelvis_rotation;
        let stance_hip = target.pelvis + r * Vector3::new(0.0, sg * half, 0.0);
        let swing_hip = target.pelvis + r * Vector3::new(0.0, -sg * half, 0.0);
        let (l1, l2) = (self.params.lower_limb_length, self.params.upper_limb_length);
        let (min, max) = ((l1 - l2).abs(), l1 + l2);
        for (leg, distance) in [
            ("stance", stance_hip.norm()),
            ("swing", (swing_hip - target.swing_tip).norm()),
        ] {
            if !(distance < max && distance > min) {
                return Err(IkError::Unreachable {
                    leg,
                    distance,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }

    /// Solves FK(q) = `target` on stance side `side` from the initial guess `guess` (9, rad;
    /// warm-start with the previous solution along a path).
    ///
    /// # Errors
    /// [`IkError::Unreachable`], [`IkError::Singular`], [`IkError::NotConverged`],
    /// [`IkError::NonFinite`].
    pub fn solve(
        &mut self,
        side: Side,
        target: &TaskPose,
        guess: &[f64; NDOF],
    ) -> Result<IkSolution, IkError> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(target.pelvis.as_slice())
            || !finite(target.pelvis_rotation.as_slice())
            || !finite(target.swing_tip.as_slice())
        {
            return Err(IkError::NonFinite { what: "target" });
        }
        if !finite(guess) {
            return Err(IkError::NonFinite { what: "guess" });
        }
        self.check_reach(side, target)?;
        let mut q = *guess;
        let mut r = Vec9::from(self.residual(side, &q, target)?);
        let mut iterations = 0;
        loop {
            let jac = self.task_jacobian(side, &q)?;
            let sigma_min = smallest_singular_value(jac);
            if sigma_min.is_nan() || sigma_min < self.options.min_singular_value {
                return Err(IkError::Singular {
                    iteration: iterations,
                    sigma_min,
                });
            }
            let residual = r.amax();
            if residual <= self.options.tolerance {
                return Ok(IkSolution {
                    q,
                    residual,
                    iterations,
                    min_singular_value: sigma_min,
                });
            }
            if iterations >= self.options.max_iterations {
                return Err(IkError::NotConverged {
                    iterations,
                    residual,
                });
            }
            let delta = jac.lu().solve(&(-r)).ok_or(IkError::Singular {
                iteration: iterations,
                sigma_min,
            })?;
            // backtracking line search on ‖r‖₂
            let norm0 = r.norm();
            let mut step = 1.0;
            let mut accepted = None;
            for _ in 0..30 {
                let trial: [f64; NDOF] = std::array::from_fn(|i| q[i] + step * delta[i]);
                let rt = Vec9::from(self.residual(side, &trial, target)?);
                if rt.norm() < norm0 {
                    accepted = Some((trial, rt));
                    break;
                }
                step *= 0.5;
            }
            iterations += 1;
            match accepted {
                Some((trial, rt)) => {
                    q = trial;
                    r = rt;
                }
                None => {
                    return Err(IkError::NotConverged {
                        iterations,
                        residual,
                    });
                }
            }
        }
    }

    /// The joint-angle rate q′ = dq/ds (9, rad per unit phase) along a task path through the
    /// solved pose `q` with pose `target` and rate `rate`: J q′ = [p′; R_dᵀ ω′; t′].
    ///
    /// # Errors
    /// Singular Jacobian or non-finite input.
    pub fn joint_rate(
        &mut self,
        side: Side,
        q: &[f64; NDOF],
        target: &TaskPose,
        rate: &TaskRate,
    ) -> Result<[f64; NDOF], IkError> {
        let jac = self.task_jacobian(side, q)?;
        let sigma_min = smallest_singular_value(jac);
        if sigma_min.is_nan() || sigma_min < self.options.min_singular_value {
            return Err(IkError::Singular {
                iteration: 0,
                sigma_min,
            });
        }
        let w = target.pelvis_rotation.transpose() * rate.pelvis_angular;
        let mut rhs = Vec9::zeros();
        rhs.fixed_rows_mut::<3>(0).copy_from(&rate.pelvis);
        rhs.fixed_rows_mut::<3>(3).copy_from(&w);
        rhs.fixed_rows_mut::<3>(6).copy_from(&rate.swing_tip);
        let qd = jac.lu().solve(&rhs).ok_or(IkError::Singular {
            iteration: 0,
            sigma_min,
        })?;
        Ok(std::array::from_fn(|i| qd[i]))
    }
}

fn vee_skew_part(a: &Matrix3<f64>) -> Vector3<f64> {
    // ½ vee(A − Aᵀ)
    Vector3::new(
        0.5 * (a[(2, 1)] - a[(1, 2)]),
        0.5 * (a[(0, 2)] - a[(2, 0)]),
        0.5 * (a[(1, 0)] - a[(0, 1)]),
    )
}

/// r = [p − p_d; ½ vee(R_dᵀR − RᵀR_d); t − t_d] (9).
fn residual_of(pose: &TaskPose, target: &TaskPose) -> [f64; NDOF] {
    let dp = pose.pelvis - target.pelvis;
    let dr = vee_skew_part(&(target.pelvis_rotation.transpose() * pose.pelvis_rotation));
    let dt = pose.swing_tip - target.swing_tip;
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z, dt.x, dt.y, dt.z]
}

/// σ_min of the 9 × 9 task Jacobian, by an SVD with an iteration limit (NaN when it does not
/// converge, e.g. for a non-finite Jacobian, which the callers report as singular).
fn smallest_singular_value(jac: SMatrix<f64, NDOF, NDOF>) -> f64 {
    SVD::try_new(
        jac,
        false,
        false,
        f64::EPSILON,
        SVD_ITERATIONS_PER_DIMENSION * NDOF,
    )
    .map_or(f64::NAN, |svd| svd.singular_values.min())
}
