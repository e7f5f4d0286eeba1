//! Measurements behind `mcdcm bench`: whole plans with the active-set fast path (the
//! scenario's margin, and margin 0 in the same run for the ratio), the clarabel reference
//! checking the last candidates of the fast plan verdict by verdict ([`replay_with_clarabel`]:
//! a whole clarabel plan with the default margin's four corners runs for far longer than a CI
//! budget), the counters of how the checks were decided, and the cost of the per-sample
//! dynamic check. Wall-clock figures; plans on the machine's cores or on one thread.

use std::time::Instant;

use crate::check_stats::CheckStats;
use crate::checker::{Candidate, Checker, Evaluation, Mode};
use crate::planner::{PlanOptions, PlanOutcome, SolverKind, plan_recorded};
use crate::scenario::Scenario;

/// One planning run of a benchmark.
#[derive(Debug, Clone)]
pub struct PlanRun {
    /// Scenario name.
    pub scenario: String,
    /// The solver.
    pub solver: SolverKind,
    /// The outcome (its `initial_s`, `improve_s` and `qp_count` are the figures).
    pub outcome: PlanOutcome,
    /// How its wrench checks were decided, per stance.
    pub stats: CheckStats,
    /// Every candidate the kept start checked, in order.
    pub candidates: Vec<Candidate>,
}

impl PlanRun {
    /// The whole planning run, every start, wall clock (s), as in the plan file's `timing`.
    pub fn planning_s(&self) -> f64 {
        self.outcome.wall_s
    }

    /// Planning time per QP solved (µs), everything else included.
    pub fn us_per_qp(&self) -> f64 {
        1e6 * self.planning_s() / self.outcome.qp_count.max(1) as f64
    }
}

/// The per-sample dynamic check on a fixed plan.
#[derive(Debug, Clone)]
pub struct SampleCheckCost {
    /// Scenario name.
    pub scenario: String,
    /// Largest number of contacts of its stances.
    pub max_contacts: usize,
    /// Samples checked per pass.
    pub samples: usize,
    /// Mean time of one sample's wrench check with the fast path (certificate or QP) (µs).
    pub fast_us: f64,
    /// Mean time of one active-set QP, no certificates (µs).
    pub active_set_us: f64,
    /// Mean time of one clarabel QP (µs).
    pub clarabel_us: f64,
}

/// Plans `scenario` with `solver` on `threads` threads (the machine's cores when `None`),
/// recording the candidates (a copy of each candidate's durations and verdict, inside the
/// planning time: microseconds per plan); keeps those of the start whose plan was kept.
pub fn plan_run(scenario: &Scenario, solver: SolverKind, threads: Option<usize>) -> PlanRun {
    let options = PlanOptions {
        solver,
        threads,
        ..PlanOptions::default()
    };
    let (outcome, stats, mut candidates) = plan_recorded(scenario, &options, true, &mut |_| {});
    let first: usize = outcome.starts[..outcome.kept_start]
        .iter()
        .map(|s| s.recorded)
        .sum();
    candidates.truncate(first + outcome.starts[outcome.kept_start].recorded);
    candidates.drain(..first);
    PlanRun {
        scenario: scenario.name.clone(),
        solver,
        outcome,
        stats,
        candidates,
    }
}

/// Candidates of a planning run checked again with the clarabel reference (no certificates,
/// every corner solved, samples in plain order), verdict by verdict.
#[derive(Debug, Clone)]
pub struct Replay {
    /// Candidates of the run.
    pub candidates: usize,
    /// Index of the first replayed candidate (the replay takes the last ones, the plans
    /// closest to the final one; the first ones are up to ten times longer).
    pub first: usize,
    /// Candidates replayed.
    pub replayed: usize,
    /// Replayed candidates the run rejected.
    pub rejected: usize,
    /// Index of the first candidate whose verdict differs, `None` when all agree.
    pub first_difference: Option<usize>,
    /// QPs clarabel solved.
    pub qp_count: u64,
    /// Wall-clock time of the replay (s).
    pub seconds: f64,
}

/// The parts of a verdict both paths must agree on: feasibility and the transition times
/// always; in [`Mode::Count`] also the number of infeasible samples and the earliest failure
/// (time, stance, limb). In [`Mode::Decide`] the failure reported is the first one found,
/// and the fast path looks first where the previous candidate failed, so only the verdict
/// is compared there.
pub fn same_verdict(mode: Mode, a: &Evaluation, b: &Evaluation) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let basic = a.feasible == b.feasible && bits(&a.transitions) == bits(&b.transitions);
    match mode {
        Mode::Decide => basic,
        Mode::Count => {
            let at = |e: &Evaluation| e.failure.map(|f| (f.time.to_bits(), f.stance, f.limb));
            basic && a.infeasible_samples == b.infeasible_samples && at(a) == at(b)
        }
    }
}

/// Checks the last `last` candidates of `run` (all when fewer) again with clarabel and
/// compares every verdict ([`same_verdict`]).
pub fn replay_with_clarabel(scenario: &Scenario, run: &PlanRun, last: usize) -> Replay {
    let start = Instant::now();
    let n = run.candidates.len();
    let first = n.saturating_sub(last);
    let mut checker = Checker::new(scenario, SolverKind::Clarabel);
    let mut first_difference = None;
    let mut rejected = 0;
    for (i, c) in run.candidates.iter().enumerate().skip(first) {
        let e = checker.evaluate(&c.durations, c.mode);
        rejected += usize::from(!c.evaluation.feasible);
        if first_difference.is_none() && !same_verdict(c.mode, &c.evaluation, &e) {
            first_difference = Some(i);
        }
    }
    Replay {
        candidates: n,
        first,
        replayed: n - first,
        rejected,
        first_difference,
        qp_count: checker.qp_count(),
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// Times the dynamic check at every sample of the plan with `durations`, `repeats` passes each
/// (after one warm-up pass), with the fast path, with active-set QPs only and with clarabel.
pub fn sample_check_cost(
    scenario: &Scenario,
    durations: &[f64],
    repeats: usize,
) -> SampleCheckCost {
    let time = |kind: SolverKind, fast: bool, repeats: usize| -> (f64, usize) {
        let mut c = Checker::new(scenario, kind);
        c.set_fast(fast);
        let e = c.evaluate(durations, Mode::Count);
        let dt = scenario.params.dt;
        let n = (e.total / dt + 1e-9).floor() as usize + 1;
        let states: Vec<_> = (0..n).map(|k| c.trajectory().eval(k as f64 * dt)).collect();
        let stances: Vec<usize> = (0..n)
            .map(|k| {
                e.transitions
                    .iter()
                    .filter(|&&t| k as f64 * dt >= t)
                    .count()
            })
            .collect();
        let start = Instant::now();
        for _ in 0..repeats {
            for (s, st) in stances.iter().zip(&states) {
                std::hint::black_box(c.wrench_feasible(*s, st));
            }
        }
        (
            start.elapsed().as_secs_f64() * 1e6 / (repeats * n) as f64,
            n,
        )
    };
    let (fast_us, samples) = time(SolverKind::ActiveSet, true, repeats);
    let (active_set_us, _) = time(SolverKind::ActiveSet, false, repeats);
    let (clarabel_us, _) = time(SolverKind::Clarabel, false, 1);
    SampleCheckCost {
        scenario: scenario.name.clone(),
        max_contacts: scenario
            .stances
            .iter()
            .map(|s| s.contacts.len())
            .max()
            .unwrap_or(0),
        samples,
        fast_us,
        active_set_us,
        clarabel_us,
    }
}
