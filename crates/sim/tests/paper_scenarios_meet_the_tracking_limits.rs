//! Issue 6 acceptance: step_over and wall_lean planned and executed closed loop on the rapier
//! plant with the default options (1 kHz, K_ξ = 2 1/s, 1 s after the plan): not fallen; CoM
//! tracking RMS ≤ 2 cm and max ≤ 5 cm; final CoM error ≤ 2 cm; torso tilt ≤ 5°; foot slip
//! ≤ 1 cm; swing clearance > 0 (step_over; wall_lean has no swing); every planned touch-down and
//! lift-off measured within 50 ms.

mod common;

use mcdcm_sim::{RunOutput, SimOptions, Summary, run};

fn execute(name: &str) -> Summary {
    let plan = common::planned(name);
    let total = plan.total;
    let result = run(
        plan,
        SimOptions::default(),
        RunOutput::default(),
        &mut |_, _| {},
    )
    .expect("the run starts");
    let s = result.summary;
    eprintln!("{name}: {s:#?}");
    assert_eq!(
        s.ticks,
        ((total + 1.0) / 1e-3).round() as u64,
        "ran to the end"
    );
    s
}

fn check(s: &Summary) {
    assert!(!s.fallen, "fell at {:?}", s.fall_time_s);
    assert!(s.com_rms_m <= 0.02, "CoM RMS {} m", s.com_rms_m);
    assert!(s.com_max_m <= 0.05, "CoM max {} m", s.com_max_m);
    assert!(
        s.final_com_error_m <= 0.02,
        "final CoM {} m",
        s.final_com_error_m
    );
    assert!(
        s.max_torso_tilt_deg <= 5.0,
        "tilt {} deg",
        s.max_torso_tilt_deg
    );
    assert!(
        s.max_foot_slip_m <= 0.01,
        "foot slip {} m",
        s.max_foot_slip_m
    );
    assert!(s.contact_events_planned > 0);
    assert_eq!(s.contact_events_missed, 0, "every planned event measured");
    let timing = s.contact_timing_error_s.expect("events were matched");
    assert!(timing <= 0.05, "contact timing error {timing} s");
}

#[test]
fn step_over_is_executed_within_the_limits() {
    let s = execute("step_over");
    check(&s);
    // Right foot lift-off, touch-down, lift-off, touch-down; left hand touch-down, lift-off.
    assert_eq!(s.contact_events_planned, 6);
    let clearance = s
        .min_swing_clearance_m
        .expect("step_over swings over the sphere");
    assert!(clearance > 0.0, "swing clearance {clearance} m");
}

#[test]
fn wall_lean_is_executed_within_the_limits() {
    let s = execute("wall_lean");
    check(&s);
    // Both hands touch the wall and leave it.
    assert_eq!(s.contact_events_planned, 4);
    assert_eq!(s.min_swing_clearance_m, None, "wall_lean has no swing");
}
