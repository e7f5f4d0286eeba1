//! The archives the packager writes: `MultiContactDcm.fmu` (modelDescription.xml, the shared
//! library under binaries/linux64/, the scenario, robot and script files under resources/),
//! `ToroPlant.fmu` (the same layout, [`mcdcm_toro_plant::package`]) and the closed loop of the
//! two as an SSP ([`crate::ssp`]). The zips are written by [`mcdcm_fmi2::archive`].

use std::path::{Path, PathBuf};

use mcdcm_fmi2::archive::{Entry, model_fmu_entries, write_zip, zip_bytes};
use mcdcm_sim::SimOptions;

use crate::model_description::{DefaultExperiment, MODEL_IDENTIFIER, model_description};
use crate::plan_data::PlanData;
use crate::variables::{DEFAULT_CONTROL_PERIOD, DEFAULT_MARGIN, DEFAULT_SCENARIO, DEFAULT_SEED};

/// What to package.
#[derive(Debug, Clone)]
pub struct PackageSpec {
    /// The built shared library (`libMultiContactDcm.so`).
    pub library: PathBuf,
    /// The workspace root: its `scenarios/` and `scripts/` become resources/.
    pub workspace: PathBuf,
    /// The archive to write.
    pub output: PathBuf,
}

/// What was packaged.
#[derive(Debug, Clone)]
pub struct PackageReport {
    /// The default experiment written: its stop time is the default scenario's plan duration
    /// plus `mcdcm run`'s 1 s of settling (the modelDescription is static, so it is the default
    /// scenario's whatever `scenario` is set to).
    pub experiment: DefaultExperiment,
    /// The planner's log line for the default scenario.
    pub plan_line: String,
    /// Files in the archive.
    pub files: Vec<String>,
}

/// The default experiment of `scenario` (relative to the workspace): from 0 to its plan's
/// duration plus `mcdcm run`'s settling time, rounded to whole default control periods as
/// `mcdcm run` counts its ticks, in steps of that period; and the planner's log line.
pub fn experiment_of(
    workspace: &Path,
    scenario: &str,
) -> Result<(DefaultExperiment, String), String> {
    let (plan, plan_line) =
        PlanData::plan(scenario, Some(workspace), DEFAULT_SEED, "", DEFAULT_MARGIN)?;
    // `mcdcm run`'s tick count (the plan + the settle time, rounded to whole ticks, as the
    // closed loop counts them), as a time: a master that takes whole steps to stopTime then
    // steps exactly as many ticks as `mcdcm run` runs, whatever the plan's duration.
    let ticks = ((plan.total + SimOptions::default().settle_time) / DEFAULT_CONTROL_PERIOD).round();
    Ok((
        DefaultExperiment {
            start_time: 0.0,
            stop_time: ticks * DEFAULT_CONTROL_PERIOD,
            step_size: DEFAULT_CONTROL_PERIOD,
        },
        plan_line,
    ))
}

/// The entries of `MultiContactDcm.fmu` with the default experiment `experiment`.
pub fn entries(
    library: &Path,
    workspace: &Path,
    experiment: &DefaultExperiment,
) -> Result<Vec<Entry>, String> {
    model_fmu_entries(
        &model_description(experiment),
        MODEL_IDENTIFIER,
        library,
        workspace,
        &["scenarios", "scripts"],
    )
}

/// Plans the default scenario (for DefaultExperiment's stop time) and writes the archive.
pub fn package(spec: &PackageSpec) -> Result<PackageReport, String> {
    let (experiment, plan_line) = experiment_of(&spec.workspace, DEFAULT_SCENARIO)?;
    let files = write_zip(
        &spec.output,
        &entries(&spec.library, &spec.workspace, &experiment)?,
    )?;
    Ok(PackageReport {
        experiment,
        plan_line,
        files,
    })
}

/// The closed-loop system: both FMUs' entries (as built from `controller` and `plant`) and
/// the SSD of `scenario`, whose default experiment is `experiment`'s.
pub fn system_entries(
    controller: &[Entry],
    plant: &[Entry],
    scenario: &str,
    experiment: &DefaultExperiment,
) -> Result<Vec<Entry>, String> {
    Ok(vec![
        Entry::Bytes(
            "SystemStructure.ssd".into(),
            crate::ssp::system_structure(scenario, experiment.stop_time).into_bytes(),
        ),
        Entry::Bytes(
            "resources/MultiContactDcm.fmu".into(),
            zip_bytes(controller)?,
        ),
        Entry::Bytes("resources/ToroPlant.fmu".into(), zip_bytes(plant)?),
    ])
}
