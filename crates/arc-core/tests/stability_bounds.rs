//! Theorem 1's formulas (docs/model.md §6.1) on hand-checkable numbers, and the Q/scaling search.

use arc_core::stability::search::log_space;
use arc_core::stability::{
    ContinuousRate, JumpConstants, LyapunovConstants, PlantConstants, SearchSpace, composite_rate,
    search_q_and_scaling, solve_lyapunov, theorem_bounds,
};
use nalgebra::DMatrix;

fn jump() -> JumpConstants {
    JumpConstants {
        l_t: 0.5,
        k_t: 2.0,
        l_x: 1.0,
        l_beta: 0.1,
        beta_m: 10.0,
    }
}

#[test]
fn formulas_by_hand() {
    let ly = LyapunovConstants {
        k1: 1.0,
        k2: 2.0,
        k3: 3.0,
    };
    let pl = PlantConstants {
        k_m: 4.0,
        k_big_m: 8.0,
        k_xi_min: 40.0,
        eps_max: 45.0,
    };
    let b = theorem_bounds(ly, pl, jump(), 0.4, 0.5, ContinuousRate::Paper, true);
    assert_eq!(b.lambda_xi, 10.0);
    assert_eq!((b.kt1, b.kt2, b.kt3), (1.0, 4.0, 3.0));
    assert_eq!(b.l_dx, 8.0);
    let delta = 4.0 * 8.0 * (-3.0_f64 * 0.4).exp();
    assert!((b.delta_max - delta).abs() < 1e-12);
    let bmax = 2.0 * 4.0 * 0.01 * 100.0 + 4.0 * 8.0 * 45.0 / 3.0 * (1.0 - (-1.5_f64).exp());
    assert!((b.b_max - bmax).abs() < 1e-9);
    assert_eq!(b.c6, delta < 1.0);
    assert!((b.c6_margin - (3.0 - 32.0_f64.ln() / 0.4)).abs() < 1e-12);
    assert!((b.required_dt_min - 32.0_f64.ln() / 3.0).abs() < 1e-12);
    // a long enough step makes δ < 1, and then the ultimate bound is finite
    let b = theorem_bounds(ly, pl, jump(), 2.0, 2.0, ContinuousRate::Paper, true);
    assert!(b.c6 && b.c6_margin > 0.0);
    assert!((b.ultimate_bound - b.b_max / (1.0 - b.delta_max)).abs() < 1e-9);
}

#[test]
fn composite_rate_bounds_the_coupling() {
    // per joint, paper gains, x_c scaled by 1/10: W = [[Q, −PB], [−BᵀP, μ k_ξ]]
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 10.0, -10.0, -20.0]);
    let q = DMatrix::identity(2, 2);
    let p = solve_lyapunov(&a, &q).unwrap().p;
    let kxi = DMatrix::identity(1, 1) * 40.0;
    let lw = composite_rate(&p, &q, &kxi, 1.0);
    // W is PD iff μ k_ξ > (PB)ᵀ Q⁻¹ (PB)
    let pb = p.column(1).into_owned();
    assert!(lw > 0.0 && 40.0 > pb.norm_squared());
    assert!(composite_rate(&p, &q, &kxi, 1e-4) < 0.0);
    let ly = LyapunovConstants {
        k1: 1.0,
        k2: 2.0,
        k3: 3.0,
    };
    let pl = PlantConstants {
        k_m: 4.0,
        k_big_m: 8.0,
        k_xi_min: 40.0,
        eps_max: 45.0,
    };
    let b = theorem_bounds(
        ly,
        pl,
        jump(),
        0.4,
        0.5,
        ContinuousRate::Composite {
            mu: 0.5,
            lambda_w: 0.8,
        },
        true,
    );
    assert_eq!((b.kt1, b.kt2, b.eps), (1.0, 2.0, 22.5));
    assert!((b.kt3 - 0.4).abs() < 1e-15);
}

#[test]
fn scaling_search_raises_k3() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 100.0, -1.0, -20.0]);
    let space = SearchSpace {
        sigma: log_space(1e-2, 1.0, 9),
        scale: vec![1.0],
        refine_iterations: 8,
        ..SearchSpace::default()
    };
    // in the paper's coordinates only (σ = 1): k3 stays ≈ 0.381 at best for Q = I-like weights
    let only_paper = SearchSpace {
        sigma: vec![1.0],
        refine_iterations: 0,
        ..space.clone()
    };
    let r = search_q_and_scaling(&a, 1, &only_paper, |c| c.constants.k3).unwrap();
    assert!(r.best_margin < 0.6, "k3 at σ = 1: {}", r.best_margin);
    let r = search_q_and_scaling(&a, 1, &space, |c| c.constants.k3).unwrap();
    assert!(
        r.best_margin > 5.8,
        "best k3 {} at σ = {}",
        r.best_margin,
        r.best.sigma
    );
    assert_eq!(r.sigma_profile.len(), 9);
    assert!(r.best.solution.residual <= 1e-10);
}
