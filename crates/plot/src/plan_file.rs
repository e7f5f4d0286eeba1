//! Reading a plan file written by `mcdcm plan --json`.

use std::path::Path;

use mcdcm_planner::PlanJson;

use crate::error::PlotError;

/// Reads the plan file `path` (format in `docs/plan-format.md`).
///
/// # Errors
/// [`PlotError::Io`] when it cannot be read, [`PlotError::Json`] when it is not a plan.
pub fn load_plan(path: &Path) -> Result<PlanJson, PlotError> {
    let text = std::fs::read_to_string(path).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| PlotError::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
