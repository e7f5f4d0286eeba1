//! Bad robot files are rejected with the file and the field path or line and column.

use std::path::Path;

use mcdcm_robot::{ConfigErrorKind, parse_robot};

fn toro_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro.yaml"),
    )
    .unwrap()
}

#[test]
fn unknown_limb_names_the_field() {
    let text = toro_text().replace("  hand_l:", "  hand_x:");
    let e = parse_robot(&text, Path::new("r.yaml")).unwrap_err();
    match e.kind {
        ConfigErrorKind::Invalid { field, message } => {
            assert_eq!(field, "limbs.hand_x");
            assert!(message.contains("unknown limb"));
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn inverted_limits_are_rejected() {
    let text = toro_text().replacen("fz_min: 50", "fz_min: 1000", 1);
    let e = parse_robot(&text, Path::new("r.yaml")).unwrap_err();
    assert!(
        matches!(e.kind, ConfigErrorKind::Invalid { ref field, .. } if field == "limbs.foot_r.fz_max"),
        "{e}"
    );
}

#[test]
fn nan_mass_is_rejected() {
    let text = toro_text().replace("mass: 76.4", "mass: .nan");
    let e = parse_robot(&text, Path::new("r.yaml")).unwrap_err();
    assert!(matches!(e.kind, ConfigErrorKind::Invalid { ref field, .. } if field == "mass"));
}

#[test]
fn syntax_error_has_a_position() {
    let text = toro_text().replace("mu: 0.4", "mu: [0.4");
    let e = parse_robot(&text, Path::new("r.yaml")).unwrap_err();
    assert!(
        matches!(
            e.kind,
            ConfigErrorKind::Syntax {
                line: Some(_),
                column: Some(_),
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with("r.yaml:"));
}
