//! Issue 23, item 2: the plan yields to the measured state. Before each lift-off the plan's
//! clock waits while the measured DCM is farther from the reference than the next stance can
//! absorb (`mcdcm_sim::Retimer`).
//!
//! - With no disturbance on the nominal model no gate closes: no event, no delay, and the run
//!   is bit for bit the one with the re-timing switched off.
//! - A 20 N·s push to the right in σ1 of step_over (0.15 s; J_max there is 37 N·s, but σ3 after
//!   the right foot's lift-off at 0.8 s absorbs only about 2 N·s to the right): with the
//!   re-timing the clock waits before the lift-off and the robot does not fall; with it off the
//!   plan lifts the foot on schedule and the robot falls in σ3. The run lasts longer by the
//!   delay, every event is in the summary, and plan time never runs ahead of time.
//! - A push after the gate (10 N·s to the right at 0.55 s, 0.25 s before that lift-off): the
//!   clock stops late, runs back to the gate, waits there and restarts; the robot does not fall.

mod common;

use mcdcm_sim::{Push, RetimeKind, RetimeOptions, RunOutput, SimOptions, run};

fn run_step_over(options: SimOptions) -> mcdcm_sim::RunResult {
    let plan = common::planned("step_over");
    run(
        plan,
        options,
        RunOutput {
            dir: None,
            keep_samples: true,
        },
        &mut |_, _| {},
    )
    .expect("run")
}

#[test]
fn nominal_runs_never_wait() {
    let on = run_step_over(SimOptions::default());
    let off = run_step_over(SimOptions {
        retime: RetimeOptions {
            enabled: false,
            ..RetimeOptions::default()
        },
        ..SimOptions::default()
    });
    let r = &on.summary.retiming;
    assert_eq!(r.delay_s, 0.0);
    assert_eq!(r.holds, 0);
    assert!(r.events.is_empty(), "{:?}", r.events);
    assert_eq!(on.samples.len(), off.samples.len());
    for (a, b) in on.samples.iter().zip(&off.samples) {
        assert_eq!(a, b, "tick at {} s differs", a.t);
        assert_eq!(a.plan_time.to_bits(), a.t.to_bits());
    }
}

/// step_over pushed by `force` (N) for 0.1 s from `start` (s), with the re-timing off and on;
/// the push must matter: without the re-timing the robot falls.
fn pushed(start: f64, force: [f64; 3]) -> (mcdcm_sim::RunResult, mcdcm_sim::RunResult) {
    let push = Push {
        start,
        force,
        duration: 0.1,
    };
    let options = |enabled| SimOptions {
        push: Some(push),
        settle_time: 6.0,
        retime: RetimeOptions {
            enabled,
            ..RetimeOptions::default()
        },
        ..SimOptions::default()
    };
    let off = run_step_over(options(false));
    assert!(
        off.summary.fallen,
        "without the re-timing the push must matter"
    );
    (off, run_step_over(options(true)))
}

#[test]
fn a_push_before_a_weaker_stance_is_waited_out() {
    let (off, on) = pushed(0.15, [0.0, -200.0, 0.0]);
    let r = &on.summary.retiming;
    eprintln!(
        "20 N·s to the right at 0.15 s: without re-timing fell at {:?} s; with it fallen {}, \
         delay {:.3} s, events {:?}",
        off.summary.fall_time_s, on.summary.fallen, r.delay_s, r.events
    );
    assert!(!on.summary.fallen, "fell at {:?}", on.summary.fall_time_s);
    assert!(r.holds >= 1 && r.delay_s > 0.1, "{r:?}");
    let first = r.events.first().expect("an event");
    assert_eq!(first.kind, RetimeKind::Hold);
    assert_eq!(first.limb, "foot_r");
    assert!(first.error_m > first.allowed_m);
    assert!(r.events.iter().any(|e| e.kind == RetimeKind::Resume));
    // The whole plan ran: the last tick is past the plan's end in plan time.
    let last = on.samples.last().unwrap();
    assert!(
        last.plan_time >= on.summary.plan_total_s,
        "plan time {} at the end",
        last.plan_time
    );
    assert!((last.t - last.plan_time - r.delay_s).abs() < 1e-9);
    // A hold in time (the push comes before the gate) never runs the clock back: plan time is
    // monotone here (to rounding: τ = t − delay while it stands), and never ahead of time.
    for w in on.samples.windows(2) {
        assert!(w[1].plan_time >= w[0].plan_time - 1e-12);
        assert!(w[1].plan_time <= w[1].t + 1e-12);
    }
}

#[test]
fn a_late_push_runs_the_clock_back_to_the_gate() {
    let (off, on) = pushed(0.55, [0.0, -100.0, 0.0]);
    let r = &on.summary.retiming;
    eprintln!(
        "10 N·s to the right at 0.55 s: without re-timing fell at {:?} s; with it fallen {}, \
         delay {:.3} s, events {:?}",
        off.summary.fall_time_s, on.summary.fallen, r.delay_s, r.events
    );
    assert!(!on.summary.fallen, "fell at {:?}", on.summary.fall_time_s);
    let hold = r.events.first().expect("a hold");
    assert_eq!(hold.kind, RetimeKind::Hold);
    // It went back: some tick's plan time is below the plan time of the hold.
    let min_after = on
        .samples
        .iter()
        .filter(|s| s.t > hold.t_s)
        .map(|s| s.plan_time)
        .fold(f64::INFINITY, f64::min);
    assert!(
        min_after < hold.plan_time_s - 0.1,
        "{min_after} vs {}",
        hold.plan_time_s
    );
}
