//! Shared setup: plan a shipped scenario and make it executable.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, load_scenario, plan};
use mcdcm_sim::ExecutionPlan;

/// `scenarios/NAME.yaml` of the repository.
pub fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.yaml"))
}

/// The planned `scenarios/NAME.yaml` with its own seed.
pub fn planned(name: &str) -> ExecutionPlan {
    let scenario = load_scenario(&scenario_path(name)).expect("scenario loads");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{name} is feasible");
    ExecutionPlan::from_outcome(scenario, &outcome).expect("executable")
}

/// [`planned`] with `planner.margin` = 0: the tests whose hand-computed times are the transitions
/// of the plain check (the margin's corner checks move Algorithm 1's transitions).
pub fn planned_at_margin_zero(name: &str) -> ExecutionPlan {
    let mut scenario = load_scenario(&scenario_path(name)).expect("scenario loads");
    scenario.params.margin = 0.0;
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{name} is feasible at margin 0");
    ExecutionPlan::from_outcome(scenario, &outcome).expect("executable")
}

/// A fresh empty folder under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mcdcm-sim-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}
