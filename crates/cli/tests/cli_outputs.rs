//! Output paths: `--json` naming a folder, or a file the command reads (the scenario, the
//! script, an imported script, the robot file), is refused with exit 1 before anything is
//! written, and leaves nothing behind (no `*.partial`); `mcdcm run --out` likewise.

mod common;

use std::path::Path;

use common::{mcdcm, root, scratch};

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn json_naming_a_folder_leaves_nothing() {
    let dir = scratch("json-dir");
    let target = dir.join("plans");
    std::fs::create_dir_all(&target).unwrap();
    let out = mcdcm(&[
        "plan",
        "scenarios/wall_lean.yaml",
        "--json",
        target.to_str().unwrap(),
        "-q",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is a folder"), "{stderr}");
    assert_eq!(files(&dir), vec!["plans".to_string()]);
    assert!(files(&target).is_empty());
}

#[test]
fn outputs_that_are_inputs_are_refused() {
    let dir = scratch("json-input");
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    let scenario = dir.join("v.yaml");
    let robot = dir.join("robots/toro.yaml");
    std::fs::copy(root().join("scenarios/wall_lean.yaml"), &scenario).unwrap();
    std::fs::copy(root().join("scenarios/robots/toro.yaml"), &robot).unwrap();
    let lean = std::fs::read_to_string(root().join("scripts/wall_lean.rhai"))
        .unwrap()
        .replace("../scenarios/robots/toro.yaml", "robots/toro.yaml");
    std::fs::write(
        dir.join("main.rhai"),
        format!("import \"part\" as p;\n{lean}"),
    )
    .unwrap();
    std::fs::write(dir.join("part.rhai"), "let a = 1;\n").unwrap();
    let originals: Vec<(std::path::PathBuf, Vec<u8>)> = [
        &scenario,
        &robot,
        &dir.join("main.rhai"),
        &dir.join("part.rhai"),
    ]
    .iter()
    .map(|p| (p.to_path_buf(), std::fs::read(p).unwrap()))
    .collect();
    let cases = [
        (scenario.clone(), scenario.clone()),
        // The same file by another spelling of its path.
        (scenario.clone(), dir.join("robots/../v.yaml")),
        (scenario.clone(), robot.clone()),
        (dir.join("main.rhai"), dir.join("main.rhai")),
        (dir.join("main.rhai"), dir.join("part.rhai")),
    ];
    for (input, output) in &cases {
        let out = mcdcm(&[
            "plan",
            input.to_str().unwrap(),
            "--json",
            output.to_str().unwrap(),
            "-q",
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{output:?}: {stderr}");
        assert!(stderr.contains("is an input"), "{stderr}");
    }
    // `run --out DIR` where DIR/plan.json would be the scenario itself.
    let plan_named = dir.join("plan.json");
    std::fs::copy(&scenario, &plan_named).unwrap();
    let out = mcdcm(&[
        "run",
        plan_named.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("would overwrite an input"), "{stderr}");
    // `run --out FILE`.
    let out = mcdcm(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        scenario.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    for (p, bytes) in &originals {
        assert_eq!(&std::fs::read(p).unwrap(), bytes, "{p:?} was changed");
    }
    let mut expected = vec!["main.rhai", "part.rhai", "plan.json", "robots", "v.yaml"];
    expected.sort();
    assert_eq!(files(&dir), expected);
}
