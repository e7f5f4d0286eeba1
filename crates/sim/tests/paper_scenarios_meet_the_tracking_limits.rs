//! Issue 6 and 12 acceptance: step_over and wall_lean planned and executed closed loop on the
//! rapier plant with the default options (1 kHz, the paper's K_ξ = 0.3 1/s, 1 s after the plan)
//! and with K_ξ = 2 1/s: not fallen; CoM tracking RMS ≤ 2 cm and max ≤ 5 cm; final CoM error
//! ≤ 2 cm; torso tilt ≤ 5°; foot slip ≤ 1 cm; hand slip ≤ 1 cm; swing clearance > 0 (step_over;
//! wall_lean has no swing); every planned touch-down and lift-off measured within 50 ms. And the
//! closed loop starts at rest on the plan: the DCM error at t = 0 is below 1 µm.

mod common;

use mcdcm_control::BalanceGains;
use mcdcm_sim::{ClosedLoop, DEFAULT_K_XI, RunOutput, SimOptions, Summary, run};

fn execute(name: &str, k_xi: f64) -> Summary {
    let plan = common::planned(name);
    let total = plan.total;
    let options = SimOptions {
        gains: BalanceGains::with_k_xi(k_xi),
        ..SimOptions::default()
    };
    let result = run(plan, options, RunOutput::default(), &mut |_, _| {}).expect("the run starts");
    let s = result.summary;
    eprintln!("{name}, K_xi {k_xi}: {s:#?}");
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
    assert!(
        s.max_hand_slip_m <= 0.01,
        "hand slip {} m",
        s.max_hand_slip_m
    );
    assert!(s.contact_events_planned > 0);
    assert_eq!(s.contact_events_missed, 0, "every planned event measured");
    let timing = s.contact_timing_error_s.expect("events were matched");
    assert!(timing <= 0.05, "contact timing error {timing} s");
}

#[test]
fn the_default_gain_is_the_papers() {
    assert_eq!(DEFAULT_K_XI, 0.3);
    assert_eq!(
        SimOptions::default().gains.k_xi,
        nalgebra::Vector3::repeat(0.3)
    );
}

#[test]
fn the_dcm_error_at_the_start_is_below_a_micrometre() {
    for name in ["step_over", "wall_lean"] {
        let mut sim = ClosedLoop::new(common::planned(name), SimOptions::default()).expect("loop");
        let s = *sim.step().expect("first tick");
        let error = (s.dcm - s.dcm_ref).norm();
        eprintln!(
            "{name}: DCM error at t = 0: {error:.3e} m, CoM error {:.3e} m",
            (s.com - s.com_ref).norm()
        );
        assert_eq!(s.t, 0.0);
        assert!(error < 1e-6, "{name}: DCM error at t = 0 is {error} m");
    }
}

fn step_over(k_xi: f64) {
    let s = execute("step_over", k_xi);
    check(&s);
    // Right foot lift-off, touch-down, lift-off, touch-down; left hand touch-down, lift-off.
    assert_eq!(s.contact_events_planned, 6);
    let clearance = s
        .min_swing_clearance_m
        .expect("step_over swings over the sphere");
    assert!(clearance > 0.0, "swing clearance {clearance} m");
}

fn wall_lean(k_xi: f64) {
    let s = execute("wall_lean", k_xi);
    check(&s);
    // Both hands touch the wall and leave it.
    assert_eq!(s.contact_events_planned, 4);
    assert_eq!(s.min_swing_clearance_m, None, "wall_lean has no swing");
}

#[test]
fn step_over_is_executed_within_the_limits_with_the_papers_gain() {
    step_over(0.3);
}

#[test]
fn step_over_is_executed_within_the_limits_with_k_xi_2() {
    step_over(2.0);
}

#[test]
fn wall_lean_is_executed_within_the_limits_with_the_papers_gain() {
    wall_lean(0.3);
}

#[test]
fn wall_lean_is_executed_within_the_limits_with_k_xi_2() {
    wall_lean(2.0);
}
