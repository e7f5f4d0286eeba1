//! `run` with a folder writes `summary.json` with the metric keys and the values of the
//! returned summary, and `trajectory.csv` with the header of `csv_columns` and one row per tick
//! whose values read back to the samples exactly.

mod common;

use mcdcm_sim::{RunOutput, SimOptions, csv_columns, run};

#[test]
fn summary_and_trajectory_files_hold_every_tick() {
    let dir = common::temp_dir("results");
    let options = SimOptions {
        settle_time: 0.25,
        ..SimOptions::default()
    };
    let mut calls = 0;
    let result = run(
        common::planned("wall_lean"),
        options,
        RunOutput {
            dir: Some(&dir),
            keep_samples: true,
        },
        &mut |t, end| {
            calls += 1;
            assert!(t <= end + 1e-12);
        },
    )
    .expect("run");
    assert!(calls >= 72, "progress reported every 100 ticks ({calls})");

    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    for key in [
        "fallen",
        "com_rms_m",
        "com_max_m",
        "final_com_error_m",
        "max_torso_tilt_deg",
        "max_foot_slip_m",
        "min_swing_clearance_m",
        "contact_timing_error_s",
        "max_contact_force_ratio",
        "real_time_factor",
    ] {
        assert!(json.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(json["com_rms_m"].as_f64(), Some(result.summary.com_rms_m));
    assert_eq!(json["fallen"].as_bool(), Some(false));
    assert_eq!(json["ticks"].as_u64(), Some(7250));

    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).expect("trajectory.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header, csv_columns());
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), result.samples.len());
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (t, cx, fz, tau) = (
        col("t"),
        col("com_x"),
        col("hand_l_fz"),
        col("tau_foot_l_d"),
    );
    for (row, s) in rows.iter().zip(&result.samples) {
        assert_eq!(row.len(), header.len());
        assert_eq!(row[t], s.t);
        assert_eq!(row[cx], s.com.x);
        assert_eq!(row[fz], s.wrench[3][2]);
        assert_eq!(row[tau], s.tau[8]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
