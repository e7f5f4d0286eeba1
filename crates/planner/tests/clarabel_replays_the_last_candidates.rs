//! The last candidates the default planner checked on step_over (the fixed point of Algorithm
//! 2: the last round's one-step trials and transfers, most of them rejected) get the same
//! verdicts from the clarabel reference, which solves every corner of every sample with no
//! certificate: the fast path's verdicts, and so the plan, do not depend on its shortcuts.

mod common;

use mcdcm_planner::SolverKind;
use mcdcm_planner::bench::{plan_run, replay_with_clarabel};

#[test]
fn step_over_last_candidates_get_the_reference_verdicts() {
    let s = common::shipped("step_over.yaml");
    let run = plan_run(&s, SolverKind::ActiveSet, None);
    assert!(run.outcome.feasible);
    assert!(run.outcome.improve_rounds >= 2, "the fixed point ran");
    let recorded = run.outcome.starts[run.outcome.kept_start].recorded;
    assert_eq!(run.candidates.len(), recorded, "the kept start's record");
    let last = run.candidates.last().expect("candidates");
    let r = replay_with_clarabel(&s, &run, 16);
    eprintln!(
        "replayed candidates {}..{} of {}: {} rejected, {} clarabel QPs, {:.2} s; last {:?}",
        r.first + 1,
        r.candidates,
        r.candidates,
        r.rejected,
        r.qp_count,
        r.seconds,
        last.durations
    );
    assert_eq!(r.replayed, 16);
    assert_eq!(r.first_difference, None, "a verdict differs");
    assert!(
        r.rejected >= 1 && r.rejected < 16,
        "both verdicts are replayed"
    );
}
