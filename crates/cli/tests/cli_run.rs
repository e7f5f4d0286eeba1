//! `mcdcm run`: plans and executes a scenario on the built-in plant, writing plan.json,
//! summary.json, trajectory.csv, run.mcap and the plots (exit 0); a fall is an outcome with its results written
//! (exit 3); an infeasible scenario writes only the plan (exit 2); bad input writes nothing
//! (exit 1).

mod common;

use common::{mcdcm, root, scratch};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).expect("summary.json"))
        .expect("JSON")
}

#[test]
fn run_writes_plan_summary_and_trajectory() {
    let dir = scratch("run").join("out");
    let out = mcdcm(&[
        "run",
        "scenarios/wall_lean.yaml",
        "--out",
        dir.to_str().unwrap(),
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("completed, not fallen"), "{stdout}");
    let s = summary(&dir);
    assert_eq!(s["fallen"], false);
    assert_eq!(s["ticks"], 8000);
    let plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["feasible"], true);
    let rows = std::fs::read_to_string(dir.join("trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 8001, "header + one row per tick");
}

#[test]
fn a_fall_is_reported_with_exit_code_3() {
    // A 200 N·s push sideways in σ3 (left foot and hand) throws the simulated robot over.
    let dir = scratch("fall");
    let out = mcdcm(&[
        "run",
        "scenarios/step_over.yaml",
        "--out",
        dir.to_str().unwrap(),
        "--push",
        "1.5,0,-1000,0.2",
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stdout).contains("FELL at t ="));
    let s = summary(&dir);
    assert_eq!(s["fallen"], true);
    let t = s["fall_time_s"].as_f64().expect("fall time");
    assert!(t > 1.0 && t < 7.4, "fell at {t}");
    assert!(dir.join("trajectory.csv").exists());
}

#[test]
fn infeasible_scenario_writes_only_the_plan() {
    let dir = scratch("run-infeasible");
    let scn = dir.join("s.yaml");
    std::fs::write(
        &scn,
        format!(
            "name: far\nrobot: {}\ncontacts:\n  r: {{limb: foot_r, position: [0, -0.113, 0]}}\n  l: {{limb: foot_l, position: [0, 0.113, 0]}}\nstances:\n  - {{contacts: [r, l], vrp: [0.4, 0, 0.9]}}\nx0: [0.4, 0, 0.9]\ndurations: [1.0]\n",
            root().join("scenarios/robots/toro.yaml").display()
        ),
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = mcdcm(&[
        "run",
        scn.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("INFEASIBLE"));
    assert!(out_dir.join("plan.json").exists());
    assert!(!out_dir.join("summary.json").exists());
    assert!(!out_dir.join("trajectory.csv").exists());
}

#[test]
fn bad_input_writes_nothing() {
    let dir = scratch("run-bad");
    for (args, message) in [
        (
            vec!["run", "scenarios/no_such_file.yaml"],
            "no_such_file.yaml",
        ),
        (
            vec!["run", "scenarios/wall_lean.yaml", "--k-xi=-1"],
            "--k-xi -1",
        ),
        (
            vec!["run", "scenarios/wall_lean.yaml", "--k-xi", "nan"],
            "--k-xi NaN",
        ),
    ] {
        let out_dir = dir.join("out");
        let mut a = args.clone();
        a.extend(["--out", out_dir.to_str().unwrap(), "-q"]);
        let out = mcdcm(&a);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!out_dir.exists(), "{args:?} wrote {}", out_dir.display());
    }
}

#[test]
fn plot_draws_a_plan_file_and_rejects_a_missing_one() {
    let dir = scratch("plot");
    let plan = dir.join("w.plan.json");
    let out = mcdcm(&[
        "plan",
        "scenarios/wall_lean.yaml",
        "--json",
        plan.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let out = mcdcm(&["plot", plan.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["plan_preview.png", "top_view.png"] {
        let bytes = std::fs::read(dir.join(name)).expect(name);
        assert!(
            bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"),
            "{name}"
        );
    }
    let out = mcdcm(&["plot", dir.join("missing.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
}
