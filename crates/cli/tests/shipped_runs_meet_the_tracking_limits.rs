//! Every shipped scenario (`scenarios/*.yaml`) and script (`scripts/*.rhai`), planned and
//! executed by `mcdcm run` with the default options (1 kHz, the paper's K_ξ = 0.3 1/s, 1 s after
//! the plan), and the paper scenarios also with `--k-xi 2`, meets the tracking limits of the
//! paper scenarios: not fallen, CoM RMS ≤ 20 mm, max ≤ 50 mm, final ≤ 20 mm, torso tilt ≤ 5°,
//! foot slip ≤ 10 mm, hand slip ≤ 10 mm, swing clearance > 0 where there are
//! swings, every planned touch-down and lift-off measured within 50 ms. The largest normal
//! force over f_z,max is printed for each run and must stay below 1.3 (a touch-down that hits
//! harder, or a contact the plan does not know, is a defect) unless the file explains a larger
//! one at its top (stairs_handrail: the hand's fast last swing piece onto the rail, ≤ 2.5).

mod common;

use std::path::Path;

use common::{mcdcm, num, root, scratch, tracking_violations};

/// Largest measured normal force over f_z,max a shipped run may reach.
const FORCE_RATIO_MAX: f64 = 1.3;
/// Runs whose file explains a larger touch-down impact at its top, with the bound it states
/// (stairs_handrail: 2.2 measured with the fixed point of Algorithm 2, 1.9 before).
const FORCE_RATIO_DOCUMENTED: &[(&str, f64)] = &[("scripts/stairs_handrail.rhai", 2.5)];
/// Largest slip of a hand in its contact a shipped run may reach (m).
const HAND_SLIP_MAX: f64 = 0.01;
/// Runs allowed more hand slip, with the bound (none since the plant solves friction in rapier's
/// bias pass: stairs_handrail's hand on its 18.4° rail slid 10.5 mm before, 3.7 mm now).
const HAND_SLIP_DOCUMENTED: &[(&str, f64)] = &[];

fn shipped() -> Vec<String> {
    let mut files = Vec::new();
    for (dir, ext) in [("scenarios", "yaml"), ("scripts", "rhai")] {
        let mut found: Vec<String> = std::fs::read_dir(root().join(dir))
            .expect(dir)
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .map(|p| format!("{dir}/{}", p.file_name().unwrap().to_string_lossy()))
            .collect();
        found.sort();
        files.extend(found);
    }
    files
}

fn run(file: &str, out: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "run",
        file,
        "--out",
        out.to_str().unwrap(),
        "--no-mcap",
        "-q",
    ];
    args.extend_from_slice(extra);
    let output = mcdcm(&args);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{file}: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).expect("summary.json"))
        .expect("JSON")
}

fn violations(file: &str, s: &serde_json::Value) -> Vec<String> {
    let hand_bound = HAND_SLIP_DOCUMENTED
        .iter()
        .find(|(f, _)| *f == file)
        .map_or(HAND_SLIP_MAX, |(_, b)| *b);
    let bound = FORCE_RATIO_DOCUMENTED
        .iter()
        .find(|(f, _)| *f == file)
        .map_or(FORCE_RATIO_MAX, |(_, b)| *b);
    let mut bad = tracking_violations(file, s, hand_bound, Some(bound));
    if bound > FORCE_RATIO_MAX {
        let text = std::fs::read_to_string(root().join(file)).expect("shipped file");
        let header: String = text
            .lines()
            .take_while(|l| l.starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        if !header.contains("f_z,max") {
            bad.push(format!(
                "{file}: its top comment does not explain the touch-down force"
            ));
        }
    }
    bad
}

#[test]
fn every_shipped_scenario_and_script_executes_within_the_limits() {
    let files = shipped();
    assert!(
        files.len() >= 6,
        "the shipped scenarios and scripts: {files:?}"
    );
    let dir = scratch("shipped");
    let mut bad = Vec::new();
    // Every file with the default gain, the paper scenarios also with K_ξ = 2 1/s.
    let mut runs: Vec<(&str, &[&str])> = files.iter().map(|f| (f.as_str(), &[][..])).collect();
    for paper in ["scenarios/step_over.yaml", "scenarios/wall_lean.yaml"] {
        assert!(files.iter().any(|f| f == paper), "{paper} is shipped");
        runs.push((paper, &["--k-xi", "2"][..]));
    }
    for (k, (file, extra)) in runs.iter().enumerate() {
        let file = *file;
        let s = run(file, &dir.join(k.to_string()), extra);
        eprintln!(
            "{file} {extra:?}: CoM RMS {:.1} mm, max {:.1} mm, final {:.1} mm, tilt {:.2}°, foot slip {:.1} mm, \
             hand slip {:.1} mm, clearance {}, timing {}, force ratio {:.2}",
            1e3 * num(&s, "com_rms_m"),
            1e3 * num(&s, "com_max_m"),
            1e3 * num(&s, "final_com_error_m"),
            num(&s, "max_torso_tilt_deg"),
            1e3 * num(&s, "max_foot_slip_m"),
            1e3 * num(&s, "max_hand_slip_m"),
            s["min_swing_clearance_m"],
            s["contact_timing_error_s"],
            num(&s, "max_contact_force_ratio"),
        );
        bad.extend(violations(file, &s));
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
