//! With `margin` 0 the planner takes the plain check at ν_d alone: step_over and wall_lean plan
//! bit for bit as before the margin existed. The bits below were printed by the planner of the
//! commit before the margin (810ad4f, default options, the scenarios' own seeds): durations and
//! transitions are the same (and the number of QPs was, 23 375 and 130, until the Newton
//! certificates decided most of them without a solve). The default margin (> 0) plans
//! differently, so the comparison can fail. Those plans came from one start and the paper's
//! single pass of Algorithm 2, so the comparison runs the planner that way
//! (`improve_mode: paper`, one start); the defaults plan shorter.

mod common;

use mcdcm_planner::{ImproveMode, PlanOptions, PlanOutcome, plan};

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn planned(file: &str, margin: f64) -> PlanOutcome {
    let mut scenario = common::shipped(file);
    scenario.params.margin = margin;
    scenario.params.improve_mode = ImproveMode::Paper;
    scenario.params.starts = 1;
    plan(&scenario, &PlanOptions::default(), &mut |_| {})
}

#[test]
fn step_over_with_margin_zero_is_the_plan_of_before() {
    let o = planned("step_over.yaml", 0.0);
    assert!(o.feasible);
    assert_eq!(
        bits(&o.initial_durations),
        [
            0x4017025bd504fac3,
            0x401e08de7cb6c049,
            0x40236e80dfe5a1da,
            0x401238089afe156e,
            0x40123715cacccddc,
            0x401eb4990988766b,
            0x40219895b3887a27,
            0x40154de23e4ec7a7,
            0x4007fbdf9da6c842,
            0x401fecb6f9036bb7,
            0x4010a4728f05ce03,
            0x401888508233fc95,
            0x4012a231612d2fb0
        ]
    );
    assert_eq!(
        bits(&o.durations),
        [
            0x3fca4b4611db5b0a,
            0x3fca837a2718e936,
            0x3fcaca1b41318d51,
            0x3fcab04d567cae24,
            0x40048304dd6d9ac0,
            0x3fca88d7fb7f76e7,
            0x3fcaacbc8e6bbad6,
            0x3fca3da24525a971,
            0x40047c84ad04b8f8,
            0x3fca9298eafb4e91,
            0x3fca9713f5bd29ad,
            0x3fca5775b744d318,
            0x3fcab6efe2df9fc8
        ]
    );
    assert_eq!(
        bits(&o.transitions),
        [
            0x3fd3c68192b3e7d2,
            0x3fe8e7455ec0d50a,
            0x400b91baca65c096,
            0x400fb5d44e5439c8,
            0x401a82ccf40cbb50,
            0x401c605300199bc2
        ]
    );
    assert_eq!(o.total.to_bits(), 7.405671448311306f64.to_bits());
    // 23 375 QPs then; the Newton certificates decide most of them without a solve now.
    assert!(o.qp_count <= 23375, "{} QPs", o.qp_count);

    // The default margin plans another motion.
    let d = planned("step_over.yaml", mcdcm_planner::params::DEFAULT_MARGIN);
    assert!(d.feasible);
    assert_ne!(bits(&d.durations), bits(&o.durations));
    // And the default planner (fixed point, two starts) a shorter one at margin 0 too.
    let mut s = common::shipped("step_over.yaml");
    s.params.margin = 0.0;
    let f = plan(&s, &PlanOptions::default(), &mut |_| {});
    assert!(
        f.feasible && f.total < o.total,
        "{} s vs {} s",
        f.total,
        o.total
    );
}

#[test]
fn wall_lean_with_margin_zero_is_the_plan_of_before() {
    let o = planned("wall_lean.yaml", 0.0);
    assert!(o.feasible);
    assert_eq!(o.durations, [1.0, 1.5, 2.0, 1.5, 1.0]);
    assert_eq!(
        bits(&o.transitions),
        [0x3ffc000000000000, 0x4015000000000000]
    );
    assert!(o.qp_count <= 130, "{} QPs", o.qp_count);
    let d = planned("wall_lean.yaml", mcdcm_planner::params::DEFAULT_MARGIN);
    assert!(d.feasible);
    assert_ne!(bits(&d.transitions), bits(&o.transitions));
}
