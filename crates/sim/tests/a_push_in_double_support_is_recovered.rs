//! Issue 12 acceptance: a 15 N·s push on the torso in double support (150 N for 0.1 s in σ7,
//! both feet down, the hand released, from t = 7.2 s) is recovered in step_over with the
//! paper's K_ξ = 0.3 1/s: not fallen, and the CoM is back within 2 cm of its reference no more
//! than 5 s after the push starts and stays there to the end of the run (6 s after the push).
//! The push is applied in the rapier plant ([`mcdcm_sim::SimOptions::push`]); forward (+x) and
//! sideways (+y). The push must matter: without it the CoM never leaves 1 cm in σ7, with it the
//! CoM error exceeds 2 cm.

mod common;

use mcdcm_sim::{Push, RunOutput, SimOptions, run};

/// Runs step_over pushed by `force` (N) from 7.2 s for 0.1 s; returns (largest CoM error after
/// the push starts (m), time from the push's start to the last tick out of 2 cm (s)).
fn pushed(force: [f64; 3]) -> (f64, f64) {
    let plan = common::planned("step_over");
    let push = Push {
        start: 7.2,
        force,
        duration: 0.1,
    };
    assert!((push.impulse() - 15.0).abs() < 1e-9, "a 15 N·s push");
    let settle_time = push.start + 6.0 - plan.total;
    assert_eq!(plan.stance_at(push.start), 6, "σ7, double support");
    assert_eq!(plan.stance_at(push.end()), 6, "σ7, double support");
    let options = SimOptions {
        settle_time,
        push: Some(push),
        ..SimOptions::default()
    };
    assert_eq!(options.gains.k_xi.x, 0.3, "the paper's gain");
    let result = run(
        plan,
        options,
        RunOutput {
            dir: None,
            keep_samples: true,
        },
        &mut |_, _| {},
    )
    .expect("run");
    assert!(
        !result.summary.fallen,
        "fell at {:?}",
        result.summary.fall_time_s
    );
    let mut max_err: f64 = 0.0;
    let mut last_out = push.start;
    for s in result.samples.iter().filter(|s| s.t >= push.start) {
        let err = (s.com - s.com_ref).norm();
        max_err = max_err.max(err);
        if err >= 0.02 {
            last_out = s.t + 1e-3;
        }
    }
    let recovery = last_out - push.start;
    eprintln!(
        "push {force:?} N for 0.1 s at 7.2 s: max CoM error {:.1} mm, back within 2 cm {recovery:.3} s \
         after the push started, final error {:.2} mm",
        max_err * 1e3,
        result.summary.final_com_error_m * 1e3
    );
    (max_err, recovery)
}

#[test]
fn a_forward_push_in_double_support_is_recovered_within_five_seconds() {
    let (max_err, recovery) = pushed([150.0, 0.0, 0.0]);
    assert!(max_err > 0.02, "the push moved the CoM by only {max_err} m");
    assert!(recovery <= 5.0, "recovery took {recovery} s");
}

#[test]
fn a_sideways_push_in_double_support_is_recovered_within_five_seconds() {
    let (max_err, recovery) = pushed([0.0, 150.0, 0.0]);
    assert!(max_err > 0.02, "the push moved the CoM by only {max_err} m");
    assert!(recovery <= 5.0, "recovery took {recovery} s");
}
