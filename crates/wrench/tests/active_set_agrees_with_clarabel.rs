//! Acceptance test of the fast wrench solver: on 10,000 random instances of the Sec. V-C QP
//! (K = 1..4 contacts, tilted frames and walls, limits around TORO's, swaying CoM with
//! accelerations) `ActiveSetSolver` reproduces `ClarabelSolver`'s divergent-wrench norm within
//! 1e-6 relative or 1e-3 N absolute, and hence the same feasibility decision |w_div| ≤ 1 outside
//! a ±1e-6 band, both cold and warm-started along each trajectory. It takes 3–4 s in a release
//! build and about as long in a debug one (the dev profile optimises dependencies); clarabel
//! dominates the time.

mod common_active_set;

use std::sync::OnceLock;

use common_active_set::{W_DIV_MAX, random_set};
use mcdcm_wrench::{ActiveSetSolver, ClarabelSolver, SolveStatus, WrenchSolver};

/// Seed of the random set.
const SEED: u64 = 0x5EC5_0C00_2019;
/// 500 stances × 20 samples, 20 ms apart.
const SCENARIOS: usize = 500;
const SAMPLES: usize = 20;
/// Half-width of the band around w_div,max in which decisions may differ.
const BAND: f64 = 1e-6;

/// One instance: |w_div| from the oracle and from the cold and warm active-set solves.
#[derive(Debug, Clone, Copy)]
struct Row {
    k: usize,
    oracle: Option<f64>,
    cold: f64,
    warm: f64,
    cold_solved: bool,
    warm_solved: bool,
    /// The warm solve confirmed the previous active set without iterating.
    warm_reused: bool,
}

fn results() -> &'static [Row] {
    static RESULTS: OnceLock<Vec<Row>> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let set = random_set(SEED, SCENARIOS, SAMPLES);
        let mut oracle = ClarabelSolver::new();
        let mut cold = ActiveSetSolver::new();
        cold.set_warm_start(false);
        let mut warm = ActiveSetSolver::new();
        let mut rows = Vec::with_capacity(SCENARIOS * SAMPLES);
        for scenario in &set {
            for i in 0..scenario.len() {
                let problem = scenario.problem(i);
                let reference = oracle.solve(&problem);
                let c = cold.solve(&problem);
                let w = warm.solve(&problem);
                rows.push(Row {
                    k: scenario.contacts.len(),
                    oracle: (reference.status == SolveStatus::Solved)
                        .then(|| reference.w_div_norm()),
                    cold: c.w_div_norm(),
                    warm: w.w_div_norm(),
                    cold_solved: c.status == SolveStatus::Solved,
                    warm_solved: w.status == SolveStatus::Solved,
                    warm_reused: warm.last_reused_active_set(),
                });
            }
        }
        rows
    })
}

/// Whether two |w_div| agree: 1e-6 relative or 1e-3 N absolute.
fn agree(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-3f64.max(1e-6 * a.max(b))
}

#[test]
fn the_random_set_has_feasible_and_infeasible_instances_of_every_size() {
    let rows = results();
    assert!(rows.len() >= 10_000);
    for k in 1..=4 {
        let of_k: Vec<_> = rows.iter().filter(|r| r.k == k).collect();
        let feasible = of_k.iter().filter(|r| r.cold <= W_DIV_MAX).count();
        eprintln!(
            "K = {k}: {} instances, {feasible} feasible, {} infeasible",
            of_k.len(),
            of_k.len() - feasible
        );
        assert!(
            feasible >= 100 && of_k.len() - feasible >= 100,
            "K = {k}: too one-sided a split"
        );
    }
    // Instances the oracle does not solve cannot be compared; they must stay rare.
    let unsolved = rows.iter().filter(|r| r.oracle.is_none()).count();
    eprintln!("clarabel failed on {unsolved} instances (not compared)");
    assert!(
        unsolved * 100 <= rows.len(),
        "the oracle failed on {unsolved} instances"
    );
}

#[test]
fn divergent_wrench_norms_agree_with_clarabel() {
    let (mut max_abs, mut max_rel) = (0.0f64, 0.0f64);
    for (i, r) in results().iter().enumerate() {
        assert!(
            r.cold_solved && r.warm_solved,
            "instance {i}: active set failed"
        );
        let Some(reference) = r.oracle else { continue };
        for (label, ours) in [("cold", r.cold), ("warm", r.warm)] {
            assert!(
                agree(ours, reference),
                "instance {i} ({label}, K = {}): |w_div| {ours} vs clarabel {reference}",
                r.k
            );
            let diff = (ours - reference).abs();
            max_abs = max_abs.max(diff);
            if reference > 1.0 {
                max_rel = max_rel.max(diff / reference);
            }
        }
    }
    eprintln!("max | |w_div| − clarabel |: {max_abs:e} N; max relative (|w_div| > 1): {max_rel:e}");
}

#[test]
fn feasibility_decisions_agree_with_clarabel_outside_the_band() {
    let mut in_band = 0;
    for (i, r) in results().iter().enumerate() {
        let Some(reference) = r.oracle else { continue };
        if (reference - W_DIV_MAX).abs() <= BAND {
            in_band += 1;
            continue;
        }
        let expected = reference <= W_DIV_MAX;
        assert_eq!(
            r.cold <= W_DIV_MAX,
            expected,
            "instance {i} (cold): {} vs clarabel {reference}",
            r.cold
        );
        assert_eq!(
            r.warm <= W_DIV_MAX,
            expected,
            "instance {i} (warm): {} vs clarabel {reference}",
            r.warm
        );
    }
    eprintln!("{in_band} instances inside the ±{BAND:e} band");
}

#[test]
fn warm_and_cold_starts_make_identical_decisions() {
    let mut max_diff = 0.0f64;
    for (i, r) in results().iter().enumerate() {
        if (r.cold - W_DIV_MAX).abs() > BAND {
            assert_eq!(
                r.cold <= W_DIV_MAX,
                r.warm <= W_DIV_MAX,
                "instance {i}: cold {} warm {}",
                r.cold,
                r.warm
            );
        }
        max_diff = max_diff.max((r.cold - r.warm).abs() / (1.0 + r.cold));
    }
    let reused = results().iter().filter(|r| r.warm_reused).count();
    eprintln!(
        "max |cold − warm| / (1 + |w_div|): {max_diff:e}; previous active set confirmed in {reused} warm solves"
    );
    assert!(max_diff <= 1e-9);
}
