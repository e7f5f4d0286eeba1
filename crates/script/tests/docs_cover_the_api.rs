//! `docs/scripting.md` documents exactly the registered script API: every function, operator
//! and property the engine registers has a `###` entry, every entry names a registered one, and
//! every entry has an example that runs without error.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use mcdcm_script::{Params, ScriptOptions, api_names, run_script_text};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn docs() -> String {
    std::fs::read_to_string(root().join("docs/scripting.md")).unwrap()
}

/// The names a `###` heading documents, as rhai names them (`get$x` for a property).
fn heading_names(heading: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (i, span) in heading.split('`').enumerate() {
        if i % 2 == 0 || span.is_empty() {
            continue;
        }
        let name = match span.split_once('(') {
            Some((head, _)) => head.rsplit('.').next().unwrap().to_string(),
            None if span.contains('.') => format!("get${}", span.rsplit('.').next().unwrap()),
            None => span.to_string(),
        };
        out.push(name);
    }
    out
}

struct Section {
    heading: String,
    examples: Vec<String>,
}

fn sections(text: &str) -> Vec<Section> {
    let mut out: Vec<Section> = Vec::new();
    let mut in_rhai: Option<String> = None;
    for line in text.lines() {
        if let Some(code) = in_rhai.as_mut() {
            if line.starts_with("```") {
                let code = in_rhai.take().unwrap();
                if let Some(s) = out.last_mut() {
                    s.examples.push(code);
                }
            } else {
                code.push_str(line);
                code.push('\n');
            }
            continue;
        }
        if line.starts_with("```rhai") {
            in_rhai = Some(String::new());
        } else if line.starts_with("## ") || line.starts_with("### ") {
            out.push(Section {
                heading: line.to_string(),
                examples: Vec::new(),
            });
        }
    }
    out
}

#[test]
fn every_registered_function_is_documented_and_nothing_else() {
    let registered: BTreeSet<String> = api_names().into_iter().collect();
    assert!(registered.contains("vec3") && registered.contains("plan"));
    let mut documented = BTreeSet::new();
    for s in sections(&docs()) {
        if s.heading.starts_with("### ") {
            documented.extend(heading_names(&s.heading));
        }
    }
    // A settable property is documented with its getter ("can be read and assigned").
    let missing: Vec<&String> = registered
        .iter()
        .filter(|n| {
            let doc_name = n.replace("set$", "get$");
            !documented.contains(&doc_name)
        })
        .collect();
    assert!(
        missing.is_empty(),
        "registered but not documented: {missing:?}"
    );
    let unknown: Vec<&String> = documented.difference(&registered).collect();
    assert!(
        unknown.is_empty(),
        "documented but not registered: {unknown:?}"
    );
}

#[test]
fn every_entry_has_an_example_that_runs() {
    let prelude = "let s = scenario(\"doc\");\ns.robot(\"../scenarios/robots/toro.yaml\");\n\
                   let r = s.contact(\"r\", \"foot_r\", vec3(0, -0.113, 0));\n\
                   let l = s.contact(\"l\", \"foot_l\", vec3(0, 0.113, 0));\n\
                   s.stance([r, l], vec3(0.03, 0, 0.9));\n";
    let path = root().join("scripts/doc_example.rhai");
    let mut ran = 0;
    for s in sections(&docs()) {
        if s.heading.starts_with("### ") {
            assert!(!s.examples.is_empty(), "no example for {}", s.heading);
        }
        for ex in &s.examples {
            // A complete script ends with its scenario already.
            let ends_with_value = ex.trim_end().lines().last() == Some("s");
            let text = if ends_with_value {
                format!("{prelude}{ex}")
            } else {
                format!("{prelude}{ex}\ns\n")
            };
            if let Err(e) = run_script_text(&text, &path, &Params::new(), &ScriptOptions::default())
            {
                panic!("example of {} fails: {e}\n{ex}", s.heading);
            }
            ran += 1;
        }
    }
    assert!(ran >= 40, "only {ran} examples");
}
