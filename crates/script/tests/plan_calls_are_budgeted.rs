//! A script calling `s.plan()` in a loop is stopped by the planner budget — at most
//! `max_plans` calls, and no call started that would likely take the planner past
//! `max_plan_seconds` — with a limit error at the call, in seconds, not minutes.

use std::path::Path;
use std::time::Instant;

use mcdcm_script::{ErrorKind, Limits, Params, ScriptOptions, run_script_text};

const LOOP: &str = r#"
let s = scenario("loop");
s.robot("../scenarios/robots/toro.yaml");
let r = s.contact("r", "foot_r", vec3(0, -0.113, 0));
let l = s.contact("l", "foot_l", vec3(0, 0.113, 0));
s.stance([r, l], vec3(0.03, 0, 0.9));
s.durations([1.0]);
let n = 0;
loop {
    s.plan();
    n += 1;
}
s
"#;

fn run(limits: Limits) -> (mcdcm_script::ScriptError, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/loop.rhai");
    let options = ScriptOptions {
        limits,
        ..ScriptOptions::default()
    };
    let start = Instant::now();
    let e = run_script_text(LOOP, &path, &Params::new(), &options).unwrap_err();
    (e, start.elapsed().as_secs_f64())
}

#[test]
fn the_count_of_plans_is_bounded() {
    let (e, _) = run(Limits {
        max_plans: 3,
        ..Limits::default()
    });
    assert_eq!(e.kind(), Some(ErrorKind::Limit), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("plan() 3 times") && text.contains("limit max_plans"),
        "{text}"
    );
    assert!(text.contains("loop.rhai:10:"), "{text}");
}

#[test]
fn the_planner_time_is_bounded() {
    let budget = 1.0;
    let (e, took) = run(Limits {
        max_plan_seconds: budget,
        max_plans: 1_000_000,
        ..Limits::default()
    });
    assert_eq!(e.kind(), Some(ErrorKind::Limit), "{e}");
    let text = e.to_string();
    assert!(text.contains("limit max_plan_seconds"), "{text}");
    // No call is started that the longest so far would take past the budget, so the planner
    // time stays within it; the rest is the script itself.
    assert!(took < budget + 1.0, "took {took:.2} s");
}

#[test]
fn the_defaults_stop_a_runaway_within_seconds() {
    let d = Limits::default();
    assert!(d.max_plan_seconds <= 10.0 && d.max_plans <= 50 && d.max_seconds <= 30.0);
    let (e, took) = run(d);
    assert_eq!(e.kind(), Some(ErrorKind::Limit), "{e}");
    assert!(took < d.max_plan_seconds + 2.0, "took {took:.2} s");
}
