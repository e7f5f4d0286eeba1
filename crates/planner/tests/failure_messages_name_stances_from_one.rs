//! Failure messages name stances σ1 … σN, as summaries and plots do (the numeric `stance`
//! field stays the 0-based index), and joint-limit messages say whether the value is below
//! the lower or above the upper limit.

mod common;

use mcdcm_planner::{Constraint, PlanOptions, plan};
use mcdcm_robot::Joint;

const BASE: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
  r2: {limb: foot_r, position: [0.3, -0.113, 0]}
";

#[test]
fn a_failure_in_the_second_stance_says_sigma_2() {
    let text = format!(
        "{BASE}stances:
  - {{contacts: [r, l], vrp: [0.03, 0, 0.9]}}
  - {{contacts: [l], vrp: [0.03, 0.113, 0.9]}}
  - {{contacts: [r2, l], vrp: [0.15, 0, 0.9]}}
durations: [1.0, 1.0, 0.2, 1.0, 1.0]
"
    );
    let s = common::scenario_from(&text).unwrap();
    let o = plan(&s, &PlanOptions::default(), &mut |_| {});
    let f = o.failure.expect("too fast a swing");
    assert_eq!(f.stance, 1);
    let msg = f.to_string();
    assert!(msg.contains("σ2") && !msg.contains("stance 1"), "{msg}");
    let json = o.to_json(&s).failure.unwrap();
    assert_eq!(json.stance, 1);
    assert!(json.message.contains("σ2"), "{}", json.message);
}

#[test]
fn a_leg_too_short_for_a_low_com_is_below_its_lower_limit() {
    // A CoM 0.55 m above the ankles: the legs (d ≥ 0.7 m) cannot be that short.
    let text = format!(
        "{BASE}stances:\n  - {{contacts: [r, l], vrp: [0.03, 0, 0.55]}}\ndurations: [1.0]\n"
    );
    let s = common::scenario_from(&text).unwrap();
    let o = plan(&s, &PlanOptions::default(), &mut |_| {});
    let f = o.failure.expect("infeasible");
    match f.constraint {
        Constraint::JointLimit {
            joint: Joint::D,
            value,
            limit,
        } => assert!(value < limit),
        c => panic!("expected a d limit, got {c:?}"),
    }
    let msg = f.to_string();
    assert!(msg.contains("below its lower limit 0.7000 m"), "{msg}");
    assert!(msg.contains("σ1"), "{msg}");
}

#[test]
fn a_leg_too_long_for_a_high_com_is_above_its_upper_limit() {
    let text = format!(
        "{BASE}stances:\n  - {{contacts: [r, l], vrp: [0.03, 0, 1.3]}}\ndurations: [1.0]\n"
    );
    let s = common::scenario_from(&text).unwrap();
    let f = plan(&s, &PlanOptions::default(), &mut |_| {})
        .failure
        .expect("infeasible");
    assert!(
        f.to_string().contains("above its upper limit 1.1000 m"),
        "{f}"
    );
}
