//! Issue 23, the model-error part of its acceptance: `mcdcm run` on both paper scenarios with
//! the plant 20 % lighter and 25 % heavier than the controller's model (every body's mass and
//! inertia, `--mass-scale`) and with the torso's CoM 3 cm off along ±x, ±y and ±z
//! (`--com-offset`, about 2 cm of whole-body CoM), default gains, the controller not told: not
//! fallen, CoM RMS ≤ 20 mm, max ≤ 50 mm, final ≤ 20 mm, torso tilt ≤ 5°, foot and hand slip
//! ≤ 10 mm — the CoM error measured on the plant's own CoM (summary.json since issue 23).
//!
//! The weight is carried by the observer's vertical channel
//! (`mcdcm_control::BalanceGains::observer_max_vertical`; with the old 40 N bound an 8 % heavier
//! step_over sank and fell at 6.11 s), the horizontal CoM offset by the CoM-offset estimator and
//! its reference shift (`mcdcm_control::ComOffsetEstimate`; without them −3 cm in y fell at
//! 1.94 s in σ3). A *vertical* CoM offset changes no moment of an upright robot, so without the
//! standing calibration it is not estimated and the plant's CoM stays that far (20.3 mm for 3 cm
//! of torso offset) above or below x_d: the first test checks ±z's RMS and final errors against
//! 20 mm plus that shift, every other limit as for the rest. The second runs all 16 with
//! `--calibrate` (a 4° bow before the plan, `mcdcm_sim::Calibration`), which estimates the
//! vertical offset, and holds every run to the limits themselves.

mod common;

use common::{mcdcm, scratch};

/// The whole-body shift of a 3 cm torso CoM offset: m_torso / m · 3 cm (TORO: 0.676 · 3 cm).
const VERTICAL_SHIFT_M: f64 = 0.0203;

/// The eight plant errors: the flag, its value and the whole-body vertical CoM shift it makes.
const CASES: [(&str, &str, f64); 8] = [
    ("--mass-scale", "0.8", 0.0),
    ("--mass-scale", "1.25", 0.0),
    ("--com-offset", "0.03,0,0", 0.0),
    ("--com-offset", "-0.03,0,0", 0.0),
    ("--com-offset", "0,0.03,0", 0.0),
    ("--com-offset", "0,-0.03,0", 0.0),
    ("--com-offset", "0,0,0.03", VERTICAL_SHIFT_M),
    ("--com-offset", "0,0,-0.03", -VERTICAL_SHIFT_M),
];

/// Runs the 16 cases (`extra` more arguments of `mcdcm run`) and returns, per case, its name,
/// its vertical shift, its summary.json and what of the acceptance it misses: a fall, or a
/// metric above its limit — CoM RMS and final error above 20 mm plus `allowance(shift)`, max
/// above 50 mm, tilt above 5°, a foot or hand slip above 10 mm (NaN, a missing metric, fails
/// too).
fn run_cases(
    tag: &str,
    extra: &[&str],
    allowance: impl Fn(f64) -> f64,
) -> Vec<(String, f64, serde_json::Value, Vec<String>)> {
    let dir = scratch(tag);
    let mut results = Vec::new();
    for scenario in ["scenarios/step_over.yaml", "scenarios/wall_lean.yaml"] {
        for (k, (flag, value, vertical)) in CASES.into_iter().enumerate() {
            let out = dir.join(format!("{}_{k}", scenario.replace('/', "_")));
            // FLAG=VALUE: a value starting with '-' is not taken for an option.
            let arg = format!("{flag}={value}");
            let mut args = vec!["run", scenario, "--out", out.to_str().unwrap(), "--no-mcap"];
            args.extend_from_slice(extra);
            args.extend_from_slice(&["-q", &arg]);
            let o = mcdcm(&args);
            let case = format!("{scenario} {} {flag} {value}", extra.join(" "));
            assert_eq!(
                o.status.code(),
                Some(0),
                "{case}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let j: serde_json::Value =
                serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
            let num = |k: &str| j[k].as_f64().unwrap_or(f64::NAN);
            eprintln!(
                "{case}: fallen {}, CoM RMS {:.1} mm, max {:.1} mm, final {:.1} mm, \
                 tilt {:.2}°, foot slip {:.1} mm, hand slip {:.1} mm, calibration {}",
                j["fallen"],
                1e3 * num("com_rms_m"),
                1e3 * num("com_max_m"),
                1e3 * num("final_com_error_m"),
                num("max_torso_tilt_deg"),
                1e3 * num("max_foot_slip_m"),
                1e3 * num("max_hand_slip_m"),
                j.get("calibration").unwrap_or(&serde_json::Value::Null)
            );
            let checks = [
                ("com_rms_m", 0.02 + allowance(vertical)),
                ("com_max_m", 0.05),
                ("final_com_error_m", 0.02 + allowance(vertical)),
                ("max_torso_tilt_deg", 5.0),
                ("max_foot_slip_m", 0.01),
                ("max_hand_slip_m", 0.01),
            ];
            let mut bad = Vec::new();
            if j["fallen"] != false {
                bad.push(format!("{case}: fell"));
            }
            for (k, limit) in checks {
                if num(k).is_nan() || num(k) > limit {
                    bad.push(format!("{case}: {k} = {} > {limit}", num(k)));
                }
            }
            results.push((case, vertical, j, bad));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    results
}

#[test]
fn mass_and_com_errors_run_both_paper_scenarios_within_the_limits() {
    // Without the calibration a vertical shift is not observable: allowed on top of 20 mm.
    let mut bad = Vec::new();
    for (case, vertical, j, mut misses) in run_cases("model_errors", &[], f64::abs) {
        // The error is the plant's CoM: with a horizontal offset the model's CoM sits about
        // 2 cm from x_d by the end (the shift), the plant's on it.
        let final_error = j["final_com_error_m"].as_f64().unwrap_or(f64::NAN);
        if vertical == 0.0
            && case.contains("--com-offset")
            && (final_error.is_nan() || final_error > 0.005)
        {
            misses.push(format!(
                "{case}: the plant's CoM ends {final_error} m from x_d (the shift did not put it back)"
            ));
        }
        bad.extend(misses);
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The same 16 runs with the standing calibration (`--calibrate`: 4 s before the plan in which
/// the torso bows 4° and back, `mcdcm_sim::Calibration`): the vertical offset is then estimated
/// and carried too, so every run, ±z included, is held to the limits themselves (20 mm RMS and
/// final, no allowance), with the calibration's 4 s counted in every metric. The estimate
/// δ̂_z of a ±z run is the whole-body shift (±20.3 mm) to 1 mm; the others' stays under 6 mm
/// (the bow's cos θ and the x offset's effect on how far the torso bows).
#[test]
fn with_the_calibration_a_vertical_offset_is_carried_too() {
    let mut bad = Vec::new();
    for (case, vertical, j, mut misses) in
        run_cases("model_errors_calibrated", &["--calibrate"], |_| 0.0)
    {
        let z = j["calibration"]["vertical_offset_m"]
            .as_f64()
            .unwrap_or(f64::NAN);
        let tolerance = if vertical != 0.0 { 0.001 } else { 0.006 };
        if z.is_nan() || (z - vertical).abs() > tolerance {
            misses.push(format!(
                "{case}: the calibration's δ̂_z = {z} m, not {vertical} ± {tolerance} m"
            ));
        }
        // The shift puts the plant's CoM back on x_d, vertically too.
        let final_error = j["final_com_error_m"].as_f64().unwrap_or(f64::NAN);
        if vertical != 0.0 && (final_error.is_nan() || final_error > 0.005) {
            misses.push(format!(
                "{case}: the plant's CoM ends {final_error} m from x_d"
            ));
        }
        if j["calibration"]["plan_start_s"].as_f64() != Some(4.0) {
            misses.push(format!("{case}: the plan did not start at 4 s"));
        }
        bad.extend(misses);
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
