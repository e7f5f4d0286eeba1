//! The robot description that points at a URDF (`scenarios/robots/<name>.yaml` with a `urdf`
//! key; `docs/urdf-robots.md`): which file, which link floats, the four end effectors with
//! their contact frames and limits, the joints to lock and the nominal posture.
//!
//! **Finding the URDF.** `urdf: package://PKG/PATH` is looked up as `PKG/PATH` under each search
//! root in turn: the `--robot-path` directories, then those of `MCDCM_ROBOT_PATH`
//! (`:`-separated). Any other `urdf` is a path relative to the description file's directory,
//! then tried under the same roots. A miss lists every place tried.
//!
//! **Contact frames.** An end effector's contact frame is given in its link's frame; its z axis
//! is the normal of the surface the limb presses on, pointing into the limb (up for a foot
//! standing flat), its x axis forward; `cop_min`/`cop_max` bound the sole or palm in its x, y.
//!
//! Units: m, kg, N, N·m, rad; degrees in the fields whose names end in `_deg`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcdcm_robot::{
    COP_RANGE, ConfigError, FORCE_RANGE, GRAVITY_RANGE, MU_RANGE, Range, SPEED_RANGE, TORQUE_RANGE,
    check_range, parse_yaml, read_config_text,
};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::error::UrdfError;
use crate::read::read_urdf;
use crate::tree::{Motion, Tree};

/// The limbs a description names, in this order.
pub const END_EFFECTORS: [&str; 4] = ["foot_r", "foot_l", "hand_r", "hand_l"];

/// Range of each coordinate of a contact frame's `xyz` (m).
pub const FRAME_OFFSET_RANGE: Range = Range::new(-10.0, 10.0, "m");
/// Range of each angle of `rpy_deg`, of `nominal_posture_deg` and `locked_joints_deg` (°).
pub const ANGLE_RANGE_DEG: Range = Range::new(-360.0, 360.0, "°");
/// Range of the SI values of `nominal_posture` and `locked_joints` (rad or m).
pub const JOINT_VALUE_RANGE: Range = Range::new(-100.0, 100.0, "rad or m");

/// Name of the environment variable with more URDF search roots (`:`-separated).
pub const ROBOT_PATH_ENV: &str = "MCDCM_ROBOT_PATH";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DescriptionFile {
    name: String,
    urdf: String,
    base_link: String,
    #[serde(default)]
    body_frame: Option<FrameFile>,
    #[serde(default = "default_gravity")]
    gravity: f64,
    end_effectors: BTreeMap<String, EndEffectorFile>,
    #[serde(default)]
    locked_joints: BTreeMap<String, f64>,
    #[serde(default)]
    locked_joints_deg: BTreeMap<String, f64>,
    #[serde(default)]
    nominal_posture: BTreeMap<String, f64>,
    #[serde(default)]
    nominal_posture_deg: BTreeMap<String, f64>,
}

fn default_gravity() -> f64 {
    9.81
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameFile {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy_deg: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EndEffectorFile {
    link: String,
    contact_frame: FrameFile,
    mu: f64,
    fz_min: f64,
    fz_max: f64,
    tau_z_max: f64,
    cop_min: [f64; 2],
    cop_max: [f64; 2],
    #[serde(default)]
    v_max_cap: Option<[f64; 3]>,
    #[serde(default)]
    root_joint: Option<String>,
}

/// An end effector: the link, its contact frame and the limits of its contact.
#[derive(Debug, Clone, PartialEq)]
pub struct EndEffector {
    /// `foot_r`, `foot_l`, `hand_r` or `hand_l`.
    pub limb: &'static str,
    /// The URDF link it is part of.
    pub link: String,
    /// The contact frame in the link frame.
    pub contact_frame: Isometry3<f64>,
    /// The tree body the link belongs to.
    pub body: usize,
    /// The contact frame in that body's frame.
    pub placement: Isometry3<f64>,
    /// Friction coefficient.
    pub mu: f64,
    /// Normal force limits (N).
    pub fz_min: f64,
    /// Largest normal force (N).
    pub fz_max: f64,
    /// Largest torque about the normal (N·m).
    pub tau_z_max: f64,
    /// Sole or palm rectangle in the contact frame's x, y (m).
    pub cop_min: [f64; 2],
    /// Its other corner (m).
    pub cop_max: [f64; 2],
    /// The largest end-effector speed per axis the planning model may use (m/s), if given;
    /// the derived v_max is what the joints' velocity limits allow, capped by it.
    pub v_max_cap: Option<[f64; 3]>,
    /// The limb's root for the planning model: the origin of this joint of its chain at the
    /// nominal posture (index into the chain; 0, its first own joint, unless the description
    /// names `root_joint`).
    pub root: usize,
    /// The limb's own joints, base side first: those on the path from the base to the link
    /// that no other end effector's path shares (tree joint indices).
    pub chain: Vec<usize>,
}

/// A robot described by a URDF and the description file, loaded and checked.
#[derive(Debug, Clone)]
pub struct UrdfRobot {
    /// `name`.
    pub name: String,
    /// The description file.
    pub description: PathBuf,
    /// The URDF found for it.
    pub urdf: PathBuf,
    /// The description's `urdf` as written (`package://…` or a relative path).
    pub urdf_source: String,
    /// Gravity (m/s², along −z).
    pub gravity: f64,
    /// The rigid-body tree (locked joints merged).
    pub tree: Tree,
    /// The end effectors, in [`END_EFFECTORS`] order.
    pub end_effectors: Vec<EndEffector>,
    /// The nominal posture: one position per tree joint (rad or m; 0 where not given).
    pub nominal: Vec<f64>,
    /// The base pose that puts the planning model's body axes (x forward, y left, z up) on the
    /// world's at the origin: the inverse of the description's `body_frame` (identity when the
    /// base link's own axes are those).
    pub upright: Isometry3<f64>,
}

/// Loading a description failed: in the description file, or in the URDF it names.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescriptionError {
    /// The description file is at fault (file, line/column or field).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The URDF is at fault (file, line, column).
    #[error(transparent)]
    Urdf(#[from] UrdfError),
}

/// The search roots: `extra` first, then `MCDCM_ROBOT_PATH`'s.
pub fn search_roots(extra: &[PathBuf]) -> Vec<PathBuf> {
    let mut roots = extra.to_vec();
    if let Some(v) = std::env::var_os(ROBOT_PATH_ENV) {
        roots.extend(std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()));
    }
    roots
}

/// Where `urdf` (as written in `description`) is, or the places tried.
pub fn locate_urdf(
    urdf: &str,
    description: &Path,
    roots: &[PathBuf],
) -> Result<PathBuf, Vec<PathBuf>> {
    let mut tried = Vec::new();
    let relative = match urdf.strip_prefix("package://") {
        Some(rest) => PathBuf::from(rest),
        None => {
            let p = PathBuf::from(urdf);
            let here = description.parent().unwrap_or(Path::new(".")).join(&p);
            if here.is_file() {
                return Ok(here);
            }
            tried.push(here);
            if p.is_absolute() {
                return Err(tried);
            }
            p
        }
    };
    for root in roots {
        let candidate = root.join(&relative);
        if candidate.is_file() {
            return Ok(candidate);
        }
        tried.push(candidate);
    }
    Err(tried)
}

/// Loads the description at `path`, finds and reads its URDF (search roots `roots`, see
/// [`search_roots`]) and builds the tree. Every error names the file and the line, column or
/// field.
pub fn load_urdf_robot(path: &Path, roots: &[PathBuf]) -> Result<UrdfRobot, DescriptionError> {
    let text = read_config_text(path)?;
    let file: DescriptionFile = parse_yaml(&text, path)?;
    let bad = |field: &str, message: String| ConfigError::invalid(path, field, message);
    check_range(&bad, "gravity", &[file.gravity], GRAVITY_RANGE)?;
    let urdf_path = locate_urdf(&file.urdf, path, roots).map_err(|tried| {
        let list: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
        bad(
            "urdf",
            format!(
                "\"{}\" not found; tried {} (add a root with --robot-path or {ROBOT_PATH_ENV})",
                file.urdf,
                if list.is_empty() {
                    "nothing: no search roots".to_string()
                } else {
                    list.join(", ")
                }
            ),
        )
    })?;
    let urdf = read_urdf(&urdf_path)?;
    let locked: Vec<(String, f64)> = joint_values(
        path,
        (&file.locked_joints, "locked_joints"),
        (&file.locked_joints_deg, "locked_joints_deg"),
    )?
    .into_iter()
    .map(|v| (v.joint, v.value))
    .collect();
    let tree = Tree::new(&urdf, Some(&file.base_link), &locked)?;
    let mut nominal = vec![0.0; tree.joint_count()];
    for v in joint_values(
        path,
        (&file.nominal_posture, "nominal_posture"),
        (&file.nominal_posture_deg, "nominal_posture_deg"),
    )? {
        let (f, name, deg) = (v.field.as_str(), &v.joint, v.degrees);
        {
            let Some(k) = tree
                .bodies
                .iter()
                .position(|b| b.joint.as_ref().is_some_and(|j| &j.name == name))
            else {
                return Err(bad(f, "is not a movable, unlocked joint of the URDF".into()).into());
            };
            let j = tree.bodies[k].joint.as_ref().expect("found by its joint");
            if deg && j.motion == Motion::Prismatic {
                return Err(bad(
                    f,
                    "is prismatic: give it in metres in nominal_posture".into(),
                )
                .into());
            }
            let value = v.value;
            if !(j.lower..=j.upper).contains(&value) {
                return Err(bad(
                    f,
                    format!(
                        "{value} is outside the joint's limits [{}, {}]",
                        j.lower, j.upper
                    ),
                )
                .into());
            }
            nominal[k - 1] = value;
        }
    }
    for (k, b) in tree.bodies.iter().enumerate().skip(1) {
        let j = b
            .joint
            .as_ref()
            .expect("every body but the base has a joint");
        if !(j.lower..=j.upper).contains(&nominal[k - 1]) {
            return Err(bad(
                "nominal_posture",
                format!(
                    "joint \"{}\" is not given and 0 is outside its limits [{}, {}]",
                    j.name, j.lower, j.upper
                ),
            )
            .into());
        }
    }
    for name in file.end_effectors.keys() {
        if !END_EFFECTORS.contains(&name.as_str()) {
            return Err(bad(
                &format!("end_effectors.{name}"),
                format!("is not one of {}", END_EFFECTORS.join(", ")),
            )
            .into());
        }
    }
    let mut end_effectors = Vec::new();
    for limb in END_EFFECTORS {
        let Some(e) = file.end_effectors.get(limb) else {
            return Err(bad(
                &format!("end_effectors.{limb}"),
                "is missing: a description names all four end effectors".into(),
            )
            .into());
        };
        let f = |k: &str| format!("end_effectors.{limb}.{k}");
        check_range(
            &bad,
            &f("contact_frame.xyz"),
            &e.contact_frame.xyz,
            FRAME_OFFSET_RANGE,
        )?;
        check_range(
            &bad,
            &f("contact_frame.rpy_deg"),
            &e.contact_frame.rpy_deg,
            ANGLE_RANGE_DEG,
        )?;
        check_range(&bad, &f("mu"), &[e.mu], MU_RANGE)?;
        check_range(&bad, &f("fz_min"), &[e.fz_min], FORCE_RANGE)?;
        check_range(&bad, &f("fz_max"), &[e.fz_max], FORCE_RANGE)?;
        check_range(&bad, &f("tau_z_max"), &[e.tau_z_max], TORQUE_RANGE)?;
        check_range(&bad, &f("cop_min"), &e.cop_min, COP_RANGE)?;
        check_range(&bad, &f("cop_max"), &e.cop_max, COP_RANGE)?;
        if let Some(cap) = &e.v_max_cap {
            check_range(&bad, &f("v_max_cap"), cap, SPEED_RANGE)?;
        }
        if e.fz_min > e.fz_max {
            return Err(bad(
                &f("fz_min"),
                format!("{} N exceeds fz_max {} N", e.fz_min, e.fz_max),
            )
            .into());
        }
        if e.cop_min[0] >= e.cop_max[0] || e.cop_min[1] >= e.cop_max[1] {
            return Err(bad(&f("cop_min"), "must be below cop_max in x and in y".into()).into());
        }
        let Some(frame) = tree.frames.iter().find(|fr| fr.link == e.link) else {
            return Err(bad(
                &f("link"),
                format!(
                    "\"{}\" is not a link at or below the base \"{}\" of {}",
                    e.link,
                    file.base_link,
                    urdf_path.display()
                ),
            )
            .into());
        };
        let [r, p, y] = e.contact_frame.rpy_deg.map(f64::to_radians);
        let contact_frame = Isometry3::from_parts(
            Translation3::from(Vector3::from(e.contact_frame.xyz)),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(r, p, y)),
        );
        end_effectors.push(EndEffector {
            limb,
            link: e.link.clone(),
            contact_frame,
            body: frame.body,
            placement: frame.placement * contact_frame,
            mu: e.mu,
            fz_min: e.fz_min,
            fz_max: e.fz_max,
            tau_z_max: e.tau_z_max,
            cop_min: e.cop_min,
            cop_max: e.cop_max,
            v_max_cap: e.v_max_cap,
            root: 0,
            chain: Vec::new(),
        });
    }
    // A limb's chain: the joints from the base to its link that no other limb's path shares
    // (a waist or torso joint above both arms is posture-controlled, not part of either).
    let paths: Vec<Vec<usize>> = end_effectors
        .iter()
        .map(|e| {
            let mut path = Vec::new();
            let mut b = e.body;
            while let Some(parent) = tree.bodies[b].parent {
                path.push(b - 1);
                b = parent;
            }
            path.reverse();
            path
        })
        .collect();
    for (i, e) in end_effectors.iter_mut().enumerate() {
        e.chain = paths[i]
            .iter()
            .copied()
            .filter(|j| {
                !paths
                    .iter()
                    .enumerate()
                    .any(|(k, p)| k != i && p.contains(j))
            })
            .collect();
        if e.chain.is_empty() {
            let other = (0..paths.len())
                .find(|&k| k != i && paths[i].iter().all(|j| paths[k].contains(j)))
                .map_or("another limb", |k| END_EFFECTORS[k]);
            return Err(bad(
                &format!("end_effectors.{}.link", e.limb),
                format!(
                    "\"{}\" has no joint of its own: every joint above it is also {other}'s",
                    e.link
                ),
            )
            .into());
        }
        if let Some(name) = &file.end_effectors[e.limb].root_joint {
            let Some(k) = e.chain.iter().position(|&j| {
                tree.bodies[j + 1]
                    .joint
                    .as_ref()
                    .is_some_and(|t| &t.name == name)
            }) else {
                return Err(bad(
                    &format!("end_effectors.{}.root_joint", e.limb),
                    format!("\"{name}\" is not one of the limb's own joints"),
                )
                .into());
            };
            e.root = k;
        }
    }
    let upright = match &file.body_frame {
        None => Isometry3::identity(),
        Some(f) => {
            check_range(&bad, "body_frame.xyz", &f.xyz, FRAME_OFFSET_RANGE)?;
            check_range(&bad, "body_frame.rpy_deg", &f.rpy_deg, ANGLE_RANGE_DEG)?;
            let [r, p, y] = f.rpy_deg.map(f64::to_radians);
            Isometry3::from_parts(
                Translation3::from(Vector3::from(f.xyz)),
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(r, p, y)),
            )
            .inverse()
        }
    };
    Ok(UrdfRobot {
        name: file.name,
        description: path.to_path_buf(),
        urdf: urdf_path,
        urdf_source: file.urdf.clone(),
        gravity: file.gravity,
        tree,
        end_effectors,
        nominal,
        upright,
    })
}

/// A joint value of a description: where it was given, and its SI value.
struct JointValue {
    /// `map.joint`, for messages.
    field: String,
    joint: String,
    /// rad or m.
    value: f64,
    /// Given in degrees.
    degrees: bool,
}

/// The values of an SI map and its `_deg` twin, range-checked and in SI; a joint in both is
/// refused.
fn joint_values(
    path: &Path,
    si: (&BTreeMap<String, f64>, &str),
    deg: (&BTreeMap<String, f64>, &str),
) -> Result<Vec<JointValue>, ConfigError> {
    let bad = |field: &str, message: String| ConfigError::invalid(path, field, message);
    let mut out: Vec<JointValue> = Vec::new();
    for ((map, field), degrees) in [(si, false), (deg, true)] {
        for (name, v) in map {
            let f = format!("{field}.{name}");
            let range = if degrees {
                ANGLE_RANGE_DEG
            } else {
                JOINT_VALUE_RANGE
            };
            check_range(&bad, &f, &[*v], range)?;
            if out.iter().any(|o| &o.joint == name) {
                return Err(bad(
                    &f,
                    format!("is given twice (in {} and {})", si.1, deg.1),
                ));
            }
            out.push(JointValue {
                field: f,
                joint: name.clone(),
                value: if degrees { v.to_radians() } else { *v },
                degrees,
            });
        }
    }
    Ok(out)
}
