//! The fast path (active-set QPs with certificates and last-failure-first ordering) and the
//! reference path (clarabel, every sample solved, plain order) take exactly the same decisions:
//! step_over and wall_lean planned with both give identical initial durations, final durations,
//! transition times and verdicts. The clarabel step_over plan solves ~4·10⁵ QPs (minutes in a
//! release build); the two paths run in parallel threads.

mod common;

use mcdcm_planner::{PlanOptions, PlanOutcome, SolverKind, plan};

fn both(file: &str) -> (PlanOutcome, PlanOutcome) {
    let scenario = common::shipped(file);
    std::thread::scope(|s| {
        let slow = s.spawn(|| {
            plan(
                &scenario,
                &PlanOptions {
                    seed: None,
                    solver: SolverKind::Clarabel,
                },
                &mut |_| {},
            )
        });
        let fast = plan(
            &scenario,
            &PlanOptions {
                seed: None,
                solver: SolverKind::ActiveSet,
            },
            &mut |_| {},
        );
        (fast, slow.join().expect("clarabel plan"))
    })
}

fn assert_same(file: &str) {
    let (fast, slow) = both(file);
    assert_eq!(fast.solver, "active-set");
    assert_eq!(slow.solver, "clarabel");
    assert!(fast.feasible && slow.feasible, "{file}");
    assert_eq!(
        fast.initial_durations, slow.initial_durations,
        "{file}: initial durations"
    );
    assert_eq!(fast.durations, slow.durations, "{file}: durations");
    assert_eq!(fast.transitions, slow.transitions, "{file}: transitions");
    assert!(
        fast.qp_count < slow.qp_count,
        "{file}: the fast path solves fewer QPs"
    );
    eprintln!(
        "{file}: {} QPs (active-set) vs {} (clarabel); total {:.3} s",
        fast.qp_count, slow.qp_count, fast.total
    );
}

#[test]
fn wall_lean_plans_alike() {
    assert_same("wall_lean.yaml");
}

#[test]
fn step_over_plans_alike() {
    assert_same("step_over.yaml");
}
