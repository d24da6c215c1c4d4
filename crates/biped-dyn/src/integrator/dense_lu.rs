//! LU factorisation with partial pivoting of the shifted matrices σ I − J (σ real, or complex
//! with J real) into preallocated storage, and the solves with it: the iteration matrices of
//! RADAU5 ([`Radau5`](super::Radau5)), refactorised whenever the step size changes.
//!
//! Algorithm: Gaussian elimination with row interchanges (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., 2013, Algorithm 3.4.1), P A = L U with unit lower-triangular L
//! stored below the diagonal and U on and above it; the pivot is the entry of largest
//! magnitude |re| + |im| in its column (the choice of LAPACK's `zgetrf`, which avoids a square
//! root). Storage is row-major, so the elimination update and both substitutions run over
//! contiguous rows; complex matrices and vectors are held as separate real and imaginary
//! parts, so that these loops are plain (vectorisable) f64 arithmetic. The reciprocal of each
//! pivot is kept, so that the solves only multiply.
//!
//! Nothing allocates after construction: a factorisation overwrites the previous one.

use nalgebra::DMatrix;

/// Copy −J (n × n, column-major) into row-major `out`. False if `jac` is not n × n.
fn negated_row_major(jac: &DMatrix<f64>, n: usize, out: &mut [f64]) -> bool {
    if jac.nrows() != n || jac.ncols() != n {
        return false;
    }
    for (j, col) in jac.column_iter().enumerate() {
        for (i, &v) in col.iter().enumerate() {
            out[i * n + j] = -v;
        }
    }
    true
}

/// The index of the largest `size(i)` for i in k..n, and that size.
fn pivot(k: usize, n: usize, size: impl Fn(usize) -> f64) -> (usize, f64) {
    let (mut p, mut best) = (k, size(k));
    for i in k + 1..n {
        let m = size(i);
        if m > best {
            (p, best) = (i, m);
        }
    }
    (p, best)
}

/// Swap rows k and p (k < p) of the row-major n-column matrix `a`.
fn swap_rows(a: &mut [f64], n: usize, k: usize, p: usize) {
    let (upper, lower) = a.split_at_mut(p * n);
    upper[k * n..(k + 1) * n].swap_with_slice(&mut lower[..n]);
}

/// The factors P(σ I − J) = L U of a real n × n matrix, σ real.
#[derive(Debug, Clone)]
pub struct RealLu {
    n: usize,
    /// L (strictly below the diagonal) and U (on and above it), row-major, n × n.
    lu: Vec<f64>,
    /// 1/U[k][k].
    inv_diag: Vec<f64>,
    /// Row k of the factors is row `perm[k]` of the matrix.
    perm: Vec<usize>,
    /// Permuted right-hand side (solve scratch).
    y: Vec<f64>,
    /// The last factorisation succeeded (every pivot non-zero and finite).
    ok: bool,
}

impl RealLu {
    /// Storage for n × n factors (nothing factorised yet).
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            inv_diag: vec![0.0; n],
            perm: (0..n).collect(),
            y: vec![0.0; n],
            ok: false,
        }
    }

    /// Whether the last factorisation succeeded (false before the first one).
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.ok
    }

    /// Factorise σ I − J for `jac` = J (n × n). Returns false (and the factors are unusable)
    /// when a pivot is zero or not finite — σ I − J singular to working precision or J not
    /// finite — or when `jac` is not n × n.
    pub fn factor_shifted(&mut self, jac: &DMatrix<f64>, sigma: f64) -> bool {
        let n = self.n;
        self.ok = false;
        if !negated_row_major(jac, n, &mut self.lu) {
            return false;
        }
        for k in 0..n {
            self.lu[k * n + k] += sigma;
            self.perm[k] = k;
        }
        for k in 0..n {
            let (p, best) = pivot(k, n, |i| self.lu[i * n + k].abs());
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            if p != k {
                swap_rows(&mut self.lu, n, k, p);
                self.perm.swap(k, p);
            }
            let inv = 1.0 / self.lu[k * n + k];
            self.inv_diag[k] = inv;
            let (head, tail) = self.lu.split_at_mut((k + 1) * n);
            let pivot_row = &head[k * n + k + 1..(k + 1) * n];
            for row in tail.chunks_exact_mut(n) {
                let l = row[k] * inv;
                row[k] = l;
                for (r, &u) in row[k + 1..].iter_mut().zip(pivot_row) {
                    *r -= l * u;
                }
            }
        }
        self.ok = true;
        true
    }

    /// Solve (σ I − J) x = b in place (`b` becomes x; length n). Does nothing unless the
    /// last factorisation succeeded and `b` has length n.
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        let n = self.n;
        if !self.ok || b.len() != n {
            return;
        }
        let y = &mut self.y;
        for (s, &p) in y.iter_mut().zip(&self.perm) {
            *s = b[p];
        }
        for i in 1..n {
            let row = &self.lu[i * n..i * n + i];
            let dot: f64 = row.iter().zip(&y[..i]).map(|(l, v)| l * v).sum();
            y[i] -= dot;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let dot: f64 = row.iter().zip(&y[i + 1..]).map(|(u, v)| u * v).sum();
            y[i] = (y[i] - dot) * self.inv_diag[i];
        }
        b.copy_from_slice(y);
    }
}

/// The factors P(σ I − J) = L U of a complex n × n matrix, σ = σ_re + i σ_im complex and J
/// real, held as real and imaginary parts.
#[derive(Debug, Clone)]
pub struct ComplexLu {
    n: usize,
    /// Real and imaginary parts of L and U, row-major, n × n.
    re: Vec<f64>,
    im: Vec<f64>,
    /// 1/U[k][k] (real, imaginary).
    inv_re: Vec<f64>,
    inv_im: Vec<f64>,
    /// Row k of the factors is row `perm[k]` of the matrix.
    perm: Vec<usize>,
    /// Permuted right-hand side (solve scratch).
    y_re: Vec<f64>,
    y_im: Vec<f64>,
    /// The last factorisation succeeded.
    ok: bool,
}

/// 1/(a + ib) by Smith's scaling (no overflow for large parts).
fn complex_recip(a: f64, b: f64) -> (f64, f64) {
    if a.abs() >= b.abs() {
        let r = b / a;
        let d = a + b * r;
        (1.0 / d, -r / d)
    } else {
        let r = a / b;
        let d = a * r + b;
        (r / d, -1.0 / d)
    }
}

impl ComplexLu {
    /// Storage for n × n factors (nothing factorised yet).
    #[must_use]
    pub fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            n,
            re: vec![0.0; n * n],
            im: vec![0.0; n * n],
            inv_re: v(),
            inv_im: v(),
            perm: (0..n).collect(),
            y_re: v(),
            y_im: v(),
            ok: false,
        }
    }

    /// Whether the last factorisation succeeded (false before the first one).
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.ok
    }

    /// Factorise (σ_re + i σ_im) I − J for `jac` = J (real, n × n). False as for
    /// [`RealLu::factor_shifted`].
    pub fn factor_shifted(&mut self, jac: &DMatrix<f64>, sigma_re: f64, sigma_im: f64) -> bool {
        let n = self.n;
        self.ok = false;
        if !negated_row_major(jac, n, &mut self.re) {
            return false;
        }
        self.im.fill(0.0);
        for k in 0..n {
            self.re[k * n + k] += sigma_re;
            self.im[k * n + k] = sigma_im;
            self.perm[k] = k;
        }
        for k in 0..n {
            let (re, im) = (&self.re, &self.im);
            let (p, best) = pivot(k, n, |i| re[i * n + k].abs() + im[i * n + k].abs());
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            if p != k {
                swap_rows(&mut self.re, n, k, p);
                swap_rows(&mut self.im, n, k, p);
                self.perm.swap(k, p);
            }
            let (ir, ii) = complex_recip(self.re[k * n + k], self.im[k * n + k]);
            self.inv_re[k] = ir;
            self.inv_im[k] = ii;
            let (head_re, tail_re) = self.re.split_at_mut((k + 1) * n);
            let (head_im, tail_im) = self.im.split_at_mut((k + 1) * n);
            let u_re = &head_re[k * n + k + 1..(k + 1) * n];
            let u_im = &head_im[k * n + k + 1..(k + 1) * n];
            for (row_re, row_im) in tail_re.chunks_exact_mut(n).zip(tail_im.chunks_exact_mut(n)) {
                let (a, b) = (row_re[k], row_im[k]);
                let (lr, li) = (a * ir - b * ii, a * ii + b * ir);
                row_re[k] = lr;
                row_im[k] = li;
                let rows = row_re[k + 1..].iter_mut().zip(row_im[k + 1..].iter_mut());
                for ((r, i), (&ur, &ui)) in rows.zip(u_re.iter().zip(u_im)) {
                    *r -= lr * ur - li * ui;
                    *i -= lr * ui + li * ur;
                }
            }
        }
        self.ok = true;
        true
    }

    /// Solve (σ I − J)(x_re + i x_im) = b_re + i b_im in place (`b_re`, `b_im` become x; each
    /// of length n). Does nothing unless the last factorisation succeeded and the lengths
    /// are n.
    pub fn solve_in_place(&mut self, b_re: &mut [f64], b_im: &mut [f64]) {
        let n = self.n;
        if !self.ok || b_re.len() != n || b_im.len() != n {
            return;
        }
        let (yr, yi) = (&mut self.y_re, &mut self.y_im);
        for (k, &p) in self.perm.iter().enumerate() {
            yr[k] = b_re[p];
            yi[k] = b_im[p];
        }
        for i in 1..n {
            let (lr, li) = (&self.re[i * n..i * n + i], &self.im[i * n..i * n + i]);
            let (mut sr, mut si) = (0.0, 0.0);
            for ((&a, &b), (&c, &d)) in lr.iter().zip(li).zip(yr[..i].iter().zip(&yi[..i])) {
                sr += a * c - b * d;
                si += a * d + b * c;
            }
            yr[i] -= sr;
            yi[i] -= si;
        }
        for i in (0..n).rev() {
            let span = i * n + i + 1..(i + 1) * n;
            let (ur, ui) = (&self.re[span.clone()], &self.im[span]);
            let (mut sr, mut si) = (0.0, 0.0);
            for ((&a, &b), (&c, &d)) in ur.iter().zip(ui).zip(yr[i + 1..].iter().zip(&yi[i + 1..]))
            {
                sr += a * c - b * d;
                si += a * d + b * c;
            }
            let (vr, vi) = (yr[i] - sr, yi[i] - si);
            let (ir, ii) = (self.inv_re[i], self.inv_im[i]);
            yr[i] = vr * ir - vi * ii;
            yi[i] = vr * ii + vi * ir;
        }
        b_re.copy_from_slice(yr);
        b_im.copy_from_slice(yi);
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Complex, DMatrix, DVector};

    use super::{ComplexLu, RealLu, complex_recip};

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
            let mut lu = RealLu::new(n);
            assert!(lu.factor_shifted(&jac, sigma));
            let mut x = b.as_slice().to_vec();
            lu.solve_in_place(&mut x);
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
        let mut lu = ComplexLu::new(n);
        assert!(lu.factor_shifted(&jac, sigma.re, sigma.im));
        let mut x_re: Vec<f64> = b.iter().map(|v| v.re).collect();
        let mut x_im: Vec<f64> = b.iter().map(|v| v.im).collect();
        lu.solve_in_place(&mut x_re, &mut x_im);
        let diff = (0..n)
            .map(|i| (Complex::new(x_re[i], x_im[i]) - expected[i]).norm())
            .fold(0.0, f64::max);
        let size = expected.iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert!(diff < 1e-10 * size, "differs by {diff:e}");
    }

    #[test]
    fn a_zero_leading_entry_is_pivoted_and_a_singular_matrix_is_reported() {
        // σ I − J = [[0, 1], [1, 0]] needs a row interchange
        let jac = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
        let mut lu = RealLu::new(2);
        assert!(lu.factor_shifted(&jac, 1.0));
        let mut x = vec![2.0, 3.0];
        lu.solve_in_place(&mut x);
        assert_eq!(x, vec![3.0, 2.0]);
        // and the complex one: (1 + i) I − J = [[i, 1], [1, i]]
        let mut lu = ComplexLu::new(2);
        assert!(lu.factor_shifted(&jac, 1.0, 1.0));
        let (mut x_re, mut x_im) = (vec![1.0, 0.0], vec![0.0, 0.0]);
        lu.solve_in_place(&mut x_re, &mut x_im);
        // [[i, 1], [1, i]] x = e₁ → x = (−i/2, 1/2)
        assert!((x_re[0]).abs() < 1e-15 && (x_im[0] + 0.5).abs() < 1e-15);
        assert!((x_re[1] - 0.5).abs() < 1e-15 && x_im[1].abs() < 1e-15);
        // σ I − J = 0 for J = σ I
        let jac = DMatrix::identity(3, 3) * 2.0;
        let mut lu = RealLu::new(3);
        assert!(!lu.factor_shifted(&jac, 2.0));
        assert!(!lu.is_ok());
        let mut clu = ComplexLu::new(3);
        assert!(!clu.factor_shifted(&jac, 2.0, 0.0));
        assert!(!clu.is_ok());
        // a solve with unusable factors leaves the right-hand side alone
        let mut x = vec![1.0, 2.0, 3.0];
        lu.solve_in_place(&mut x);
        assert_eq!(x, vec![1.0, 2.0, 3.0]);
        // and the wrong size is refused
        assert!(!lu.factor_shifted(&DMatrix::zeros(2, 2), 1.0));
        assert!(!clu.factor_shifted(&DMatrix::zeros(2, 2), 1.0, 1.0));
    }

    #[test]
    fn the_complex_reciprocal_is_accurate_for_both_orderings() {
        for z in [
            Complex::new(3.0, -4.0),
            Complex::new(1e-3, 7e2),
            Complex::new(-2.0, 0.0),
        ] {
            let (re, im) = complex_recip(z.re, z.im);
            assert!((Complex::new(re, im) * z - Complex::new(1.0, 0.0)).norm() < 1e-15);
        }
    }
}
