//! Reading the robot description (`scenarios/robots/*.yaml`).

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;

use crate::error::ConfigError;
use crate::limb::{Limb, LimbParams};
use crate::model::RobotModel;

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
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError::io(path, &e))?;
    parse_robot(&text, path)
}

/// Parses a robot description from `text`; `path` names it in errors.
pub fn parse_robot(text: &str, path: &Path) -> Result<RobotModel, ConfigError> {
    let file: RobotFile = serde_yaml::from_str(text).map_err(|e| ConfigError::yaml(path, &e))?;
    let bad = |field: &str, message: String| ConfigError::invalid(path, field, message);
    for (field, v) in [
        ("mass", file.mass),
        ("gravity", file.gravity),
        ("dz_vrp", file.dz_vrp),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(field, format!("must be a positive number, got {v}")));
        }
    }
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
    let finite = |field: &str, values: &[f64]| -> Result<(), ConfigError> {
        match values.iter().find(|v| !v.is_finite()) {
            Some(v) => Err(bad(
                &format!("{at}.{field}"),
                format!("must be finite, got {v}"),
            )),
            None => Ok(()),
        }
    };
    finite("joint_offset", &l.joint_offset)?;
    finite("q_min", &[l.q_min.alpha_deg, l.q_min.beta_deg, l.q_min.d])?;
    finite("q_max", &[l.q_max.alpha_deg, l.q_max.beta_deg, l.q_max.d])?;
    finite("v_max", &l.v_max)?;
    finite("mu", &[l.mu, l.fz_min, l.fz_max, l.tau_z_max])?;
    finite("cop_min", &l.cop_min)?;
    finite("cop_max", &l.cop_max)?;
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
    if l.q_min.d < 0.0 {
        return Err(bad(
            &format!("{at}.q_min.d"),
            "limb length must be ≥ 0 m".into(),
        ));
    }
    if l.v_max.iter().any(|&v| v <= 0.0) {
        return Err(bad(&format!("{at}.v_max"), "speeds must be > 0 m/s".into()));
    }
    if l.mu <= 0.0 {
        return Err(bad(
            &format!("{at}.mu"),
            format!("must be > 0, got {}", l.mu),
        ));
    }
    if l.fz_min <= 0.0 {
        return Err(bad(
            &format!("{at}.fz_min"),
            "must be > 0 N (contacts are unilateral)".into(),
        ));
    }
    if l.fz_max < l.fz_min {
        return Err(bad(&format!("{at}.fz_max"), "must be ≥ fz_min".into()));
    }
    if l.tau_z_max < 0.0 {
        return Err(bad(&format!("{at}.tau_z_max"), "must be ≥ 0 N·m".into()));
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
