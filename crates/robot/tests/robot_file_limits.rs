//! Robot files: every number has a range (the field, the range and the value in the error),
//! files are read with a size bound, and deep nesting or aliases are refused before parsing.

use std::path::Path;
use std::time::{Duration, Instant};

use mcdcm_robot::{ConfigErrorKind, MAX_FILE_BYTES, check_yaml_text, load_robot, parse_robot};

fn toro_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro.yaml"),
    )
    .unwrap()
}

fn invalid(text: &str) -> (String, String) {
    match parse_robot(text, Path::new("r.yaml")).unwrap_err().kind {
        ConfigErrorKind::Invalid { field, message } => (field, message),
        k => panic!("{k:?}"),
    }
}

#[test]
fn the_shipped_robot_is_within_every_range() {
    parse_robot(&toro_text(), Path::new("toro.yaml")).expect("toro.yaml is valid");
}

#[test]
fn extreme_constants_name_field_range_and_value() {
    let (field, msg) = invalid(&toro_text().replace("gravity: 9.81", "gravity: 1e-300"));
    assert_eq!(field, "gravity");
    assert_eq!(msg, "must be within [0.1, 100] m/s², got 1e-300");
    let (field, msg) = invalid(&toro_text().replace("dz_vrp: 0.9", "dz_vrp: 1e300"));
    assert_eq!(field, "dz_vrp");
    assert!(
        msg.contains("[0.01, 10] m") && msg.contains("1e300"),
        "{msg}"
    );
}

#[test]
fn extreme_limb_values_name_their_field() {
    for (from, to, field) in [
        ("fz_max: 900", "fz_max: 1e300", "limbs.foot_r.fz_max"),
        ("mu: 0.4", "mu: 1e-300", "limbs.foot_r.mu"),
        (
            "v_max: [0.5, 0.5, 0.5]",
            "v_max: [0.5, 1e-310, 0.5]",
            "limbs.foot_r.v_max",
        ),
        (
            "{alpha_deg: -45, beta_deg: -20, d: 0.7}",
            "{alpha_deg: -45, beta_deg: -20, d: -0.1}",
            "limbs.foot_r.q_min.d",
        ),
        (
            "{alpha_deg: 60, beta_deg: 45, d: 1.1}",
            "{alpha_deg: 6e10, beta_deg: 45, d: 1.1}",
            "limbs.foot_r.q_max.alpha_deg",
        ),
        ("tau_z_max: 9", "tau_z_max: -1", "limbs.foot_r.tau_z_max"),
        (
            "cop_max: [0.11, 0.035]",
            "cop_max: [1e100, 0.035]",
            "limbs.foot_r.cop_max",
        ),
    ] {
        let text = toro_text().replacen(from, to, 1);
        assert_ne!(text, toro_text(), "{from}");
        let (f, msg) = invalid(&text);
        assert_eq!(f, field, "{to}: {msg}");
        assert!(msg.contains("within"), "{msg}");
    }
}

#[test]
fn dev_zero_is_refused_at_the_size_limit() {
    let zero = Path::new("/dev/zero");
    if !zero.exists() {
        return;
    }
    let start = Instant::now();
    let e = load_robot(zero).unwrap_err();
    assert_eq!(
        e.kind,
        ConfigErrorKind::TooLarge {
            limit_bytes: MAX_FILE_BYTES
        }
    );
    assert_eq!(
        e.to_string(),
        "/dev/zero: larger than 16 MiB, the limit for scenario and robot files"
    );
    assert!(start.elapsed() < Duration::from_secs(10), "hang guard");
}

#[test]
fn deep_nesting_and_aliases_are_refused_with_their_position() {
    let p = Path::new("r.yaml");
    let deep = format!("name: x\nlimbs: {}\n", "{a: ".repeat(50_000));
    let e = parse_robot(&deep, p).unwrap_err();
    assert!(
        matches!(&e.kind, ConfigErrorKind::Syntax { line: Some(2), column: Some(_), message } if message.contains("nested deeper than 32")),
        "{e}"
    );
    let aliased = toro_text()
        .replacen("mu: 0.4", "mu: &m 0.4", 1)
        .replacen("mu: 0.4", "mu: *m", 1);
    let e = parse_robot(&aliased, p).unwrap_err();
    assert!(e.to_string().contains("aliases (*m)"), "{e}");
    // The format's own depth and plain text pass.
    check_yaml_text(&toro_text(), p).expect("toro.yaml passes the pre-scan");
}

#[test]
fn script_override_names_have_the_file_ranges() {
    use mcdcm_robot::{GRAVITY_RANGE, LENGTH_RANGE, robot_param_range};
    assert_eq!(robot_param_range("gravity"), Some(GRAVITY_RANGE));
    assert_eq!(robot_param_range("d_min"), Some(LENGTH_RANGE));
    assert!(!robot_param_range("gravity").unwrap().contains(1e-300));
    assert!(robot_param_range("mass").unwrap().contains(76.4));
    assert_eq!(robot_param_range("wings"), None);
}
