//! `mcdcm run` with the perturbations of issue 15: `--push T,FX,FY,FZ,DURATION` (the vertical
//! component), `--friction MU`, `--mass-scale S`, `--com-offset X,Y,Z` reach the run and
//! summary.json records them (the defaults too); a value out of its range or malformed is a
//! clear error naming the option and the value, and nothing is written.

mod common;

use common::{mcdcm, scratch};

/// `mcdcm run scenarios/step_over.yaml --out DIR ARGS…`.
fn run_step_over(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    let mut all = vec![
        "run",
        "scenarios/step_over.yaml",
        "--out",
        dir.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    mcdcm(&all)
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).expect("summary.json"))
        .expect("JSON")
}

#[test]
fn perturbations_are_run_and_recorded() {
    // A 35 N·s push with a downward part in σ2 throws the heavier robot over: the run stops at
    // the fall, so it is short.
    let dir = scratch("perturbed").join("out");
    let out = run_step_over(
        &dir,
        &[
            "--no-mcap",
            "--push",
            "1.0,350,0,-60,0.1",
            "--friction",
            "0.6",
            "--mass-scale",
            "1.05",
            "--com-offset",
            "0.01,-0.005,0.02",
            "-q",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = summary(&dir);
    assert_eq!(s["push"]["start_s"], 1.0);
    assert_eq!(s["push"]["force_n"], serde_json::json!([350.0, 0.0, -60.0]));
    assert_eq!(s["push"]["duration_s"], 0.1);
    assert_eq!(s["friction"], 0.6);
    assert_eq!(s["mass_scale"], 1.05);
    assert_eq!(s["com_offset_m"], serde_json::json!([0.01, -0.005, 0.02]));
    assert_eq!(s["fallen"], true);
    let perturbed = std::fs::read(dir.join("trajectory.csv")).unwrap();

    // The four-number push is horizontal; the defaults are recorded as such.
    let dir = scratch("perturbed-defaults").join("out");
    let out = run_step_over(&dir, &["--no-mcap", "--push", "1.0,350,0,0.1", "-q"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d = summary(&dir);
    assert_eq!(d["push"]["force_n"], serde_json::json!([350.0, 0.0, 0.0]));
    assert_eq!(d["friction"], 0.4);
    assert_eq!(d["mass_scale"], 1.0);
    assert_eq!(d["com_offset_m"], serde_json::json!([0.0, 0.0, 0.0]));
    assert!(
        d.get("calibration").is_none(),
        "no calibration record without --calibrate"
    );
    // The model errors changed the run: another fall time or trajectory.
    assert_ne!(
        std::fs::read(dir.join("trajectory.csv")).unwrap(),
        perturbed
    );
}

#[test]
fn bad_perturbations_are_errors_and_write_nothing() {
    let cases: [(&str, &str, &str); 9] = [
        ("--friction", "0", "friction = 0"),
        ("--friction", "2.5", "friction = 2.5"),
        ("--friction", "nan", "friction = NaN"),
        ("--mass-scale", "3", "mass_scale = 3"),
        ("--mass-scale", "x", "expected a number"),
        ("--com-offset", "0,0.2,0", "com_offset.y = 0.2"),
        ("--com-offset", "0,0", "expected three numbers"),
        ("--push", "1,0,0,20000,0.1", "within ±10⁴ N"),
        ("--push", "1,0,0", "expected four or five numbers"),
    ];
    for (option, value, says) in cases {
        let dir = scratch("bad-perturbation").join("out");
        let out = run_step_over(&dir, &[option, value, "-q"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{option} {value}");
        assert!(
            err.contains(option) && err.contains(says),
            "{option} {value}: {err}"
        );
        assert!(!dir.exists(), "{option} {value}: nothing is written");
    }
}

/// The standing calibration on a URDF robot (G1's step_over and wall_lean on its own tree, the
/// whole-body CoM 15 mm higher than the model's): the base link bows, δ̂_z is the offset to
/// 1 mm, the plant's CoM ends within 5 mm of x_d and every limit of the paper runs holds; the
/// same runs without `--calibrate` end about 15 mm off. Needs example-robot-data through
/// `MCDCM_ROBOT_PATH` (tests/run sets it) and says it skipped otherwise.
#[test]
fn the_calibration_finds_a_urdf_robots_vertical_offset() {
    let Some(roots) = std::env::var_os("MCDCM_ROBOT_PATH") else {
        eprintln!("skipped: MCDCM_ROBOT_PATH is not set (tests/run sets it to example-robot-data)");
        return;
    };
    let roots = roots.to_string_lossy().into_owned();
    let mut bad = Vec::new();
    for scenario in ["step_over", "wall_lean"] {
        for calibrate in [true, false] {
            let dir = scratch(&format!("calibrate-g1-{scenario}-{calibrate}")).join("out");
            let path = format!("scenarios/g1/{scenario}.yaml");
            let mut args = vec![
                "run",
                &path,
                "--urdf-robot",
                "scenarios/robots/g1.yaml",
                "--robot-path",
                &roots,
                "--com-offset=0,0,0.015",
                "--out",
                dir.to_str().unwrap(),
                "--no-mcap",
                "-q",
            ];
            if calibrate {
                args.push("--calibrate");
            }
            let out = mcdcm(&args);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{scenario}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let s = summary(&dir);
            let num = |k: &str| s[k].as_f64().unwrap_or(f64::NAN);
            let z = s["calibration"]["vertical_offset_m"]
                .as_f64()
                .unwrap_or(f64::NAN);
            eprintln!(
                "G1 {scenario} calibrate {calibrate}: CoM RMS {:.1} mm, max {:.1} mm, final {:.1} \
                 mm, tilt {:.2}°, slip {:.1} / {:.1} mm, δ̂_z {:.2} mm",
                1e3 * num("com_rms_m"),
                1e3 * num("com_max_m"),
                1e3 * num("final_com_error_m"),
                num("max_torso_tilt_deg"),
                1e3 * num("max_foot_slip_m"),
                1e3 * num("max_hand_slip_m"),
                1e3 * z
            );
            if !calibrate {
                if s.get("calibration").is_some() || num("final_com_error_m") < 0.012 {
                    bad.push(format!("{scenario} without --calibrate: {s}"));
                }
                continue;
            }
            let violations = common::tracking_violations(&path, &s, 0.01, None);
            bad.extend(violations);
            if z.is_nan() || (z - 0.015).abs() > 0.001 {
                bad.push(format!("{scenario}: δ̂_z = {z} m, not 0.015 ± 0.001"));
            }
            if num("final_com_error_m").is_nan() || num("final_com_error_m") > 0.005 {
                bad.push(format!(
                    "{scenario}: ends {} m from x_d",
                    num("final_com_error_m")
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
