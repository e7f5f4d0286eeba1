//! `Trajectory::eval` performs zero heap allocations (real-time path), and `rebuild` of a plan
//! that fits the existing capacity performs zero allocations too; counted with a global
//! allocator wrapper on the test thread (`mcdcm_testkit::CountingAllocator`).

mod common;

use common::{b_paper, plan_60s};
use mcdcm_dcm::Trajectory;

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

use mcdcm_testkit::allocations;

#[test]
fn eval_and_rebuild_in_capacity_do_not_allocate() {
    let plan = plan_60s();
    let mut traj = Trajectory::new(b_paper(), plan.x0, plan.xi_end, &plan.specs).unwrap();
    let shorter = &plan.specs[..7];
    let xi_short = shorter[6].vrp_end;

    let before = allocations();
    let mut acc = 0.0;
    for k in 0..100_000 {
        let t = -1.0 + k as f64 * 1e-3 * (traj.duration() + 5.0) / 100.0;
        acc += traj.eval(t).com_acc.x;
        acc += traj.segment(traj.segment_at(t)).eval(0.01).dcm.y;
    }
    let after_eval = allocations();
    traj.rebuild(plan.x0, plan.xi_end, &plan.specs).unwrap();
    traj.rebuild(plan.x0, xi_short, shorter).unwrap();
    traj.rebuild(plan.x0, plan.xi_end, &plan.specs).unwrap();
    let after_rebuild = allocations();

    assert!(acc.is_finite());
    assert_eq!(after_eval - before, 0, "eval allocated");
    assert_eq!(
        after_rebuild - after_eval,
        0,
        "rebuild within capacity allocated"
    );
}
