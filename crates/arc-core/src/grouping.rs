//! Parameter grouping π = π₀ + P β: which combination of the 10·nb inertial parameters the
//! uncertain vector β ∈ ℝᵖ moves (docs/model.md §1.4; docs/conventions.md "Inertial parameters").
//!
//! Each term says "body i's inertia gains β_c · D" for a direction D (an [`Inertia`]); π₀ holds
//! the known part. The regressor is then Y = Y_π P (n × p) and f0 = Y_π π₀ (n).

use nalgebra::{DMatrix, DVector};

use crate::spatial::{Inertia, PARAMS_PER_BODY};
use crate::{DynamicsError, Model};

/// One column entry of P: body `body`'s inertia moves by β\[param\] · `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupTerm {
    /// The body.
    pub body: usize,
    /// The index in β.
    pub param: usize,
    /// The inertia added per unit of β\[param\].
    pub direction: Inertia,
}

/// π = π₀ + P β for a tree of `nbodies` bodies and p = `nparams` uncertain parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterGrouping {
    nparams: usize,
    base: Vec<Inertia>,
    has_base: bool,
    terms: Vec<GroupTerm>,
}

impl ParameterGrouping {
    /// Groups by mass at fixed geometry: body i belongs to group `groups[i]` (`None`: known,
    /// kept in π₀) and its inertia is m_i · (I_i / m_i), so β_g is the mass of every body of
    /// group g (each body of a group must have the same mass in `model`). This is the paper's
    /// β = [m1, m2, mT] for the biped, with π₀ = 0 when every massive body is in a group.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] if `groups` does not have one entry per body or a
    /// group index is ≥ `nparams`; [`DynamicsError::InvalidParameter`] for a grouped body with
    /// zero mass or a group whose bodies' masses differ.
    pub fn by_mass(
        model: &Model,
        groups: &[Option<usize>],
        nparams: usize,
    ) -> Result<Self, DynamicsError> {
        if groups.len() != model.nbodies() {
            return Err(DynamicsError::DimensionMismatch {
                what: "groups",
                expected: model.nbodies().to_string(),
                got: groups.len().to_string(),
            });
        }
        let mut grouping = Self::empty(model.nbodies(), nparams);
        let mut group_mass: Vec<Option<f64>> = vec![None; nparams];
        for (body, (inertia, group)) in model.inertias().iter().zip(groups).enumerate() {
            match *group {
                None => {
                    grouping.base[body] = *inertia;
                    grouping.has_base |= *inertia != Inertia::zero();
                }
                Some(param) => {
                    if param >= nparams {
                        return Err(DynamicsError::DimensionMismatch {
                            what: "group index",
                            expected: format!("< {nparams}"),
                            got: param.to_string(),
                        });
                    }
                    let m = inertia.mass;
                    if m <= 0.0 {
                        return Err(DynamicsError::InvalidParameter {
                            what: format!("mass of grouped body {body}"),
                            requirement: "positive",
                            value: m,
                        });
                    }
                    match group_mass[param] {
                        Some(m0) if (m0 - m).abs() > 1e-12 * m0.abs() => {
                            return Err(DynamicsError::InvalidParameter {
                                what: format!(
                                    "mass of body {body} in group {param} (group mass {m0})"
                                ),
                                requirement: "equal to the group's other masses",
                                value: m,
                            });
                        }
                        _ => group_mass[param] = Some(m),
                    }
                    grouping.terms.push(GroupTerm {
                        body,
                        param,
                        direction: *inertia * (1.0 / m),
                    });
                }
            }
        }
        Ok(grouping)
    }

    /// A grouping with π₀ = 0 and no terms (add them with [`ParameterGrouping::add_term`]).
    #[must_use]
    pub fn empty(nbodies: usize, nparams: usize) -> Self {
        Self {
            nparams,
            base: vec![Inertia::zero(); nbodies],
            has_base: false,
            terms: Vec::new(),
        }
    }

    /// Adds β\[param\] · `direction` to body `body`'s inertia.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] for an out-of-range body or parameter.
    pub fn add_term(
        &mut self,
        body: usize,
        param: usize,
        direction: Inertia,
    ) -> Result<(), DynamicsError> {
        if body >= self.base.len() || param >= self.nparams {
            return Err(DynamicsError::DimensionMismatch {
                what: "group term (body, param)",
                expected: format!("< ({}, {})", self.base.len(), self.nparams),
                got: format!("({body}, {param})"),
            });
        }
        self.terms.push(GroupTerm {
            body,
            param,
            direction,
        });
        Ok(())
    }

    /// Sets body `body`'s known inertia in π₀.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] for an out-of-range body.
    pub fn set_base(&mut self, body: usize, inertia: Inertia) -> Result<(), DynamicsError> {
        let nbodies = self.base.len();
        let slot = self
            .base
            .get_mut(body)
            .ok_or_else(|| DynamicsError::DimensionMismatch {
                what: "body index",
                expected: format!("< {nbodies}"),
                got: body.to_string(),
            })?;
        *slot = inertia;
        self.has_base = self.base.iter().any(|b| *b != Inertia::zero());
        Ok(())
    }

    /// p, the length of β.
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.nparams
    }

    /// Number of bodies of the tree this grouping is for.
    #[must_use]
    pub fn nbodies(&self) -> usize {
        self.base.len()
    }

    /// The terms of P.
    #[must_use]
    pub fn terms(&self) -> &[GroupTerm] {
        &self.terms
    }

    /// π₀ per body.
    #[must_use]
    pub fn base(&self) -> &[Inertia] {
        &self.base
    }

    /// Whether π₀ ≠ 0 (then f0 ≠ 0 in general).
    #[must_use]
    pub fn has_base(&self) -> bool {
        self.has_base
    }

    /// Body inertias for a given β: I_i = π₀_i + Σ_terms β_c D.
    ///
    /// # Errors
    /// [`DynamicsError::DimensionMismatch`] / [`DynamicsError::NonFinite`] for a bad β.
    pub fn inertias(&self, beta: &[f64]) -> Result<Vec<Inertia>, DynamicsError> {
        crate::error::check_vector("beta", beta, self.nparams)?;
        let mut out = self.base.clone();
        for t in &self.terms {
            out[t.body] += t.direction * beta[t.param];
        }
        Ok(out)
    }

    /// The matrix P (10·nb × p) and π₀ (10·nb), for tests and interoperability.
    #[must_use]
    pub fn to_matrices(&self) -> (DMatrix<f64>, DVector<f64>) {
        let nb = self.base.len();
        let mut p = DMatrix::zeros(PARAMS_PER_BODY * nb, self.nparams);
        for t in &self.terms {
            for (k, v) in t.direction.to_params().iter().enumerate() {
                p[(PARAMS_PER_BODY * t.body + k, t.param)] += v;
            }
        }
        let pi0 = DVector::from_iterator(
            PARAMS_PER_BODY * nb,
            self.base.iter().flat_map(Inertia::to_params),
        );
        (p, pi0)
    }
}
