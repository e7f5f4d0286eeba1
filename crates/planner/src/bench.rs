//! Measurements behind `mcdcm bench`: whole plans with both wrench solvers in one run, and the
//! cost of the per-sample dynamic check. Wall-clock figures on one thread.

use std::time::Instant;

use crate::checker::{Checker, Mode};
use crate::planner::{PlanOptions, PlanOutcome, SolverKind, plan};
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
}

impl PlanRun {
    /// initial + improvement (s), as in the plan file's `timing`.
    pub fn planning_s(&self) -> f64 {
        self.outcome.initial_s + self.outcome.improve_s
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

/// Plans `scenario` with `solver`.
pub fn plan_run(scenario: &Scenario, solver: SolverKind) -> PlanRun {
    let options = PlanOptions { seed: None, solver };
    PlanRun {
        scenario: scenario.name.clone(),
        solver,
        outcome: plan(scenario, &options, &mut |_| {}),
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
