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

/// The standing calibration is TORO's: with `--urdf-robot` it is refused before anything is
/// planned or written, naming both options.
#[test]
fn calibrate_with_a_urdf_robot_is_an_error_and_writes_nothing() {
    let dir = scratch("calibrate-urdf").join("out");
    let out = run_step_over(
        &dir,
        &[
            "--calibrate",
            "--urdf-robot",
            "scenarios/robots/g1.yaml",
            "-q",
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--calibrate") && err.contains("--urdf-robot"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing is written");
}
