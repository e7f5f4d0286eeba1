//! A mistake inside an entry of a list (or of the `contacts` map) is reported at that entry's
//! own line and column, with its index in the field path (`environment[2]`), for every list of
//! the scenario format: environment, contacts, stances (and their contact names), swings (and
//! their via points), durations.

mod common;

use mcdcm_robot::ConfigErrorKind;

/// Line 1 is `name: t`; the lists below start at fixed lines so each test knows where the
/// faulty entry is.
fn scenario(environment: &str, contacts: &str, stances: &str, rest: &str) -> String {
    format!(
        "name: t\nrobot: robots/toro.yaml\nenvironment:\n{environment}contacts:\n{contacts}stances:\n{stances}{rest}"
    )
}

const ENV: &str = "  - {type: ground, height: 0.0}\n  - {type: sphere, name: ball, center: [1, 0, 0], radius: 0.1}\n  - {type: box, name: table, center: [1, 1, 0.4], size: [0.3, 0.3, 0.8]}\n";
const CONTACTS: &str = "  r: {limb: foot_r, position: [0, -0.113, 0]}\n  l: {limb: foot_l, position: [0, 0.113, 0]}\n  r2: {limb: foot_r, position: [0.2, -0.113, 0]}\n";
const STANCES: &str = "  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}\n  - {contacts: [l], vrp: [0.03, 0.1, 0.9]}\n  - {contacts: [r2, l], vrp: [0.1, 0, 0.9]}\n";

/// The position and message of a syntax or type error.
fn syntax(text: &str) -> (usize, usize, String) {
    let e = common::scenario_from(text).expect_err("must be rejected");
    let shown = e.to_string();
    match e.kind {
        ConfigErrorKind::Syntax {
            line: Some(l),
            column: Some(c),
            message,
        } => {
            assert!(shown.contains(&format!("test.yaml:{l}:{c}:")), "{shown}");
            (l, c, message)
        }
        k => panic!("expected a positioned error, got {k:?}"),
    }
}

#[test]
fn valid_lists_load() {
    common::scenario_from(&scenario(ENV, CONTACTS, STANCES, ""))
        .expect("the base scenario is valid");
}

#[test]
fn environment_typo_names_its_entry_line_and_index() {
    // Lines 4, 5, 6 hold environment[0..3]; the misspelt `radious` is in entry 1 on line 5.
    let env = ENV.replace("radius: 0.1", "radious: 0.1");
    let (line, col, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 5, "{msg}");
    assert!(col > 3, "{col}: {msg}");
    assert!(
        msg.contains("environment[1]") && msg.contains("radious"),
        "{msg}"
    );
    // And in the last entry, on line 6, when `type` comes after the typo.
    let env = ENV
        .replace("{type: box, name: table,", "{name: table, type: box,")
        .replace("size:", "siez:");
    let (line, _, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 6, "{msg}");
    assert!(
        msg.contains("environment[2]") && msg.contains("siez"),
        "{msg}"
    );
}

#[test]
fn environment_wrong_type_missing_key_and_foreign_key_name_their_entry() {
    let env = ENV.replace("radius: 0.1", "radius: big");
    let (line, _, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 5, "{msg}");
    assert!(msg.contains("environment[1].radius"), "{msg}");

    let env = ENV.replace(", radius: 0.1", "");
    let (line, _, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 5, "{msg}");
    assert!(
        msg.contains("environment[1]") && msg.contains("radius"),
        "{msg}"
    );

    // `size` is a box key, not a sphere's.
    let env = ENV.replace("radius: 0.1", "size: [1, 1, 1]");
    let (line, _, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 5, "{msg}");
    assert!(
        msg.contains("environment[1]") && msg.contains("size"),
        "{msg}"
    );

    let env = ENV.replace("type: box", "type: cube");
    let (line, _, msg) = syntax(&scenario(&env, CONTACTS, STANCES, ""));
    assert_eq!(line, 6, "{msg}");
    assert!(
        msg.contains("environment[2]") && msg.contains("cube"),
        "{msg}"
    );
}

#[test]
fn contacts_typo_names_its_entry_line() {
    // Contacts on lines 8, 9, 10.
    let contacts = CONTACTS.replace("r2: {limb: foot_r, position", "r2: {limb: foot_r, positon");
    let (line, _, msg) = syntax(&scenario(ENV, &contacts, STANCES, ""));
    assert_eq!(line, 10, "{msg}");
    assert!(
        msg.contains("contacts.r2") && msg.contains("positon"),
        "{msg}"
    );
}

#[test]
fn stances_typo_names_its_entry_line_and_index() {
    // Stances on lines 12, 13, 14.
    let stances = STANCES.replace("[l], vrp", "[l], vrpp");
    let (line, _, msg) = syntax(&scenario(ENV, CONTACTS, &stances, ""));
    assert_eq!(line, 13, "{msg}");
    assert!(msg.contains("stances[1]") && msg.contains("vrpp"), "{msg}");
    // A contact name of the wrong type inside a stance's list.
    let stances = STANCES.replace("[r2, l]", "[r2, [l]]");
    let (line, _, msg) = syntax(&scenario(ENV, CONTACTS, &stances, ""));
    assert_eq!(line, 14, "{msg}");
    assert!(msg.contains("stances[2].contacts[1]"), "{msg}");
}

#[test]
fn swings_and_via_points_name_their_entry_line_and_index() {
    let swings = "swings:\n  - {limb: foot_r, from: r, to: r2}\n  - {limb: foot_r, from: r, to: r2, vai: []}\n";
    let (line, _, msg) = syntax(&scenario(ENV, CONTACTS, STANCES, swings));
    assert_eq!(line, 17, "{msg}");
    assert!(msg.contains("swings[1]") && msg.contains("vai"), "{msg}");

    let swings = "swings:\n  - {limb: foot_r, from: r, to: r2,\n     via: [[0.1, -0.113, 0.1],\n           [0.1, -0.113]]}\n";
    let (line, _, msg) = syntax(&scenario(ENV, CONTACTS, STANCES, swings));
    assert_eq!(line, 18, "{msg}");
    assert!(msg.contains("swings[0].via[1]"), "{msg}");
}

#[test]
fn durations_entry_names_its_line_and_index() {
    let rest = "durations:\n  - 1.0\n  - 1.0\n  - one\n  - 1.0\n  - 1.0\n";
    let (line, _, msg) = syntax(&scenario(ENV, CONTACTS, STANCES, rest));
    assert_eq!(line, 18, "{msg}");
    assert!(msg.contains("durations[2]"), "{msg}");
}
