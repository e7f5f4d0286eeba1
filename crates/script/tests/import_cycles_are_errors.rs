//! Import cycles — a script importing itself, two scripts importing each other, a longer
//! ring — end in a positioned error naming every import of the cycle (file:line:column), not
//! in a stack overflow; an import chain without a cycle still works, also when a module is
//! imported twice.

use std::path::{Path, PathBuf};

use mcdcm_script::{ErrorKind, Params, ScriptOptions, run_script};

fn folder(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcdcm-cycle-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (f, text) in files {
        std::fs::write(d.join(f), text).unwrap();
    }
    d
}

fn run(dir: &Path, main: &str) -> Result<mcdcm_planner::Scenario, mcdcm_script::ScriptError> {
    run_script(&dir.join(main), &Params::new(), &ScriptOptions::default())
}

const END: &str = "let s = scenario(\"x\");\ns\n";

#[test]
fn a_script_importing_itself() {
    let dir = folder("self", &[("me.rhai", "// me\n  import \"me\" as me;\n")]);
    let e = run(&dir, "me.rhai").unwrap_err();
    assert_eq!(e.kind(), Some(ErrorKind::Runtime), "{e}");
    let text = e.to_string();
    assert!(
        text.starts_with(&format!(
            "{}:2:10: import cycle",
            dir.join("me.rhai").display()
        )),
        "{text}"
    );
    assert!(text.contains("imports \"me\""), "{text}");
}

#[test]
fn two_scripts_importing_each_other() {
    let dir = folder(
        "pair",
        &[
            ("a.rhai", &format!("import \"b\" as b;\n{END}")),
            ("b.rhai", "let z = 0;\nimport \"a\" as a;\n"),
        ],
    );
    let a = dir.join("a.rhai").display().to_string();
    let b = dir.join("b.rhai").display().to_string();
    let text = run(&dir, "a.rhai").unwrap_err().to_string();
    // Reported where the cycle closes, in b, with both imports and the import stack.
    assert!(
        text.starts_with(&format!("{b}:2:8: import cycle")),
        "{text}"
    );
    assert!(text.contains(&format!("{a}:1:8 imports \"b\"")), "{text}");
    assert!(text.contains(&format!("{b}:2:8 imports \"a\"")), "{text}");
    assert!(
        text.contains(&format!("in import \"b\" called at {a}:1:8")),
        "{text}"
    );
    // Entered from b the cycle is the same, seen from the other side.
    let text = run(&dir, "b.rhai").unwrap_err().to_string();
    assert!(
        text.starts_with(&format!("{a}:1:8: import cycle")),
        "{text}"
    );
}

#[test]
fn a_ring_of_three() {
    let dir = folder(
        "ring",
        &[
            ("a.rhai", &format!("import \"b\" as b;\n{END}")),
            ("b.rhai", "import \"c\" as c;\n"),
            ("c.rhai", "\n\nimport \"b\" as b;\n"),
        ],
    );
    let text = run(&dir, "a.rhai").unwrap_err().to_string();
    let b = dir.join("b.rhai").display().to_string();
    let c = dir.join("c.rhai").display().to_string();
    assert!(
        text.starts_with(&format!("{c}:3:8: import cycle")),
        "{text}"
    );
    assert!(text.contains(&format!("{b}:1:8 imports \"c\"")), "{text}");
    assert!(text.contains(&format!("{c}:3:8 imports \"b\"")), "{text}");
}

#[test]
fn a_chain_without_a_cycle_still_imports() {
    let dir = folder(
        "chain",
        &[
            (
                "a.rhai",
                "import \"b\" as b;\nimport \"c\" as c;\nimport \"c\" as c2;\nlet s = scenario(\"x\");\nif c::K + b::K != 3 { throw \"wrong\"; }\ns\n",
            ),
            ("b.rhai", "import \"c\" as c;\nexport const K = 2;\n"),
            ("c.rhai", "export const K = 1;\n"),
        ],
    );
    // The scenario has no stances, so validation fails, but only after the imports ran.
    let e = run(&dir, "a.rhai").unwrap_err();
    assert_eq!(e.kind(), Some(ErrorKind::Scenario), "{e}");
}
