//! Issue 23, the mass part of its acceptance: `mcdcm run` on both paper scenarios with the plant
//! 20 % lighter and 25 % heavier than the controller's model (every body's mass and inertia,
//! `--mass-scale`), default gains: not fallen, CoM RMS ≤ 20 mm, max ≤ 50 mm, final ≤ 20 mm,
//! torso tilt ≤ 5°, foot and hand slip ≤ 10 mm. The observer's vertical channel carries the
//! weight the model does not know (`mcdcm_control::BalanceGains::observer_max_vertical`); with
//! old 40 N bound an 8 % heavier step_over already sank and fell (at 6.11 s).

mod common;

use common::{mcdcm, scratch};

#[test]
fn a_lighter_or_heavier_robot_runs_both_paper_scenarios_within_the_limits() {
    let dir = scratch("mass");
    let mut bad = Vec::new();
    for scenario in ["scenarios/step_over.yaml", "scenarios/wall_lean.yaml"] {
        for s in ["0.8", "1.25"] {
            let out = dir.join(format!("{}_{s}", scenario.replace('/', "_")));
            let o = mcdcm(&[
                "run",
                scenario,
                "--out",
                out.to_str().unwrap(),
                "--no-mcap",
                "-q",
                "--mass-scale",
                s,
            ]);
            assert_eq!(
                o.status.code(),
                Some(0),
                "{scenario} × {s}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let j: serde_json::Value =
                serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
            let num = |k: &str| j[k].as_f64().unwrap_or(f64::NAN);
            eprintln!(
                "{scenario} mass × {s}: fallen {}, CoM RMS {:.1} mm, max {:.1} mm, final {:.1} mm, \
                 tilt {:.2}°, foot slip {:.1} mm, hand slip {:.1} mm",
                j["fallen"],
                1e3 * num("com_rms_m"),
                1e3 * num("com_max_m"),
                1e3 * num("final_com_error_m"),
                num("max_torso_tilt_deg"),
                1e3 * num("max_foot_slip_m"),
                1e3 * num("max_hand_slip_m")
            );
            let checks = [
                ("com_rms_m", 0.02),
                ("com_max_m", 0.05),
                ("final_com_error_m", 0.02),
                ("max_torso_tilt_deg", 5.0),
                ("max_foot_slip_m", 0.01),
                ("max_hand_slip_m", 0.01),
            ];
            if j["fallen"] != false {
                bad.push(format!("{scenario} × {s}: fell"));
            }
            for (k, limit) in checks {
                // NaN (a missing metric) fails too.
                if num(k).is_nan() || num(k) > limit {
                    bad.push(format!("{scenario} × {s}: {k} = {} > {limit}", num(k)));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
