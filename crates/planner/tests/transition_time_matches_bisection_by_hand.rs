//! Algorithm 1 on cases whose answer follows by hand: a slow (10 s) VRP move from the left
//! foot (y = 0.113 m) to the middle of both feet. Single support on the left foot is feasible
//! while the CoM is above its sole (y ≥ 0.078 m, quasi-statically); double support is feasible
//! throughout. The first bisection probe (T/2, CoM near y = 0.057 m) fails for the single
//! stance, the second (T/4, CoM near y = 0.10 m) passes both: the answer is t_start + T/4
//! exactly. With the stances swapped in the other order of probes, and for two disjoint
//! stances, the known answers are checked too.

mod common;

use mcdcm_planner::{Checker, SolverKind};

fn two_stance(first: &str, second: &str, vrp1: [f64; 3], vrp2: [f64; 3]) -> String {
    format!(
        "name: t
robot: robots/toro.yaml
contacts:
  r: {{limb: foot_r, position: [0, -0.113, 0]}}
  l: {{limb: foot_l, position: [0, 0.113, 0]}}
  far_r: {{limb: foot_r, position: [0.9, -0.113, 0]}}
stances:
  - {{contacts: [{first}], vrp: {vrp1:?}}}
  - {{contacts: [{second}], vrp: {vrp2:?}}}
x0: {vrp1:?}
durations: [4.0, 10.0, 4.0]
"
    )
}

#[test]
fn touchdown_is_found_at_a_quarter_of_the_segment() {
    let s = common::scenario_from(&two_stance(
        "l",
        "r, l",
        [0.03, 0.113, 0.9],
        [0.03, 0.0, 0.9],
    ))
    .unwrap();
    let mut c = Checker::new(&s, SolverKind::Clarabel);
    c.set_durations(&[4.0, 10.0, 4.0]).unwrap();
    // Independent facts behind the expected answer: at T/2 the CoM is left of the sole's inner
    // edge, at T/4 it is above the sole.
    let mid = c.trajectory().eval(4.0 + 5.0).com.y;
    let quarter = c.trajectory().eval(4.0 + 2.5).com.y;
    assert!(mid < 0.078 - 0.01, "CoM at T/2: y = {mid}");
    assert!(
        quarter > 0.078 + 0.01 && quarter < 0.148,
        "CoM at T/4: y = {quarter}"
    );
    assert_eq!(c.transition_time(0), Some(4.0 + 2.5));
}

#[test]
fn lift_off_is_found_at_three_quarters_of_the_segment() {
    // Double support → left foot only while the VRP moves onto the left foot: the probe at
    // T/2 fails for the single stance, so t_min moves up and the answer is at 3T/4.
    let s = common::scenario_from(&two_stance(
        "r, l",
        "l",
        [0.03, 0.0, 0.9],
        [0.03, 0.113, 0.9],
    ))
    .unwrap();
    let mut c = Checker::new(&s, SolverKind::Clarabel);
    c.set_durations(&[4.0, 10.0, 4.0]).unwrap();
    assert_eq!(c.transition_time(0), Some(4.0 + 7.5));
}

#[test]
fn disjoint_stances_have_no_transition() {
    // From the left foot at x = 0 to the right foot at x = 0.9: no CoM position is feasible
    // for both, so the first probe fails for both stances (line 15).
    let s = common::scenario_from(&two_stance(
        "l",
        "far_r",
        [0.03, 0.113, 0.9],
        [0.93, -0.113, 0.9],
    ))
    .unwrap();
    let mut c = Checker::new(&s, SolverKind::Clarabel);
    c.set_durations(&[4.0, 10.0, 4.0]).unwrap();
    assert_eq!(c.transition_time(0), None);
}
