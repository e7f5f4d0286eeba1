//! With the default margin, the fast path (certificates from earlier optima, the corners
//! tried in its own order, one checker reused so the certificates carry over) decides every
//! wrench check exactly as the plain four-corner check does (an active-set QP at every
//! corner, no certificates): at every sample of random candidates and of the final plan, for
//! every stance (so many checks fail), both scenarios. Also the planner's own candidates, in
//! the order it checked them, get the same verdicts from the plain check.

mod common;

use mcdcm_planner::rng::SplitMix64;
use mcdcm_planner::{Checker, Mode, PlanOptions, Scenario, SolverKind, plan_recorded};

/// Every (sample, stance) verdict of the candidates `list`, fast against plain; returns
/// (checks, feasible verdicts, infeasible verdicts, certified corners of the fast path).
fn compare(s: &Scenario, list: &[Vec<f64>]) -> (usize, usize, usize, u64) {
    let mut fast = Checker::new(s, SolverKind::ActiveSet);
    let mut plain = Checker::new(s, SolverKind::ActiveSet);
    plain.set_fast(false);
    let (mut checks, mut yes, mut no) = (0, 0, 0);
    for d in list {
        let a = fast.evaluate(d, Mode::Count);
        let b = plain.evaluate(d, Mode::Count);
        assert_eq!(a.feasible, b.feasible, "{d:?}");
        assert_eq!(a.infeasible_samples, b.infeasible_samples, "{d:?}");
        assert_eq!(a.transitions, b.transitions, "{d:?}");
        let dt = s.params.dt;
        let n = (a.total / dt + 1e-9).floor() as usize + 1;
        for k in 0..n {
            let state = fast.trajectory().eval(k as f64 * dt);
            for stance in 0..s.stance_count() {
                let (ok_fast, _) = fast.wrench_feasible(stance, &state);
                let (ok_plain, _) = plain.wrench_feasible(stance, &state);
                assert_eq!(ok_fast, ok_plain, "sample {k}, stance {stance}: {d:?}");
                checks += 1;
                if ok_plain {
                    yes += 1;
                } else {
                    no += 1;
                }
            }
        }
    }
    assert_eq!(
        plain.certified_count(),
        0,
        "the plain check certifies nothing"
    );
    (checks, yes, no, fast.certified_count())
}

fn random_and_final(file: &str, candidates: usize, t_max: f64) {
    let s = common::shipped(file);
    assert!(s.params.margin > 0.0, "the default margin");
    let (o, _, _) = plan_recorded(&s, &PlanOptions::default(), false, &mut |_| {});
    assert!(o.feasible);
    let mut rng = SplitMix64::new(5);
    let m = s.segment_count();
    let mut list = vec![o.durations.clone()];
    for _ in 0..candidates {
        list.push((0..m).map(|_| rng.range(0.2, t_max)).collect());
    }
    let (checks, yes, no, certified) = compare(&s, &list);
    eprintln!(
        "{file}: {checks} checks ({yes} feasible, {no} infeasible), {certified} corners certified"
    );
    assert!(yes > 1000 && no > 1000, "both verdicts are exercised");
    assert!(
        certified as usize > checks,
        "the certificates are exercised"
    );
}

#[test]
fn step_over_checks_are_decided_alike() {
    random_and_final("step_over.yaml", 3, 1.5);
}

#[test]
fn wall_lean_checks_are_decided_alike() {
    random_and_final("wall_lean.yaml", 3, 1.5);
}

#[test]
fn the_planners_own_candidates_get_the_plain_verdicts() {
    for file in ["step_over.yaml", "wall_lean.yaml"] {
        let s = common::shipped(file);
        let (_, stats, log) = plan_recorded(&s, &PlanOptions::default(), true, &mut |_| {});
        assert!(!log.is_empty());
        let t = stats.total();
        eprintln!("{file}: {t:?}");
        // Every way of deciding was taken (so the comparison below covers them): interpolated
        // blocks, plain, corrected and Newton certificates, QPs, and on step_over (whose
        // transitions have trials that fail) dual refutations.
        assert!(t.interpolated > t.corners / 2, "{file}: {t:?}");
        assert!(t.plain.iter().sum::<u64>() > 0 && t.corrected.iter().sum::<u64>() > 0);
        assert!(
            t.qps > 0 && t.certified() + t.qps + t.refuted == t.corners,
            "{t:?}"
        );
        if file == "step_over.yaml" {
            assert!(t.newton > 0 && t.refuted > 0, "{t:?}");
        }
        let mut plain = Checker::new(&s, SolverKind::ActiveSet);
        plain.set_fast(false);
        // The last 40 (the first ones are plans up to ten times longer).
        let skip = log.len().saturating_sub(40);
        let mut rejected = 0;
        for c in &log[skip..] {
            let e = plain.evaluate(&c.durations, c.mode);
            assert!(
                mcdcm_planner::bench::same_verdict(c.mode, &c.evaluation, &e),
                "{file}: {:?}",
                c.durations
            );
            rejected += usize::from(!e.feasible);
        }
        eprintln!(
            "{file}: {} candidates, {rejected} rejected",
            log.len() - skip
        );
        if file == "step_over.yaml" {
            assert!(rejected > 0, "some candidates are rejected");
        }
    }
}
