//! A recording into a folder that does not exist fails with `RecordError::Io` naming the path.

mod common;

use mcdcm_plant::PlantConfig;
use mcdcm_record::{McapRecorder, RecordError};

#[test]
fn unwritable_path_is_an_io_error() {
    let (plan, plan_json) = common::planned("wall_lean");
    let path = std::env::temp_dir()
        .join(format!("mcdcm-record-missing-{}", std::process::id()))
        .join("no/such/dir/run.mcap");
    let err = McapRecorder::create(&path, &plan, &plan_json, &PlantConfig::toro())
        .err()
        .expect("creating in a missing folder fails");
    match &err {
        RecordError::Io { path: p, source } => {
            assert_eq!(p, &path.display().to_string());
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected RecordError::Io, got {other:?}"),
    }
    assert!(err.to_string().contains("no/such/dir/run.mcap"), "{err}");
}
