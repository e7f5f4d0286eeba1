//! Algorithm 2: shortening the segments of a feasible plan, once as in the paper or to a fixed
//! point.
//!
//! **One pass** (the paper's Algorithm 2): for each segment j a binary search on [T_min, T_j]
//! keeps the shortest duration for which the whole plan stays feasible, the other segments
//! fixed, to the resolution Δt. Where one pass ends depends on where the randomized search
//! started: a swing needs its time in *some* segment between lift-off and touch-down, and the
//! pass leaves it in whichever segment it visits last, however long that one was at first.
//!
//! **To a fixed point** ([`ImproveMode::FixedPoint`], the default) repeats rounds of
//!
//! 1. the pass, where a segment that was already shortened is first tried at T_j − Δt (one
//!    check) and searched again only when that is feasible;
//! 2. *transfers*, the move a single-segment search cannot make: for each pair of neighbouring
//!    segments (a, b), b = a ± 1, time goes from a to b with the total unchanged,
//!    (T_a, T_b) ← (T_a − x, T_b + x), all of a's time above T_min (x = T_a − T_min) when that
//!    plan is feasible, else the largest feasible x found by a binary search to Δt (the plan
//!    as it was, x = 0, is feasible); then T_b is searched on [T_min, T_b + x] as in the pass.
//!    The move is kept when the total fell by at least Δt, otherwise the two durations are
//!    restored;
//!
//! until a round shortens the total by less than Δt (the tolerance of every search), or after
//! [`MAX_ROUNDS`] rounds. Every kept plan was checked feasible, so the result is feasible, never
//! longer than one pass's, and it depends only on the scenario and the search's durations:
//! the same input gives the same durations bit for bit.

use crate::checker::{Checker, Mode};
use crate::params::{ImproveMode, ImproveOrder};
use crate::scenario::Scenario;

/// Most rounds of [`ImproveMode::FixedPoint`]; the shipped scenarios settle in 2–6.
pub const MAX_ROUNDS: usize = 30;

/// What a run of Algorithm 2 did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ImproveReport {
    /// Candidate plans checked.
    pub checks: usize,
    /// Rounds run (1 for the paper's single pass).
    pub rounds: usize,
    /// Transfers kept.
    pub transfers: usize,
}

/// Runs Algorithm 2 in the scenario's [`ImproveMode`] on the feasible durations `durations`
/// (changed in place, feasible on return). `progress` is called with (j, M) after each segment
/// of the first pass, then with (M, M) after each later round.
pub fn improve(
    checker: &mut Checker<'_>,
    scenario: &Scenario,
    durations: &mut [f64],
    progress: &mut dyn FnMut(usize, usize),
) -> ImproveReport {
    let p = &scenario.params;
    let m = durations.len();
    let mut report = ImproveReport {
        rounds: 1,
        ..ImproveReport::default()
    };
    // The paper visits j = 1 … M; `longest_first` visits the segments in decreasing initial
    // duration (ties by index), which leaves the slack of a swing in the segments processed last.
    let mut order: Vec<usize> = (0..m).collect();
    if p.improve_order == ImproveOrder::LongestFirst {
        order.sort_by(|&a, &b| durations[b].total_cmp(&durations[a]).then(a.cmp(&b)));
    }
    for (done, &j) in order.iter().enumerate() {
        shorten(checker, scenario, durations, j, durations[j], &mut report);
        progress(done + 1, m);
    }
    if p.improve_mode == ImproveMode::Paper {
        return report;
    }
    while report.rounds < MAX_ROUNDS {
        report.rounds += 1;
        let before: f64 = durations.iter().sum();
        for &j in &order {
            // One check tells whether the segment can give anything at all.
            let tj = durations[j];
            if tj - p.t_min < p.dt {
                continue;
            }
            durations[j] = tj - p.dt;
            report.checks += 1;
            if checker.evaluate(durations, Mode::Decide).feasible {
                let hi = durations[j];
                shorten(checker, scenario, durations, j, hi, &mut report);
            } else {
                durations[j] = tj;
            }
        }
        for a in 0..m {
            for b in [a.wrapping_sub(1), a + 1] {
                if b < m {
                    transfer(checker, scenario, durations, a, b, &mut report);
                }
            }
        }
        progress(m, m);
        let after: f64 = durations.iter().sum();
        if before - after < p.dt {
            break;
        }
    }
    report
}

/// Lines 2-19 of Algorithm 2 for segment j: the shortest feasible T_j in [T_min, `t_feasible`]
/// to Δt, where `t_feasible` is known feasible with the other durations as they are.
fn shorten(
    checker: &mut Checker<'_>,
    scenario: &Scenario,
    durations: &mut [f64],
    j: usize,
    t_feasible: f64,
    report: &mut ImproveReport,
) {
    let p = &scenario.params;
    let mut t_lo = p.t_min; // line 2
    let mut t_hi = t_feasible; // line 3
    let mut t_feasible = t_feasible; // line 4
    while t_hi - t_lo >= p.dt {
        // lines 5-19
        durations[j] = 0.5 * (t_lo + t_hi); // line 6
        report.checks += 1;
        if checker.evaluate(durations, Mode::Decide).feasible {
            // lines 7-13
            t_feasible = durations[j];
            t_hi = durations[j];
        } else {
            t_lo = durations[j];
        }
    }
    durations[j] = t_feasible;
}

/// The transfer of segment a's time above T_min to its neighbour b, kept when the plan stays
/// feasible and b then shortens the total by at least Δt. When moving all of it is infeasible,
/// a binary search finds the largest amount x ≤ T_a − T_min, to Δt, for which
/// (T_a − x, T_b + x) is (the total unchanged).
fn transfer(
    checker: &mut Checker<'_>,
    scenario: &Scenario,
    durations: &mut [f64],
    a: usize,
    b: usize,
    report: &mut ImproveReport,
) {
    let p = &scenario.params;
    let (ta, tb) = (durations[a], durations[b]);
    let all = ta - p.t_min;
    if all < p.dt {
        return;
    }
    let mut moved = 0.0; // the plan as it is: feasible
    let mut moves = |x: f64, durations: &mut [f64], report: &mut ImproveReport| {
        durations[a] = ta - x;
        durations[b] = tb + x;
        report.checks += 1;
        checker.evaluate(durations, Mode::Decide).feasible
    };
    if moves(all, durations, report) {
        moved = all;
    } else {
        let mut hi = all;
        while hi - moved >= p.dt {
            let x = 0.5 * (moved + hi);
            if moves(x, durations, report) {
                moved = x;
            } else {
                hi = x;
            }
        }
    }
    if moved >= p.dt {
        durations[a] = ta - moved;
        durations[b] = tb + moved;
        let hi = durations[b];
        shorten(checker, scenario, durations, b, hi, report);
        if (ta + tb) - (durations[a] + durations[b]) >= p.dt {
            report.transfers += 1;
            return;
        }
    }
    durations[a] = ta;
    durations[b] = tb;
}
