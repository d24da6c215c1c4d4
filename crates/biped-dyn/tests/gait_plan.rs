//! The nominal plan's measured numbers (gait::planner): IK residuals, conditioning, fit error,
//! joint ranges, swing clearance and touchdown velocity of the joint reference by forward
//! kinematics, and the degree option.

use biped_dyn::gait::{NominalGaitSpec, NominalPlan, PlanOptions};
use biped_dyn::{BipedParams, Side, mirror};

#[test]
fn nominal_plan_numbers() {
    let plan = NominalPlan::new(
        BipedParams::paper(),
        NominalGaitSpec::default(),
        PlanOptions::default(),
    )
    .expect("plan");
    let st = plan.stats();
    eprintln!("{st:#?}");
    assert!(
        st.max_ik_residual <= 1e-12,
        "IK residual {:e}",
        st.max_ik_residual
    );
    assert!(
        st.min_singular_value > 1e-2,
        "sigma_min {:e}",
        st.min_singular_value
    );
    assert!(
        st.max_fit_error < 1e-2,
        "fit error {} rad",
        st.max_fit_error
    );
    assert!(
        st.max_task_position_error < 5e-3,
        "task error {} m",
        st.max_task_position_error
    );
    let c = &st.check;
    assert!(c.min_height >= 0.0, "min swing height {:e}", c.min_height);
    assert!(
        (c.max_height - 0.04).abs() < 2e-3,
        "clearance {}",
        c.max_height
    );
    assert!(
        (c.touchdown_velocity.z + 0.15).abs() < 1e-8,
        "ż_sw(1) {}",
        c.touchdown_velocity.z
    );
    assert!(
        c.touchdown_velocity.x.abs() < 1e-8,
        "ẋ_sw(1) {}",
        c.touchdown_velocity.x
    );
    assert!((c.touchdown_position.x - 0.2).abs() < 1e-10 && c.touchdown_position.z.abs() < 1e-10);
    // knees bent throughout, hips and ankles in a plausible walking range
    assert!(
        st.joint_min[3] > 0.3 && st.joint_min[8] > 0.3,
        "knees {:?}",
        st.joint_min
    );
    for i in 0..9 {
        assert!(st.joint_min[i] > -1.0 && st.joint_max[i] < 1.5, "joint {i}");
    }
    // the right step is the exact mirror
    let (l, r) = (plan.bezier(Side::Left), plan.bezier(Side::Right));
    for (a, b) in l.coefficients().iter().zip(r.coefficients()) {
        assert_eq!(&mirror(a), b);
    }
}

#[test]
fn other_degrees_fit_too() {
    for degree in [4, 5, 8] {
        let plan = NominalPlan::new(
            BipedParams::paper(),
            NominalGaitSpec::default(),
            PlanOptions {
                degree,
                ..PlanOptions::default()
            },
        )
        .expect("plan");
        let st = plan.stats();
        eprintln!(
            "M = {degree}: fit error {:.3e} rad, task error {:.3e} m, clearance {:.4} m, min height {:.2e} m",
            st.max_fit_error, st.max_task_position_error, st.check.max_height, st.check.min_height
        );
        assert_eq!(plan.bezier(Side::Left).degree(), degree);
    }
}
