//! A whole run: the closed loop from t = 0 until `settle_time` after the plan, with progress
//! reports, written to a folder (`summary.json`, `trajectory.csv`).

use std::path::Path;
use std::time::Instant;

use crate::closed_loop::{ClosedLoop, SimOptions};
use crate::error::SimError;
use crate::metrics::Summary;
use crate::plan::ExecutionPlan;
use crate::record::CsvRecorder;
use crate::sample::Sample;

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The metrics.
    pub summary: Summary,
    /// Every tick's record, when asked for.
    pub samples: Vec<Sample>,
}

/// Where a run writes and what it keeps.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOutput<'a> {
    /// Folder for `summary.json` and `trajectory.csv` (created if missing); `None` writes
    /// nothing.
    pub dir: Option<&'a Path>,
    /// Keep every sample in [`RunResult::samples`].
    pub keep_samples: bool,
}

/// Runs `plan` closed loop with `options`. `progress(t, t_end)` is called every 100 ticks and at
/// the end (s). A fall ends the run early and is reported in the summary, not as an error.
pub fn run(
    plan: ExecutionPlan,
    options: SimOptions,
    output: RunOutput<'_>,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<RunResult, SimError> {
    run_with(plan, options, output, progress, &mut |_| Ok(()))
}

/// [`run`] that also hands every sample to `on_sample` (a recorder); its error ends the run
/// as [`SimError::Sink`].
pub fn run_with(
    plan: ExecutionPlan,
    options: SimOptions,
    output: RunOutput<'_>,
    progress: &mut dyn FnMut(f64, f64),
    on_sample: &mut dyn FnMut(&Sample) -> Result<(), String>,
) -> Result<RunResult, SimError> {
    let mut sim = ClosedLoop::new(plan, options)?;
    let mut csv = match output.dir {
        Some(dir) => {
            create_dir(dir)?;
            Some(CsvRecorder::create(&dir.join("trajectory.csv"))?)
        }
        None => None,
    };
    let t_end = sim.total_ticks() as f64 * sim.options().dt;
    let mut samples = Vec::new();
    if output.keep_samples {
        samples.reserve(sim.total_ticks() as usize);
    }
    let mut wall = 0.0;
    while !sim.finished() {
        let start = Instant::now();
        let sample = *sim.step()?;
        wall += start.elapsed().as_secs_f64();
        if let Some(csv) = csv.as_mut() {
            csv.write(&sample)?;
        }
        on_sample(&sample).map_err(SimError::Sink)?;
        if output.keep_samples {
            samples.push(sample);
        }
        if sim.ticks() % 100 == 0 {
            progress(sim.time(), t_end);
        }
    }
    progress(sim.time(), t_end);
    let summary = sim.summary(wall);
    if let (Some(dir), Some(csv)) = (output.dir, csv) {
        csv.finish()?;
        write_summary(dir, &summary)?;
    }
    Ok(RunResult { summary, samples })
}

/// Creates the output folder `dir` (and its parents).
pub(crate) fn create_dir(dir: &std::path::Path) -> Result<(), SimError> {
    std::fs::create_dir_all(dir).map_err(|source| SimError::Io {
        path: dir.display().to_string(),
        source,
    })
}

/// Writes `summary` as DIR/summary.json.
pub(crate) fn write_summary(dir: &std::path::Path, summary: &Summary) -> Result<(), SimError> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary).expect("the summary serializes");
    std::fs::write(&path, text + "\n").map_err(|source| SimError::Io {
        path: path.display().to_string(),
        source,
    })
}
