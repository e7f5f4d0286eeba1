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
        Some(2),
        "clap rejects a malformed --param"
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
