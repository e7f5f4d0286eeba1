//! Helpers shared by the CLI's integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty scratch folder unique to this test process and `name`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcdcm-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `mcdcm` with `args` from the repository root.
pub fn mcdcm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mcdcm"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// The number `key` of a summary.json.
pub fn num(s: &serde_json::Value, key: &str) -> f64 {
    s[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {}", s[key]))
}

/// The paper scenarios' tracking limits a run's `summary.json` `s` must meet: not fallen, CoM
/// RMS ≤ 20 mm, max ≤ 50 mm, final ≤ 20 mm, torso tilt ≤ 5°, foot slip ≤ 10 mm, hand slip ≤
/// `hand_slip` (m), swing clearance > 0 where there are swings, no planned contact event missed
/// and each within 50 ms, and, when given, the largest normal force over f_z,max ≤
/// `force_ratio`. One line per violation, naming `file`.
pub fn tracking_violations(
    file: &str,
    s: &serde_json::Value,
    hand_slip: f64,
    force_ratio: Option<f64>,
) -> Vec<String> {
    let mut bad = Vec::new();
    let mut limit = |ok: bool, what: String| {
        if !ok {
            bad.push(format!("{file}: {what}"));
        }
    };
    limit(
        s["fallen"] == false,
        format!("fell at {}", s["fall_time_s"]),
    );
    let rms = num(s, "com_rms_m");
    limit(rms <= 0.02, format!("CoM RMS {rms} m > 0.02"));
    let max = num(s, "com_max_m");
    limit(max <= 0.05, format!("CoM max {max} m > 0.05"));
    let fin = num(s, "final_com_error_m");
    limit(fin <= 0.02, format!("final CoM error {fin} m > 0.02"));
    let tilt = num(s, "max_torso_tilt_deg");
    limit(tilt <= 5.0, format!("torso tilt {tilt}° > 5"));
    let slip = num(s, "max_foot_slip_m");
    limit(slip <= 0.01, format!("foot slip {slip} m > 0.01"));
    let hand = num(s, "max_hand_slip_m");
    limit(
        hand <= hand_slip,
        format!("hand slip {hand} m > {hand_slip}"),
    );
    if let Some(c) = s["min_swing_clearance_m"].as_f64() {
        limit(c > 0.0, format!("swing clearance {c} m"));
    }
    let missed = s["contact_events_missed"].as_u64().expect("count");
    limit(
        missed == 0,
        format!("{missed} planned contact events missed"),
    );
    if let Some(t) = s["contact_timing_error_s"].as_f64() {
        limit(t <= 0.05, format!("contact timing error {t} s > 0.05"));
    }
    if let Some(bound) = force_ratio {
        let ratio = num(s, "max_contact_force_ratio");
        limit(
            ratio <= bound,
            format!("normal force {ratio} × f_z,max > {bound}"),
        );
    }
    bad
}
