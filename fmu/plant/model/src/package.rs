//! The entries of `ToroPlant.fmu`: modelDescription.xml, the library, and the scenario, robot
//! and script files under resources/ (what `scenario` names).

use std::path::Path;

use mcdcm_fmi2::archive::{Entry, model_fmu_entries};
use mcdcm_fmi2::xml::DefaultExperiment;

use crate::model_description::{MODEL_IDENTIFIER, model_description};
use crate::variables::DEFAULT_STEP;

/// The archive's entries for the built library `library` and the workspace root `workspace`;
/// the default experiment runs from 0 to `stop_time` (s) in steps of `step`.
pub fn entries(library: &Path, workspace: &Path, stop_time: f64) -> Result<Vec<Entry>, String> {
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time,
        step_size: DEFAULT_STEP,
    };
    model_fmu_entries(
        &model_description(&experiment),
        MODEL_IDENTIFIER,
        library,
        workspace,
        &["scenarios", "scripts"],
    )
}
