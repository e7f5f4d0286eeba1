//! Nesting deeper than the format needs and YAML aliases are refused before parsing, with a
//! message that says so (not "unknown field"), at the offending line and column. The time
//! bound is a hang guard only.

mod common;

use std::time::{Duration, Instant};

use mcdcm_robot::ConfigErrorKind;

fn syntax(text: &str) -> (usize, String) {
    let start = Instant::now();
    let e = common::scenario_from(text).expect_err("must be rejected");
    assert!(start.elapsed() < Duration::from_secs(10), "hang guard");
    match e.kind {
        ConfigErrorKind::Syntax {
            line: Some(l),
            column: Some(_),
            message,
        } => (l, message),
        k => panic!("expected a positioned error, got {k:?}"),
    }
}

#[test]
fn a_hundred_thousand_flow_levels_are_refused() {
    let text = format!(
        "name: t\nrobot: {}{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let (line, msg) = syntax(&text);
    assert_eq!(line, 2);
    assert!(msg.contains("nested deeper than 32"), "{msg}");
}

#[test]
fn a_hundred_thousand_block_sequence_levels_are_refused() {
    let text = format!("name: t\nstances:\n{}x\n", "- ".repeat(100_000));
    let (line, msg) = syntax(&text);
    assert_eq!(line, 3);
    assert!(msg.contains("nested deeper"), "{msg}");
    let mut text = String::from("name: t\nenvironment:\n");
    for i in 0..200 {
        text.push_str(&" ".repeat(i));
        text.push_str("a:\n");
    }
    let (_, msg) = syntax(&text);
    assert!(msg.contains("nested deeper"), "{msg}");
}

#[test]
fn a_billion_laughs_file_is_refused_for_its_aliases() {
    let mut text = String::from(
        "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n",
    );
    for (name, prev) in [
        ("b", "a"),
        ("c", "b"),
        ("d", "c"),
        ("e", "d"),
        ("f", "e"),
        ("g", "f"),
        ("h", "g"),
        ("i", "h"),
    ] {
        text.push_str(&format!(
            "{name}: &{name} [{}]\n",
            vec![format!("*{prev}"); 9].join(",")
        ));
    }
    let (line, msg) = syntax(&text);
    assert_eq!(line, 2);
    assert!(msg.contains("aliases") && msg.contains("*a"), "{msg}");
    assert!(!msg.contains("unknown field"), "{msg}");
}

#[test]
fn quoted_stars_brackets_and_comments_are_not_mistaken() {
    let text = "name: t
description: 'a *star, [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[ and # not a comment'
# a comment with *stars and [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[
robot: robots/toro.yaml  # [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
stances:
  - {contacts: [r], vrp: [0.0, -0.113, 0.9]}
";
    common::scenario_from(text).expect("a valid file");
}
