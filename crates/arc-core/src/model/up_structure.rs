//! The structure of X_up = X_J(q) X_tree that the joint and its tree transform fix for every q
//! (Featherstone §4.4, Table 4.1), so that the recursions apply X_up with fewer products than a
//! general Plücker transform X = [E 0; −E[r×] E]:
//!
//! - a prismatic joint on a tree transform without rotation: E = 1, so X m = (ω; v − r × ω)
//!   and Xᵀ f = (n + r × f; f);
//! - a revolute joint about a coordinate axis e_k on a tree transform without rotation: E is the
//!   elementary rotation about e_k (`rot_x`, `rot_y`, `rot_z`), which mixes only the two other
//!   coordinates (a, b) = (k + 1, k + 2) mod 3: (E u)_a = c u_a + s u_b, (E u)_b = −s u_a + c u_b,
//!   (E u)_k = u_k, with c = E_aa and s = E_ab read from the transform itself.
//!
//! Everything else (a tree rotation, a general axis) is applied as a general transform.

use nalgebra::{Matrix3, Vector3};

use super::{Joint, JointAxis, JointKind};
use crate::spatial::{Force, Motion, Transform};

/// What is known of X_up's rotation (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UpStructure {
    /// E = 1.
    Translation,
    /// E is the elementary rotation about coordinate axis `index` (0, 1, 2 for x, y, z).
    AxisRotation {
        /// The axis.
        index: usize,
    },
    /// No known structure.
    General,
}

/// E_index(θ) M for the elementary rotation E about coordinate axis `index` with
/// (sin θ, cos θ) = (`s`, `c`): rows A and B of M mixed, row `index` kept.
#[inline]
pub(crate) fn elementary_times(index: usize, s: f64, c: f64, m: &Matrix3<f64>) -> Matrix3<f64> {
    fn rows<const A: usize, const B: usize>(s: f64, c: f64, m: &Matrix3<f64>) -> Matrix3<f64> {
        let mut out = *m;
        for j in 0..3 {
            out[(A, j)] = c * m[(A, j)] + s * m[(B, j)];
            out[(B, j)] = c * m[(B, j)] - s * m[(A, j)];
        }
        out
    }
    match index {
        0 => rows::<1, 2>(s, c, m),
        1 => rows::<2, 0>(s, c, m),
        _ => rows::<0, 1>(s, c, m),
    }
}

/// E u (`TRANSPOSE`: Eᵀ u) for E the elementary rotation mixing coordinates A and B
/// (c = E_AA, s = E_AB); constant indices, so no bounds checks and no stores through an index.
#[inline]
fn mix<const A: usize, const B: usize, const TRANSPOSE: bool>(
    e: &Matrix3<f64>,
    u: &Vector3<f64>,
) -> Vector3<f64> {
    let (c, s) = (e[(A, A)], if TRANSPOSE { -e[(A, B)] } else { e[(A, B)] });
    let mut out = *u;
    out[A] = c * u[A] + s * u[B];
    out[B] = c * u[B] - s * u[A];
    out
}

/// E u or Eᵀ u for the elementary rotation about axis `index`.
#[inline]
fn elementary<const TRANSPOSE: bool>(
    e: &Matrix3<f64>,
    index: usize,
    u: &Vector3<f64>,
) -> Vector3<f64> {
    match index {
        0 => mix::<1, 2, TRANSPOSE>(e, u),
        1 => mix::<2, 0, TRANSPOSE>(e, u),
        _ => mix::<0, 1, TRANSPOSE>(e, u),
    }
}

impl UpStructure {
    /// The structure of X_J(q) X_tree for `joint` after `x_tree`.
    pub(crate) fn of(joint: &Joint, x_tree: &Transform) -> Self {
        if x_tree.rot != Matrix3::identity() {
            return Self::General;
        }
        match (joint.kind, joint.axis) {
            (JointKind::Prismatic, _) => Self::Translation,
            (JointKind::Revolute, JointAxis::Coordinate { index, .. }) => {
                Self::AxisRotation { index }
            }
            (JointKind::Revolute, JointAxis::General(_)) => Self::General,
        }
    }

    /// X m for the transform `x` of this structure.
    #[inline(always)]
    pub(crate) fn apply_motion(self, x: &Transform, m: &Motion) -> Motion {
        match self {
            Self::Translation => Motion {
                ang: m.ang,
                lin: m.lin - x.trans.cross(&m.ang),
            },
            Self::AxisRotation { index } => Motion {
                ang: elementary::<false>(&x.rot, index, &m.ang),
                lin: elementary::<false>(&x.rot, index, &(m.lin - x.trans.cross(&m.ang))),
            },
            Self::General => x.apply_motion(m),
        }
    }

    /// Xᵀ f for the transform `x` of this structure.
    #[inline(always)]
    pub(crate) fn transpose_apply_force(self, x: &Transform, f: &Force) -> Force {
        match self {
            Self::Translation => Force {
                ang: f.ang + x.trans.cross(&f.lin),
                lin: f.lin,
            },
            Self::AxisRotation { index } => {
                let lin = elementary::<true>(&x.rot, index, &f.lin);
                Force {
                    ang: elementary::<true>(&x.rot, index, &f.ang) + x.trans.cross(&lin),
                    lin,
                }
            }
            Self::General => x.transpose_apply_force(f),
        }
    }
}
