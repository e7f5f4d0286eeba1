//! `mcdcm-fmu-package`: builds `MultiContactDcm.fmu`, `ToroPlant.fmu` and the closed loop of
//! the two, `closed_loop.ssp`, from the libraries built beside this program.
//!
//! ```text
//! mcdcm-fmu-package [--out PATH] [--plant-out PATH] [--ssp-out PATH] [--scenario SCENARIO]
//! ```
//!
//! Without an output flag all three are written to `$CARGO_TARGET_DIR/fmu/` (else
//! `target/fmu/` in the workspace): `MultiContactDcm.fmu`, `ToroPlant.fmu` and
//! `closed_loop.ssp` (`closed_loop_<name>.ssp` with `--scenario scenarios/<name>.yaml`). With
//! output flags only the archives named are written: `--out` MultiContactDcm, `--plant-out`
//! ToroPlant, `--ssp-out` the system. `--scenario` (relative to the FMUs' resources/, default
//! `scenarios/step_over.yaml`) is the system's scenario binding for both components, and its
//! plan's duration + 1 s the SSD's stopTime.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use MultiContactDcm::package::{entries, experiment_of, system_entries};
use MultiContactDcm::variables::DEFAULT_SCENARIO;
use mcdcm_fmi2::archive::write_zip;

const USAGE: &str = "usage: mcdcm-fmu-package [--out PATH] [--plant-out PATH] [--ssp-out PATH] [--scenario SCENARIO]";

#[derive(Default)]
struct Args {
    controller: Option<PathBuf>,
    plant: Option<PathBuf>,
    ssp: Option<PathBuf>,
    scenario: Option<String>,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut a = Args::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        let slot = match flag.as_str() {
            "--out" => &mut a.controller,
            "--plant-out" => &mut a.plant,
            "--ssp-out" => &mut a.ssp,
            "--scenario" => {
                a.scenario = Some(value.clone());
                continue;
            }
            _ => return Err(format!("unknown argument '{flag}'\n{USAGE}")),
        };
        *slot = Some(PathBuf::from(value));
    }
    Ok(a)
}

/// The newer of `lib<name>.so` in `dir/deps` and `dir`: cargo leaves a library in deps/ and
/// copies it up a folder only when the library itself is the target of the command.
fn library(dir: &Path, name: &str) -> PathBuf {
    let file = format!("lib{name}.so");
    [dir.join("deps"), dir.to_path_buf()]
        .into_iter()
        .map(|d| d.join(&file))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
        .unwrap_or_else(|| dir.join(&file))
}

fn run() -> Result<(), String> {
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    // Canonical, so the paths printed read `/…/target/fmu/…`, not `/…/fmu/../target/fmu/…`.
    let workspace = workspace.canonicalize().unwrap_or(workspace);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut a = parse(&args)?;
    let scenario = a
        .scenario
        .clone()
        .unwrap_or_else(|| DEFAULT_SCENARIO.to_string());
    if a.controller.is_none() && a.plant.is_none() && a.ssp.is_none() {
        let dir = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace.join("target"))
            .join("fmu");
        let ssp = match Path::new(&scenario).file_stem() {
            Some(stem) if scenario != DEFAULT_SCENARIO => {
                format!("closed_loop_{}.ssp", stem.to_string_lossy())
            }
            _ => "closed_loop.ssp".to_string(),
        };
        a.controller = Some(dir.join("MultiContactDcm.fmu"));
        a.plant = Some(dir.join("ToroPlant.fmu"));
        a.ssp = Some(dir.join(ssp));
    }
    let exe = std::env::current_exe().map_err(|e| format!("own path: {e}"))?;
    let dir = exe.parent().ok_or("the program has no folder")?;
    let (experiment, plan_line) = experiment_of(&workspace, DEFAULT_SCENARIO)?;
    eprintln!("{plan_line}");
    let controller = entries(&library(dir, "MultiContactDcm"), &workspace, &experiment)?;
    let plant = mcdcm_toro_plant::package::entries(
        &library(dir, "ToroPlant"),
        &workspace,
        experiment.stop_time,
    )?;
    let mut written = Vec::new();
    if let Some(out) = &a.controller {
        let files = write_zip(out, &controller)?;
        written.push((out.clone(), files.len()));
    }
    if let Some(out) = &a.plant {
        let files = write_zip(out, &plant)?;
        written.push((out.clone(), files.len()));
    }
    if let Some(out) = &a.ssp {
        let system = if scenario == DEFAULT_SCENARIO {
            experiment
        } else {
            let (e, line) = experiment_of(&workspace, &scenario)?;
            eprintln!("{line}");
            e
        };
        let files = write_zip(
            out,
            &system_entries(&controller, &plant, &scenario, &system)?,
        )?;
        written.push((out.clone(), files.len()));
        eprintln!(
            "system: scenario {scenario}, DefaultExperiment stopTime {:?} s",
            system.stop_time
        );
    }
    for (out, n) in written {
        let out = out.canonicalize().unwrap_or(out);
        eprintln!(
            "wrote {} ({n} files; DefaultExperiment stopTime {:?} s, stepSize {:?} s)",
            out.display(),
            experiment.stop_time,
            experiment.step_size
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
