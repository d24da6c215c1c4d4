//! A link's `<inertial>` as a spatial inertia about the link frame's origin, in link
//! coordinates. The URDF gives the mass m, the centre-of-mass frame C (origin c, axes R_C from
//! `<origin xyz rpy>`) and the inertia tensor I_C about the centre of mass in C's axes; in link
//! axes it is R_C I_C R_Cᵀ, and about the link origin Ī_O = R_C I_C R_Cᵀ + m [c×][c×]ᵀ
//! (parallel-axis theorem, Featherstone eq. 2.63; [`Inertia::from_com`]).
//!
//! Checks: a negative or non-finite mass is rejected; a zero mass is accepted only with a zero
//! tensor (a massless frame link, common in real URDFs); a positive mass needs a symmetric
//! positive definite I_C.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::error::{At, UrdfError};
use super::pose::rpy_rotation;
use crate::spatial::Inertia;

/// Relative rounding allowed below zero in the smallest principal moment.
const ROUNDING: f64 = 1e-12;

/// The link's inertia about its origin, or `None` for a massless link.
///
/// # Errors
/// [`UrdfError::BadMass`], [`UrdfError::InertiaNotPositiveDefinite`].
pub(crate) fn link_inertia(link: &urdf_rs::Link, at: At) -> Result<Option<Inertia>, UrdfError> {
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    let t = &inertial.inertia;
    let tensor = Matrix3::new(
        t.ixx, t.ixy, t.ixz, //
        t.ixy, t.iyy, t.iyz, //
        t.ixz, t.iyz, t.izz,
    );
    let bad_mass = |problem| UrdfError::BadMass {
        link: link.name.clone(),
        mass,
        problem,
        at,
    };
    let finite_pose = super::pose::is_finite(*inertial.origin.xyz, *inertial.origin.rpy);
    if !mass.is_finite() || !tensor.iter().all(|v| v.is_finite()) || !finite_pose {
        return Err(bad_mass("not finite (or its inertia or origin is not)"));
    }
    if mass < 0.0 {
        return Err(bad_mass("negative"));
    }
    if mass == 0.0 {
        return if tensor == Matrix3::zeros() {
            Ok(None)
        } else {
            Err(bad_mass("zero with a non-zero inertia tensor"))
        };
    }
    let eigenvalues = SymmetricEigen::new(tensor).eigenvalues;
    let (smallest, largest) = (eigenvalues.min(), eigenvalues.max());
    if !(largest > 0.0 && smallest >= -ROUNDING * largest) {
        return Err(UrdfError::InertiaNotPositiveDefinite {
            link: link.name.clone(),
            smallest,
            at,
        });
    }
    let rpy = *inertial.origin.rpy;
    let about_com = if rpy == [0.0; 3] {
        tensor
    } else {
        let r = rpy_rotation(rpy);
        r * tensor * r.transpose()
    };
    Ok(Some(Inertia::from_com(
        mass,
        Vector3::from(*inertial.origin.xyz),
        about_com,
    )))
}
