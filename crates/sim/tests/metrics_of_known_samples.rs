//! The metrics on hand-made samples with known answers: RMS and max of the CoM error, tilt in
//! degrees, foot slip measured tangentially from the first loaded sample of a hold, force ratio,
//! and contact events matched to the plan's.

mod common;

use mcdcm_robot::Limb;
use mcdcm_sim::{Metrics, Sample, Schedule, ScheduleOptions};
use nalgebra::Vector3;

#[test]
fn metrics_match_hand_computed_values() {
    // wall_lean's schedule: hands touch down at 1.75 s and lift off at 5.25 s.
    let plan = common::planned_at_margin_zero("wall_lean");
    let schedule = Schedule::new(&plan, ScheduleOptions::default());
    let mut m = Metrics::new([true, true, false, false]);
    let up = Some(Vector3::z());
    let wall = Some(-Vector3::x());
    let fz_max = [900.0, 900.0, 50.0, 50.0];
    let dt = 1e-3;
    let n = 6000;
    for k in 0..n {
        let t = k as f64 * dt;
        let mut s = Sample {
            t,
            plan_time: t,
            ..Sample::default()
        };
        // The plant's CoM error 3 mm for the first half, 4 mm for the second: RMS √12.5 mm,
        // max 4 mm. The controller's model CoM is elsewhere (as with a CoM offset): the metrics
        // judge the plant's.
        s.com_true = Vector3::new(
            if k < n / 2 { 0.003 } else { 0.0 },
            if k < n / 2 { 0.0 } else { 0.004 },
            0.0,
        );
        s.com = Vector3::new(0.02, -0.02, 0.0);
        s.torso_tilt = if k == 10 { 2f64.to_radians() } else { 0.0 };
        for l in 0..2 {
            s.planned_contact[l] = true;
            s.measured_contact[l] = true;
            s.normal_force[l] = 360.0;
        }
        // The right foot slides 2 mm along x and sinks 5 mm (normal motion is no slip).
        s.ee_position[0] = Vector3::new(0.002 * t / 6.0, 0.0, -0.005 * t / 6.0);
        // Right hand measured on the wall from 1.76 s to 5.23 s (10 ms late, 20 ms early).
        let on = (1.76..5.23).contains(&t);
        let planned = (1.75..5.25).contains(&t);
        s.planned_contact[2] = planned;
        s.measured_contact[2] = on;
        s.normal_force[2] = if on { 60.0 } else { 0.0 };
        s.ee_position[2] =
            Vector3::new(0.62, -0.3, 1.2 + if on { 0.001 * (t - 1.76) } else { 0.0 });
        // The left hand never touches: two missed events.
        s.planned_contact[3] = planned;
        let normals = [
            up,
            up,
            if planned { wall } else { None },
            if planned { wall } else { None },
        ];
        m.add(&s, &normals, &fz_max, None);
    }
    let s = m.summary("test", 0, &schedule, dt, 7.0, 1.5, 10.0);
    let rms = (0.5f64 * 0.003 * 0.003 + 0.5 * 0.004 * 0.004).sqrt();
    assert!((s.com_rms_m - rms).abs() < 1e-12, "{}", s.com_rms_m);
    assert_eq!(s.com_max_m, 0.004);
    assert_eq!(s.final_com_error_m, 0.004);
    assert!((s.max_torso_tilt_deg - 2.0).abs() < 1e-12);
    assert!(
        (s.max_foot_slip_m - 0.002 * 5.999 / 6.0).abs() < 1e-12,
        "{}",
        s.max_foot_slip_m
    );
    // The hand moved 3.47 mm up the wall while loaded, all of it tangential.
    assert!(
        (s.max_hand_slip_m - 0.001 * (5.229 - 1.76)).abs() < 1e-9,
        "{}",
        s.max_hand_slip_m
    );
    assert!((s.max_contact_force_ratio - 1.2).abs() < 1e-12);
    assert_eq!(s.contact_events_planned, 4);
    assert_eq!(s.contact_events_missed, 2);
    let timing = s
        .contact_timing_error_s
        .expect("the right hand's events match");
    assert!((timing - 0.02).abs() < 1e-9, "{timing}");
    assert_eq!(s.min_swing_clearance_m, None);
    assert!((s.real_time_factor - 6.0 / 1.5).abs() < 1e-12);
    assert!(!s.fallen);
    let _ = Limb::ALL;
}
