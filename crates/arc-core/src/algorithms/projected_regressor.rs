//! The Slotine–Li regressor of a parameter grouping, Y = Y_π P and f0 = Y_π π₀
//! (docs/model.md §1.4), evaluated pair by pair without forming Y_π (n × 10·nb) or applying P to
//! it afterwards.
//!
//! As in [`super::full_regressor_into`], body i's force is K_i π_i and joint j (an ancestor of
//! i, or i itself) transmits it as the torque m_ij · K_i π_i, with m_ij = X_base,i s_j joint j's
//! motion in body i's coordinates. Every term of the grouping (body i, column c, direction D)
//! therefore adds m_ij · K_i π(D) to Y(j, c), and π₀_i adds m_ij · K_i π₀_i to f0(j). A
//! direction with few non-zero parameters (a link's own parameter, the usual choice) is read off
//! the row m_ijᵀ K_i of [`BodyRegressor::row`]; a dense one (a link merged into its body by a
//! fixed joint, a mass at fixed geometry, π₀) becomes one body force K_i π(D) per call, dotted
//! with each m_ij. One motion transform per body–ancestor pair, nothing carried up the tree.

use std::ops::Range;

use nalgebra::{DMatrix, DVector, Vector3};

use super::body_regressor::BodyRegressor;
use super::kinematics::kinematics_with_base_unchecked;
use super::recursion::{Reference, body_force, forward_pass};
use super::{validate, world};
use crate::grouping::GroupTerm;
use crate::model::JointKind;
use crate::spatial::{Inertia, Motion, PARAMS_PER_BODY};
use crate::{DynamicsError, Model, ParameterGrouping, Workspace};

/// A direction with at most this many non-zero parameters is read off the row m ᵀ K (one
/// multiply–add per non-zero per pair); a denser one is a body force (six per pair).
const MAX_ROW_ENTRIES: usize = 6;

/// Entries of Y zeroed per memset call (2 KiB).
const ZEROING_PIECE: usize = 256;

/// One non-zero entry of P read off the row: Y(·, `column`) += `weight` · row\[`param`\].
#[derive(Clone, Copy, Debug)]
struct RowEntry {
    param: usize,
    column: usize,
    weight: f64,
}

/// What one body contributes: ranges into the plan's entry lists.
#[derive(Clone, Debug)]
struct BodyTerms {
    body: usize,
    /// The body's ten own parameters, unit weights, as columns `c..c + 10` that nothing else
    /// touches: the row is written straight into them, with no multiply.
    block: Option<usize>,
    rows: Range<usize>,
    forces: Range<usize>,
}

/// Where a dense direction's body force goes: a column of Y, or f0.
#[derive(Clone, Copy, Debug)]
enum Target {
    Column(usize),
    Offset,
}

/// The non-zero structure of a grouping's P and π₀, sorted by body, built once.
#[derive(Clone, Debug)]
pub struct RegressorPlan {
    nbodies: usize,
    nparams: usize,
    bodies: Vec<BodyTerms>,
    /// The tree the plan was built for (each body's parent): the pairs and `ancestors` follow
    /// it, so a model with another tree is rejected, not evaluated with the wrong pairs.
    parents: Vec<Option<usize>>,
    /// The bodies whose joint is a strict ancestor of a planned body: the only world
    /// subspaces s_j the pairs read (j = i uses the joint's own axis), in body order.
    ancestors: Vec<usize>,
    row_entries: Vec<RowEntry>,
    force_terms: Vec<(Inertia, Target)>,
}

impl RegressorPlan {
    /// The plan of `grouping` for `model` (zero directions and a zero π₀ dropped here, once).
    /// A grouping made for another tree gives a plan that [`projected_regressor_into`] rejects.
    #[must_use]
    pub fn new(model: &Model, grouping: &ParameterGrouping) -> Self {
        let nbodies = grouping.nbodies();
        let p = grouping.nparams();
        // how many terms touch each column: a block's columns must have exactly one
        let mut uses = vec![0_usize; p];
        for t in grouping.terms() {
            uses[t.param] += 1;
        }
        let mut plan = Self {
            nbodies,
            nparams: p,
            bodies: Vec::new(),
            parents: model.parents.clone(),
            ancestors: Vec::new(),
            row_entries: Vec::new(),
            force_terms: Vec::new(),
        };
        if nbodies != model.nbodies() {
            return plan;
        }
        for body in 0..nbodies {
            let terms: Vec<_> = grouping.terms().iter().filter(|t| t.body == body).collect();
            let block = own_parameter_block(&terms, &uses);
            let (rows_start, forces_start) = (plan.row_entries.len(), plan.force_terms.len());
            for t in terms.iter().filter(|_| block.is_none()) {
                let params = t.direction.to_params();
                let nonzero = params.iter().filter(|w| **w != 0.0).count();
                if nonzero > MAX_ROW_ENTRIES {
                    plan.force_terms
                        .push((t.direction, Target::Column(t.param)));
                } else {
                    plan.row_entries.extend(
                        params.iter().enumerate().filter(|(_, w)| **w != 0.0).map(
                            |(param, &weight)| RowEntry {
                                param,
                                column: t.param,
                                weight,
                            },
                        ),
                    );
                }
            }
            let base = grouping.base()[body];
            if base != Inertia::zero() {
                plan.force_terms.push((base, Target::Offset));
            }
            if block.is_some()
                || plan.row_entries.len() > rows_start
                || plan.force_terms.len() > forces_start
            {
                plan.bodies.push(BodyTerms {
                    body,
                    block,
                    rows: rows_start..plan.row_entries.len(),
                    forces: forces_start..plan.force_terms.len(),
                });
            }
        }
        let mut is_ancestor = vec![false; nbodies];
        for terms in &plan.bodies {
            let mut j = terms.body;
            while let Some(parent) = model.parents[j] {
                is_ancestor[parent] = true;
                j = parent;
            }
        }
        plan.ancestors = (0..nbodies).filter(|&j| is_ancestor[j]).collect();
        plan
    }

    /// p, the number of columns of Y.
    #[must_use]
    pub fn nparams(&self) -> usize {
        self.nparams
    }
}

/// The first column c when `terms` (one body's) are exactly its ten unit parameters in order,
/// as columns c..c + 10 that no other term touches.
fn own_parameter_block(terms: &[&GroupTerm], uses: &[usize]) -> Option<usize> {
    let first = terms.first()?.param;
    let is_block = terms.len() == PARAMS_PER_BODY
        && terms.iter().enumerate().all(|(k, t)| {
            let mut unit = [0.0; PARAMS_PER_BODY];
            unit[k] = 1.0;
            t.param == first + k && uses[t.param] == 1 && t.direction.to_params() == unit
        });
    is_block.then_some(first)
}

/// Writes Y (n × p) and f0 (n) of the grouping `plan` was built from:
/// M q̈_r + C(q, q̇) q̇_r + G = f0 + Y β.
///
/// # Errors
/// [`DynamicsError::DimensionMismatch`] or [`DynamicsError::NonFinite`] for bad inputs or
/// outputs, or a plan built for another tree.
#[allow(
    clippy::too_many_arguments,
    reason = "the four state vectors of the Slotine–Li regressor and two outputs"
)]
pub fn projected_regressor_into(
    model: &Model,
    ws: &mut Workspace,
    plan: &RegressorPlan,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    y: &mut DMatrix<f64>,
    f0: &mut DVector<f64>,
) -> Result<(), DynamicsError> {
    validate::output_shape("regressor", y, model.ndof(), plan.nparams)?;
    let states = [q, qd, qd_r, qdd_r];
    regressor_in::<ColumnMajor>(model, ws, plan, states, y.as_mut_slice(), f0.as_mut_slice())
}

/// [`projected_regressor_into`] with Y written row-major into `y_rows` (n · p values, entry
/// (j, c) at j · p + c: the layout of a C-order array) and f0 into `f0` (n values).
///
/// # Errors
/// As [`projected_regressor_into`].
#[allow(
    clippy::too_many_arguments,
    reason = "the four state vectors of the Slotine–Li regressor and two outputs"
)]
pub fn projected_regressor_rows_into(
    model: &Model,
    ws: &mut Workspace,
    plan: &RegressorPlan,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    y_rows: &mut [f64],
    f0: &mut [f64],
) -> Result<(), DynamicsError> {
    validate::output_len(
        "regressor (row-major)",
        y_rows.len(),
        model.ndof() * plan.nparams,
    )?;
    regressor_in::<RowMajor>(model, ws, plan, [q, qd, qd_r, qdd_r], y_rows, f0)
}

/// Where entry (row j, column c) of the n × p matrix Y lives in its buffer.
trait Layout {
    fn at(n: usize, p: usize, j: usize, c: usize) -> usize;
}

/// nalgebra's layout: column c is entries c · n .. (c + 1) · n.
struct ColumnMajor;

impl Layout for ColumnMajor {
    #[inline]
    fn at(n: usize, _p: usize, j: usize, c: usize) -> usize {
        c * n + j
    }
}

/// A C-order array's layout: row j is entries j · p .. (j + 1) · p.
struct RowMajor;

impl Layout for RowMajor {
    #[inline]
    fn at(_n: usize, p: usize, j: usize, c: usize) -> usize {
        j * p + c
    }
}

/// The pair-by-pair evaluation (see the module doc) into a Y buffer of layout `L` whose length
/// the caller has checked; `states` = (q, q̇, q̇_r, q̈_r).
fn regressor_in<L: Layout>(
    model: &Model,
    ws: &mut Workspace,
    plan: &RegressorPlan,
    states: [&[f64]; 4],
    y: &mut [f64],
    f0: &mut [f64],
) -> Result<(), DynamicsError> {
    let [q, qd, qd_r, qdd_r] = states;
    let (n, p) = (model.ndof(), plan.nparams);
    validate::workspace(ws.nbodies, n)?;
    validate::output_len("plan bodies", plan.nbodies, n)?;
    if plan.parents != model.parents {
        return Err(DynamicsError::DimensionMismatch {
            what: "regressor plan",
            expected: "the tree it was built for".to_owned(),
            got: "a model with other parents".to_owned(),
        });
    }
    validate::vectors(n, &[("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)])?;
    validate::output_len("f0", f0.len(), n)?;
    // forward pass: actual and reference velocities, reference accelerations; the world
    // subspaces of the ancestor joints
    kinematics_with_base_unchecked(model, ws, q);
    forward_pass(model, ws, qd, Reference::Rates(qd_r), qdd_r, true);
    for &j in &plan.ancestors {
        world::motion_subspace(model, ws, j);
    }
    // zeroed in pieces of at most 2 KiB: glibc's memset then stores whole vector registers,
    // above that it switches to `rep stosb`, which instruction counts charge byte by byte
    for piece in y.chunks_mut(ZEROING_PIECE) {
        piece.fill(0.0);
    }
    f0.fill(0.0);
    for terms in &plan.bodies {
        let i = terms.body;
        let (v, w, a) = (&ws.v[i], &ws.w[i], &ws.a[i]);
        let rows = &plan.row_entries[terms.rows.clone()];
        let x_base = &ws.x_base[i];
        let k = (terms.block.is_some() || !rows.is_empty()).then(|| BodyRegressor::new(v, w, a));
        let force_terms = &plan.force_terms[terms.forces.clone()];
        ws.f_cols.clear();
        ws.f_cols.extend(
            force_terms
                .iter()
                .map(|(direction, _)| body_force(direction, v, w, a)),
        );
        let mut j = i;
        loop {
            // joint j's motion in body i's coordinates: the joint's own axis when j = i (a
            // prismatic joint's has no angular part)
            let m = &if j == i {
                model.joints[i].motion(1.0)
            } else {
                let s = &ws.s_world[j];
                match model.joints[j].kind {
                    JointKind::Prismatic => Motion::new(Vector3::zeros(), x_base.rot * s.lin),
                    JointKind::Revolute => x_base.apply_motion(s),
                }
            };
            if let Some(k) = &k {
                let row = k.row(m);
                if let Some(c) = terms.block {
                    for (offset, value) in row.into_iter().enumerate() {
                        y[L::at(n, p, j, c + offset)] = value;
                    }
                }
                for e in rows {
                    y[L::at(n, p, j, e.column)] += e.weight * row[e.param];
                }
            }
            for ((_, target), f) in force_terms.iter().zip(&ws.f_cols) {
                let value = m.dot(f);
                match *target {
                    Target::Column(c) => y[L::at(n, p, j, c)] += value,
                    Target::Offset => f0[j] += value,
                }
            }
            match model.parents[j] {
                Some(parent) => j = parent,
                None => break,
            }
        }
    }
    Ok(())
}
