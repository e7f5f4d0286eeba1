//! Algorithm 2: shortening the segments of a feasible plan one at a time.

use crate::checker::{Checker, Mode};
use crate::params::ImproveOrder;
use crate::scenario::Scenario;

/// Runs Algorithm 2 on the feasible durations `durations` (changed in place). For each segment
/// j a binary search on [T_min, T_j] keeps the shortest duration for which the whole plan stays
/// feasible, to the resolution Δt. `progress` is called with (j, M) after each segment.
/// Returns the number of candidate plans checked.
pub fn improve(
    checker: &mut Checker<'_>,
    scenario: &Scenario,
    durations: &mut [f64],
    progress: &mut dyn FnMut(usize, usize),
) -> usize {
    let p = &scenario.params;
    let m = durations.len();
    let mut checks = 0;
    // The paper visits j = 1 … M; `longest_first` visits the segments in decreasing initial
    // duration (ties by index), which leaves the slack of a swing in the segments processed last.
    let mut order: Vec<usize> = (0..m).collect();
    if p.improve_order == ImproveOrder::LongestFirst {
        order.sort_by(|&a, &b| durations[b].total_cmp(&durations[a]).then(a.cmp(&b)));
    }
    for (done, &j) in order.iter().enumerate() {
        let mut t_lo = p.t_min; // line 2
        let mut t_hi = durations[j]; // line 3
        let mut t_feasible = durations[j]; // line 4
        while t_hi - t_lo >= p.dt {
            // lines 5-19
            durations[j] = 0.5 * (t_lo + t_hi); // line 6
            checks += 1;
            if checker.evaluate(durations, Mode::Decide).feasible {
                // lines 7-13
                t_feasible = durations[j];
                t_hi = durations[j];
            } else {
                t_lo = durations[j];
            }
        }
        durations[j] = t_feasible;
        progress(done + 1, m);
    }
    checks
}
