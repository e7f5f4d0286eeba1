//! In plans of 65 s and 120 s the reference DCM ends at its target ξ_d,T,N within 1e-9 m, the
//! segments join exactly (ξ_d,T,i = ξ_d,0,i+1) and the DCM and CoM stay finite and within 2 m of
//! the VRP path although e^{T/b} ≈ e^{400} over the whole plan.

mod common;

use common::{Plan, b_paper, plan_60s, plan_120s};
use mcdcm_dcm::{Trajectory, Vector3};

fn check_plan(name: &str, plan: &Plan) {
    let b = b_paper();
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).expect("valid plan");
    assert_eq!(traj.segment_count(), plan.specs.len());
    assert!((traj.duration() - plan.duration()).abs() < 1e-9);

    // End of plan: through the trajectory, through the last segment, and the stored value.
    let end_eval = (traj.eval(traj.duration()).dcm - plan.xi_end).norm();
    let last = traj.segment(traj.segment_count() - 1);
    let end_seg = (last.eval(last.duration()).dcm - plan.xi_end).norm();
    let end_stored = (traj.dcm_end() - plan.xi_end).norm();
    eprintln!(
        "{name}: {:.2} s, {} segments, |ξ(T) − ξ_end| = {end_eval:.2e} m (segment eval {end_seg:.2e} m, stored {end_stored:.2e} m)",
        traj.duration(),
        traj.segment_count()
    );
    assert!(
        end_eval <= 1e-9,
        "{name}: DCM misses its target by {end_eval:e} m"
    );
    assert!(end_seg <= 1e-9);
    assert!(end_stored <= 1e-9);

    // Segments join: ξ_d,T,i = ξ_d,0,i+1 and x_d,T,i = x_d,0,i+1 (Sec. IV-B).
    for i in 0..traj.segment_count() - 1 {
        assert_eq!(
            traj.segment(i).dcm_end(),
            traj.segment(i + 1).dcm_start(),
            "segment {i}"
        );
        assert_eq!(
            traj.segment(i).com_end(),
            traj.segment(i + 1).com_start(),
            "segment {i}"
        );
    }
    assert_eq!(traj.com_start(), plan.x0);

    // Boundedness on a 1 ms grid: distance from the segment's VRP line must stay small.
    let mut worst_dcm = 0.0f64;
    let mut worst_com = 0.0f64;
    let n = (traj.duration() / 1e-3).ceil() as usize;
    for k in 0..=n {
        let t = (k as f64 * 1e-3).min(traj.duration());
        let s = traj.eval(t);
        let fields = [
            s.vrp, s.vrp_vel, s.vrp_acc, s.dcm, s.dcm_vel, s.com, s.com_vel, s.com_acc,
        ];
        assert!(
            fields.iter().all(|v| v.iter().all(|c| c.is_finite())),
            "{name}: non-finite state at t = {t}"
        );
        worst_dcm = worst_dcm.max((s.dcm - s.vrp).norm());
        worst_com = worst_com.max((s.com - s.vrp).norm());
    }
    eprintln!("{name}: max |ξ − ν| = {worst_dcm:.3} m, max |x − ν| = {worst_com:.3} m");
    assert!(worst_dcm < 2.0 && worst_com < 2.0);
}

#[test]
fn dcm_reaches_target_after_65_s() {
    check_plan("65 s plan", &plan_60s());
}

#[test]
fn dcm_reaches_target_after_120_s() {
    let plan = plan_120s();
    assert!(plan.duration() >= 120.0);
    check_plan("120 s plan", &plan);
}

#[test]
fn dcm_reaches_target_when_the_plan_ends_in_a_transition() {
    let mut plan = plan_120s();
    // Drop the final 10 s fixed-VRP segment: the plan now ends in a 0.5 s transition.
    plan.specs.pop();
    plan.xi_end = plan.specs.last().unwrap().vrp_end + Vector3::new(-0.01, 0.02, 0.0);
    assert!(plan.duration() >= 110.0);
    check_plan("110 s plan ending in a transition", &plan);
}

/// Why the backward anchoring matters: chaining (17)-(18) *forward* from the exact ξ_d,0 (the
/// textbook reading of Sec. IV-B) amplifies rounding by e^{T/b} and misses the target by
/// metres. This pins down that the plans above are a real test of the numerics.
#[test]
fn forward_chaining_of_eq_18_would_blow_up() {
    let plan = plan_60s();
    let b = b_paper();
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).expect("valid plan");
    let mut xi: Vector3<f64> = traj.dcm_start();
    for spec in &plan.specs {
        let b_t = b / spec.duration;
        let d = spec.vrp_end - spec.vrp_start;
        let g1 = d * (360.0 * b_t.powi(4));
        let g2 = g1 * (2.0 * b_t - 1.0) + d * (60.0 * b_t.powi(3));
        let g3 = (xi - spec.vrp_start - g2) * 0.5;
        xi = spec.vrp_end + g1 * 2.0 + g2 + g3 * (2.0 * (spec.duration / b).exp());
    }
    let miss = (xi - plan.xi_end).norm();
    eprintln!("forward chaining of (18) misses ξ_end by {miss:.2e} m");
    assert!(
        miss.is_nan() || miss >= 1.0,
        "forward chaining unexpectedly accurate: {miss:e} m"
    );
}
