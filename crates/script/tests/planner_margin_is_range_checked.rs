//! `s.planner(#{ margin: ... })` sets the planner's robustness margin (m); a margin out of
//! [0, 0.2] m (negative, NaN, too large) or not a number is an error naming `planner.margin`.

use std::path::PathBuf;

use mcdcm_script::{Params, ScriptOptions, run_script_text};

fn script(margin: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/step_over.rhai");
    let text = std::fs::read_to_string(path).unwrap();
    let line = "s.planner(#{ improve_order: \"longest_first\" });";
    assert!(text.contains(line));
    text.replace(
        line,
        &format!("s.planner(#{{ improve_order: \"longest_first\", margin: {margin} }});"),
    )
}

fn run(margin: &str) -> Result<mcdcm_planner::Scenario, String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/margin_test.rhai");
    run_script_text(
        &script(margin),
        &path,
        &Params::new(),
        &ScriptOptions::default(),
    )
    .map_err(|e| e.to_string())
}

#[test]
fn the_margin_reaches_the_planner() {
    assert_eq!(run("0.015").unwrap().params.margin, 0.015);
    assert_eq!(run("0.0").unwrap().params.margin, 0.0);
}

#[test]
fn bad_margins_are_errors_naming_the_field() {
    for bad in ["-0.01", "0.25", "1e3", "0.0 / 0.0", "\"2cm\""] {
        let e = run(bad).expect_err(bad);
        assert!(e.contains("planner.margin"), "{bad}: {e}");
    }
}

/// The search settings of issue 25 from a script: `starts` and `improve_mode`.
fn run_with(extra: &str) -> Result<mcdcm_planner::Scenario, String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/step_over.rhai");
    let text = std::fs::read_to_string(path).unwrap().replace(
        "s.planner(#{ improve_order: \"longest_first\" });",
        &format!("s.planner(#{{ improve_order: \"longest_first\", {extra} }});"),
    );
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/starts_test.rhai");
    run_script_text(&text, &path, &Params::new(), &ScriptOptions::default())
        .map_err(|e| e.to_string())
}

#[test]
fn starts_and_improve_mode_reach_the_planner() {
    let s = run_with("starts: 5, improve_mode: \"paper\"").unwrap();
    assert_eq!(s.params.starts, 5);
    assert_eq!(s.params.improve_mode, mcdcm_planner::ImproveMode::Paper);
    let e = run_with("starts: 0").expect_err("0 starts");
    assert!(e.contains("planner.starts"), "{e}");
    let e = run_with("improve_mode: \"twice\"").expect_err("unknown mode");
    assert!(
        e.contains("planner.improve_mode") && e.contains("starts_test.rhai:22:"),
        "{e}"
    );
}
