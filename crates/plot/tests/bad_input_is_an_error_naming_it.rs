//! Bad input is an error that says what is wrong, and no image is drawn: no samples →
//! `EmptyData`; a NaN → `NonFinite` naming the series and the index; a file in a directory
//! that does not exist → `Io` naming the path; a length mismatch → `LengthMismatch`.

mod common;

use std::path::PathBuf;

use common::{cleanup, step_over, temp_png};
use mcdcm_plot::{PlotError, TrackingData};

fn missing_dir_png() -> PathBuf {
    std::env::temp_dir()
        .join(format!("mcdcm-plot-no-such-dir-{}", std::process::id()))
        .join("plot.png")
}

fn tiny_tracking() -> TrackingData {
    TrackingData {
        t: vec![0.0, 0.5, 1.0],
        com_ref: vec![[0.0, 0.0, 0.9]; 3],
        com_meas: vec![[0.0, 0.0, 0.9]; 3],
        dcm_ref: vec![[0.0, 0.0, 0.9]; 3],
        dcm_meas: vec![[0.0, 0.0, 0.9]; 3],
        normal_force: std::array::from_fn(|_| vec![100.0; 3]),
        normal_force_limit: [900.0, 900.0, 50.0, 50.0],
        tau: vec![[1.0; 24]; 3],
        stance_start_times: vec![0.0],
        ..TrackingData::default()
    }
}

#[test]
fn empty_samples_are_empty_data() {
    let mut plan = step_over().clone();
    plan.samples.clear();
    let png = temp_png("empty.png");
    for r in [
        mcdcm_plot::plan_preview(&plan, &png),
        mcdcm_plot::top_view(&plan, &png),
    ] {
        assert!(
            matches!(r, Err(PlotError::EmptyData { ref series }) if series == "samples"),
            "{r:?}"
        );
    }
    let r = mcdcm_plot::tracking(&TrackingData::default(), &png);
    assert!(
        matches!(r, Err(PlotError::EmptyData { ref series }) if series == "tracking.t"),
        "{r:?}"
    );
    assert!(!png.exists(), "nothing drawn");
    cleanup(&png);
}

#[test]
fn nan_is_non_finite_with_series_and_index() {
    let mut plan = step_over().clone();
    plan.samples[17].dcm[1] = f64::NAN;
    let png = temp_png("nan.png");
    for r in [
        mcdcm_plot::plan_preview(&plan, &png),
        mcdcm_plot::top_view(&plan, &png),
    ] {
        match r {
            Err(PlotError::NonFinite { series, index }) => {
                assert_eq!((series.as_str(), index), ("samples.dcm", 17))
            }
            other => panic!("expected NonFinite, got {other:?}"),
        }
    }
    let mut data = tiny_tracking();
    data.normal_force[3][2] = f64::INFINITY;
    match mcdcm_plot::tracking(&data, &png) {
        Err(PlotError::NonFinite { series, index }) => {
            assert_eq!(
                (series.as_str(), index),
                ("tracking.normal_force.hand_l", 2)
            )
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let mut data = tiny_tracking();
    data.tau[1][23] = f64::NAN;
    let err = mcdcm_plot::tracking(&data, &png).expect_err("NaN torque");
    assert_eq!(err.to_string(), "`tracking.tau` is not finite at index 1");
    assert!(!png.exists(), "nothing drawn");
    cleanup(&png);
}

#[test]
fn length_mismatch_names_the_series() {
    let mut data = tiny_tracking();
    data.dcm_meas.pop();
    let png = temp_png("short.png");
    match mcdcm_plot::tracking(&data, &png) {
        Err(PlotError::LengthMismatch {
            series,
            found,
            expected,
        }) => {
            assert_eq!(
                (series.as_str(), found, expected),
                ("tracking.dcm_meas", 2, 3)
            )
        }
        other => panic!("expected LengthMismatch, got {other:?}"),
    }
    cleanup(&png);
}

#[test]
fn unwritable_path_is_io_with_the_path() {
    let png = missing_dir_png();
    let plan = step_over();
    let results = [
        mcdcm_plot::plan_preview(plan, &png),
        mcdcm_plot::top_view(plan, &png),
        mcdcm_plot::tracking(&tiny_tracking(), &png),
    ];
    for r in results {
        match r {
            Err(e @ PlotError::Io { .. }) => {
                let PlotError::Io {
                    ref path,
                    ref source,
                } = e
                else {
                    unreachable!()
                };
                assert_eq!(path, &png);
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
                assert!(
                    e.to_string().contains(&png.display().to_string()),
                    "message names the path: {e}"
                );
            }
            other => panic!("expected Io, got {other:?}"),
        }
    }
}

#[test]
fn contact_of_an_unknown_limb_is_named() {
    let mut plan = step_over().clone();
    plan.stances[2].contacts[0].limb = "tail".into();
    let name = plan.stances[2].contacts[0].name.clone();
    let png = temp_png("tail.png");
    match mcdcm_plot::top_view(&plan, &png) {
        Err(PlotError::UnknownLimb { contact, limb }) => {
            assert_eq!((contact, limb.as_str()), (name, "tail"))
        }
        other => panic!("expected UnknownLimb, got {other:?}"),
    }
    cleanup(&png);
}
