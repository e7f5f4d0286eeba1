//! The robot of a RobotDcm FMU, from its resources/: `robot.txt` names the description (a
//! robot description YAML, `docs/urdf-robots.md`) and the default scenario, both relative to
//! resources/:
//!
//! ```text
//! description: scenarios/robots/g1.yaml
//! scenario: scenarios/g1/step_over.yaml
//! ```
//!
//! The description's URDF is searched next to it, then under resources/robot-data/ (where the
//! packager puts a `package://` URDF), then in `MCDCM_ROBOT_PATH`.

use std::path::{Path, PathBuf};

pub use mcdcm_urdf::search_roots;
use mcdcm_urdf::{Motion, UrdfRobot};

use crate::model_description::write;
use crate::variables::{Layout, Var, build};

/// The file in resources/ that names the robot.
pub const ROBOT_FILE: &str = "robot.txt";
/// The folder in resources/ that is a search root for the description's URDF.
pub const ROBOT_DATA: &str = "robot-data";

/// A robot and the interface of its FMU.
#[derive(Debug, Clone)]
pub struct RobotInfo {
    /// The robot (description, URDF tree, end effectors).
    pub robot: UrdfRobot,
    /// Its joints in tree order: URDF name and motion.
    pub joints: Vec<(String, Motion)>,
    /// The description, relative to resources/ (as `robot.txt` names it).
    pub description: String,
    /// The default scenario, relative to resources/.
    pub scenario: String,
    /// The variable table.
    pub table: Vec<Var>,
    /// The layout of its Real inputs and outputs.
    pub layout: Layout,
    /// The GUID of its modelDescription.
    pub guid: String,
}

/// `robot.txt`'s text for a description and a default scenario (paths relative to
/// resources/).
pub fn robot_file(description: &str, scenario: &str) -> String {
    format!("description: {description}\nscenario: {scenario}\n")
}

fn parse_robot_file(path: &Path, text: &str) -> Result<(String, String), String> {
    let (mut description, mut scenario) = (None, None);
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let (key, value) = line.split_once(':').ok_or_else(|| {
            format!(
                "{}:{}: expected 'key: value', got {line:?}",
                path.display(),
                i + 1
            )
        })?;
        let slot = match key.trim() {
            "description" => &mut description,
            "scenario" => &mut scenario,
            other => {
                return Err(format!(
                    "{}:{}: unknown key '{other}' (expected description, scenario)",
                    path.display(),
                    i + 1
                ));
            }
        };
        *slot = Some(value.trim().to_string());
    }
    match (description, scenario) {
        (Some(d), Some(s)) => Ok((d, s)),
        (None, _) => Err(format!("{}: no 'description:' line", path.display())),
        (_, None) => Err(format!("{}: no 'scenario:' line", path.display())),
    }
}

/// The robot an FMU's resources/ name ([`ROBOT_FILE`]).
pub fn from_resources(resources: &Path) -> Result<RobotInfo, String> {
    let file = resources.join(ROBOT_FILE);
    let text = std::fs::read_to_string(&file).map_err(|e| {
        format!(
            "{}: {e} (a RobotDcm FMU names its robot there)",
            file.display()
        )
    })?;
    let (description, scenario) = parse_robot_file(&file, &text)?;
    let roots = mcdcm_urdf::search_roots(&[resources.join(ROBOT_DATA)]);
    load(resources, &description, &scenario, &roots)
}

/// The robot of the description `root`/`description` (its URDF searched in `roots`), with the
/// default scenario `scenario`.
pub fn load(
    root: &Path,
    description: &str,
    scenario: &str,
    roots: &[PathBuf],
) -> Result<RobotInfo, String> {
    let path = root.join(description);
    let robot = mcdcm_urdf::load_urdf_robot(&path, roots).map_err(|e| e.to_string())?;
    let joints: Vec<(String, Motion)> = robot
        .tree
        .bodies
        .iter()
        .filter_map(|b| b.joint.as_ref().map(|j| (j.name.clone(), j.motion)))
        .collect();
    let table = build(&robot.name, &joints, scenario)?;
    let layout = Layout {
        joints: joints.len(),
    };
    let mut info = RobotInfo {
        robot,
        joints,
        description: description.to_string(),
        scenario: scenario.to_string(),
        table,
        layout,
        guid: String::new(),
    };
    info.guid = mcdcm_fmi2::xml::guid_of(&write(&info, "", None));
    Ok(info)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_file_is_read_back_and_errors_name_the_line() {
        let p = Path::new("robot.txt");
        let text = robot_file("scenarios/robots/g1.yaml", "scenarios/g1/step_over.yaml");
        assert_eq!(
            parse_robot_file(p, &text).unwrap(),
            (
                "scenarios/robots/g1.yaml".to_string(),
                "scenarios/g1/step_over.yaml".to_string()
            )
        );
        let e = parse_robot_file(p, "description: a\nrobot: b\n").unwrap_err();
        assert!(e.contains("robot.txt:2") && e.contains("robot"), "{e}");
        let e = parse_robot_file(p, "description: a\n").unwrap_err();
        assert!(e.contains("scenario"), "{e}");
    }
}
