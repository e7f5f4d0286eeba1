//! The fast path (active-set QPs with certificates and last-failure-first ordering) and the
//! reference path (clarabel, every sample solved, plain order) take exactly the same decisions:
//! wall_lean with the default margin and step_over with margin 0, planned with both, give
//! identical initial durations, final durations, transition times and verdicts. The clarabel
//! step_over plan solves ~4·10⁵ QPs at margin 0 (minutes in a release build; with the default
//! margin's four corners it runs for far longer than CI allows), so with the default margin the
//! two checkers are compared verdict by verdict on the fast path's final plan and on the 13
//! candidates Algorithm 2 would try next (each segment 10 % shorter): same verdict, same first
//! failure. The two paths run in parallel threads.

mod common;

use mcdcm_planner::{Checker, Mode, PlanOptions, PlanOutcome, SolverKind, plan};

fn both(file: &str, margin: Option<f64>) -> (PlanOutcome, PlanOutcome) {
    let mut scenario = common::shipped(file);
    if let Some(m) = margin {
        scenario.params.margin = m;
    }
    std::thread::scope(|s| {
        let slow = s.spawn(|| {
            plan(
                &scenario,
                &PlanOptions {
                    seed: None,
                    solver: SolverKind::Clarabel,
                    ..PlanOptions::default()
                },
                &mut |_| {},
            )
        });
        let fast = plan(
            &scenario,
            &PlanOptions {
                seed: None,
                solver: SolverKind::ActiveSet,
                ..PlanOptions::default()
            },
            &mut |_| {},
        );
        (fast, slow.join().expect("clarabel plan"))
    })
}

fn assert_same(file: &str, margin: Option<f64>) {
    let (fast, slow) = both(file, margin);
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
    assert_same("wall_lean.yaml", None);
}

#[test]
fn step_over_plans_alike_at_margin_zero() {
    assert_same("step_over.yaml", Some(0.0));
}

#[test]
fn step_over_verdicts_agree_with_the_default_margin() {
    let scenario = common::shipped("step_over.yaml");
    assert!(scenario.params.margin > 0.0);
    let fast_plan = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(fast_plan.feasible);
    let mut candidates = vec![fast_plan.durations.clone()];
    for j in 0..fast_plan.durations.len() {
        let mut d = fast_plan.durations.clone();
        d[j] = (d[j] * 0.9).max(scenario.params.t_min);
        candidates.push(d);
    }
    let verdicts = |kind: SolverKind| {
        let mut checker = Checker::new(&scenario, kind);
        candidates
            .iter()
            .map(|d| checker.evaluate(d, Mode::Decide))
            .collect::<Vec<_>>()
    };
    let (fast, slow) = std::thread::scope(|s| {
        let slow = s.spawn(|| verdicts(SolverKind::Clarabel));
        (
            verdicts(SolverKind::ActiveSet),
            slow.join().expect("clarabel"),
        )
    });
    let mut rejected = 0;
    for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
        assert_eq!(a.feasible, b.feasible, "candidate {k}");
        assert_eq!(a.transitions, b.transitions, "candidate {k}: transitions");
        let where_ = |e: &mcdcm_planner::Evaluation| {
            e.failure
                .as_ref()
                .map(|f| (f.time.to_bits(), f.stance, f.limb))
        };
        assert_eq!(where_(a), where_(b), "candidate {k}: first failure");
        rejected += usize::from(!a.feasible);
    }
    eprintln!(
        "step_over, margin {} m: {} candidates, {rejected} rejected, identical verdicts",
        scenario.params.margin,
        candidates.len()
    );
    assert!(fast[0].feasible);
    assert!(
        rejected >= 1,
        "some neighbour must be rejected for the check to mean anything"
    );
}
