//! Infeasible scenarios end in an outcome naming the first failing time, stance, limb and
//! constraint — never a panic: hand-fixed durations too short for the swing (v_max), a VRP
//! that puts the CoM far outside its support (wrench), and a VRP the legs cannot reach
//! (joint limit).

mod common;

use mcdcm_planner::{Constraint, PlanOptions, plan};
use mcdcm_robot::{Joint, Limb};

const BASE: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
  r2: {limb: foot_r, position: [0.3, -0.113, 0]}
";

#[test]
fn too_fast_swing_is_reported_with_its_limb() {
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
    assert!(!o.feasible);
    let f = o.failure.unwrap();
    assert_eq!(f.limb, Some(Limb::FootR));
    // 0.3 m at 0.5 m/s needs 15/8 · 0.6 s = 1.125 s.
    match f.constraint {
        Constraint::SwingSpeed {
            min_duration,
            duration,
        } => {
            assert!((min_duration - 1.125).abs() < 1e-12);
            assert!(duration < min_duration);
        }
        c => panic!("expected a swing-speed failure, got {c:?}"),
    }
    assert_eq!(f.stance, 1);
    let json = o.to_json(&s);
    assert!(!json.feasible);
    assert_eq!(json.failure.unwrap().constraint, "swing_speed");
}

#[test]
fn com_outside_support_is_a_wrench_failure() {
    let text = format!(
        "{BASE}stances:
  - {{contacts: [r, l], vrp: [0.35, 0, 0.9]}}
x0: [0.35, 0, 0.9]
durations: [1.0]
"
    );
    let s = common::scenario_from(&text).unwrap();
    let o = plan(&s, &PlanOptions::default(), &mut |_| {});
    assert!(!o.feasible);
    let f = o.failure.unwrap();
    assert_eq!(f.time, 0.0);
    assert_eq!(f.stance, 0);
    assert!(matches!(f.constraint, Constraint::Wrench { w_div, .. } if w_div > 1.0));
}

#[test]
fn search_gives_up_after_i_max_with_the_best_failure() {
    // A VRP 1.3 m above the feet: the legs (d ≤ 1.1 m) cannot reach the ground from there.
    let text = format!(
        "{BASE}planner: {{i_max: 3, candidates: 2, elites: 1}}
stances:
  - {{contacts: [r, l], vrp: [0.03, 0, 1.3]}}
  - {{contacts: [r, l], vrp: [0.03, 0, 1.3]}}
"
    );
    let s = common::scenario_from(&text).unwrap();
    let o = plan(&s, &PlanOptions::default(), &mut |_| {});
    assert!(!o.feasible);
    assert_eq!(o.iterations, 3);
    let f = o.failure.unwrap();
    assert!(f.limb.is_some_and(|l| l.is_foot()));
    assert!(
        matches!(f.constraint, Constraint::JointLimit { joint: Joint::D, value, limit } if value > limit)
    );
}
