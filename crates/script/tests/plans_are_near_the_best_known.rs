//! The yardstick of plan durations (`mcdcm_planner::best_known`, `crates/planner/data/
//! best_known.json`) and the default planner measured against it over seeds 1…40:
//! - every recorded best known plan belongs to its shipped file (same fingerprint), is feasible
//!   when checked again from its durations alone, and lies above the proven lower bound;
//! - step_over (default 2 cm margin): every seed plans within 7.9 s (the paper's 7.92 s) and
//!   within 1.05 × the best known, and with one start the fixed point of Algorithm 2 is never
//!   longer than the paper's single pass from the same search;
//! - walk and stairs_handrail: every seed within 1.10 × the best known, and the best known is
//!   at most the best the single pass found over seeds 1…40 (measured before the fixed point
//!   landed: walk 11.894 s, stairs_handrail 22.910 s);
//! - no plan is shorter than the best known (the table holds the shortest plan seen) nor than
//!   the lower bound.

use std::path::{Path, PathBuf};

use mcdcm_planner::best_known::{BestKnown, best_known, fingerprint, table};
use mcdcm_planner::bound::lower_bound;
use mcdcm_planner::{Checker, ImproveMode, Mode, PlanOptions, Scenario, SolverKind, plan};
use mcdcm_script::{Params, load_any};

const SEEDS: std::ops::RangeInclusive<u64> = 1..=40;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(file: &str) -> Scenario {
    load_any(&root().join(file), &Params::new()).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn recorded(s: &Scenario, file: &str) -> BestKnown {
    best_known(s).unwrap_or_else(|| {
        panic!(
            "{file}: no best known plan for fingerprint {} (the problem changed? record it again \
             with `mcdcm plan {file} --starts 200`)",
            fingerprint(s)
        )
    })
}

fn plan_seed(s: &Scenario, seed: u64, starts: Option<usize>) -> f64 {
    let o = plan(
        s,
        &PlanOptions {
            seed: Some(seed),
            starts,
            ..PlanOptions::default()
        },
        &mut |_| {},
    );
    assert!(o.feasible, "{} seed {seed}: {:?}", s.name, o.failure);
    o.total
}

/// Plans seeds 1…40 with the defaults; every total within `ratio` × the best known and at
/// most `cap`. Returns the totals.
fn seeds_within(file: &str, ratio: f64, cap: f64) -> Vec<f64> {
    let s = load(file);
    let best = recorded(&s, file);
    let bound = lower_bound(&s).total;
    let totals: Vec<f64> = SEEDS.map(|seed| plan_seed(&s, seed, None)).collect();
    for (seed, &t) in SEEDS.zip(&totals) {
        assert!(
            t <= ratio * best.total && t <= cap,
            "{file} seed {seed}: {t:.3} s > min({ratio} × best known {:.3} s, {cap} s)",
            best.total
        );
        assert!(
            t >= best.total - 1e-9,
            "{file} seed {seed}: {t:.3} s beats the best known {:.3} s: record it",
            best.total
        );
        assert!(
            t >= bound,
            "{file} seed {seed}: {t} s below the bound {bound} s"
        );
    }
    let mut sorted = totals.clone();
    sorted.sort_by(f64::total_cmp);
    eprintln!(
        "{file}: seeds 1…40 best {:.3} s, median {:.3} s, worst {:.3} s; best known {:.3} s, \
         lower bound {bound:.3} s",
        sorted[0],
        0.5 * (sorted[19] + sorted[20]),
        sorted[39],
        best.total
    );
    totals
}

#[test]
fn recorded_plans_are_feasible_and_above_the_bound() {
    let entries = table();
    assert!(
        entries.len() >= 3,
        "step_over, walk and stairs_handrail are recorded"
    );
    for e in &entries {
        let s = load(&e.file);
        assert_eq!(s.name, e.scenario, "{}", e.file);
        assert_eq!(
            fingerprint(&s),
            e.fingerprint,
            "{}: the problem changed",
            e.file
        );
        let mut checker = Checker::new(&s, SolverKind::ActiveSet);
        let ev = checker.evaluate(&e.durations, Mode::Count);
        assert!(
            ev.feasible,
            "{}: the recorded plan is infeasible: {:?}",
            e.file, ev.failure
        );
        assert!((ev.total - e.total).abs() < 1e-9, "{}: total", e.file);
        let bound = lower_bound(&s).total;
        assert!(
            bound <= e.total,
            "{}: bound {bound} above {}",
            e.file,
            e.total
        );
        eprintln!(
            "{}: best known {:.3} s, lower bound {bound:.3} s ({:.1} % above)",
            e.file,
            e.total,
            100.0 * (e.total / bound - 1.0)
        );
    }
    for (file, today_best) in [
        ("scripts/walk.rhai", 11.894),
        ("scripts/stairs_handrail.rhai", 22.910),
    ] {
        let s = load(file);
        assert!(recorded(&s, file).total <= today_best, "{file}");
    }
}

#[test]
fn step_over_plans_within_the_paper_and_five_per_cent_of_the_best_known() {
    seeds_within("scenarios/step_over.yaml", 1.05, 7.9);
    // The fixed point starts from the paper's pass, so from the same search it is never longer.
    let s = load("scenarios/step_over.yaml");
    let mut paper = s.clone();
    paper.params.improve_mode = ImproveMode::Paper;
    let mut longer_by_paper = 0;
    for seed in SEEDS.step_by(4) {
        let fixed = plan_seed(&s, seed, Some(1));
        let single = plan_seed(&paper, seed, Some(1));
        assert!(
            fixed <= single,
            "seed {seed}: fixed point {fixed} > single pass {single}"
        );
        longer_by_paper += usize::from(single > fixed + 0.5);
    }
    assert!(
        longer_by_paper >= 3,
        "the single pass is much longer for some seeds (otherwise this compares nothing)"
    );
}

#[test]
fn walk_plans_within_ten_per_cent_of_the_best_known() {
    seeds_within("scripts/walk.rhai", 1.10, f64::INFINITY);
}

#[test]
fn stairs_plans_within_ten_per_cent_of_the_best_known() {
    seeds_within("scripts/stairs_handrail.rhai", 1.10, f64::INFINITY);
}
