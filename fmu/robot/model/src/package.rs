//! The entries of a RobotDcm FMU for one robot: modelDescription.xml, the library, and under
//! resources/ the repository's `scenarios/` and `scripts/`, `robot.txt` naming the robot, and
//! the description's URDF when it is a `package://` path (under `robot-data/`, so the FMU
//! carries everything it loads; the URDF's meshes are not needed and not packed).

use std::path::Path;

use mcdcm_fmi2::archive::{Entry, collect, fmu_entries};
use mcdcm_fmi2::xml::DefaultExperiment;

use crate::instance::{Params, plan_total};
use crate::model_description::{MODEL_IDENTIFIER, model_description};
use crate::robot::{ROBOT_DATA, ROBOT_FILE, RobotInfo, robot_file};
use crate::variables::DEFAULT_CONTROL_PERIOD;

/// The default experiment of `robot`'s FMU: its default scenario (relative to `workspace`,
/// which has the resources' layout) planned, from 0 to the plan's end + 1 s, in control
/// periods.
pub fn experiment_of(robot: &RobotInfo, workspace: &Path) -> Result<DefaultExperiment, String> {
    let total = plan_total(robot, &Params::defaults(robot), workspace)?;
    Ok(DefaultExperiment {
        start_time: 0.0,
        stop_time: ((total + 1.0) * 1e3).ceil() / 1e3,
        step_size: DEFAULT_CONTROL_PERIOD,
    })
}

/// The archive's entries for the built library `library`, the workspace root `workspace` and
/// `robot` (loaded from `workspace`).
pub fn entries(
    library: &Path,
    workspace: &Path,
    robot: &RobotInfo,
    experiment: &DefaultExperiment,
) -> Result<Vec<Entry>, String> {
    let mut resources = Vec::new();
    for dir in ["scenarios", "scripts"] {
        collect(
            &workspace.join(dir),
            &format!("resources/{dir}"),
            &mut resources,
        )
        .map_err(|e| format!("{}: {e}", workspace.join(dir).display()))?;
    }
    resources.push(Entry::Bytes(
        format!("resources/{ROBOT_FILE}"),
        robot_file(&robot.description, &robot.scenario).into_bytes(),
    ));
    let r = &robot.robot;
    match r.urdf_source.strip_prefix("package://") {
        Some(rest) => resources.push(Entry::File(
            format!("resources/{ROBOT_DATA}/{rest}"),
            r.urdf.clone(),
        )),
        None => {
            let packed = ["scenarios", "scripts"]
                .iter()
                .any(|d| r.urdf.starts_with(workspace.join(d)));
            if !packed {
                return Err(format!(
                    "{}: the URDF {} is neither a package:// path nor under scenarios/ or scripts/, so the FMU would not carry it",
                    r.description.display(),
                    r.urdf.display()
                ));
            }
        }
    }
    Ok(fmu_entries(
        &model_description(robot, experiment),
        MODEL_IDENTIFIER,
        library,
        resources,
    ))
}
