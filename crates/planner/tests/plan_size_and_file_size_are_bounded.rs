//! A plan's sample count is bounded (at most `MAX_SAMPLES`, checked before anything is
//! allocated, with Δt, the duration and the limit in the message), so are files read (16 MiB:
//! `/dev/zero` as a scenario or robot file ends quickly with a clear error).

mod common;

use std::time::{Duration, Instant};

use mcdcm_planner::{MAX_SAMPLES, load_scenario};
use mcdcm_robot::{ConfigErrorKind, MAX_FILE_BYTES, load_robot};

const HEAD: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
stances:
  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}
  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}
";

fn invalid(text: &str) -> (String, String) {
    let e = common::scenario_from(text).expect_err("must be rejected");
    match e.kind {
        ConfigErrorKind::Invalid { field, message } => (field, message),
        k => panic!("expected an invalid value, got {k:?}"),
    }
}

#[test]
fn fixed_durations_with_too_many_samples_are_rejected_naming_dt_total_and_limit() {
    // Each value is in range, but 3000 s at Δt = 0.1 ms is 3·10⁷ samples.
    let (field, msg) = invalid(&format!(
        "{HEAD}planner: {{dt: 0.0001}}\ndurations: [1000, 1000, 1000]\n"
    ));
    assert_eq!(field, "planner.dt");
    assert!(msg.contains("Δt = 1e-4 s"), "{msg}");
    assert!(msg.contains("30000001 samples"), "{msg}");
    assert!(msg.contains("3000 s"), "{msg}");
    assert!(msg.contains(&MAX_SAMPLES.to_string()), "{msg}");
}

#[test]
fn a_search_that_could_draw_too_long_plans_is_rejected() {
    // M · T_max = 3 · 1000 s at Δt = 1 ms: 3·10⁶ samples.
    let (field, msg) = invalid(&format!("{HEAD}planner: {{dt: 0.001, t_max: 1000}}\n"));
    assert_eq!(field, "planner.dt");
    assert!(msg.contains("M · T_max") && msg.contains("3000 s"), "{msg}");
}

#[test]
fn plans_just_under_the_limit_load() {
    // 999.9 s at 1 ms: 999 901 samples.
    common::scenario_from(&format!(
        "{HEAD}planner: {{dt: 0.001}}\ndurations: [333.3, 333.3, 333.3]\n"
    ))
    .expect("under the limit");
}

#[test]
fn dev_zero_as_robot_or_scenario_file_is_refused_at_the_size_limit() {
    let zero = std::path::Path::new("/dev/zero");
    if !zero.exists() {
        return;
    }
    let start = Instant::now();
    let e = load_robot(zero).expect_err("refused");
    assert_eq!(
        e.kind,
        ConfigErrorKind::TooLarge {
            limit_bytes: MAX_FILE_BYTES
        }
    );
    assert!(e.to_string().contains("16 MiB"), "{e}");
    let e = load_scenario(zero).expect_err("refused");
    assert!(matches!(e.kind, ConfigErrorKind::TooLarge { .. }), "{e}");
    // A hang guard, not a speed claim.
    assert!(start.elapsed() < Duration::from_secs(10));
}

#[test]
fn a_scenario_naming_dev_zero_as_its_robot_is_refused() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    let text = HEAD.replace("robots/toro.yaml", "/dev/zero");
    let e = common::scenario_from(&text).expect_err("refused");
    assert!(matches!(e.kind, ConfigErrorKind::TooLarge { .. }), "{e}");
}
