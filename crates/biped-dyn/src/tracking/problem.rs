//! A tracking setup resolved against its robot: the uncertain parameters β as a grouping
//! (`arc_core::urdf::parameters`), the true plant π = π₀ + P β_true, the controller's box and
//! initial estimate, the gains, the reference, and the controller itself.

use arc_core::Model;
use arc_core::control::{
    AdaptiveControl, AdaptiveRobustControl, ArcGains, Controller, IoPd, RobustControl, ScalarGains,
};
use arc_core::urdf::{BaseKind, ParameterSelection, Robot, SelectedModel, UncertainParameter};
use nalgebra::{DMatrix, DVector, Vector3};

use super::error::TrackingError;
use super::reference::JointReference;
use super::setup::{TrackingCase, TrackingSetup, UncertainKind};
use crate::simulation::KeyError;

/// Default box and true value of a payload (kg).
const PAYLOAD_MIN: f64 = 0.0;
const PAYLOAD_MAX: f64 = 5.0;
const PAYLOAD_TRUE: f64 = 2.0;
/// Default box and true value of a link mass, as multiples of the URDF's.
const MASS_MIN: f64 = 0.5;
const MASS_MAX: f64 = 2.0;
const MASS_TRUE: f64 = 1.3;

/// Everything a run needs, checked.
#[derive(Debug)]
pub struct TrackingProblem {
    /// The setup it came from.
    pub setup: TrackingSetup,
    /// The robot's name.
    pub robot: String,
    /// Joint names (n).
    pub joint_names: Vec<String>,
    /// Effort limits (n), ∞ where the URDF sets none.
    pub effort: Vec<f64>,
    /// Position limits (n each).
    pub lower: Vec<f64>,
    /// Upper position limits.
    pub upper: Vec<f64>,
    /// The chosen β.
    pub selection: ParameterSelection,
    /// β of the plant (p).
    pub beta_true: Vec<f64>,
    /// β_min (p).
    pub beta_min: Vec<f64>,
    /// β_max (p).
    pub beta_max: Vec<f64>,
    /// β̂(0) (p).
    pub beta_hat0: Vec<f64>,
    /// ε_β (p).
    pub eps_beta: Vec<f64>,
    /// The plant: the robot with π = π₀ + P β_true.
    pub plant: Model,
    /// The controller's model (π₀ and P, no β).
    pub model: SelectedModel,
    /// q_d(t).
    pub reference: JointReference,
}

impl TrackingProblem {
    /// Resolves `setup` on `robot`.
    ///
    /// # Errors
    /// [`TrackingError`] for a floating base, an unknown link, a box that does not contain
    /// its true value or initial estimate, a reference outside the limits, bad gains.
    pub fn new(robot: &Robot, setup: &TrackingSetup) -> Result<Self, TrackingError> {
        if robot.base() != BaseKind::Fixed {
            return Err(TrackingError::FloatingBase);
        }
        setup.validate()?;
        let (choices, defaults) = choices(robot, setup)?;
        let selection = robot.select_parameters(&choices)?;
        let p = choices.len();
        let (mut beta_true, mut beta_min, mut beta_max, mut beta_hat0) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, (entry, d)) in setup.uncertain.iter().zip(&defaults).enumerate() {
            let lo = entry.min.unwrap_or(d[0]);
            let hi = entry.max.unwrap_or(d[1]);
            let truth = entry.true_value.unwrap_or(d[2]);
            let init = entry.initial.unwrap_or(selection.nominal[i]);
            if lo >= hi {
                return Err(KeyError::range(
                    format!("uncertain[{i}].max"),
                    &format!("above min = {lo}"),
                    hi,
                )
                .into());
            }
            for (key, v) in [("true_value", truth), ("initial", init)] {
                if !(lo..=hi).contains(&v) {
                    return Err(KeyError::range(
                        format!("uncertain[{i}].{key}"),
                        &format!("inside the box [min, max] = [{lo}, {hi}]"),
                        v,
                    )
                    .into());
                }
            }
            beta_true.push(truth);
            beta_min.push(lo);
            beta_max.push(hi);
            beta_hat0.push(init);
        }
        let plant = robot
            .model()
            .with_inertias(selection.grouping.inertias(&beta_true)?)?;
        let limits: Vec<_> = robot.joints().iter().map(|j| j.limits).collect();
        let reference = JointReference::new(&setup.reference, &limits)?;
        Ok(Self {
            setup: setup.clone(),
            robot: robot.name().to_owned(),
            joint_names: robot.joints().iter().map(|j| j.name.clone()).collect(),
            effort: limits.iter().map(|l| l.effort).collect(),
            lower: limits.iter().map(|l| l.lower).collect(),
            upper: limits.iter().map(|l| l.upper).collect(),
            model: SelectedModel::new(robot.model(), &selection),
            selection,
            beta_true,
            beta_min,
            beta_max,
            beta_hat0,
            eps_beta: vec![setup.gains.eps_beta; p],
            plant,
            reference,
        })
    }

    /// n.
    #[must_use]
    pub fn ndof(&self) -> usize {
        self.joint_names.len()
    }

    /// p.
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.beta_true.len()
    }

    /// The ARC gains of the setup (the paper's structure, the setup's scalars, this box).
    #[must_use]
    pub fn arc_gains(&self) -> ArcGains {
        let g = &self.setup.gains;
        let scalars = ScalarGains {
            a_c: 0.0,
            b_c: g.b_c,
            c_c: 1.0,
            d_c: g.d_c,
            k_xi: g.k_xi,
            k_s: g.k_s,
            phi: g.phi,
            eps1: g.eps1,
            eps2: g.eps2,
            gamma: g.gamma,
            eps_beta: g.eps_beta,
            h_f: g.h_f,
        };
        let mut gains = ArcGains::from_scalars(
            self.ndof(),
            &scalars,
            &self.beta_min,
            &self.beta_max,
            &self.beta_hat0,
        );
        gains.eps_beta = DVector::from_column_slice(&self.eps_beta);
        gains
    }

    /// The controller of the setup's case over a fresh copy of the controller's model.
    ///
    /// # Errors
    /// [`TrackingError::Control`] for gains that do not build the law.
    pub fn controller(&self) -> Result<Box<dyn Controller>, TrackingError> {
        let model = self.model.clone();
        let gains = self.arc_gains();
        let g = &self.setup.gains;
        let n = self.ndof();
        Ok(match self.setup.controller {
            TrackingCase::Arc => Box::new(AdaptiveRobustControl::new(model, &gains)?),
            TrackingCase::Ac => Box::new(AdaptiveControl::new(model, &gains.with_k_xi(g.ac_k_xi))?),
            TrackingCase::Rc => Box::new(RobustControl::new(model, &gains)?),
            TrackingCase::IoPd => Box::new(IoPd::new(
                model,
                DMatrix::identity(n, n) * g.kp,
                DMatrix::identity(n, n) * g.kd,
                DVector::from_column_slice(&self.beta_hat0),
            )?),
        })
    }
}

/// The parameter choices of the setup and each one's default (min, max, true value).
fn choices(
    robot: &Robot,
    setup: &TrackingSetup,
) -> Result<(Vec<UncertainParameter>, Vec<[f64; 3]>), TrackingError> {
    let mut choices = Vec::new();
    let mut defaults = Vec::new();
    for (i, entry) in setup.uncertain.iter().enumerate() {
        let mut moving = robot.links().iter().filter(|l| l.body.is_some());
        let link = match (&entry.link, entry.kind) {
            (Some(name), _) => Some(robot.link(name)?),
            (None, UncertainKind::Payload) => moving.next_back(),
            (None, UncertainKind::Mass) => {
                moving.rfind(|l| l.inertia.is_some_and(|m| m.mass > 0.0))
            }
        }
        .ok_or_else(|| {
            KeyError::new(
                format!("uncertain[{i}].link"),
                crate::simulation::KeyProblem::Invalid,
                "the robot has no moving link for this entry",
            )
        })?;
        let name = link.name.clone();
        match entry.kind {
            UncertainKind::Payload => {
                choices.push(UncertainParameter::Payload {
                    frame: name,
                    offset: Vector3::from(entry.offset),
                });
                defaults.push([PAYLOAD_MIN, PAYLOAD_MAX, PAYLOAD_TRUE]);
            }
            UncertainKind::Mass => {
                let m = link.inertia.map_or(0.0, |i| i.mass);
                choices.push(UncertainParameter::LinkMass(name));
                defaults.push([MASS_MIN * m, MASS_MAX * m, MASS_TRUE * m]);
            }
        }
    }
    Ok((choices, defaults))
}
