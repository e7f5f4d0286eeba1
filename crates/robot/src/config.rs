//! Reading the robot description (`scenarios/robots/*.yaml`).

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;

use crate::error::ConfigError;
use crate::limb::{Limb, LimbParams};
use crate::model::RobotModel;
use crate::range::{Range, check_range};
use crate::yaml_input::{parse_yaml, read_config_text};

/// Range of `mass` (kg).
pub const MASS_RANGE: Range = Range::new(0.1, 1e4, "kg");
/// Range of `gravity` (m/s²).
pub const GRAVITY_RANGE: Range = Range::new(0.1, 100.0, "m/s²");
/// Range of `dz_vrp` (m); with [`GRAVITY_RANGE`], b = √(Δz_vrp/g) lies in [0.01, 10] s.
pub const DZ_VRP_RANGE: Range = Range::new(0.01, 10.0, "m");
/// Range of each coordinate of `joint_offset` (m).
pub const JOINT_OFFSET_RANGE: Range = Range::new(-10.0, 10.0, "m");
/// Range of the joint angle limits `alpha_deg`, `beta_deg` (degrees).
pub const ANGLE_DEG_RANGE: Range = Range::new(-360.0, 360.0, "°");
/// Range of the prismatic joint limits `d` (m).
pub const LENGTH_RANGE: Range = Range::new(0.0, 10.0, "m");
/// Range of each axis of `v_max` (m/s).
pub const SPEED_RANGE: Range = Range::new(1e-3, 100.0, "m/s");
/// Range of the friction coefficient `mu`.
pub const MU_RANGE: Range = Range::new(1e-3, 10.0, "");
/// Range of the normal force limits `fz_min`, `fz_max` (N).
pub const FORCE_RANGE: Range = Range::new(1e-3, 1e6, "N");
/// Range of `tau_z_max` (N·m).
pub const TORQUE_RANGE: Range = Range::new(0.0, 1e6, "N·m");
/// Range of each coordinate of `cop_min`, `cop_max` (m).
pub const COP_RANGE: Range = Range::new(-10.0, 10.0, "m");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    mass: f64,
    #[serde(default = "default_gravity")]
    gravity: f64,
    dz_vrp: f64,
    limbs: BTreeMap<String, LimbFile>,
}

fn default_gravity() -> f64 {
    9.81
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointRange {
    alpha_deg: f64,
    beta_deg: f64,
    d: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LimbFile {
    joint_offset: [f64; 3],
    q_min: JointRange,
    q_max: JointRange,
    v_max: [f64; 3],
    mu: f64,
    fz_min: f64,
    fz_max: f64,
    tau_z_max: f64,
    cop_min: [f64; 2],
    cop_max: [f64; 2],
}

/// Reads and validates a robot file. Angles in the file are in degrees (keys ending in `_deg`);
/// the model holds radians.
pub fn load_robot(path: &Path) -> Result<RobotModel, ConfigError> {
    let text = read_config_text(path)?;
    parse_robot(&text, path)
}

/// Parses a robot description from `text`; `path` names it in errors.
pub fn parse_robot(text: &str, path: &Path) -> Result<RobotModel, ConfigError> {
    let file: RobotFile = parse_yaml(text, path)?;
    let bad = |field: &str, message: String| ConfigError::invalid(path, field, message);
    check_range(&bad, "mass", &[file.mass], MASS_RANGE)?;
    check_range(&bad, "gravity", &[file.gravity], GRAVITY_RANGE)?;
    check_range(&bad, "dz_vrp", &[file.dz_vrp], DZ_VRP_RANGE)?;
    for name in file.limbs.keys() {
        if Limb::from_name(name).is_none() {
            return Err(bad(
                &format!("limbs.{name}"),
                format!("unknown limb '{name}' (expected foot_r, foot_l, hand_r or hand_l)"),
            ));
        }
    }
    let mut limbs = Vec::with_capacity(4);
    for limb in Limb::ALL {
        let Some(l) = file.limbs.get(limb.name()) else {
            return Err(bad(
                &format!("limbs.{limb}"),
                "missing: all four limbs are required".into(),
            ));
        };
        limbs.push(limb_params(l, &format!("limbs.{limb}"), &bad)?);
    }
    Ok(RobotModel {
        name: file.name,
        mass: file.mass,
        gravity: file.gravity,
        dz_vrp: file.dz_vrp,
        limbs: [limbs[0], limbs[1], limbs[2], limbs[3]],
    })
}

fn limb_params(
    l: &LimbFile,
    at: &str,
    bad: &dyn Fn(&str, String) -> ConfigError,
) -> Result<LimbParams, ConfigError> {
    let field = |f: &str| format!("{at}.{f}");
    check_range(
        bad,
        &field("joint_offset"),
        &l.joint_offset,
        JOINT_OFFSET_RANGE,
    )?;
    for (name, q) in [("q_min", &l.q_min), ("q_max", &l.q_max)] {
        check_range(
            bad,
            &field(&format!("{name}.alpha_deg")),
            &[q.alpha_deg],
            ANGLE_DEG_RANGE,
        )?;
        check_range(
            bad,
            &field(&format!("{name}.beta_deg")),
            &[q.beta_deg],
            ANGLE_DEG_RANGE,
        )?;
        check_range(bad, &field(&format!("{name}.d")), &[q.d], LENGTH_RANGE)?;
    }
    check_range(bad, &field("v_max"), &l.v_max, SPEED_RANGE)?;
    check_range(bad, &field("mu"), &[l.mu], MU_RANGE)?;
    check_range(bad, &field("fz_min"), &[l.fz_min], FORCE_RANGE)?;
    check_range(bad, &field("fz_max"), &[l.fz_max], FORCE_RANGE)?;
    check_range(bad, &field("tau_z_max"), &[l.tau_z_max], TORQUE_RANGE)?;
    check_range(bad, &field("cop_min"), &l.cop_min, COP_RANGE)?;
    check_range(bad, &field("cop_max"), &l.cop_max, COP_RANGE)?;
    let q_min = [
        l.q_min.alpha_deg.to_radians(),
        l.q_min.beta_deg.to_radians(),
        l.q_min.d,
    ];
    let q_max = [
        l.q_max.alpha_deg.to_radians(),
        l.q_max.beta_deg.to_radians(),
        l.q_max.d,
    ];
    for (i, name) in ["alpha_deg", "beta_deg", "d"].into_iter().enumerate() {
        if q_min[i] > q_max[i] {
            return Err(bad(
                &format!("{at}.q_min.{name}"),
                "is greater than q_max".into(),
            ));
        }
    }
    if l.fz_max < l.fz_min {
        return Err(bad(&format!("{at}.fz_max"), "must be ≥ fz_min".into()));
    }
    for i in 0..2 {
        if l.cop_min[i] > l.cop_max[i] {
            return Err(bad(
                &format!("{at}.cop_min"),
                "is greater than cop_max".into(),
            ));
        }
    }
    Ok(LimbParams {
        joint_offset: Vector3::from(l.joint_offset),
        q_min,
        q_max,
        v_max: Vector3::from(l.v_max),
        mu: l.mu,
        fz_min: l.fz_min,
        fz_max: l.fz_max,
        tau_z_max: l.tau_z_max,
        cop_min: l.cop_min,
        cop_max: l.cop_max,
    })
}

/// The range of a robot parameter by the name scripts use to override it (`mass`, `gravity`,
/// `dz_vrp`, and per limb `mu`, `fz_min`, `fz_max`, `tau_z_max`, `v_max`, `d_min`, `d_max`),
/// the same range the robot file's field has; `None` for an unknown name.
pub fn robot_param_range(key: &str) -> Option<Range> {
    Some(match key {
        "mass" => MASS_RANGE,
        "gravity" => GRAVITY_RANGE,
        "dz_vrp" => DZ_VRP_RANGE,
        "mu" => MU_RANGE,
        "fz_min" | "fz_max" => FORCE_RANGE,
        "tau_z_max" => TORQUE_RANGE,
        "v_max" => SPEED_RANGE,
        "d_min" | "d_max" => LENGTH_RANGE,
        _ => return None,
    })
}
