//! `load_any` dispatches: a `.rhai` script runs; a YAML with `script:` runs that script (path
//! relative to the YAML, `params:` overridden by the caller's); a plain YAML is a scenario, as
//! `load_scenario` reads it.

use std::path::{Path, PathBuf};

use mcdcm_planner::load_scenario;
use mcdcm_script::{Params, ScriptError, load_any};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcdcm-yaml-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_yaml_script_key_runs_the_script_with_its_params() {
    let dir = scratch("key");
    let scripts = root().join("scripts");
    let yaml = dir.join("walk3.yaml");
    std::fs::write(
        &yaml,
        format!(
            "# three steps\nscript: {}\nparams: {{steps: 3, length: 0.25}}\n",
            scripts.join("walk.rhai").display()
        ),
    )
    .unwrap();
    let s = load_any(&yaml, &Params::new()).unwrap();
    assert_eq!(s.stance_count(), 7);
    let front = s.stances[6]
        .contacts
        .iter()
        .map(|c| c.position.x)
        .fold(0.0, f64::max);
    assert!((front - 0.75).abs() < 1e-12, "{front}");

    // The caller's parameters override the file's.
    let mut p = Params::new();
    p.insert("steps".into(), "2".into());
    assert_eq!(load_any(&yaml, &p).unwrap().stance_count(), 5);

    // A relative script path is relative to the YAML's folder.
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::copy(scripts.join("wall_lean.rhai"), dir.join("wall_lean.rhai")).unwrap();
    let rel = sub.join("lean.yaml");
    std::fs::write(&rel, "script: ../wall_lean.rhai\n").unwrap();
    // wall_lean.rhai names its robot relative to its own folder; here that file is missing,
    // and the error says so at the s.robot(...) line.
    let err = load_any(&rel, &Params::new()).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("wall_lean.rhai:"), "{text}");
    assert!(text.contains("toro.yaml"), "{text}");
}

#[test]
fn a_yaml_with_a_script_key_rejects_other_keys() {
    let dir = scratch("unknown");
    let yaml = dir.join("bad.yaml");
    std::fs::write(&yaml, "script: x.rhai\nstances: []\n").unwrap();
    let err = load_any(&yaml, &Params::new()).unwrap_err();
    assert!(matches!(err, ScriptError::Config(_)), "{err:?}");
    assert!(err.to_string().contains("stances"), "{err}");
}

#[test]
fn a_plain_yaml_loads_as_a_scenario() {
    let path = root().join("scenarios/wall_lean.yaml");
    let a = load_any(&path, &Params::new()).unwrap();
    let b = load_scenario(&path).unwrap();
    assert_eq!(a.vrps, b.vrps);
    assert_eq!(a.fixed_durations, b.fixed_durations);
    let mut p = Params::new();
    p.insert("steps".into(), "2".into());
    let err = load_any(&path, &p).unwrap_err();
    assert!(matches!(err, ScriptError::Param { .. }), "{err:?}");
    let err = load_any(Path::new("no/such.rhai"), &Params::new()).unwrap_err();
    assert!(matches!(err, ScriptError::Io { .. }), "{err:?}");
}
