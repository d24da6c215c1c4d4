//! LU factorisation with partial pivoting of the shifted matrices σ I − J (σ real or complex)
//! into preallocated storage, and the solves with it: the iteration matrices of RADAU5
//! ([`Radau5`](super::Radau5)), refactorised whenever the step size changes.
//!
//! Algorithm: Gaussian elimination with row interchanges (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., 2013, Algorithm 3.4.1), P A = L U with unit lower-triangular L
//! stored below the diagonal and U on and above it; the pivot is the entry of largest
//! magnitude |re| + |im| in its column (the choice of LAPACK's `zgetrf`, which avoids a square
//! root). Storage is row-major, so the elimination update and both substitutions run over
//! contiguous rows. The reciprocal of each pivot is kept, so that the solves only multiply.
//!
//! Nothing allocates after [`ShiftedLu::new`]: a factorisation overwrites the previous one.

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::{Complex, DMatrix};

/// A scalar of the factorisation: f64 or `Complex<f64>`.
pub trait LuScalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// 0.
    const ZERO: Self;
    /// The real number `v`.
    fn from_real(v: f64) -> Self;
    /// |re| + |im| (the pivot's size).
    fn magnitude(self) -> f64;
    /// 1/self (self ≠ 0).
    fn recip(self) -> Self;
}

impl LuScalar for f64 {
    const ZERO: Self = 0.0;
    fn from_real(v: f64) -> Self {
        v
    }
    fn magnitude(self) -> f64 {
        self.abs()
    }
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl LuScalar for Complex<f64> {
    const ZERO: Self = Complex { re: 0.0, im: 0.0 };
    fn from_real(v: f64) -> Self {
        Complex::new(v, 0.0)
    }
    fn magnitude(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    fn recip(self) -> Self {
        // scaled (Smith's) reciprocal: no overflow for large entries
        if self.re.abs() >= self.im.abs() {
            let r = self.im / self.re;
            let d = self.re + self.im * r;
            Complex::new(1.0 / d, -r / d)
        } else {
            let r = self.re / self.im;
            let d = self.re * r + self.im;
            Complex::new(r / d, -1.0 / d)
        }
    }
}

/// The factors P(σ I − J) = L U of an n × n matrix, in preallocated storage.
#[derive(Debug, Clone)]
pub struct ShiftedLu<T> {
    n: usize,
    /// L (strictly below the diagonal) and U (on and above it), row-major, n × n.
    lu: Vec<T>,
    /// 1/U[k][k].
    inv_diag: Vec<T>,
    /// Row k of the factors is row `perm[k]` of the matrix.
    perm: Vec<usize>,
    /// The last factorisation succeeded (every pivot non-zero and finite).
    ok: bool,
}

impl<T: LuScalar> ShiftedLu<T> {
    /// Storage for n × n factors (nothing factorised yet).
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![T::ZERO; n * n],
            inv_diag: vec![T::ZERO; n],
            perm: (0..n).collect(),
            ok: false,
        }
    }

    /// Whether the last factorisation succeeded (false before the first one).
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.ok
    }

    /// Factorise σ I − J for `jac` = J (n × n). Returns false (and the factors are unusable)
    /// when a pivot is zero or not finite: σ I − J is singular to working precision, or J
    /// holds non-finite entries, or `jac` is not n × n.
    pub fn factor_shifted(&mut self, jac: &DMatrix<f64>, sigma: T) -> bool {
        let n = self.n;
        self.ok = false;
        if jac.nrows() != n || jac.ncols() != n {
            return false;
        }
        for (j, col) in jac.column_iter().enumerate() {
            for (i, &v) in col.iter().enumerate() {
                self.lu[i * n + j] = T::from_real(-v);
            }
        }
        for k in 0..n {
            self.lu[k * n + k] = self.lu[k * n + k] + sigma;
            self.perm[k] = k;
        }
        for k in 0..n {
            // pivot: largest magnitude in column k at or below the diagonal
            let (mut p, mut best) = (k, self.lu[k * n + k].magnitude());
            for i in k + 1..n {
                let m = self.lu[i * n + k].magnitude();
                if m > best {
                    (p, best) = (i, m);
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            if p != k {
                let (upper, lower) = self.lu.split_at_mut(p * n);
                upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
                self.perm.swap(k, p);
            }
            let inv = self.lu[k * n + k].recip();
            self.inv_diag[k] = inv;
            let (head, tail) = self.lu.split_at_mut((k + 1) * n);
            let pivot_row = &head[k * n + k + 1..(k + 1) * n];
            for row in tail.chunks_exact_mut(n) {
                let l = row[k] * inv;
                row[k] = l;
                for (r, &u) in row[k + 1..].iter_mut().zip(pivot_row) {
                    *r = *r - l * u;
                }
            }
        }
        self.ok = true;
        true
    }

    /// Solve (σ I − J) x = b in place (`b` becomes x; length n), with `scratch` (length n)
    /// for the permuted right-hand side. Does nothing unless the last factorisation succeeded
    /// and the lengths are n.
    pub fn solve_in_place(&self, b: &mut [T], scratch: &mut [T]) {
        let n = self.n;
        if !self.ok || b.len() != n || scratch.len() != n {
            return;
        }
        for (s, &p) in scratch.iter_mut().zip(&self.perm) {
            *s = b[p];
        }
        // L y = P b (unit diagonal)
        for i in 1..n {
            let row = &self.lu[i * n..i * n + i];
            let mut acc = scratch[i];
            for (&l, &y) in row.iter().zip(&scratch[..i]) {
                acc = acc - l * y;
            }
            scratch[i] = acc;
        }
        // U x = y
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let mut acc = scratch[i];
            for (&u, &x) in row.iter().zip(&scratch[i + 1..]) {
                acc = acc - u * x;
            }
            scratch[i] = acc * self.inv_diag[i];
        }
        b.copy_from_slice(scratch);
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Complex, DMatrix, DVector};

    use super::ShiftedLu;

    /// A deterministic, non-symmetric n × n test matrix with entries in [−1, 1].
    fn test_matrix(n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed;
        DMatrix::from_fn(n, n, |_, _| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1_u64 << 52) as f64 - 1.0
        })
    }

    #[test]
    fn real_solve_matches_nalgebra() {
        for (n, seed) in [(1, 1), (5, 2), (31, 3)] {
            let jac = test_matrix(n, seed);
            let sigma = 0.7;
            let a = DMatrix::identity(n, n) * sigma - &jac;
            let b = DVector::from_fn(n, |i, _| (i as f64 + 1.0).sin());
            let expected = a.clone().lu().solve(&b).expect("invertible");
            let mut lu = ShiftedLu::new(n);
            assert!(lu.factor_shifted(&jac, sigma));
            let (mut x, mut scratch) = (b.as_slice().to_vec(), vec![0.0; n]);
            lu.solve_in_place(&mut x, &mut scratch);
            let residual = (&a * DVector::from_column_slice(&x) - &b).amax();
            let diff = (DVector::from_column_slice(&x) - &expected).amax();
            assert!(
                residual < 1e-12 * n as f64,
                "n = {n}: residual {residual:e}"
            );
            assert!(diff < 1e-10, "n = {n}: differs from nalgebra by {diff:e}");
        }
    }

    #[test]
    fn complex_solve_matches_nalgebra() {
        let n = 31;
        let jac = test_matrix(n, 4) * 50.0;
        let sigma = Complex::new(3.0, 2.5);
        let a = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                sigma
            } else {
                Complex::new(0.0, 0.0)
            };
            d - Complex::new(jac[(i, j)], 0.0)
        });
        let b = DVector::from_fn(n, |i, _| Complex::new((i as f64).cos(), 0.5 * i as f64));
        let expected = a.clone().lu().solve(&b).expect("invertible");
        let mut lu = ShiftedLu::new(n);
        assert!(lu.factor_shifted(&jac, sigma));
        let (mut x, mut scratch) = (b.as_slice().to_vec(), vec![Complex::new(0.0, 0.0); n]);
        lu.solve_in_place(&mut x, &mut scratch);
        let diff = x
            .iter()
            .zip(expected.iter())
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max);
        let size = expected.iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert!(diff < 1e-10 * size, "differs by {diff:e}");
    }

    #[test]
    fn a_zero_leading_entry_is_pivoted_and_a_singular_matrix_is_reported() {
        // σ I − J = [[0, 1], [1, 0]] needs a row interchange
        let jac = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
        let mut lu = ShiftedLu::new(2);
        assert!(lu.factor_shifted(&jac, 1.0));
        let (mut x, mut scratch) = (vec![2.0, 3.0], vec![0.0; 2]);
        lu.solve_in_place(&mut x, &mut scratch);
        assert_eq!(x, vec![3.0, 2.0]);
        // σ I − J = 0 for J = σ I
        let jac = DMatrix::identity(3, 3) * 2.0;
        let mut lu = ShiftedLu::new(3);
        assert!(!lu.factor_shifted(&jac, 2.0));
        assert!(!lu.is_ok());
        // a solve with unusable factors leaves the right-hand side alone
        let (mut x, mut scratch) = (vec![1.0, 2.0, 3.0], vec![0.0; 3]);
        lu.solve_in_place(&mut x, &mut scratch);
        assert_eq!(x, vec![1.0, 2.0, 3.0]);
        // and the wrong size is refused
        assert!(!lu.factor_shifted(&DMatrix::zeros(2, 2), 1.0));
    }

    #[test]
    fn the_complex_reciprocal_is_accurate_for_both_orderings() {
        use super::LuScalar;
        for z in [
            Complex::new(3.0, -4.0),
            Complex::new(1e-3, 7e2),
            Complex::new(-2.0, 0.0),
        ] {
            let r = z.recip();
            assert!((r * z - Complex::new(1.0, 0.0)).norm() < 1e-15);
        }
    }
}
