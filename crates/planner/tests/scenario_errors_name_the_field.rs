//! Bad scenario files are rejected with the file and either the line and column (syntax and
//! type errors) or the path of the field (values), for each error the format can have.

mod common;

use mcdcm_robot::ConfigErrorKind;

const HEAD: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
";

fn err(text: &str) -> mcdcm_robot::ConfigError {
    common::scenario_from(text).expect_err("must be rejected")
}

fn invalid_field(text: &str) -> (String, String) {
    let e = err(text);
    let msg = e.to_string();
    assert!(msg.contains("test.yaml"), "message names the file: {msg}");
    match e.kind {
        ConfigErrorKind::Invalid { field, .. } => (field, msg),
        k => panic!("expected an invalid field, got {k:?}"),
    }
}

#[test]
fn malformed_yaml_names_line_and_column() {
    let e = err(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  r: {limb: foot_r, position: [0, 0\nstances: []\n",
    );
    match &e.kind {
        ConfigErrorKind::Syntax {
            line: Some(l),
            column: Some(_),
            ..
        } => assert!(*l >= 4),
        k => panic!("expected a syntax error with a position, got {k:?}"),
    }
    assert!(e.to_string().contains("test.yaml:"));
}

#[test]
fn wrong_type_names_line_and_column() {
    let e = err(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0, 0, high]}}\n"
    ));
    match &e.kind {
        ConfigErrorKind::Syntax {
            line: Some(7),
            column: Some(_),
            ..
        } => {}
        k => panic!("expected a type error at line 7, got {k:?}"),
    }
}

#[test]
fn unknown_limb() {
    let (field, msg) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  x: {limb: tail, position: [0, 0, 0]}\nstances:\n  - {contacts: [x], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "contacts.x.limb");
    assert!(msg.contains("tail"));
}

#[test]
fn rotation_not_orthonormal() {
    let (field, _) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  r: {limb: foot_r, position: [0, 0, 0], rotation: [1, 0, 0, 0, 2, 0, 0, 0, 1]}\nstances:\n  - {contacts: [r], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "contacts.r.rotation");
}

#[test]
fn reflection_is_not_a_rotation() {
    let (field, msg) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  r: {limb: foot_r, position: [0, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, -1]}\nstances:\n  - {contacts: [r], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "contacts.r.rotation");
    assert!(msg.contains("reflection"));
}

#[test]
fn nan_is_rejected() {
    let (field, _) = invalid_field(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0, .nan, 0.9]}}\n"
    ));
    assert_eq!(field, "stances[0].vrp");
}

#[test]
fn negative_duration() {
    let (field, msg) = invalid_field(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\ndurations: [1, -0.5, 1]\n"
    ));
    assert_eq!(field, "durations[1]");
    assert!(msg.contains("-0.5"));
}

#[test]
fn wrong_number_of_durations() {
    let (field, _) = invalid_field(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\ndurations: [1, 1]\n"
    ));
    assert_eq!(field, "durations");
}

#[test]
fn empty_stance() {
    let (field, _) = invalid_field(&format!(
        "{HEAD}stances:\n  - {{contacts: [], vrp: [0, 0, 0.9]}}\n"
    ));
    assert_eq!(field, "stances[0].contacts");
}

#[test]
fn no_stances() {
    let (field, _) = invalid_field(&format!("{HEAD}stances: []\n"));
    assert_eq!(field, "stances");
}

#[test]
fn unknown_contact_name() {
    let (field, msg) = invalid_field(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, q], vrp: [0, 0, 0.9]}}\n"
    ));
    assert_eq!(field, "stances[0].contacts[1]");
    assert!(msg.contains("'q'"));
}

#[test]
fn unreachable_contact() {
    let (field, msg) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  r: {limb: foot_r, position: [0, -0.113, 0]}\n  h: {limb: hand_r, position: [0, -0.3, 4.0]}\nstances:\n  - {contacts: [r, h], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "stances[0].contacts");
    assert!(msg.contains("cannot reach"));
}

#[test]
fn limb_twice_in_a_stance() {
    let (field, _) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  a: {limb: foot_r, position: [0, -0.113, 0]}\n  b: {limb: foot_r, position: [0.2, -0.113, 0]}\nstances:\n  - {contacts: [a, b], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "stances[0].contacts[1]");
}

#[test]
fn contact_jump_without_free_stance() {
    let (field, msg) = invalid_field(
        "name: t\nrobot: robots/toro.yaml\ncontacts:\n  a: {limb: foot_r, position: [0, -0.113, 0]}\n  b: {limb: foot_r, position: [0.2, -0.113, 0]}\nstances:\n  - {contacts: [a], vrp: [0, 0, 0.9]}\n  - {contacts: [b], vrp: [0, 0, 0.9]}\n",
    );
    assert_eq!(field, "stances[1].contacts");
    assert!(msg.contains("jumps"));
}

#[test]
fn unknown_field_is_a_typo_with_position() {
    let e = err(&format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\nplaner: {{dt: 0.01}}\n"
    ));
    assert!(
        matches!(e.kind, ConfigErrorKind::Syntax { line: Some(_), .. }),
        "{e}"
    );
    assert!(e.to_string().contains("planer"));
}

#[test]
fn missing_robot_file() {
    let e = err("name: t\nrobot: robots/nope.yaml\ncontacts: {}\nstances: []\n");
    assert!(matches!(e.kind, ConfigErrorKind::Io { .. }));
    assert!(e.to_string().contains("nope.yaml"));
}

#[test]
fn bad_planner_parameter() {
    let (field, _) = invalid_field(&format!(
        "{HEAD}planner: {{dt: -0.01}}\nstances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n"
    ));
    assert_eq!(field, "planner.dt");
}

#[test]
fn bad_start_count_and_improve_mode() {
    for starts in ["0", "1001"] {
        let (field, msg) = invalid_field(&format!(
            "{HEAD}planner: {{starts: {starts}}}\nstances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n"
        ));
        assert_eq!(field, "planner.starts");
        assert!(msg.contains("1 ..= 1000"), "{msg}");
    }
    let e = err(&format!(
        "{HEAD}planner: {{improve_mode: twice}}\nstances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n"
    ));
    let msg = e.to_string();
    assert!(msg.contains("test.yaml:6:"), "names the line: {msg}");
    assert!(
        msg.contains("paper") && msg.contains("fixed_point"),
        "{msg}"
    );
    let s = common::scenario_from(&format!(
        "{HEAD}planner: {{improve_mode: paper, starts: 3}}\nstances:\n  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}\n"
    ))
    .expect("valid");
    assert_eq!(s.params.improve_mode, mcdcm_planner::ImproveMode::Paper);
    assert_eq!(s.params.starts, 3);
}
