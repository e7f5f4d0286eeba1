//! The command line itself: usage errors exit 1 (bad input; 2 means "infeasible"), `--help` and
//! `--version` exit 0, negative numbers reach the options' own range checks, the help texts
//! state values and units, and progress messages share one style and are not repeated.

mod common;

use common::{mcdcm, scratch};

#[test]
fn usage_errors_exit_1_and_help_exits_0() {
    for args in [
        &["plan", "scenarios/wall_lean.yaml", "--seed", "abc"][..],
        &["plan", "scripts/walk.rhai", "--param", "steps"][..],
        &[][..],
        &["plan", "scenarios/wall_lean.yaml", "--no-such-flag"][..],
        &["frobnicate"][..],
        &["run"][..],
        &["plan", "scenarios/wall_lean.yaml", "--solver", "simplex"][..],
        &["plan", "scenarios/wall_lean.yaml", "--seed", "-1"][..],
    ] {
        let out = mcdcm(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "mcdcm {args:?}: {stderr}");
        assert!(!stderr.trim().is_empty(), "mcdcm {args:?}: no message");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    for args in [
        &["--help"][..],
        &["--version"][..],
        &["plan", "--help"][..],
        &["run", "-h"][..],
    ] {
        let out = mcdcm(args);
        assert_eq!(out.status.code(), Some(0), "mcdcm {args:?}");
        assert!(!out.stdout.is_empty(), "mcdcm {args:?}: nothing printed");
    }
}

#[test]
fn a_negative_gain_gets_the_range_check() {
    let dir = scratch("negative-k-xi");
    let out = mcdcm(&[
        "run",
        "scenarios/wall_lean.yaml",
        "--k-xi",
        "-1",
        "--out",
        dir.join("run").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--k-xi -1: must be a positive number (1/s)"),
        "{stderr}"
    );
    assert!(!stderr.contains("'-- -1'"), "{stderr}");
    assert!(!dir.join("run").exists());
}

#[test]
fn help_texts_give_values_and_units() {
    let out = mcdcm(&["run", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(!help.contains("DEFAULT_K_XI"), "{help}");
    assert!(
        help.contains("1/s") && help.contains("[default: 0.3]"),
        "{help}"
    );
    let out = mcdcm(&["bench", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("closed loop"), "{help}");
}

#[test]
fn progress_lines_share_one_style_and_the_last_is_printed_once() {
    let dir = scratch("progress");
    // stdout and stderr are pipes here, as in a log.
    let out = mcdcm(&[
        "run",
        "scenarios/wall_lean.yaml",
        "--out",
        dir.join("run").to_str().unwrap(),
        "--no-mcap",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    let last = lines
        .iter()
        .filter(|l| l.contains("100.0%"))
        .collect::<Vec<_>>();
    assert_eq!(
        last.len(),
        1,
        "the final progress line {last:?} in:\n{stderr}"
    );
    for w in lines.windows(2) {
        assert_ne!(w[0], w[1], "a repeated line in:\n{stderr}");
    }
    for l in &lines {
        assert!(
            l.starts_with("plan: ") || l.starts_with("simulate: "),
            "'{l}' is not a progress line of the one style"
        );
    }
    let plan = mcdcm(&[
        "plan",
        "scenarios/step_over.yaml",
        "--json",
        dir.join("p.json").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&plan.stderr);
    assert_eq!(plan.status.code(), Some(0), "{stderr}");
    assert!(stderr.lines().count() > 0);
    for l in stderr.lines() {
        assert!(l.starts_with("plan: "), "'{l}' in mcdcm plan's progress");
    }
}
