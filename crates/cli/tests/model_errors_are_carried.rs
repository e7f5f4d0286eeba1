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
//! 1.94 s in σ3). A *vertical* CoM offset changes no moment of an upright robot, so it is not
//! estimated and the plant's CoM stays that far (20.3 mm for 3 cm of torso offset) above or below
//! x_d: for ±z the RMS and final errors are checked against 20 mm plus that shift, every other
//! limit as for the rest.

mod common;

use common::{mcdcm, scratch};

/// The whole-body shift of a 3 cm torso CoM offset: m_torso / m · 3 cm (TORO: 0.676 · 3 cm).
const VERTICAL_SHIFT_M: f64 = 0.0203;

#[test]
fn mass_and_com_errors_run_both_paper_scenarios_within_the_limits() {
    let dir = scratch("model_errors");
    let mut bad = Vec::new();
    let cases: [(&str, &str, bool); 8] = [
        ("--mass-scale", "0.8", false),
        ("--mass-scale", "1.25", false),
        ("--com-offset", "0.03,0,0", false),
        ("--com-offset", "-0.03,0,0", false),
        ("--com-offset", "0,0.03,0", false),
        ("--com-offset", "0,-0.03,0", false),
        ("--com-offset", "0,0,0.03", true),
        ("--com-offset", "0,0,-0.03", true),
    ];
    for scenario in ["scenarios/step_over.yaml", "scenarios/wall_lean.yaml"] {
        for (k, (flag, value, vertical)) in cases.into_iter().enumerate() {
            let out = dir.join(format!("{}_{k}", scenario.replace('/', "_")));
            // FLAG=VALUE: a value starting with '-' is not taken for an option.
            let arg = format!("{flag}={value}");
            let o = mcdcm(&[
                "run",
                scenario,
                "--out",
                out.to_str().unwrap(),
                "--no-mcap",
                "-q",
                &arg,
            ]);
            let case = format!("{scenario} {flag} {value}");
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
                 tilt {:.2}°, foot slip {:.1} mm, hand slip {:.1} mm",
                j["fallen"],
                1e3 * num("com_rms_m"),
                1e3 * num("com_max_m"),
                1e3 * num("final_com_error_m"),
                num("max_torso_tilt_deg"),
                1e3 * num("max_foot_slip_m"),
                1e3 * num("max_hand_slip_m")
            );
            let unobservable = if vertical { VERTICAL_SHIFT_M } else { 0.0 };
            let checks = [
                ("com_rms_m", 0.02 + unobservable),
                ("com_max_m", 0.05),
                ("final_com_error_m", 0.02 + unobservable),
                ("max_torso_tilt_deg", 5.0),
                ("max_foot_slip_m", 0.01),
                ("max_hand_slip_m", 0.01),
            ];
            if j["fallen"] != false {
                bad.push(format!("{case}: fell"));
            }
            for (k, limit) in checks {
                // NaN (a missing metric) fails too.
                if num(k).is_nan() || num(k) > limit {
                    bad.push(format!("{case}: {k} = {} > {limit}", num(k)));
                }
            }
            // The error is the plant's CoM: with a horizontal offset the model's CoM sits
            // about 2 cm from x_d by the end (the shift), the plant's on it.
            if !vertical && flag == "--com-offset" && num("final_com_error_m") > 0.005 {
                bad.push(format!(
                    "{case}: the plant's CoM ends {} m from x_d (the shift did not put it back)",
                    num("final_com_error_m")
                ));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
