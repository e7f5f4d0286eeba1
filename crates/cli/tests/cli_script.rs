//! `mcdcm plan` with scripts: `scripts/walk.rhai --param steps=6` plans feasibly (exit 0) and
//! writes the plan; a broken script exits 1 with file:line:column on stderr, writes nothing
//! and does not panic; a YAML naming a script runs it.

mod common;

use common::{mcdcm, root, scratch};

#[test]
fn walk_script_with_six_steps_plans_feasibly() {
    let dir = scratch("script-walk");
    let json = dir.join("walk.json");
    let out = mcdcm(&[
        "plan",
        "scripts/walk.rhai",
        "--param",
        "steps=6",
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
    assert!(stdout.contains("result     feasible"), "{stdout}");
    assert!(stdout.contains("stances    13"), "{stdout}");
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(plan["feasible"], true);
    assert_eq!(plan["transitions"].as_array().unwrap().len(), 12);
}

#[test]
fn a_broken_script_exits_1_with_its_position() {
    let dir = scratch("script-broken");
    let json = dir.join("p.json");
    let cases = [
        (
            "syntax.rhai",
            "let s = scenario(\"x\");\nlet a = 1 +;\ns\n",
            "syntax.rhai:2:12:",
        ),
        (
            "spin.rhai",
            "let i = 0;\nloop {\n    i += 1;\n}\n",
            "spin.rhai:3:",
        ),
        (
            "big.rhai",
            "let a = [];\na.pad(1_000_000_000, 0);\n",
            "big.rhai:2:3:",
        ),
        (
            "types.rhai",
            "let v = vec3(1, 2, 3) * \"two\";\n",
            "types.rhai:1:",
        ),
    ];
    for (name, text, needle) in cases {
        let script = dir.join(name);
        std::fs::write(&script, text).unwrap();
        let out = mcdcm(&[
            "plan",
            script.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{name}: '{needle}' not in: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(!json.exists(), "{name}: a plan was written");
    }
    let out = mcdcm(&["plan", "scripts/walk.rhai", "--param", "stpes=6"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stpes"));
    let out = mcdcm(&["plan", "scripts/walk.rhai", "--param", "steps"]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "a malformed --param is bad input (2 means infeasible)"
    );
}

#[test]
fn a_yaml_naming_a_script_runs_it() {
    let dir = scratch("script-yaml");
    let yaml = dir.join("lean.yaml");
    std::fs::write(
        &yaml,
        format!(
            "script: {}\nparams: {{hold: 3.0}}\n",
            root().join("scripts/wall_lean.rhai").display()
        ),
    )
    .unwrap();
    let json = dir.join("lean.json");
    let out = mcdcm(&[
        "plan",
        yaml.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!(
        (plan["total"].as_f64().unwrap() - 8.0).abs() < 1e-9,
        "{}",
        plan["total"]
    );
}

#[test]
fn an_import_cycle_exits_1_naming_both_files() {
    let dir = scratch("script-cycle");
    let json = dir.join("p.json");
    std::fs::write(
        dir.join("a.rhai"),
        "// a\nimport \"b\" as b;\nlet s = scenario(\"x\");\ns\n",
    )
    .unwrap();
    std::fs::write(dir.join("b.rhai"), "let k = 1;\n\n  import \"a\" as a;\n").unwrap();
    std::fs::write(dir.join("me.rhai"), "import \"me\" as me;\n").unwrap();
    for (script, needles) in [
        ("a.rhai", &["a.rhai:2:8", "b.rhai:3:10", "import cycle"][..]),
        ("me.rhai", &["me.rhai:1:8", "import cycle"][..]),
    ] {
        let out = mcdcm(&[
            "plan",
            dir.join(script).to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{script}: {stderr}");
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "{script}: '{needle}' not in {stderr}"
            );
        }
        assert!(!json.exists());
        let out = mcdcm(&[
            "run",
            dir.join(script).to_str().unwrap(),
            "--out",
            dir.join("run").to_str().unwrap(),
            "-q",
        ]);
        assert_eq!(out.status.code(), Some(1), "run {script}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("import cycle"));
        assert!(!dir.join("run").exists());
    }
}

#[test]
fn a_script_planning_in_a_loop_ends_within_seconds() {
    let dir = scratch("script-plan-loop");
    std::fs::create_dir_all(dir.join("scripts")).unwrap();
    std::fs::create_dir_all(dir.join("scenarios/robots")).unwrap();
    std::fs::copy(
        root().join("scenarios/robots/toro.yaml"),
        dir.join("scenarios/robots/toro.yaml"),
    )
    .unwrap();
    let script = dir.join("scripts/loop.rhai");
    let text = std::fs::read_to_string(root().join("scripts/step_over.rhai")).unwrap();
    // The shipped script's last line is the scenario `s`; plan it over and over first.
    let body = text.trim_end().strip_suffix("\ns").unwrap();
    std::fs::write(&script, format!("{body}\nloop {{ s.plan(); }}\ns\n")).unwrap();
    let start = std::time::Instant::now();
    let out = mcdcm(&[
        "plan",
        script.to_str().unwrap(),
        "-q",
        "--json",
        dir.join("p.json").to_str().unwrap(),
    ]);
    let took = start.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("limit max_plans") || stderr.contains("limit max_plan_seconds"),
        "{stderr}"
    );
    assert!(stderr.contains("loop.rhai:"), "{stderr}");
    // The budget is 10 s of planning (or 50 plans); the process, a margin for a loaded machine.
    assert!(took < 20.0, "took {took:.1} s");
    assert!(!dir.join("p.json").exists());
}
