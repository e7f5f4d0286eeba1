//! Helpers shared by the planner's integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, Scenario, SolverKind, load_scenario, parse_scenario};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped scenario by file name.
pub fn shipped(name: &str) -> Scenario {
    load_scenario(&root().join("scenarios").join(name)).expect("shipped scenario loads")
}

/// Parses scenario text as if it lived in `scenarios/` (so `robots/toro.yaml` resolves).
pub fn scenario_from(text: &str) -> Result<Scenario, mcdcm_robot::ConfigError> {
    parse_scenario(text, &root().join("scenarios").join("test.yaml"))
}

/// The default options with the given solver.
pub fn options(solver: SolverKind) -> PlanOptions {
    PlanOptions {
        seed: None,
        solver,
        ..PlanOptions::default()
    }
}
