//! Determinism: planning the same scenario with the same seed twice gives the same plan file,
//! byte for byte once the wall-clock timings are blanked; another seed starts the search
//! elsewhere (different initial durations), so the seed really is used. With several starts
//! the plan is the same on 1, 2 or 3 threads and while other threads keep every core busy
//! (the starts may then finish in another order), and the starts really differ.

mod common;

use std::sync::atomic::{AtomicBool, Ordering};

use mcdcm_planner::{PlanOptions, PlanOutcome, plan};

fn plan_with(file: &str, options: &PlanOptions) -> (String, PlanOutcome) {
    let scenario = common::shipped(file);
    let outcome = plan(&scenario, options, &mut |_| {});
    let mut json = outcome.to_json(&scenario);
    json.timing.initial_s = 0.0;
    json.timing.improve_s = 0.0;
    json.timing.wall_s = None;
    json.timing.threads = None;
    (serde_json::to_string_pretty(&json).unwrap(), outcome)
}

fn plan_text(file: &str, seed: u64) -> (String, Vec<f64>) {
    let options = PlanOptions {
        seed: Some(seed),
        ..PlanOptions::default()
    };
    let (text, outcome) = plan_with(file, &options);
    (text, outcome.initial_durations)
}

#[test]
fn step_over_is_bit_for_bit_repeatable() {
    let (a, da) = plan_text("step_over.yaml", 1);
    let (b, _) = plan_text("step_over.yaml", 1);
    assert_eq!(a, b);
    let (_, dc) = plan_text("step_over.yaml", 2);
    assert_ne!(da, dc);
}

#[test]
fn starts_give_one_plan_whatever_the_threads_and_the_load() {
    let options = |threads| PlanOptions {
        seed: Some(3),
        starts: Some(6),
        threads: Some(threads),
        ..PlanOptions::default()
    };
    let (one, o1) = plan_with("step_over.yaml", &options(1));
    assert_eq!(o1.threads, 1);
    assert_eq!(o1.starts.len(), 6);
    let totals: Vec<f64> = o1.starts.iter().map(|s| s.total).collect();
    assert!(
        totals.iter().any(|&t| t != totals[0]),
        "the starts search from different seeds: {totals:?}"
    );
    assert_eq!(
        o1.total,
        totals.iter().copied().fold(f64::INFINITY, f64::min)
    );
    for threads in [2, 3] {
        let (text, o) = plan_with("step_over.yaml", &options(threads));
        assert_eq!(o.threads, threads);
        assert_eq!(text, one, "{threads} threads");
    }
    // Two spinning threads per core while planning on two threads.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let stop = AtomicBool::new(false);
    let loaded = std::thread::scope(|s| {
        for _ in 0..2 * cores {
            s.spawn(|| {
                let mut x = 0u64;
                while !stop.load(Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            });
        }
        let r = plan_with("step_over.yaml", &options(2));
        stop.store(true, Ordering::Relaxed);
        r
    });
    assert_eq!(loaded.0, one, "under load");
}
