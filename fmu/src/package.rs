//! The `.fmu` archive: modelDescription.xml at the root, the shared library under
//! binaries/linux64/, and the scenario, robot and script files under resources/.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

use crate::model_description::{DefaultExperiment, MODEL_IDENTIFIER, model_description};
use mcdcm_sim::SimOptions;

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

fn collect(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) -> std::io::Result<()> {
    if !dir.is_dir() {
        return Ok(());
    }
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}/{}", e.file_name().to_string_lossy());
        if e.file_type()?.is_dir() {
            collect(&e.path(), &name, out)?;
        } else {
            out.push((name, e.path()));
        }
    }
    Ok(())
}

/// Plans the default scenario (for DefaultExperiment's stop time) and writes the archive.
pub fn package(spec: &PackageSpec) -> Result<PackageReport, String> {
    let scenarios = spec.workspace.join("scenarios");
    let (plan, plan_line) = PlanData::plan(
        DEFAULT_SCENARIO,
        Some(&spec.workspace),
        DEFAULT_SEED,
        "",
        DEFAULT_MARGIN,
    )?;
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: plan.total + SimOptions::default().settle_time,
        step_size: DEFAULT_CONTROL_PERIOD,
    };
    let xml = model_description(&experiment);
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    collect(&scenarios, "resources/scenarios", &mut files).map_err(|e| e.to_string())?;
    collect(
        &spec.workspace.join("scripts"),
        "resources/scripts",
        &mut files,
    )
    .map_err(|e| e.to_string())?;
    if let Some(dir) = spec.output.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = File::create(&spec.output).map_err(|e| format!("{}: {e}", spec.output.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let err = |e: zip::result::ZipError| e.to_string();
    let mut names = Vec::new();
    zip.start_file("modelDescription.xml", opts).map_err(err)?;
    zip.write_all(xml.as_bytes()).map_err(|e| e.to_string())?;
    names.push("modelDescription.xml".to_string());
    let lib =
        std::fs::read(&spec.library).map_err(|e| format!("{}: {e}", spec.library.display()))?;
    let so = format!("binaries/linux64/{MODEL_IDENTIFIER}.so");
    zip.start_file(so.as_str(), opts.unix_permissions(0o755))
        .map_err(err)?;
    zip.write_all(&lib).map_err(|e| e.to_string())?;
    names.push(so);
    for (name, path) in files {
        let data = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        zip.start_file(name.as_str(), opts).map_err(err)?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
        names.push(name);
    }
    zip.finish().map_err(err)?;
    Ok(PackageReport {
        experiment,
        plan_line,
        files: names,
    })
}
