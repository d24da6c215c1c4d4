//! Bezier polynomials (gait::bezier): derivatives against central finite differences
//! (h = 1e-6, tolerance 1e-6 relative, docs/conventions.md), endpoint identities, time scaling,
//! extrapolation of an exactly known polynomial, and input errors.

use biped_dyn::gait::bezier::bernstein;
use biped_dyn::gait::{Bezier, GaitError, PhaseRange};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const FD_STEP: f64 = 1e-6;
const FD_TOL: f64 = 1e-6;

fn random_bezier(r: &mut ChaCha8Rng, m: usize) -> Bezier<3> {
    let coeffs = (0..=m)
        .map(|_| std::array::from_fn(|_| r.random_range(-1.0..1.0)))
        .collect();
    Bezier::new(coeffs).expect("bezier")
}

#[test]
fn derivatives_match_finite_differences() {
    let mut r = ChaCha8Rng::seed_from_u64(11);
    let mut worst = 0.0_f64;
    for m in [1, 2, 4, 6, 8] {
        let b = random_bezier(&mut r, m);
        for s in [-0.25, -0.1, 0.0, 0.3, 0.5, 0.77, 1.0, 1.2, 1.25] {
            let (mut v, mut d, mut dd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            b.eval(s, &mut v, &mut d, &mut dd);
            let (mut vp, mut dp, mut ddp) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            let (mut vm, mut dm, mut ddm) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            b.eval(s + FD_STEP, &mut vp, &mut dp, &mut ddp);
            b.eval(s - FD_STEP, &mut vm, &mut dm, &mut ddm);
            let value = b.value(s);
            for j in 0..3 {
                assert!((value[j] - v[j]).abs() < 1e-15, "value() vs eval()");
                let fd1 = (vp[j] - vm[j]) / (2.0 * FD_STEP);
                let fd2 = (dp[j] - dm[j]) / (2.0 * FD_STEP);
                let e1 = (fd1 - d[j]).abs() / (1.0 + d[j].abs());
                let e2 = (fd2 - dd[j]).abs() / (1.0 + dd[j].abs());
                worst = worst.max(e1).max(e2);
                assert!(
                    e1 < FD_TOL && e2 < FD_TOL,
                    "M = {m}, s = {s}, joint {j}: b' {} vs fd {fd1} (rel {e1:e}); b'' {} vs fd {fd2} (rel {e2:e})",
                    d[j],
                    dd[j]
                );
            }
        }
    }
    eprintln!("bezier derivative vs FD: worst relative error {worst:e}");
}

#[test]
fn endpoint_identities() {
    let mut r = ChaCha8Rng::seed_from_u64(5);
    for m in [2, 3, 6] {
        let b = random_bezier(&mut r, m);
        let a = b.coefficients();
        let mf = m as f64;
        let (mut v0, mut d0, mut dd0) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        let (mut v1, mut d1, mut dd1) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        b.eval(0.0, &mut v0, &mut d0, &mut dd0);
        b.eval(1.0, &mut v1, &mut d1, &mut dd1);
        for j in 0..3 {
            let checks = [
                ("b(0) = α0", v0[j], a[0][j]),
                ("b'(0) = M(α1 − α0)", d0[j], mf * (a[1][j] - a[0][j])),
                (
                    "b''(0) = M(M−1)(α2 − 2α1 + α0)",
                    dd0[j],
                    mf * (mf - 1.0) * (a[2][j] - 2.0 * a[1][j] + a[0][j]),
                ),
                ("b(1) = αM", v1[j], a[m][j]),
                ("b'(1) = M(αM − αM−1)", d1[j], mf * (a[m][j] - a[m - 1][j])),
            ];
            for (what, got, want) in checks {
                assert!(
                    (got - want).abs() < 1e-13,
                    "M = {m}, joint {j}: {what}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn time_derivatives_scale_with_the_period() {
    let mut r = ChaCha8Rng::seed_from_u64(9);
    let b = random_bezier(&mut r, 6);
    let period = 0.4;
    let (mut v, mut d, mut dd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let (mut q, mut qd, mut qdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    b.eval(0.37, &mut v, &mut d, &mut dd);
    b.eval_time(0.37, period, &mut q, &mut qd, &mut qdd);
    for j in 0..3 {
        assert!((q[j] - v[j]).abs() < 1e-15);
        assert!(
            (qd[j] - d[j] / period).abs() < 1e-13,
            "{} vs {}",
            qd[j],
            d[j] / period
        );
        assert!(
            (qdd[j] - dd[j] / (period * period)).abs() < 1e-12,
            "{} vs {}",
            qdd[j],
            dd[j] / (period * period)
        );
    }
}

#[test]
fn extrapolation_is_the_polynomial() {
    // s² in the degree-2 Bernstein basis is α = [0, 0, 1]; in degree 4 (elevated) [0, 0, 1/6, 1/2, 1]
    let b2 = Bezier::new(vec![[0.0], [0.0], [1.0]]).expect("b2");
    let b4 = Bezier::new(vec![[0.0], [0.0], [1.0 / 6.0], [0.5], [1.0]]).expect("b4");
    for s in [-0.25, -0.1, 0.4, 1.1, 1.25] {
        for b in [&b2, &b4] {
            let (mut v, mut d, mut dd) = ([0.0], [0.0], [0.0]);
            b.eval(s, &mut v, &mut d, &mut dd);
            assert!(
                (v[0] - s * s).abs() < 1e-14
                    && (d[0] - 2.0 * s).abs() < 1e-13
                    && (dd[0] - 2.0).abs() < 1e-12,
                "degree {}: s = {s}: b = {}, b' = {}, b'' = {}",
                b.degree(),
                v[0],
                d[0],
                dd[0]
            );
        }
    }
    // partition of unity
    for s in [-0.2, 0.3, 1.2] {
        let sum: f64 = (0..=6).map(|i| bernstein(6, i, s)).sum();
        assert!((sum - 1.0).abs() < 1e-13, "Σ B_i,6({s}) = {sum}");
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        Bezier::<2>::new(vec![[0.0, 1.0]]),
        Err(GaitError::InvalidSpec { .. })
    ));
    assert!(matches!(
        Bezier::<2>::new(vec![[0.0, 1.0], [f64::NAN, 0.0]]),
        Err(GaitError::NonFiniteInput { index: 0, .. })
    ));
    assert!(PhaseRange::default().validate().is_ok());
    let range = PhaseRange::default();
    assert!(range.contains(-0.25) && range.contains(1.25) && !range.contains(1.2500001));
    assert!(matches!(
        PhaseRange {
            min: 0.1,
            max: 1.25
        }
        .validate(),
        Err(GaitError::InvalidSpec {
            what: "phase_range.min",
            ..
        })
    ));
    assert!(matches!(
        PhaseRange {
            min: -0.25,
            max: 0.9
        }
        .validate(),
        Err(GaitError::InvalidSpec {
            what: "phase_range.max",
            ..
        })
    ));
}
