//! Determinism: planning the same scenario with the same seed twice gives the same plan file,
//! byte for byte once the wall-clock timings are blanked; another seed starts the search
//! elsewhere (different initial durations), so the seed really is used.

mod common;

use mcdcm_planner::{PlanOptions, plan};

fn plan_text(file: &str, seed: u64) -> (String, Vec<f64>) {
    let scenario = common::shipped(file);
    let options = PlanOptions {
        seed: Some(seed),
        ..PlanOptions::default()
    };
    let outcome = plan(&scenario, &options, &mut |_| {});
    let mut json = outcome.to_json(&scenario);
    json.timing.initial_s = 0.0;
    json.timing.improve_s = 0.0;
    (
        serde_json::to_string_pretty(&json).unwrap(),
        outcome.initial_durations,
    )
}

#[test]
fn step_over_is_bit_for_bit_repeatable() {
    let (a, da) = plan_text("step_over.yaml", 1);
    let (b, _) = plan_text("step_over.yaml", 1);
    assert_eq!(a, b);
    let (_, dc) = plan_text("step_over.yaml", 2);
    assert_ne!(da, dc);
}
