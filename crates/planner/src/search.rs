//! The randomized, guided search for initial segment durations (Sec. V-D).
//!
//! Iteration 0 draws `candidates` duration vectors uniformly from [T_min, T_max]^M. Each
//! iteration ranks the candidates by their count of infeasible samples (the distance to the
//! feasible set), keeps the `elites` most promising, and refills the population with small
//! multiplicative adjustments of them, T_j ← T_j · exp(σ n_j) with n_j standard normal,
//! clamped to [T_min, T_max]. The search ends at the first feasible candidate (T_initial) or
//! after I_max iterations. Ties are broken by candidate order, and the generator is seeded, so
//! the same scenario and seed give the same result bit for bit.

use crate::checker::{Checker, Evaluation, Mode};
use crate::rng::SplitMix64;
use crate::scenario::Scenario;

/// The end of the search.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The first feasible durations, or the best candidate found (s).
    pub durations: Vec<f64>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Iterations run.
    pub iterations: usize,
    /// Candidates evaluated.
    pub evaluations: usize,
}

/// Runs the search on `checker`'s scenario with `seed`. `progress` is called after every
/// iteration with (iteration, best infeasible-sample count).
pub fn initial_search(
    checker: &mut Checker<'_>,
    scenario: &Scenario,
    seed: u64,
    progress: &mut dyn FnMut(usize, usize),
) -> SearchResult {
    let p = &scenario.params;
    let m = scenario.segment_count();
    let mut rng = SplitMix64::new(seed);
    let mut population: Vec<(Vec<f64>, Option<Evaluation>)> = (0..p.candidates)
        .map(|_| ((0..m).map(|_| rng.range(p.t_min, p.t_max)).collect(), None))
        .collect();
    let mut evaluations = 0;
    let mut best: Option<(Vec<f64>, Evaluation)> = None;
    for iteration in 1..=p.i_max {
        for (durations, eval) in population.iter_mut() {
            if eval.is_none() {
                let e = checker.evaluate(durations, Mode::Count);
                evaluations += 1;
                if e.feasible {
                    return SearchResult {
                        durations: durations.clone(),
                        evaluation: e,
                        iterations: iteration,
                        evaluations,
                    };
                }
                *eval = Some(e);
            }
        }
        // Rank: fewest infeasible samples first; the stable sort keeps candidate order on ties.
        population.sort_by_key(|(_, e)| e.as_ref().map_or(usize::MAX, |e| e.infeasible_samples));
        let (d0, e0) = &population[0];
        let e0 = e0.clone().expect("evaluated above");
        if best
            .as_ref()
            .is_none_or(|(_, b)| e0.infeasible_samples < b.infeasible_samples)
        {
            best = Some((d0.clone(), e0.clone()));
        }
        progress(iteration, e0.infeasible_samples);
        if iteration == p.i_max {
            break;
        }
        population.truncate(p.elites);
        for k in 0..p.candidates - p.elites {
            let parent = &population[k % p.elites].0;
            let child: Vec<f64> = parent
                .iter()
                .map(|t| (t * (p.mutation * rng.normal()).exp()).clamp(p.t_min, p.t_max))
                .collect();
            population.push((child, None));
        }
    }
    let (durations, evaluation) = best.expect("at least one iteration ran");
    SearchResult {
        durations,
        evaluation,
        iterations: p.i_max,
        evaluations,
    }
}
