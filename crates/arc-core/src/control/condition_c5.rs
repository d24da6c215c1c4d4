//! Condition (C5) of Theorem 1: the compensator's error-system matrix
//! A_z = [[A_c, B_c], [−C_c, −D_c]] (eq. (10)) is Hurwitz. The check always terminates:
//!
//! - when A_c, B_c, C_c, D_c are all diagonal (the paper's gains, and every gain given per
//!   joint), A_z is a permutation of n blocks [[a, b], [−c, −d]] (a = A_c[i,i], …), each
//!   Hurwitz iff its trace a − d < 0 and its determinant b c − a d > 0 (the Routh–Hurwitz
//!   conditions of s² + (d − a) s + (b c − a d)); exact, no eigenvalues;
//! - otherwise, the Schur form with an iteration limit, and the Lyapunov criterion when that
//!   iteration does not converge (`crate::stability::is_hurwitz`).
//!
//! A failure is a [`ControlError::InvalidGain`] for `A_z` whose reason names the gains'
//! entries (e.g. B_c = 0 with the other paper gains: determinant B_c[0,0]·C_c[0,0] −
//! A_c[0,0]·D_c[0,0] = 0).

use nalgebra::DMatrix;

use crate::control::ControlError;
use crate::stability::{lyapunov_criterion, spectral_abscissa};

/// Whether every off-diagonal entry of `m` is exactly zero.
fn is_diagonal(m: &DMatrix<f64>) -> bool {
    m.iter()
        .enumerate()
        .all(|(k, v)| *v == 0.0 || k % m.nrows() == k / m.nrows())
}

/// The error of a failed (C5).
fn not_hurwitz(reason: String) -> ControlError {
    ControlError::gain(
        "A_z",
        format!("A_z = [[A_c, B_c], [-C_c, -D_c]] is not Hurwitz (condition C5): {reason}"),
    )
}

/// Checks (C5) for finite n × n gains (shapes and finiteness checked by the caller); `a_z` is
/// A_z built from them.
///
/// # Errors
/// [`ControlError::InvalidGain`] for `A_z` when A_z is not Hurwitz.
pub(crate) fn check_condition_c5(
    a_c: &DMatrix<f64>,
    b_c: &DMatrix<f64>,
    c_c: &DMatrix<f64>,
    d_c: &DMatrix<f64>,
    a_z: &DMatrix<f64>,
) -> Result<(), ControlError> {
    if [a_c, b_c, c_c, d_c].into_iter().all(is_diagonal) {
        for i in 0..a_c.nrows() {
            let (a, b, c, d) = (a_c[(i, i)], b_c[(i, i)], c_c[(i, i)], d_c[(i, i)]);
            let trace = a - d;
            if trace >= 0.0 {
                return Err(not_hurwitz(format!(
                    "joint {i}: trace A_c[{i},{i}] - D_c[{i},{i}] = {a} - {d} = {trace:e} >= 0"
                )));
            }
            let det = b * c - a * d;
            if det <= 0.0 {
                return Err(not_hurwitz(format!(
                    "joint {i}: determinant B_c[{i},{i}]*C_c[{i},{i}] - A_c[{i},{i}]*D_c[{i},{i}] \
                     = {b}*{c} - {a}*{d} = {det:e} <= 0"
                )));
            }
        }
        return Ok(());
    }
    match spectral_abscissa(a_z) {
        Some(abscissa) if abscissa < 0.0 => Ok(()),
        Some(abscissa) => Err(not_hurwitz(format!(
            "largest eigenvalue real part {abscissa:e} >= 0"
        ))),
        None if lyapunov_criterion(a_z) => Ok(()),
        None => Err(not_hurwitz(
            "the Schur iteration did not converge and A_z^T P + P A_z = -I has no positive \
             definite solution"
                .into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::is_hurwitz;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn a_z(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, d: &DMatrix<f64>) -> DMatrix<f64> {
        let n = a.nrows();
        let mut m = DMatrix::zeros(2 * n, 2 * n);
        m.view_mut((0, 0), (n, n)).copy_from(a);
        m.view_mut((0, n), (n, n)).copy_from(b);
        m.view_mut((n, 0), (n, n)).copy_from(&(-c));
        m.view_mut((n, n), (n, n)).copy_from(&(-d));
        m
    }

    fn check(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, d: &DMatrix<f64>) -> bool {
        check_condition_c5(a, b, c, d, &a_z(a, b, c, d)).is_ok()
    }

    /// The closed form: the roots of s² + (d − a) s + (b c − a d) have negative real parts.
    fn block_roots_stable(a: f64, b: f64, c: f64, d: f64) -> bool {
        let (p, q) = (d - a, b * c - a * d);
        let disc = p * p - 4.0 * q;
        let largest_re = if disc >= 0.0 {
            (-p + disc.sqrt()) / 2.0
        } else {
            -p / 2.0
        };
        largest_re < 0.0
    }

    #[test]
    fn diagonal_criterion_matches_the_block_roots_and_the_general_test() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut stable, mut unstable) = (0, 0);
        for _ in 0..1000 {
            let n = rng.random_range(1..=4);
            let diag = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| {
                DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |_, _| {
                    rng.random_range(lo..hi)
                }))
            };
            let a = diag(&mut rng, -5.0, 5.0);
            let b = diag(&mut rng, -50.0, 150.0);
            let c = diag(&mut rng, 0.2, 2.0);
            let d = diag(&mut rng, -10.0, 30.0);
            let reference =
                (0..n).all(|i| block_roots_stable(a[(i, i)], b[(i, i)], c[(i, i)], d[(i, i)]));
            assert_eq!(check(&a, &b, &c, &d), reference);
            let abscissa = spectral_abscissa(&a_z(&a, &b, &c, &d)).unwrap();
            if abscissa.abs() > 1e-6 {
                assert_eq!(is_hurwitz(&a_z(&a, &b, &c, &d)), reference);
            }
            if reference {
                stable += 1;
            } else {
                unstable += 1;
            }
        }
        assert!(stable > 150 && unstable > 150, "{stable} / {unstable}");
    }

    #[test]
    fn general_path_matches_the_lyapunov_criterion_on_random_coupled_gains() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let (mut stable, mut unstable) = (0, 0);
        for _ in 0..300 {
            let n = rng.random_range(1..=4);
            let mut r = |lo: f64, hi: f64| DMatrix::from_fn(n, n, |_, _| rng.random_range(lo..hi));
            let a = r(-1.0, 1.0);
            let b = r(-1.0, 1.0) + DMatrix::identity(n, n) * 20.0;
            let c = DMatrix::identity(n, n) + r(-0.3, 0.3);
            let d = r(-1.0, 1.0) + DMatrix::identity(n, n) * r(-4.0, 12.0)[(0, 0)];
            let m = a_z(&a, &b, &c, &d);
            let abscissa = spectral_abscissa(&m).unwrap();
            if abscissa.abs() < 1e-6 {
                continue;
            }
            let reference = lyapunov_criterion(&m);
            assert_eq!(reference, abscissa < 0.0);
            assert_eq!(check(&a, &b, &c, &d), reference);
            if reference {
                stable += 1;
            } else {
                unstable += 1;
            }
        }
        assert!(stable > 30 && unstable > 30, "{stable} / {unstable}");
    }
}
