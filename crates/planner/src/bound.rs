//! A proven lower bound on the duration of every feasible plan of a scenario.
//!
//! Two of the feasibility conditions do not depend on the dynamics:
//! - every segment lasts at least T_min: T_j ≥ T_min, j = 1 … M;
//! - a swing of a limb that leaves its contact at t_{σa→σa+1} and reaches the next one at
//!   t_{σb−1→σb} lasts at least T_c,min = Σ_k T_k,min ([`crate::swing`], Sec. V-B). Algorithm 1
//!   finds t_{σi→σi+1} inside the transition segment ν_i → ν_{i+1}, segment 2i of
//!   1 … M, so the swing lies within segments 2a … 2(b − 1), and their durations add up to at
//!   least T_c,min.
//!
//! Any feasible plan satisfies both, so the least total under them, the linear programme
//!
//!   min Σ_j T_j  s.t.  T_j ≥ T_min,  Σ_{j ∈ [l_s, r_s]} T_j ≥ T_c,min,s for every swing s,
//!
//! bounds every plan from below. Its constraints are intervals of segments, and visiting them
//! by increasing right end r_s and putting each one's deficit on its segment r_s is optimal
//! (segment r_s belongs to every later interval that any other segment of [l_s, r_s] belongs
//! to), so the bound needs no solver; a test checks it against clarabel. It ignores the
//! dynamics: the wrench and joint-limit checks only lengthen plans.

use crate::scenario::Scenario;
use crate::timeline::{LimbPhase, Timeline};
use mcdcm_robot::Limb;

/// One swing's constraint of the bound.
#[derive(Debug, Clone, PartialEq)]
pub struct SwingBound {
    /// The swinging limb.
    pub limb: Limb,
    /// Contact left.
    pub from: String,
    /// Contact reached.
    pub to: String,
    /// First and last segment the swing can lie in (0-based, inclusive).
    pub segments: (usize, usize),
    /// T_c,min (s).
    pub min_duration: f64,
}

/// The lower bound and the durations that attain it.
#[derive(Debug, Clone, PartialEq)]
pub struct LowerBound {
    /// The bound (s).
    pub total: f64,
    /// Durations attaining it (s), one per segment.
    pub durations: Vec<f64>,
    /// The swing constraints.
    pub swings: Vec<SwingBound>,
}

/// The swing constraints of `scenario` (see the module docs).
pub fn swing_bounds(scenario: &Scenario) -> Vec<SwingBound> {
    let n = scenario.stances.len();
    // The swings' shortest durations depend only on their points; any transition times do.
    let transitions: Vec<f64> = (1..n).map(|i| i as f64).collect();
    let timeline = Timeline::build(scenario, &transitions, n as f64);
    let mut out = Vec::new();
    for limb in Limb::ALL {
        let phases = &timeline.phases[limb.index()];
        for w in phases.windows(3) {
            if let [
                LimbPhase::Hold { last_stance, .. },
                LimbPhase::Swing { from, to, swing },
                LimbPhase::Hold { first_stance, .. },
            ] = w
            {
                // Lift-off at transition `last_stance` (0-based), in segment 2·last + 1;
                // touch-down at transition `first_stance − 1`, in segment 2·first − 1.
                out.push(SwingBound {
                    limb,
                    from: from.clone(),
                    to: to.clone(),
                    segments: (2 * last_stance + 1, 2 * first_stance - 1),
                    min_duration: swing.min_duration,
                });
            }
        }
    }
    out
}

/// The lower bound of `scenario` (see the module docs).
pub fn lower_bound(scenario: &Scenario) -> LowerBound {
    let m = scenario.segment_count();
    let swings = swing_bounds(scenario);
    let durations = interval_cover(m, scenario.params.t_min, &swings);
    LowerBound {
        total: durations.iter().sum(),
        durations,
        swings,
    }
}

/// The least durations with T_j ≥ `t_min` and every swing's interval summing to at least its
/// T_c,min: by increasing right end, each deficit on the right end.
fn interval_cover(m: usize, t_min: f64, swings: &[SwingBound]) -> Vec<f64> {
    let mut d = vec![t_min; m];
    let mut order: Vec<&SwingBound> = swings.iter().collect();
    order.sort_by_key(|s| (s.segments.1, s.segments.0));
    for s in order {
        let (l, r) = s.segments;
        let have: f64 = d[l..=r].iter().sum();
        if have < s.min_duration {
            d[r] += s.min_duration - have;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SupportedConeT};

    fn sb(l: usize, r: usize, c: f64) -> SwingBound {
        SwingBound {
            limb: Limb::FootR,
            from: String::new(),
            to: String::new(),
            segments: (l, r),
            min_duration: c,
        }
    }

    /// The LP of the module docs solved by clarabel: min 1ᵀT s.t. −T ≤ −t_min and
    /// −Σ_{[l, r]} T ≤ −c.
    fn lp(m: usize, t_min: f64, swings: &[SwingBound]) -> f64 {
        let rows = m + swings.len();
        // Column-major dense A, then CSC.
        let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); m];
        for (j, col) in cols.iter_mut().enumerate() {
            col.push((j, -1.0));
        }
        for (k, s) in swings.iter().enumerate() {
            for col in &mut cols[s.segments.0..=s.segments.1] {
                col.push((m + k, -1.0));
            }
        }
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for col in &cols {
            for &(r, v) in col {
                rowval.push(r);
                nzval.push(v);
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(rows, m, colptr, rowval, nzval);
        let p = CscMatrix::new(m, m, vec![0; m + 1], Vec::new(), Vec::new());
        let q = vec![1.0; m];
        let mut b = vec![-t_min; m];
        b.extend(swings.iter().map(|s| -s.min_duration));
        let cones = [SupportedConeT::NonnegativeConeT(rows)];
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
        solver.solve();
        solver.solution.obj_val
    }

    #[test]
    fn the_greedy_cover_is_the_lp_optimum() {
        // Random interval sets, including nested, overlapping and shared-end intervals.
        let mut rng = crate::rng::SplitMix64::new(7);
        for case in 0..200 {
            let m = 3 + (rng.next_u64() % 15) as usize;
            let k = 1 + (rng.next_u64() % 5) as usize;
            let swings: Vec<SwingBound> = (0..k)
                .map(|_| {
                    let l = (rng.next_u64() % m as u64) as usize;
                    let r = l + (rng.next_u64() % (m - l) as u64) as usize;
                    sb(l, r, rng.range(0.0, 4.0))
                })
                .collect();
            let greedy: f64 = interval_cover(m, 0.2, &swings).iter().sum();
            let reference = lp(m, 0.2, &swings);
            assert!(
                (greedy - reference).abs() <= 1e-6 * (1.0 + reference),
                "case {case}: greedy {greedy} vs clarabel {reference} for {swings:?}"
            );
            let d = interval_cover(m, 0.2, &swings);
            for s in &swings {
                let sum: f64 = d[s.segments.0..=s.segments.1].iter().sum();
                assert!(
                    sum >= s.min_duration - 1e-12,
                    "case {case}: {s:?} uncovered"
                );
            }
        }
    }

    #[test]
    fn without_swings_the_bound_is_m_times_t_min() {
        let d = interval_cover(7, 0.2, &[]);
        assert_eq!(d, vec![0.2; 7]);
    }
}
