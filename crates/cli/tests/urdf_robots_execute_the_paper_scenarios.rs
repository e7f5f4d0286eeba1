//! `mcdcm run --urdf-robot`: the paper's two scenarios executed on each robot's own URDF tree
//! (its rapier multibody with the description's soles and palms, the tree balance controller),
//! default gains, meet the paper scenarios' tracking limits (`common::tracking_violations`):
//! TORO from its exported URDF on `scenarios/{step_over,wall_lean}.yaml`, G1 and Talos (their
//! URDFs from example-robot-data, found through `MCDCM_ROBOT_PATH`, which tests/run sets) on
//! `scenarios/{g1,talos}/`. The same for the scenarios fitted to each robot file by
//! `scripts/step_over_fit.rhai` and `scripts/wall_lean_fit.rhai`, given nothing but the robot's
//! derived planning model, on every robot's tree and on TORO's built-in plant. The largest
//! normal force over f_z,max is printed, not bounded: the G1 hands' 40 N limit is hit harder at
//! touch-down (docs/urdf-robots.md). A scenario planned for another robot's model is refused,
//! naming both masses.

mod common;

use common::{mcdcm, scratch, tracking_violations};

/// Runs `scenario` (with the script parameters `params`) on `description`'s tree, or on TORO's
/// built-in plant for `None`, and returns its summary.json.
fn run_with(
    scenario: &str,
    params: &[&str],
    description: Option<&str>,
    roots: &[String],
) -> serde_json::Value {
    let name = format!("{scenario}{params:?}{description:?}");
    let out = scratch(&format!(
        "urdf-{}",
        name.replace(|c: char| !c.is_alphanumeric(), "_")
    ));
    let mut args = vec![
        "run",
        scenario,
        "--out",
        out.to_str().unwrap(),
        "--no-mcap",
        "-q",
    ];
    for p in params {
        args.extend_from_slice(&["--param", p]);
    }
    if let Some(d) = description {
        args.extend_from_slice(&["--urdf-robot", d]);
    }
    for r in roots {
        args.extend_from_slice(&["--robot-path", r]);
    }
    let description = description.unwrap_or("the built-in plant");
    let output = mcdcm(&args);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{scenario} on {description}: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    eprintln!(
        "{scenario} {params:?} on {description}: CoM RMS {:.2} mm, max {:.2} mm, final {:.2} mm, tilt {:.2}°, slip feet {:.2} mm, hands {:.2} mm, timing {:.1} ms, clearance {:?}, max f/f_z,max {:.2}",
        summary["com_rms_m"].as_f64().unwrap() * 1e3,
        summary["com_max_m"].as_f64().unwrap() * 1e3,
        summary["final_com_error_m"].as_f64().unwrap() * 1e3,
        summary["max_torso_tilt_deg"].as_f64().unwrap(),
        summary["max_foot_slip_m"].as_f64().unwrap() * 1e3,
        summary["max_hand_slip_m"].as_f64().unwrap() * 1e3,
        summary["contact_timing_error_s"]
            .as_f64()
            .unwrap_or(f64::NAN)
            * 1e3,
        summary["min_swing_clearance_m"].as_f64(),
        summary["max_contact_force_ratio"].as_f64().unwrap(),
    );
    summary
}

/// Runs `scenario` on `description`'s tree and returns its summary.json.
fn run(scenario: &str, description: &str, roots: &[String]) -> serde_json::Value {
    run_with(scenario, &[], Some(description), roots)
}

fn both_scenarios(scenarios: [&str; 2], description: &str, roots: &[String]) {
    let mut bad = Vec::new();
    for scenario in scenarios {
        let s = run(scenario, description, roots);
        bad.extend(tracking_violations(scenario, &s, 0.01, None));
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// example-robot-data's share root from `MCDCM_ROBOT_PATH`, or `None` (the test says it is
/// skipped) when the variable is not set; set but without the robots it is a failure.
fn robot_data() -> Option<Vec<String>> {
    let Some(value) = std::env::var_os("MCDCM_ROBOT_PATH") else {
        eprintln!("skipped: MCDCM_ROBOT_PATH is not set (tests/run sets it to example-robot-data)");
        return None;
    };
    let roots: Vec<String> = std::env::split_paths(&value)
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        roots.iter().any(|r| std::path::Path::new(r)
            .join("example-robot-data/robots")
            .is_dir()),
        "MCDCM_ROBOT_PATH={value:?} holds no example-robot-data"
    );
    Some(roots)
}

#[test]
fn toro_on_its_own_urdf_tree_executes_both_paper_scenarios() {
    both_scenarios(
        ["scenarios/step_over.yaml", "scenarios/wall_lean.yaml"],
        "scenarios/robots/toro_urdf.yaml",
        &[],
    );
}

#[test]
fn g1_executes_both_paper_scenarios() {
    if let Some(roots) = robot_data() {
        both_scenarios(
            ["scenarios/g1/step_over.yaml", "scenarios/g1/wall_lean.yaml"],
            "scenarios/robots/g1.yaml",
            &roots,
        );
    }
}

#[test]
fn talos_executes_both_paper_scenarios() {
    if let Some(roots) = robot_data() {
        both_scenarios(
            [
                "scenarios/talos/step_over.yaml",
                "scenarios/talos/wall_lean.yaml",
            ],
            "scenarios/robots/talos.yaml",
            &roots,
        );
    }
}

/// The fitting scripts build the paper's scenarios from a robot file alone; each fitted
/// scenario runs within the limits on each robot's tree, and TORO's also on its built-in plant.
#[test]
fn the_scenarios_fitted_to_each_robot_file_execute_on_it() {
    let mut cases: Vec<(&str, Option<&str>)> = vec![
        ("toro.yaml", None),
        ("toro.yaml", Some("scenarios/robots/toro_urdf.yaml")),
    ];
    let roots = robot_data();
    if roots.is_some() {
        cases.push(("g1_model.yaml", Some("scenarios/robots/g1.yaml")));
        cases.push(("talos_model.yaml", Some("scenarios/robots/talos.yaml")));
    }
    let roots = roots.unwrap_or_default();
    let mut bad = Vec::new();
    for (model, description) in cases {
        let param = format!("robot=../scenarios/robots/{model}");
        for script in ["scripts/step_over_fit.rhai", "scripts/wall_lean_fit.rhai"] {
            let s = run_with(script, &[&param], description, &roots);
            let case = format!("{script} for {model} on {description:?}");
            bad.extend(tracking_violations(&case, &s, 0.01, None));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// Without `--no-mcap` the run also writes run.mcap, the robot drawn from its tree's bodies
/// (its content is checked in `crates/record/tests/a_tree_robot_is_drawn_from_its_bodies.rs`),
/// and the trajectory is the same as without it.
#[test]
fn a_tree_run_is_recorded_for_foxglove() {
    let mut csvs = Vec::new();
    for mcap in [true, false] {
        let out = scratch(&format!("urdf-mcap-{mcap}"));
        let mut args = vec![
            "run",
            "scenarios/wall_lean.yaml",
            "--urdf-robot",
            "scenarios/robots/toro_urdf.yaml",
            "--out",
            out.to_str().unwrap(),
            "-q",
        ];
        if !mcap {
            args.push("--no-mcap");
        }
        let output = mcdcm(&args);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let file = out.join("run.mcap");
        assert_eq!(file.exists(), mcap, "{}", file.display());
        if mcap {
            let bytes = std::fs::read(&file).unwrap();
            assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "an MCAP file");
            assert!(bytes.len() > 1_000_000, "{} bytes", bytes.len());
        }
        csvs.push(std::fs::read(out.join("trajectory.csv")).unwrap());
    }
    assert!(csvs[0] == csvs[1], "recording changes the run");
}

#[test]
fn a_scenario_planned_for_another_robot_is_refused() {
    let out = scratch("urdf-mismatch");
    let output = mcdcm(&[
        "run",
        "scenarios/g1/wall_lean.yaml",
        "--urdf-robot",
        "scenarios/robots/toro_urdf.yaml",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains("toro_urdf.yaml") && err.contains("weighs") && err.contains("--derive"),
        "{err}"
    );
    assert!(
        !out.join("summary.json").exists(),
        "nothing is written for a refused run"
    );
    // A URDF in place of its description is named as such.
    let output = mcdcm(&[
        "run",
        "scenarios/wall_lean.yaml",
        "--urdf-robot",
        "scenarios/robots/toro.urdf",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("needs a robot description"), "{err}");
    assert!(!out.join("plan.json").exists());
    // `mcdcm export --urdf-robot` refuses the same mismatch, and TORO's other exports beside
    // it, writing nothing.
    let mjcf = out.join("robot.xml");
    for extra in [&[][..], &["--urdf", "x.urdf"][..]] {
        let (scenario, description) = if extra.is_empty() {
            (
                "scenarios/g1/wall_lean.yaml",
                "scenarios/robots/toro_urdf.yaml",
            )
        } else {
            (
                "scenarios/wall_lean.yaml",
                "scenarios/robots/toro_urdf.yaml",
            )
        };
        let mut args = vec![
            "export",
            scenario,
            "--urdf-robot",
            description,
            "--mjcf",
            mjcf.to_str().unwrap(),
            "-q",
        ];
        args.extend_from_slice(extra);
        let output = mcdcm(&args);
        assert_eq!(output.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&output.stderr);
        let expected = if extra.is_empty() {
            "weighs"
        } else {
            "only --mjcf"
        };
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!mjcf.exists(), "{args:?} wrote the MJCF");
    }
}
