//! The schedule of wall_lean (transitions 1.75 s and 5.25 s, total 7 s): each hand parks 2 cm
//! off the wall, approaches over the last 0.5 s before its touch-down, holds with force ramps of
//! 0.1 s at both ends, retreats over 0.5 s and parks again; the feet hold from 0 to ∞ without
//! ramps. And step_over's right foot: hold, planned swing, hold, swing, hold, the swing's
//! reference equal to the planner's timeline, in flight (where the swing clearance is measured)
//! only farther than the 2 cm stand-off from both ends.

mod common;

use mcdcm_control::LimbTask;
use mcdcm_robot::Limb;
use mcdcm_sim::{PhaseKind, Schedule, ScheduleOptions};
use nalgebra::Vector3;

fn scale(schedule: &Schedule, limb: Limb, t: f64) -> f64 {
    match schedule.command(limb, t).task {
        LimbTask::Contact { scale, .. } => scale,
        other => panic!("{limb:?} at {t} s is not in contact: {other:?}"),
    }
}

fn reference(schedule: &Schedule, limb: Limb, t: f64) -> Vector3<f64> {
    match schedule.command(limb, t).task {
        LimbTask::Track(r) => r.position,
        other => panic!("{limb:?} at {t} s is not tracking: {other:?}"),
    }
}

#[test]
fn hands_approach_hold_and_retreat() {
    let plan = common::planned_at_margin_zero("wall_lean");
    assert_eq!(plan.transitions, vec![1.75, 5.25]);
    let schedule = Schedule::new(&plan, ScheduleOptions::default());
    let hand = Limb::HandR;
    let spans: Vec<(f64, f64, &'static str)> = schedule.limbs[hand.index()]
        .iter()
        .map(|p| {
            let kind = match &p.kind {
                PhaseKind::Free => "free",
                PhaseKind::Hold { .. } => "hold",
                PhaseKind::Move { .. } => "move",
            };
            (p.t_start, p.t_end, kind)
        })
        .collect();
    assert_eq!(
        spans,
        vec![
            (0.0, 1.25, "move"),
            (1.25, 1.75, "move"),
            (1.75, 5.25, "hold"),
            (5.25, 5.75, "move"),
            (5.75, f64::INFINITY, "move"),
        ]
    );
    let contact = Vector3::new(0.62, -0.30, 1.20);
    let standoff = contact - Vector3::new(0.02, 0.0, 0.0); // normal −x, towards the robot
    let pose = schedule
        .initial_pose(hand)
        .expect("a hand with contacts has a pose");
    assert!((pose.translation.vector - standoff).norm() < 1e-12);
    assert!((pose.rotation * Vector3::z() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
    assert!((reference(&schedule, hand, 0.6) - standoff).norm() < 1e-12);
    assert!((reference(&schedule, hand, 1.5) - (standoff + contact) / 2.0).norm() < 1e-12);
    assert!((reference(&schedule, hand, 1.75 - 1e-9) - contact).norm() < 1e-9);
    assert!((reference(&schedule, hand, 6.0) - standoff).norm() < 1e-12);
    // Ramps: up over 0.1 s after 1.75 s, down over 0.1 s before 5.25 s.
    assert!((scale(&schedule, hand, 1.75) - 0.0).abs() < 1e-12);
    assert!((scale(&schedule, hand, 1.8) - 0.5).abs() < 1e-9);
    assert!((scale(&schedule, hand, 3.0) - 1.0).abs() < 1e-12);
    assert!((scale(&schedule, hand, 5.225) - 0.25).abs() < 1e-9);
    assert!(schedule.command(hand, 1.74).task != schedule.command(hand, 1.76).task);
    // Feet: one hold without ramps from 0 on.
    for foot in [Limb::FootR, Limb::FootL] {
        assert_eq!(schedule.limbs[foot.index()].len(), 1);
        assert_eq!(scale(&schedule, foot, 0.0), 1.0);
        assert_eq!(scale(&schedule, foot, 100.0), 1.0);
    }
    let events: Vec<(Limb, f64, bool)> = schedule
        .events
        .iter()
        .map(|e| (e.limb, e.time, e.touch_down))
        .collect();
    assert_eq!(
        events,
        vec![
            (Limb::HandR, 1.75, true),
            (Limb::HandR, 5.25, false),
            (Limb::HandL, 1.75, true),
            (Limb::HandL, 5.25, false),
        ]
    );
}

#[test]
fn planned_swings_follow_the_timeline() {
    let plan = common::planned("step_over");
    let schedule = Schedule::new(&plan, ScheduleOptions::default());
    let foot = Limb::FootR;
    let kinds: Vec<&'static str> = schedule.limbs[foot.index()]
        .iter()
        .map(|p| match &p.kind {
            PhaseKind::Free => "free",
            PhaseKind::Hold { .. } => "hold",
            PhaseKind::Move {
                planned_swing: true,
                ..
            } => "swing",
            PhaseKind::Move { .. } => "move",
        })
        .collect();
    assert_eq!(kinds, vec!["hold", "swing", "hold", "swing", "hold"]);
    let (a, b) = (plan.transitions[1], plan.transitions[2]);
    let lift_off = plan.timeline.reference(foot, a).expect("at lift-off");
    let touch_down = plan.timeline.reference(foot, b).expect("at touch-down");
    let mut flight = 0;
    for i in 1..100 {
        let t = a + (b - a) * i as f64 / 100.0;
        let expected = plan.timeline.reference(foot, t).expect("swinging");
        assert_eq!(reference(&schedule, foot, t), expected, "t = {t}");
        // Flight: at least the 2 cm stand-off from both ends of the swing.
        let in_flight =
            (expected - lift_off).norm() >= 0.02 && (expected - touch_down).norm() >= 0.02;
        assert_eq!(schedule.command(foot, t).swinging, in_flight, "t = {t}");
        flight += usize::from(in_flight);
    }
    assert!(
        schedule.command(foot, 0.5 * (a + b)).swinging,
        "mid-swing is flight"
    );
    assert!(
        !schedule.command(foot, a + 0.01 * (b - a)).swinging,
        "lift-off is not"
    );
    assert!(
        !schedule.command(foot, b - 0.01 * (b - a)).swinging,
        "touch-down is not"
    );
    assert!(flight > 50, "{flight} of 99 instants in flight");
    // The never-touching right hand keeps its posture.
    assert_eq!(schedule.command(Limb::HandR, 3.0).task, LimbTask::Posture);
    assert_eq!(schedule.initial_pose(Limb::HandR), None);
}

#[test]
fn an_early_first_contact_is_approached_from_nearer() {
    // wall_lean with its hands on the wall at 0.2 s instead of 1.75 s: the approach takes
    // 0.2 s from 2 cm · 0.2 / 0.5 = 8 mm off, no faster than a full 0.5 s approach from 2 cm.
    let path = common::scenario_path("wall_lean");
    let text = std::fs::read_to_string(&path).expect("wall_lean.yaml");
    let text = text.replace(
        "durations: [1.0, 1.5, 2.0, 1.5, 1.0]",
        "durations: [0.5, 0.2, 2.0, 1.5, 1.0]",
    );
    // (A first segment of 0.1 s no longer plans: starting at rest, its solved start VRP is
    // far from σ1's and the start acceleration is beyond the feet.)
    assert!(text.contains("[0.5, 0.2, 2.0"), "durations replaced");
    let mut scenario = mcdcm_planner::parse_scenario(&text, &path).expect("parses");
    // The plain check: with the margin's corners σ1 cannot start this early.
    scenario.params.margin = 0.0;
    let outcome = mcdcm_planner::plan(
        &scenario,
        &mcdcm_planner::PlanOptions::default(),
        &mut |_| {},
    );
    let plan = mcdcm_sim::ExecutionPlan::from_outcome(scenario, &outcome).expect("executable");
    let t1 = plan.transitions[0];
    // An approach time longer than the time to the first touch-down.
    let options = ScheduleOptions {
        approach_time: 1.0,
        ..ScheduleOptions::default()
    };
    assert!(t1 < options.approach_time, "first touch-down at {t1} s");
    let schedule = Schedule::new(&plan, options);
    let hand = Limb::HandR;
    let contact = Vector3::new(0.62, -0.30, 1.20);
    let start = schedule
        .initial_pose(hand)
        .expect("pose")
        .translation
        .vector;
    let off = (start - contact).norm();
    assert!(
        (off - 0.02 * t1 / options.approach_time).abs() < 1e-12,
        "starts {off} m off the wall"
    );
    assert!((reference(&schedule, hand, t1 - 1e-9) - contact).norm() < 1e-9);
}
