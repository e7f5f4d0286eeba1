//! `load_plan` reads back what serde_json wrote (the CLI's `--json` output) unchanged, and
//! names the file when it is missing or not a plan.

mod common;

use common::{cleanup, step_over, temp_png};
use mcdcm_plot::PlotError;

#[test]
fn round_trip_and_errors() {
    let plan = step_over();
    let file = temp_png("plan.json");
    std::fs::write(&file, serde_json::to_string(plan).expect("serialise")).expect("write");
    assert_eq!(&mcdcm_plot::load_plan(&file).expect("reads"), plan);

    std::fs::write(&file, "{\"format\": 3}").expect("write");
    match mcdcm_plot::load_plan(&file) {
        Err(PlotError::Json { path, message }) => {
            assert_eq!(path, file);
            assert!(message.contains("line 1"), "{message}");
        }
        other => panic!("expected Json, got {other:?}"),
    }
    let missing = file.with_file_name("missing.json");
    assert!(
        matches!(mcdcm_plot::load_plan(&missing), Err(PlotError::Io { path, .. }) if path == missing)
    );
    cleanup(&file);
}
