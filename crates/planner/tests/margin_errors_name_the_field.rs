//! `planner.margin` is range checked like the other planner parameters: negative, NaN,
//! infinite or above 0.2 m is an error naming the file and `planner.margin`; in range it reaches
//! the planner, and without it the default applies.

mod common;

use mcdcm_planner::params::DEFAULT_MARGIN;
use mcdcm_robot::ConfigErrorKind;

fn scenario(planner: &str) -> String {
    format!(
        "name: t
robot: robots/toro.yaml
planner: {planner}
contacts:
  r: {{limb: foot_r, position: [0, -0.113, 0]}}
  l: {{limb: foot_l, position: [0, 0.113, 0]}}
stances:
  - {{contacts: [r, l], vrp: [0, 0, 0.9]}}
"
    )
}

#[test]
fn bad_margins_name_the_field() {
    for bad in ["-0.01", "-1", ".nan", ".inf", "0.2001", "5"] {
        let e = common::scenario_from(&scenario(&format!("{{margin: {bad}}}"))).expect_err(bad);
        let msg = e.to_string();
        assert!(msg.contains("test.yaml"), "{bad}: {msg}");
        match e.kind {
            ConfigErrorKind::Invalid { field, .. } => {
                assert_eq!(field, "planner.margin", "{bad}: {msg}")
            }
            k => panic!("{bad}: expected an invalid field, got {k:?}"),
        }
    }
}

#[test]
fn margins_in_range_reach_the_planner() {
    for (text, want) in [("0", 0.0), ("0.2", 0.2), ("0.015", 0.015)] {
        let s = common::scenario_from(&scenario(&format!("{{margin: {text}}}"))).unwrap();
        assert_eq!(s.params.margin, want);
    }
    let s = common::scenario_from(&scenario("{}")).unwrap();
    assert_eq!(s.params.margin, DEFAULT_MARGIN);
}
