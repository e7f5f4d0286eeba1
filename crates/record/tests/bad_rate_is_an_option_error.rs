//! A scene or trail rate that is not a positive number is `RecordError::Option`, naming the
//! option and its value, and the file is not created.

mod common;

use mcdcm_plant::PlantConfig;
use mcdcm_record::{McapRecorder, RecordError, RecordOptions};

#[test]
fn bad_rate_is_an_option_error() {
    let (plan, plan_json) = common::planned("wall_lean");
    let path = common::temp_file("bad-rate");
    for (options, name) in [
        (
            RecordOptions {
                scene_rate: 0.0,
                ..RecordOptions::default()
            },
            "scene_rate",
        ),
        (
            RecordOptions {
                scene_rate: f64::NAN,
                ..RecordOptions::default()
            },
            "scene_rate",
        ),
        (
            RecordOptions {
                trail_rate: -50.0,
                ..RecordOptions::default()
            },
            "trail_rate",
        ),
    ] {
        let err =
            McapRecorder::create_with(&path, &plan, &plan_json, &PlantConfig::toro(), &options)
                .err()
                .expect("a bad rate is refused");
        match &err {
            RecordError::Option { option, .. } => assert_eq!(*option, name),
            other => panic!("expected RecordError::Option, got {other:?}"),
        }
        assert!(err.to_string().contains(name), "{err}");
        assert!(err.to_string().contains("positive"), "{err}");
        assert!(!path.exists(), "nothing written");
    }
}
