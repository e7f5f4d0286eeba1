//! The script's `Scenario` value: a [`ScenarioSpec`] under construction, with the script
//! position of every entry so that a validation error points at the line that made it.

use std::collections::BTreeMap;
use std::path::Path;

use mcdcm_planner::scenario::{
    ContactSpec, EnvSpec, ImproveModeSpec, ImproveOrderSpec, PlannerSpec, StanceSpec, SwingEntry,
};
use mcdcm_planner::{Scenario, ScenarioSpec, build_scenario_with};
use mcdcm_robot::{ConfigError, ConfigErrorKind, Limb, RobotModel};
use nalgebra::{Rotation3, Vector3};
use rhai::{Array, Dynamic, EvalAltResult, Map, Position};

use crate::geometry::{Orientation, Vec3, finite, num, rt, type_err};

/// Most entries (contacts, stances, swings, environment objects) one scenario may hold.
pub const MAX_ENTRIES: usize = 10_000;

/// A robot parameter changed by the script, applied after the robot file is read.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotOverride {
    /// `None` for the whole robot (`mass`, `gravity`, `dz_vrp`), else the limb.
    pub limb: Option<Limb>,
    /// The parameter's name.
    pub key: String,
    /// Its value (SI units).
    pub value: f64,
    /// Where the script set it.
    pub at: Position,
}

/// A scenario under construction by a script (the script type `Scenario`).
#[derive(Debug, Clone)]
pub struct ScenarioBuilder {
    /// The data model of a scenario file, as built so far.
    pub spec: ScenarioSpec,
    /// Field prefix of each entry (`stances[3]`, `contacts.foot_l`, ...) and where it was made.
    pub origins: Vec<(String, Position)>,
    /// Robot parameter overrides in the order given.
    pub robot_overrides: Vec<RobotOverride>,
    /// Where `scenario(name)` was called.
    pub created: Position,
    /// Every stance's VRP (m) as the last `plan()` placed them, with the state of the scenario
    /// they belong to (`spec` and `robot_overrides` as debug text), so `vrp(i)` can tell
    /// whether they are still current.
    pub placed: Option<(String, Vec<[f64; 3]>)>,
}

/// Why a built scenario was rejected, with the script position of the entry at fault.
#[derive(Debug, Clone)]
pub struct BuildError {
    /// The message (names the field).
    pub message: String,
    /// The script position of the entry at fault, if known.
    pub at: Position,
}

impl ScenarioBuilder {
    /// An empty scenario named `name`, created at `at`.
    pub fn new(name: &str, at: Position) -> Self {
        ScenarioBuilder {
            spec: ScenarioSpec {
                name: name.to_string(),
                description: None,
                robot: String::new(),
                seed: 0,
                planner: PlannerSpec::default(),
                environment: Vec::new(),
                contacts: BTreeMap::new(),
                stances: Vec::new(),
                x0: None,
                xi_end: None,
                swings: Vec::new(),
                durations: None,
            },
            origins: vec![("name".into(), at)],
            robot_overrides: Vec::new(),
            created: at,
            placed: None,
        }
    }

    /// The debug text of everything that determines the built scenario.
    fn state_key(&self) -> String {
        format!("{:?}{:?}", self.spec, self.robot_overrides)
    }

    /// Records the VRPs of `scenario`, built from this builder's current state.
    pub fn remember_vrps(&mut self, scenario: &Scenario) {
        let vrps = scenario.vrps.iter().map(|v| [v.x, v.y, v.z]).collect();
        self.placed = Some((self.state_key(), vrps));
    }

    /// The VRP of stance `i`: the one it was given, else the one the last `plan()` placed
    /// (while the scenario is unchanged since), else an error saying so.
    pub fn vrp(&self, i: usize) -> Result<[f64; 3], Box<EvalAltResult>> {
        let n = self.spec.stances.len();
        let st = self
            .spec
            .stances
            .get(i)
            .ok_or_else(|| rt(format!("stance index {i} is out of range 0..{n}")))?;
        if let Some(v) = st.vrp {
            return Ok(v);
        }
        match &self.placed {
            Some((key, vrps)) if *key == self.state_key() => vrps
                .get(i)
                .copied()
                .ok_or_else(|| rt(format!("stance index {i} is out of range 0..{n}"))),
            Some(_) => Err(rt(format!(
                "stance {i} has no vrp, and the scenario changed since the last plan() placed                  one: call s.plan() again to place it"
            ))),
            None => Err(rt(format!(
                "stance {i} has no vrp yet: the planner places it when the scenario is planned                  (call s.plan() first, or give the stance a vrp)"
            ))),
        }
    }

    fn note(&mut self, field: String, at: Position) -> Result<(), Box<EvalAltResult>> {
        if self.origins.len() >= 4 * MAX_ENTRIES {
            return Err(rt(format!(
                "the scenario is too large (more than {MAX_ENTRIES} entries of one kind)"
            )));
        }
        self.origins.retain(|(f, _)| f != &field);
        self.origins.push((field, at));
        Ok(())
    }

    /// The limb of contact `name`, or an error naming the known contacts.
    pub fn contact(&self, name: &str) -> Result<&ContactSpec, Box<EvalAltResult>> {
        self.spec.contacts.get(name).ok_or_else(|| {
            let known: Vec<&str> = self.spec.contacts.keys().map(String::as_str).collect();
            rt(format!(
                "no contact named '{name}' (defined so far: {})",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            ))
        })
    }

    /// Adds a contact; the name must be new.
    pub fn add_contact(
        &mut self,
        at: Position,
        name: &str,
        limb: &str,
        position: Vec3,
        orientation: Option<Orientation>,
    ) -> Result<String, Box<EvalAltResult>> {
        if self.spec.contacts.contains_key(name) {
            return Err(rt(format!("contact '{name}' is already defined")));
        }
        if Limb::from_name(limb).is_none() {
            return Err(rt(format!(
                "unknown limb '{limb}' (expected foot_r, foot_l, hand_r or hand_l)"
            )));
        }
        if self.spec.contacts.len() >= MAX_ENTRIES {
            return Err(rt(format!("more than {MAX_ENTRIES} contacts")));
        }
        let rotation = orientation.map(|o| {
            let m = o.0;
            (0..3)
                .flat_map(|r| (0..3).map(move |c| m[(r, c)]))
                .collect::<Vec<f64>>()
        });
        self.spec.contacts.insert(
            name.to_string(),
            ContactSpec {
                limb: limb.to_string(),
                position: position.0.into(),
                rotation,
                rpy_deg: None,
            },
        );
        self.note(format!("contacts.{name}"), at)?;
        Ok(name.to_string())
    }

    /// Appends a stance with the named contacts and its VRP (m), or none for the planner to
    /// place.
    pub fn add_stance(
        &mut self,
        at: Position,
        names: Vec<String>,
        vrp: Option<Vec3>,
    ) -> Result<(), Box<EvalAltResult>> {
        for n in &names {
            self.contact(n)?;
        }
        if self.spec.stances.len() >= MAX_ENTRIES {
            return Err(rt(format!("more than {MAX_ENTRIES} stances")));
        }
        let i = self.spec.stances.len();
        self.spec.stances.push(StanceSpec {
            contacts: names,
            vrp: vrp.map(|v| v.0.into()),
        });
        self.note(format!("stances[{i}]"), at)
    }

    /// Contacts of the last stance.
    pub fn last_contacts(&self) -> Result<Vec<String>, Box<EvalAltResult>> {
        self.spec
            .stances
            .last()
            .map(|s| s.contacts.clone())
            .ok_or_else(|| rt("there is no stance yet: add one with s.stance([...], vrp) first"))
    }

    /// Appends the last stance without `name`.
    pub fn release(
        &mut self,
        at: Position,
        name: &str,
        vrp: Option<Vec3>,
    ) -> Result<(), Box<EvalAltResult>> {
        let mut c = self.last_contacts()?;
        let before = c.len();
        c.retain(|n| n != name);
        if c.len() == before {
            return Err(rt(format!(
                "the last stance does not hold contact '{name}' (it holds {})",
                c.join(", ")
            )));
        }
        if c.is_empty() {
            return Err(rt(format!(
                "releasing '{name}' would leave a stance without contacts"
            )));
        }
        self.add_stance(at, c, vrp)
    }

    /// Appends the last stance with `name` added.
    pub fn attach(
        &mut self,
        at: Position,
        name: &str,
        vrp: Option<Vec3>,
    ) -> Result<(), Box<EvalAltResult>> {
        let mut c = self.last_contacts()?;
        let limb = self.contact(name)?.limb.clone();
        if let Some(other) = c.iter().find(|n| {
            self.spec
                .contacts
                .get(n.as_str())
                .is_some_and(|o| o.limb == limb)
        }) {
            return Err(rt(format!(
                "limb {limb} already holds contact '{other}' in the last stance; release it first"
            )));
        }
        c.push(name.to_string());
        self.add_stance(at, c, vrp)
    }

    /// Appends the two stances of a step: the last stance without `from` (the swing), then
    /// with `to` in `from`'s place (the order of contacts is kept).
    pub fn step(
        &mut self,
        at: Position,
        from: &str,
        to: &str,
        vrp_swing: Option<Vec3>,
        vrp_after: Option<Vec3>,
    ) -> Result<(), Box<EvalAltResult>> {
        let last = self.last_contacts()?;
        let i = last.iter().position(|n| n == from).ok_or_else(|| {
            rt(format!(
                "the last stance does not hold contact '{from}' (it holds {})",
                last.join(", ")
            ))
        })?;
        let (a, b) = (
            self.contact(from)?.limb.clone(),
            self.contact(to)?.limb.clone(),
        );
        if a != b {
            return Err(rt(format!(
                "a step moves one limb: '{from}' is {a}, '{to}' is {b}"
            )));
        }
        self.release(at, from, vrp_swing)?;
        let mut after = last;
        after[i] = to.to_string();
        self.add_stance(at, after, vrp_after)
    }

    /// Adds the via points of the swing from `from` to `to` (m).
    pub fn add_swing(
        &mut self,
        at: Position,
        from: &str,
        to: &str,
        via: Vec<Vec3>,
    ) -> Result<(), Box<EvalAltResult>> {
        let limb = self.contact(from)?.limb.clone();
        let to_limb = self.contact(to)?.limb.clone();
        if limb != to_limb {
            return Err(rt(format!(
                "a swing joins contacts of one limb: '{from}' is {limb}, '{to}' is {to_limb}"
            )));
        }
        if self.spec.swings.len() >= MAX_ENTRIES {
            return Err(rt(format!("more than {MAX_ENTRIES} swings")));
        }
        let i = self.spec.swings.len();
        self.spec.swings.push(SwingEntry {
            limb,
            from: from.to_string(),
            to: to.to_string(),
            via: via.iter().map(|v| v.0.into()).collect(),
        });
        self.note(format!("swings[{i}]"), at)
    }

    /// Adds an environment object.
    pub fn add_env(&mut self, at: Position, e: EnvSpec) -> Result<(), Box<EvalAltResult>> {
        if self.spec.environment.len() >= MAX_ENTRIES {
            return Err(rt(format!("more than {MAX_ENTRIES} environment objects")));
        }
        let i = self.spec.environment.len();
        self.spec.environment.push(e);
        self.note(format!("environment[{i}]"), at)
    }

    /// Applies planner overrides from a script map (`#{dt: 0.01, improve_order: "longest_first"}`).
    pub fn set_planner(&mut self, at: Position, map: Map) -> Result<(), Box<EvalAltResult>> {
        let p = &mut self.spec.planner;
        for (key, value) in map {
            let key = key.as_str();
            let count = |v: &Dynamic| -> Result<usize, Box<EvalAltResult>> {
                match v.clone().try_cast::<rhai::INT>() {
                    Some(i) if i >= 0 => Ok(i as usize),
                    _ => Err(type_err(
                        &format!("a non-negative integer for planner.{key}"),
                        v.type_name(),
                    )),
                }
            };
            match key {
                "dt" => p.dt = Some(num(&value, "planner.dt")?),
                "t_min" => p.t_min = Some(num(&value, "planner.t_min")?),
                "t_max" => p.t_max = Some(num(&value, "planner.t_max")?),
                "w_div_max" => p.w_div_max = Some(num(&value, "planner.w_div_max")?),
                "mutation" => p.mutation = Some(num(&value, "planner.mutation")?),
                "margin" => p.margin = Some(num(&value, "planner.margin")?),
                "i_max" => p.i_max = Some(count(&value)?),
                "candidates" => p.candidates = Some(count(&value)?),
                "elites" => p.elites = Some(count(&value)?),
                "starts" => p.starts = Some(count(&value)?),
                "improve_mode" => {
                    p.improve_mode = Some(choice(
                        &value,
                        "planner.improve_mode",
                        &[
                            ("paper", ImproveModeSpec::Paper),
                            ("fixed_point", ImproveModeSpec::FixedPoint),
                        ],
                    )?)
                }
                "improve" => {
                    p.improve = Some(
                        value
                            .as_bool()
                            .map_err(|t| type_err("a bool for planner.improve", t))?,
                    )
                }
                "improve_order" => {
                    p.improve_order = Some(choice(
                        &value,
                        "planner.improve_order",
                        &[
                            ("sequential", ImproveOrderSpec::Sequential),
                            ("longest_first", ImproveOrderSpec::LongestFirst),
                        ],
                    )?)
                }
                "q_diag" => {
                    let a = value.clone().try_cast::<Array>().ok_or_else(|| {
                        type_err(
                            "an array of 6 numbers for planner.q_diag",
                            value.type_name(),
                        )
                    })?;
                    if a.len() != 6 {
                        return Err(rt(format!(
                            "planner.q_diag needs 6 numbers, got {}",
                            a.len()
                        )));
                    }
                    let mut q = [0.0; 6];
                    for (k, v) in a.iter().enumerate() {
                        q[k] = num(v, "planner.q_diag")?;
                    }
                    p.q_diag = Some(q);
                }
                other => {
                    return Err(rt(format!(
                        "unknown planner parameter '{other}' (known: dt, t_min, t_max, w_div_max, \
                         i_max, q_diag, candidates, elites, mutation, improve, improve_order, improve_mode, \
                         starts, margin)"
                    )));
                }
            }
        }
        self.note("planner".into(), at)
    }

    /// Records a robot parameter override (checked when the robot file is read).
    pub fn set_robot_param(
        &mut self,
        at: Position,
        limb: Option<&str>,
        key: &str,
        value: f64,
    ) -> Result<(), Box<EvalAltResult>> {
        let limb = match limb {
            None => {
                if !matches!(key, "mass" | "gravity" | "dz_vrp") {
                    return Err(rt(format!(
                        "unknown robot parameter '{key}' (known: mass, gravity, dz_vrp)"
                    )));
                }
                None
            }
            Some(l) => {
                let limb = Limb::from_name(l).ok_or_else(|| {
                    rt(format!(
                        "unknown limb '{l}' (expected foot_r, foot_l, hand_r or hand_l)"
                    ))
                })?;
                if !matches!(
                    key,
                    "mu" | "fz_min" | "fz_max" | "tau_z_max" | "v_max" | "d_min" | "d_max"
                ) {
                    return Err(rt(format!(
                        "unknown limb parameter '{key}' (known: mu, fz_min, fz_max, tau_z_max, \
                         v_max, d_min, d_max)"
                    )));
                }
                Some(limb)
            }
        };
        let value = finite(value, key)?;
        if value <= 0.0 {
            return Err(rt(format!("{key} must be > 0, got {value}")));
        }
        // The robot file's range for the same field (mcdcm_robot).
        if let Some(r) = mcdcm_robot::robot_param_range(key).filter(|r| !r.contains(value)) {
            return Err(rt(format!("{key} must be within {r}, got {value:e}")));
        }
        self.robot_overrides.push(RobotOverride {
            limb,
            key: key.to_string(),
            value,
            at,
        });
        Ok(())
    }

    /// The position of the entry a validation error names (longest matching field prefix).
    pub fn origin_of(&self, field: &str) -> Position {
        self.origins
            .iter()
            .filter(|(f, _)| {
                field == f
                    || (field.starts_with(f.as_str())
                        && matches!(field.as_bytes().get(f.len()), Some(b'.') | Some(b'[')))
            })
            .max_by_key(|(f, _)| f.len())
            .map(|(_, p)| *p)
            .unwrap_or(self.created)
    }

    /// Validates the scenario with [`mcdcm_planner::build_scenario_with`] (the same checks as a
    /// YAML file, VRP placement included), as if it were a file at `path`, with the robot
    /// overrides applied to the robot before anything uses it.
    pub fn build(&self, path: &Path) -> Result<Scenario, BuildError> {
        if self.spec.robot.is_empty() {
            return Err(BuildError {
                message: "the scenario has no robot: call s.robot(\"path/to/robot.yaml\")".into(),
                at: self.created,
            });
        }
        // The overrides apply to the robot before anything uses it (VRP placement included).
        let mut failed: Option<BuildError> = None;
        let mut adjust = |robot: &mut RobotModel| -> Result<(), ConfigError> {
            for o in &self.robot_overrides {
                if let Err(message) = apply_override(robot, o) {
                    let e = ConfigError::invalid(path, "robot", message.clone());
                    failed = Some(BuildError { message, at: o.at });
                    return Err(e);
                }
            }
            Ok(())
        };
        let built = build_scenario_with(self.spec.clone(), path, &mut adjust);
        if let Some(e) = failed {
            return Err(e);
        }
        built.map_err(|e| {
            let at = match &e.kind {
                ConfigErrorKind::Invalid { field, .. } if e.file == path => self.origin_of(field),
                _ => self.origin_of("robot"),
            };
            BuildError {
                message: config_message(&e, path),
                at,
            }
        })
    }
}

/// A validation error's text without the file name when it is the script itself.
fn config_message(e: &ConfigError, path: &Path) -> String {
    match &e.kind {
        ConfigErrorKind::Invalid { field, message } if e.file == path => {
            format!("invalid scenario: {field}: {message}")
        }
        _ => e.to_string(),
    }
}

fn apply_override(robot: &mut RobotModel, o: &RobotOverride) -> Result<(), String> {
    let v = o.value;
    match o.limb {
        None => match o.key.as_str() {
            "mass" => robot.mass = v,
            "gravity" => robot.gravity = v,
            _ => robot.dz_vrp = v,
        },
        Some(limb) => {
            let p = &mut robot.limbs[limb.index()];
            match o.key.as_str() {
                "mu" => p.mu = v,
                "fz_min" => p.fz_min = v,
                "fz_max" => p.fz_max = v,
                "tau_z_max" => p.tau_z_max = v,
                "v_max" => p.v_max = Vector3::repeat(v),
                "d_min" => p.q_min[2] = v,
                _ => p.q_max[2] = v,
            }
            if p.fz_min >= p.fz_max {
                return Err(format!(
                    "{limb}: fz_min = {} N must be below fz_max = {} N",
                    p.fz_min, p.fz_max
                ));
            }
            if p.q_min[2] >= p.q_max[2] {
                return Err(format!(
                    "{limb}: d_min = {} m must be below d_max = {} m",
                    p.q_min[2], p.q_max[2]
                ));
            }
        }
    }
    Ok(())
}

/// Roll, pitch, yaw (degrees) of a rotation, for environment boxes.
pub fn rpy_deg_of(o: &Orientation) -> [f64; 3] {
    let (r, p, y) = Rotation3::from_matrix_unchecked(o.0).euler_angles();
    [r.to_degrees(), p.to_degrees(), y.to_degrees()]
}

/// The option named by the string `value` among `options` (name, value); an error naming
/// `field` and every name otherwise.
fn choice<T: Copy>(
    value: &Dynamic,
    field: &str,
    options: &[(&str, T)],
) -> Result<T, Box<EvalAltResult>> {
    let s = value
        .clone()
        .into_string()
        .map_err(|t| type_err(&format!("a string for {field}"), t))?;
    options
        .iter()
        .find(|(name, _)| *name == s)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            rt(format!(
                "{field}: expected {}, got \"{s}\"",
                names.join(" or ")
            ))
        })
}
