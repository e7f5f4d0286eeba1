//! Issue 12 acceptance: both paper scenarios with every stance's `vrp` removed (the planner
//! places the VRPs, `planner::vrp_placement`) plan feasibly and execute on the rapier plant with
//! the paper's K_ξ = 0.3 1/s (the default) within the limits of
//! `paper_scenarios_meet_the_tracking_limits.rs`: not fallen, CoM RMS ≤ 2 cm, max ≤ 5 cm,
//! final ≤ 2 cm, tilt ≤ 5°, foot and hand slip ≤ 1 cm, contact timing ≤ 50 ms. (Before the
//! plant solved friction in rapier's bias pass too, step_over's hand crept 14.2 mm on the table
//! with the placed VRPs; now 0.8 mm.)

mod common;

use mcdcm_planner::{PlanOptions, parse_scenario, plan};
use mcdcm_sim::{ExecutionPlan, RunOutput, SimOptions, run};

fn execute_without_vrps(name: &str, hand_slip_limit: f64) {
    let path = common::scenario_path(name);
    let text = mcdcm_testkit::strip_vrps(&std::fs::read_to_string(&path).unwrap());
    assert!(!text.contains("vrp:"), "{name}: every vrp removed");
    let scenario = parse_scenario(&text, &path).expect("loads without VRPs");
    assert!(scenario.vrp_auto.iter().all(|&a| a), "{name}: all placed");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{name}: {:?}", outcome.failure);
    let exec = ExecutionPlan::from_outcome(scenario, &outcome).unwrap();
    let s = run(
        exec,
        SimOptions::default(),
        RunOutput::default(),
        &mut |_, _| {},
    )
    .expect("the run starts")
    .summary;
    eprintln!(
        "{name} without VRPs, duration {:.3} s: {s:#?}",
        outcome.total
    );
    assert!(!s.fallen, "fell at {:?}", s.fall_time_s);
    assert!(s.com_rms_m <= 0.02, "CoM RMS {} m", s.com_rms_m);
    assert!(s.com_max_m <= 0.05, "CoM max {} m", s.com_max_m);
    assert!(
        s.final_com_error_m <= 0.02,
        "final {} m",
        s.final_com_error_m
    );
    assert!(
        s.max_torso_tilt_deg <= 5.0,
        "tilt {}°",
        s.max_torso_tilt_deg
    );
    assert!(
        s.max_foot_slip_m <= 0.01,
        "foot slip {} m",
        s.max_foot_slip_m
    );
    assert!(
        s.max_hand_slip_m <= hand_slip_limit,
        "hand slip {} m",
        s.max_hand_slip_m
    );
    assert_eq!(s.contact_events_missed, 0);
    let timing = s.contact_timing_error_s.expect("events matched");
    assert!(timing <= 0.05, "timing {timing} s");
}

#[test]
fn step_over_without_vrps_is_executed_within_the_limits() {
    execute_without_vrps("step_over", 0.01);
}

#[test]
fn wall_lean_without_vrps_is_executed_within_the_limits() {
    execute_without_vrps("wall_lean", 0.01);
}
