//! Sample by sample, the fast path (active-set QPs, certificates from earlier optima, one
//! checker reused across candidates so the certificates carry over) judges every sample as the
//! reference path (clarabel on every sample) does: on random candidates of both paper
//! scenarios (the wall lean pushed 34 cm past the toes), many of them infeasible, the counts of infeasible samples, the first failures and
//! the transition times are identical.

mod common;

use mcdcm_planner::rng::SplitMix64;
use mcdcm_planner::{Checker, Mode, SolverKind};

fn compare(file: &str, candidates: usize, t_max: f64, lean: Option<f64>) {
    let mut s = common::shipped(file);
    if let Some(x) = lean {
        // Lean farther, so that the hands' 50 N are sometimes not enough.
        s.vrps[1].x = x;
    }
    let m = s.segment_count();
    let mut fast = Checker::new(&s, SolverKind::ActiveSet);
    let mut slow = Checker::new(&s, SolverKind::Clarabel);
    let mut rng = SplitMix64::new(11);
    let mut infeasible_seen = 0;
    for _ in 0..candidates {
        let d: Vec<f64> = (0..m).map(|_| rng.range(0.2, t_max)).collect();
        let a = fast.evaluate(&d, Mode::Count);
        let b = slow.evaluate(&d, Mode::Count);
        assert_eq!(a.infeasible_samples, b.infeasible_samples, "{file}: {d:?}");
        assert_eq!(a.transitions, b.transitions, "{file}: {d:?}");
        assert_eq!(
            a.failure.map(|f| (f.time, f.stance, f.limb)),
            b.failure.map(|f| (f.time, f.stance, f.limb))
        );
        infeasible_seen += a.infeasible_samples;
    }
    assert!(
        fast.certified_count() > 0,
        "the certificates were exercised"
    );
    assert!(fast.qp_count() < slow.qp_count());
    assert!(infeasible_seen > 0, "infeasible samples were exercised");
    eprintln!(
        "{file}: {} QPs + {} certified (fast) vs {} QPs (reference), {infeasible_seen} infeasible samples",
        fast.qp_count(),
        fast.certified_count(),
        slow.qp_count()
    );
}

#[test]
fn step_over_candidates_are_judged_alike() {
    compare("step_over.yaml", 12, 3.0, None);
}

#[test]
fn wall_lean_candidates_are_judged_alike() {
    compare("wall_lean.yaml", 12, 1.0, Some(0.45));
}
