//! `mcdcm plan` end to end: a feasible scenario prints the paper's comparison and writes the
//! plan file (exit 0); an infeasible one writes the plan with its failure (exit 2); bad input
//! prints the file with the line/column or field and writes nothing (exit 1).

mod common;

use common::{mcdcm, root, scratch};

#[test]
fn feasible_plan_prints_summary_and_writes_json() {
    let dir = scratch("ok");
    let json = dir.join("wall.json");
    let out = mcdcm(&[
        "plan",
        "scenarios/wall_lean.yaml",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for needle in [
        "duration   initial",
        "improved",
        "planning   ",
        "kept start: initial",
        "QPs",
        "transitions",
        "result     feasible",
    ] {
        assert!(stdout.contains(needle), "missing '{needle}' in:\n{stdout}");
    }
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(plan["feasible"], true);
    assert_eq!(plan["transitions"].as_array().unwrap().len(), 2);
    for key in [
        "robot",
        "planner",
        "stances",
        "x0",
        "xi_end",
        "segments",
        "initial_durations",
        "initial_total",
        "total",
        "timing",
        "qp_count",
        "samples",
    ] {
        assert!(plan.get(key).is_some(), "plan lacks '{key}'");
    }
}

#[test]
fn step_over_prints_its_starts_and_the_yardstick() {
    let dir = scratch("yardstick");
    let json = dir.join("so.json");
    let out = mcdcm(&[
        "plan",
        "scenarios/step_over.yaml",
        "--starts",
        "3",
        "--threads",
        "1",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    for needle in [
        "starts     3 (3 feasible): best ",
        "seed 1 (kept start ",
        "; 1 threads)",
        "yardstick  lower bound 6.725 s",
        "best known 7.475 s",
        "fixed_point)",
    ] {
        assert!(stdout.contains(needle), "missing '{needle}' in:\n{stdout}");
    }
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(plan["search"]["starts"].as_array().unwrap().len(), 3);
    assert_eq!(plan["seed"], 1);
    let kept = plan["search"]["kept_start"].as_u64().unwrap();
    assert_eq!(plan["search"]["kept_seed"], 1 + kept);
    assert_eq!(plan["planner"]["improve_mode"], "fixed_point");
    // The paper's single pass from one start, and bad counts refused before anything runs.
    let out = mcdcm(&[
        "plan",
        "scenarios/step_over.yaml",
        "--improve-mode",
        "paper",
        "--starts",
        "1",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("1 rounds, 0 transfers, paper)"), "{stdout}");
    assert!(!stdout.contains("starts     "), "{stdout}");
    for bad in ["0", "1001", "x"] {
        let out = mcdcm(&["plan", "scenarios/step_over.yaml", "--starts", bad, "-q"]);
        assert_eq!(out.status.code(), Some(1), "--starts {bad}");
    }
}

#[test]
fn infeasible_plan_exits_2_and_records_the_failure() {
    let dir = scratch("infeasible");
    let scn = dir.join("s.yaml");
    let robot = root().join("scenarios/robots/toro.yaml");
    std::fs::write(
        &scn,
        format!(
            "name: far\nrobot: {}\ncontacts:\n  r: {{limb: foot_r, position: [0, -0.113, 0]}}\n  l: {{limb: foot_l, position: [0, 0.113, 0]}}\nstances:\n  - {{contacts: [r, l], vrp: [0.4, 0, 0.9]}}\nx0: [0.4, 0, 0.9]\ndurations: [1.0]\n",
            robot.display()
        ),
    )
    .unwrap();
    let json = dir.join("p.json");
    let out = mcdcm(&[
        "plan",
        scn.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("INFEASIBLE"));
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(plan["feasible"], false);
    assert_eq!(plan["failure"]["constraint"], "wrench");
    assert_eq!(plan["failure"]["stance"], 0);
}

#[test]
fn bad_input_exits_1_and_writes_nothing() {
    let dir = scratch("bad");
    let robot = root().join("scenarios/robots/toro.yaml");
    let head = format!(
        "name: bad\nrobot: {}\ncontacts:\n  r: {{limb: foot_r, position: [0, -0.113, 0]}}\n  l: {{limb: foot_l, position: [0, 0.113, 0]}}\n",
        robot.display()
    );
    let cases: Vec<(&str, String, &str)> = vec![
        ("syntax", format!("{head}stances: [\n"), "s.yaml:"),
        (
            "limb",
            format!(
                "{head}  x: {{limb: tail, position: [0, 0, 0]}}\nstances:\n  - {{contacts: [x], vrp: [0, 0, 0.9]}}\n"
            ),
            "contacts.x.limb",
        ),
        (
            "rotation",
            format!(
                "{head}  h: {{limb: hand_r, position: [0.3, -0.3, 1.0], rotation: [1, 0, 0, 0, 1, 0, 0, 1, 1]}}\nstances:\n  - {{contacts: [r, l, h], vrp: [0, 0, 0.9]}}\n"
            ),
            "contacts.h.rotation",
        ),
        (
            "nan",
            format!("{head}stances:\n  - {{contacts: [r, l], vrp: [.nan, 0, 0.9]}}\n"),
            "stances[0].vrp",
        ),
        (
            "duration",
            format!(
                "{head}stances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\ndurations: [-1]\n"
            ),
            "durations[0]",
        ),
        (
            "empty",
            format!("{head}stances:\n  - {{contacts: [], vrp: [0, 0, 0.9]}}\n"),
            "stances[0].contacts",
        ),
        (
            "reach",
            format!(
                "{head}  h: {{limb: hand_r, position: [3, -0.3, 1.0]}}\nstances:\n  - {{contacts: [r, h], vrp: [0, 0, 0.9]}}\n"
            ),
            "cannot reach",
        ),
    ];
    for (name, text, needle) in cases {
        let scn = dir.join("s.yaml");
        std::fs::write(&scn, text).unwrap();
        let json = dir.join(format!("{name}.json"));
        let out = mcdcm(&[
            "plan",
            scn.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{name}: '{needle}' not in: {stderr}"
        );
        assert!(
            stderr.contains("s.yaml"),
            "{name}: file not named: {stderr}"
        );
        assert!(!json.exists(), "{name}: a plan was written");
        assert!(out.stdout.is_empty(), "{name}: printed a summary");
    }
    let out = mcdcm(&["plan", "no/such/file.yaml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.yaml"));
}
