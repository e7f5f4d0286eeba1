//! `mcdcm-fmu-package`: builds `MultiContactDcm.fmu`, `ToroPlant.fmu` and the closed loop of
//! the two, `closed_loop.ssp`, from the libraries built beside this program; or, with
//! `--robot`, the `RobotDcm` FMU of one URDF robot.
//!
//! ```text
//! mcdcm-fmu-package [--out PATH] [--plant-out PATH] [--ssp-out PATH] [--scenario SCENARIO]
//! mcdcm-fmu-package --robot DESCRIPTION [--robot-scenario SCENARIO] [--robot-path DIR]… [--robot-out PATH]
//! ```
//!
//! `--robot` (a robot description relative to the workspace, e.g. `scenarios/robots/g1.yaml`)
//! writes `--robot-out` (default `$CARGO_TARGET_DIR/fmu/RobotDcm_<stem>.fmu`) alone: the
//! robot's URDF is found as `mcdcm run --urdf-robot` finds it (`--robot-path`, then
//! `MCDCM_ROBOT_PATH`) and packed; `--robot-scenario` (default `scenarios/<stem>/step_over.yaml`,
//! `<stem>` the description's file stem) is the default of its `scenario` parameter, and its
//! plan's duration + 1 s the DefaultExperiment's stopTime.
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

const USAGE: &str = "usage: mcdcm-fmu-package [--out PATH] [--plant-out PATH] [--ssp-out PATH] [--scenario SCENARIO]\n       mcdcm-fmu-package --robot DESCRIPTION [--robot-scenario SCENARIO] [--robot-path DIR]... [--robot-out PATH]";

#[derive(Default)]
struct Args {
    controller: Option<PathBuf>,
    plant: Option<PathBuf>,
    ssp: Option<PathBuf>,
    scenario: Option<String>,
    robot: Option<String>,
    robot_scenario: Option<String>,
    robot_paths: Vec<PathBuf>,
    robot_out: Option<PathBuf>,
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
            "--robot" => {
                a.robot = Some(value.clone());
                continue;
            }
            "--robot-scenario" => {
                a.robot_scenario = Some(value.clone());
                continue;
            }
            "--robot-path" => {
                a.robot_paths.push(PathBuf::from(value));
                continue;
            }
            "--robot-out" => &mut a.robot_out,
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
    if a.robot.is_some() {
        return package_robot(&a, &workspace);
    }
    if a.robot_scenario.is_some() || !a.robot_paths.is_empty() || a.robot_out.is_some() {
        return Err(format!(
            "--robot-scenario, --robot-path and --robot-out need --robot\n{USAGE}"
        ));
    }
    let scenario = a
        .scenario
        .clone()
        .unwrap_or_else(|| DEFAULT_SCENARIO.to_string());
    if a.controller.is_none() && a.plant.is_none() && a.ssp.is_none() {
        let dir = fmu_dir(&workspace);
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

/// The directory the FMUs go to by default: `$CARGO_TARGET_DIR/fmu`, else `target/fmu`.
fn fmu_dir(workspace: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target"))
        .join("fmu")
}

/// `--robot`: the RobotDcm FMU of one robot description.
fn package_robot(a: &Args, workspace: &Path) -> Result<(), String> {
    let description = a.robot.as_deref().expect("called with --robot");
    let stem = Path::new(description)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "robot".into());
    let scenario = a
        .robot_scenario
        .clone()
        .unwrap_or_else(|| format!("scenarios/{stem}/step_over.yaml"));
    if !workspace.join(&scenario).is_file() {
        return Err(format!(
            "--robot {description}: no scenario {scenario} in the workspace; name one with --robot-scenario\n{USAGE}"
        ));
    }
    let roots = mcdcm_robot_dcm::robot::search_roots(&a.robot_paths);
    let robot = mcdcm_robot_dcm::robot::load(workspace, description, &scenario, &roots)?;
    let experiment = mcdcm_robot_dcm::package::experiment_of(&robot, workspace)?;
    let exe = std::env::current_exe().map_err(|e| format!("own path: {e}"))?;
    let dir = exe.parent().ok_or("the program has no folder")?;
    let entries = mcdcm_robot_dcm::package::entries(
        &library(dir, "RobotDcm"),
        workspace,
        &robot,
        &experiment,
    )?;
    let out = a
        .robot_out
        .clone()
        .unwrap_or_else(|| fmu_dir(workspace).join(format!("RobotDcm_{stem}.fmu")));
    let files = write_zip(&out, &entries)?;
    let out = out.canonicalize().unwrap_or(out);
    eprintln!(
        "wrote {} ({} files; {} with {} joints, scenario {scenario}, DefaultExperiment stopTime {:?} s, stepSize {:?} s)",
        out.display(),
        files.len(),
        robot.robot.name,
        robot.joints.len(),
        experiment.stop_time,
        experiment.step_size
    );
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
