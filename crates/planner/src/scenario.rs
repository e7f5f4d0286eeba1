//! Scenario files: the robot, the environment, the contacts, the stance sequence with its VRPs
//! and the planner settings. The format is documented in `docs/scenario-format.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcdcm_robot::{
    ConfigError, Contact, Limb, Range, RobotModel, Stance, check_range, load_robot, parse_yaml,
    read_config_text,
};
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

pub use crate::env_spec::EnvSpec;
use crate::overlap::{Warning, overlap_warnings};
use crate::params::{ImproveMode, ImproveOrder, MAX_STARTS, PlannerParams};
use crate::vrp_placement::{place_vrps, support_height};

/// Range of every coordinate of a position: contacts, VRPs, `x0`, `xi_end`, via points,
/// object centres, ground height (m).
pub const POSITION_RANGE: Range = Range::new(-1e3, 1e3, "m");
/// Range of box edge lengths and sphere radii (m).
pub const SIZE_RANGE: Range = Range::new(1e-4, 1e3, "m");
/// Range of each angle of `rpy_deg` (degrees).
pub const RPY_DEG_RANGE: Range = Range::new(-360.0, 360.0, "°");
/// Range of segment durations, `durations` entries and `planner.t_min`, `planner.t_max` (s).
pub const DURATION_RANGE: Range = Range::new(1e-3, 1e3, "s");
/// Range of `planner.dt` (s).
pub const DT_RANGE: Range = Range::new(1e-4, 1.0, "s");
/// Range of `planner.w_div_max`.
pub const W_DIV_MAX_RANGE: Range = Range::new(1e-9, 1e6, "");
/// Range of the `planner.q_diag` weights.
pub const Q_DIAG_RANGE: Range = Range::new(1e-6, 1e9, "");
/// Range of `planner.mutation`.
pub const MUTATION_RANGE: Range = Range::new(1e-6, 10.0, "");
/// Range of `planner.margin` (m).
pub const MARGIN_RANGE: Range = Range::new(0.0, 0.2, "m");
/// Largest `planner.i_max`.
pub const MAX_ITERATIONS: usize = 1_000_000;
/// Largest `planner.candidates`.
pub const MAX_CANDIDATES: usize = 10_000;
/// Most samples one plan may have (its total duration / Δt + 1): the check allocates the
/// states of every sample. With fixed durations the bound applies to their sum; otherwise to
/// the longest plan the search can draw, M · T_max.
pub const MAX_SAMPLES: usize = 1_000_000;

/// An object of the environment, for the plant, the viewer and clearance checks (m).
#[derive(Debug, Clone, PartialEq)]
pub enum EnvObject {
    /// The horizontal ground plane z = `height`.
    Ground {
        /// Height of the plane (m).
        height: f64,
    },
    /// An oriented box (a wall, a table, a step).
    Box {
        /// Name given in the scenario.
        name: String,
        /// Centre (m).
        center: Vector3<f64>,
        /// Edge lengths along the box axes (m).
        size: Vector3<f64>,
        /// Orientation of the box axes.
        rotation: Matrix3<f64>,
    },
    /// A sphere (an obstacle).
    Sphere {
        /// Name given in the scenario.
        name: String,
        /// Centre (m).
        center: Vector3<f64>,
        /// Radius (m).
        radius: f64,
    },
}

/// The path a limb follows between two contacts: from the first, through the via points, to the
/// second, each piece an interpolation (22).
#[derive(Debug, Clone, PartialEq)]
pub struct SwingSpec {
    /// The limb.
    pub limb: Limb,
    /// Name of the contact it leaves.
    pub from: String,
    /// Name of the contact it reaches.
    pub to: String,
    /// Via points in world coordinates (m).
    pub via: Vec<Vector3<f64>>,
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name of the scenario.
    pub name: String,
    /// The file it was read from.
    pub path: PathBuf,
    /// The robot model.
    pub robot: RobotModel,
    /// The robot file it came from.
    pub robot_path: PathBuf,
    /// Planner parameters.
    pub params: PlannerParams,
    /// Seed of the randomized search.
    pub seed: u64,
    /// Environment objects.
    pub environment: Vec<EnvObject>,
    /// The stance sequence σ_1 … σ_N.
    pub stances: Vec<Stance>,
    /// Reference VRP ν_{d,i} of each stance (m): given by the scenario or placed by the planner
    /// ([`crate::vrp_placement`]) when the stance has no `vrp`.
    pub vrps: Vec<Vector3<f64>>,
    /// Whether each stance's VRP was placed automatically (the stance gave none).
    pub vrp_auto: Vec<bool>,
    /// The static margin of each stance's VRP (m, [`crate::vrp_placement`]): the half-width of
    /// the largest square of VRP offsets the stance can hold at rest there; `None` when it
    /// cannot hold the robot at rest with the CoM at that (given) VRP.
    pub static_margins: Vec<Option<f64>>,
    /// Initial CoM x_0 (m).
    pub x0: Vector3<f64>,
    /// Final DCM ξ_{d,T,M} (m).
    pub xi_end: Vector3<f64>,
    /// Via points of the swings that have them.
    pub swings: Vec<SwingSpec>,
    /// Segment durations fixed by hand (M = 2N − 1 of them), if any (s).
    pub fixed_durations: Option<Vec<f64>>,
    /// What looks wrong but is valid, e.g. an environment object over a contact
    /// ([`crate::overlap`]); the CLI prints them.
    pub warnings: Vec<Warning>,
}

impl Scenario {
    /// Number of stances N.
    pub fn stance_count(&self) -> usize {
        self.stances.len()
    }

    /// Number of trajectory segments M = 2N − 1.
    pub fn segment_count(&self) -> usize {
        2 * self.stances.len() - 1
    }

    /// The via points of the swing of `limb` from `from` to `to`, if the scenario gives them.
    pub fn swing_via(&self, limb: Limb, from: &str, to: &str) -> &[Vector3<f64>] {
        self.swings
            .iter()
            .find(|s| s.limb == limb && s.from == from && s.to == to)
            .map(|s| s.via.as_slice())
            .unwrap_or(&[])
    }
}

/// A scenario as written in its file, before validation (the YAML data model of
/// `docs/scenario-format.md`). Scripts build one of these too, so both entry points share
/// [`build_scenario`]'s checks.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Scenario name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Robot file, relative to the scenario's folder.
    pub robot: String,
    /// Search seed.
    #[serde(default)]
    pub seed: u64,
    /// Planner parameter overrides.
    #[serde(default)]
    pub planner: PlannerSpec,
    /// Environment objects.
    #[serde(default)]
    pub environment: Vec<EnvSpec>,
    /// Contacts by name.
    pub contacts: BTreeMap<String, ContactSpec>,
    /// The stance sequence.
    pub stances: Vec<StanceSpec>,
    /// Initial CoM (m).
    #[serde(default)]
    pub x0: Option<[f64; 3]>,
    /// Final DCM (m).
    #[serde(default)]
    pub xi_end: Option<[f64; 3]>,
    /// Via points of swings.
    #[serde(default)]
    pub swings: Vec<SwingEntry>,
    /// Hand-fixed segment durations (s).
    #[serde(default)]
    pub durations: Option<Vec<f64>>,
}

/// Planner parameter overrides; `None` keeps the default (Table I).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    /// Δt (s).
    pub dt: Option<f64>,
    /// T_min (s).
    pub t_min: Option<f64>,
    /// T_max (s).
    pub t_max: Option<f64>,
    /// w_div,max.
    pub w_div_max: Option<f64>,
    /// I_max.
    pub i_max: Option<usize>,
    /// diag(Q).
    pub q_diag: Option<[f64; 6]>,
    /// Candidates per search iteration.
    pub candidates: Option<usize>,
    /// Candidates kept per iteration.
    pub elites: Option<usize>,
    /// Log-normal step of the search.
    pub mutation: Option<f64>,
    /// Whether to run Algorithm 2.
    pub improve: Option<bool>,
    /// Order of Algorithm 2.
    pub improve_order: Option<ImproveOrderSpec>,
    /// One pass of Algorithm 2 (`paper`) or to a fixed point.
    pub improve_mode: Option<ImproveModeSpec>,
    /// Starts of the search, each from its own seed.
    pub starts: Option<usize>,
    /// Robustness margin (m).
    pub margin: Option<f64>,
}

/// Order of Algorithm 2 as written in files.
#[derive(Debug, Deserialize, Serialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub enum ImproveOrderSpec {
    /// j = 1 … M.
    Sequential,
    /// Longest initial duration first.
    LongestFirst,
}

/// Extent of Algorithm 2 as written in files.
#[derive(Debug, Deserialize, Serialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub enum ImproveModeSpec {
    /// One pass, as in the paper.
    Paper,
    /// Rounds until nothing shortens.
    FixedPoint,
}

/// A contact as written in files.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Limb name.
    pub limb: String,
    /// Contact point (m).
    pub position: [f64; 3],
    /// R_c row-major (9 numbers).
    #[serde(default)]
    pub rotation: Option<Vec<f64>>,
    /// Roll, pitch, yaw (degrees), instead of `rotation`.
    #[serde(default)]
    pub rpy_deg: Option<[f64; 3]>,
}

/// A stance as written in files.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StanceSpec {
    /// Contact names.
    pub contacts: Vec<String>,
    /// Reference VRP (m); `None` lets the planner place it ([`crate::vrp_placement`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vrp: Option<[f64; 3]>,
}

/// A swing's via points as written in files.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SwingEntry {
    /// Limb name.
    pub limb: String,
    /// Contact it leaves.
    pub from: String,
    /// Contact it reaches.
    pub to: String,
    /// Via points (m).
    #[serde(default)]
    pub via: Vec<[f64; 3]>,
}

/// Rotation from roll, pitch, yaw in degrees: R = R_z(yaw) R_y(pitch) R_x(roll).
pub fn rotation_from_rpy_deg(rpy_deg: [f64; 3]) -> Matrix3<f64> {
    let [r, p, y] = rpy_deg.map(f64::to_radians);
    Rotation3::from_euler_angles(r, p, y).into_inner()
}

/// Reads and validates a scenario file. Relative paths in it (the robot file) are resolved
/// against the scenario's folder.
pub fn load_scenario(path: &Path) -> Result<Scenario, ConfigError> {
    let text = read_config_text(path)?;
    parse_scenario(&text, path)
}

/// Parses and validates a scenario from `text`; `path` names it in errors and anchors
/// relative paths.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario, ConfigError> {
    let spec: ScenarioSpec = parse_yaml(text, path)?;
    build_scenario(spec, path)
}

/// Validates a scenario given as data; `path` names it in errors, and relative paths in it
/// (the robot file) are resolved against `path`'s folder. Stances without a `vrp` get one
/// placed here ([`crate::vrp_placement`]), so everything downstream sees every VRP.
pub fn build_scenario(file: ScenarioSpec, path: &Path) -> Result<Scenario, ConfigError> {
    build_scenario_with(file, path, &mut |_| Ok(()))
}

/// [`build_scenario`] with `adjust_robot` applied to the robot model right after its file is
/// read, before anything uses it (scripts override robot parameters this way, so VRPs are
/// placed for the robot the plan uses).
pub fn build_scenario_with(
    file: ScenarioSpec,
    path: &Path,
    adjust_robot: &mut dyn FnMut(&mut RobotModel) -> Result<(), ConfigError>,
) -> Result<Scenario, ConfigError> {
    let bad = |field: &str, message: String| ConfigError::invalid(path, field, message);
    let _ = &file.description;

    let base = path.parent().unwrap_or(Path::new("."));
    let robot_path = base.join(&file.robot);
    let mut robot = load_robot(&robot_path)?;
    adjust_robot(&mut robot)?;

    let params = planner_params(&file.planner, &bad)?;

    let mut environment = Vec::with_capacity(file.environment.len());
    for (i, e) in file.environment.iter().enumerate() {
        let at = format!("environment[{i}]");
        environment.push(match e {
            EnvSpec::Ground { height } => {
                check_range(&bad, &format!("{at}.height"), &[*height], POSITION_RANGE)?;
                EnvObject::Ground { height: *height }
            }
            EnvSpec::Box {
                name,
                center,
                size,
                rpy_deg,
            } => {
                check_range(&bad, &format!("{at}.center"), center, POSITION_RANGE)?;
                check_range(&bad, &format!("{at}.size"), size, SIZE_RANGE)?;
                check_range(&bad, &format!("{at}.rpy_deg"), rpy_deg, RPY_DEG_RANGE)?;
                EnvObject::Box {
                    name: name.clone(),
                    center: Vector3::from(*center),
                    size: Vector3::from(*size),
                    rotation: rotation_from_rpy_deg(*rpy_deg),
                }
            }
            EnvSpec::Sphere {
                name,
                center,
                radius,
            } => {
                check_range(&bad, &format!("{at}.center"), center, POSITION_RANGE)?;
                check_range(&bad, &format!("{at}.radius"), &[*radius], SIZE_RANGE)?;
                EnvObject::Sphere {
                    name: name.clone(),
                    center: Vector3::from(*center),
                    radius: *radius,
                }
            }
        });
    }

    let mut contacts: BTreeMap<&str, Contact> = BTreeMap::new();
    for (name, c) in &file.contacts {
        let at = format!("contacts.{name}");
        let limb = Limb::from_name(&c.limb).ok_or_else(|| {
            bad(
                &format!("{at}.limb"),
                format!(
                    "unknown limb '{}' (expected foot_r, foot_l, hand_r or hand_l)",
                    c.limb
                ),
            )
        })?;
        check_range(&bad, &format!("{at}.position"), &c.position, POSITION_RANGE)?;
        let rotation = match (&c.rotation, &c.rpy_deg) {
            (Some(_), Some(_)) => {
                return Err(bad(&at, "give either rotation or rpy_deg, not both".into()));
            }
            (Some(r), None) => rotation_from_rows(r, &format!("{at}.rotation"), &bad)?,
            (None, Some(rpy)) => {
                check_range(&bad, &format!("{at}.rpy_deg"), rpy, RPY_DEG_RANGE)?;
                rotation_from_rpy_deg(*rpy)
            }
            (None, None) => Matrix3::identity(),
        };
        contacts.insert(
            name,
            Contact {
                name: name.clone(),
                limb,
                position: Vector3::from(c.position),
                rotation,
            },
        );
    }

    if file.stances.is_empty() {
        return Err(bad("stances", "at least one stance is required".into()));
    }
    let mut stances = Vec::with_capacity(file.stances.len());
    let mut vrps = Vec::with_capacity(file.stances.len());
    for (i, s) in file.stances.iter().enumerate() {
        let at = format!("stances[{i}]");
        if s.contacts.is_empty() {
            return Err(bad(
                &format!("{at}.contacts"),
                "a stance needs at least one contact".into(),
            ));
        }
        let mut list: Vec<Contact> = Vec::with_capacity(s.contacts.len());
        for (j, name) in s.contacts.iter().enumerate() {
            let c = contacts.get(name.as_str()).ok_or_else(|| {
                bad(
                    &format!("{at}.contacts[{j}]"),
                    format!("no contact named '{name}'"),
                )
            })?;
            if let Some(other) = list.iter().find(|o| o.limb == c.limb) {
                return Err(bad(
                    &format!("{at}.contacts[{j}]"),
                    format!(
                        "limb {} is already in contact '{}' in this stance",
                        c.limb, other.name
                    ),
                ));
            }
            list.push(c.clone());
        }
        if let Some(v) = &s.vrp {
            check_range(&bad, &format!("{at}.vrp"), v, POSITION_RANGE)?;
        }
        check_reach(&robot, &list, &at, &bad)?;
        stances.push(Stance { contacts: list });
        vrps.push(s.vrp.map(Vector3::from));
    }

    // A limb may change contact only through a stance in which it is free.
    for i in 1..stances.len() {
        for c in &stances[i].contacts {
            if let Some(p) = stances[i - 1].contact_of(c.limb) {
                if p.name != c.name {
                    return Err(bad(
                        &format!("stances[{i}].contacts"),
                        format!(
                            "limb {} jumps from contact '{}' to '{}' between stances[{}] and \
                             stances[{i}] (σ{} → σ{}); insert a stance in which it is free",
                            c.limb,
                            p.name,
                            c.name,
                            i - 1,
                            i,
                            i + 1
                        ),
                    ));
                }
            }
        }
    }

    if let Some(v) = &file.x0 {
        check_range(&bad, "x0", v, POSITION_RANGE)?;
    }
    if let Some(v) = &file.xi_end {
        check_range(&bad, "xi_end", v, POSITION_RANGE)?;
    }

    let mut swings = Vec::with_capacity(file.swings.len());
    for (i, s) in file.swings.iter().enumerate() {
        let at = format!("swings[{i}]");
        let limb = Limb::from_name(&s.limb)
            .ok_or_else(|| bad(&format!("{at}.limb"), format!("unknown limb '{}'", s.limb)))?;
        for (field, name) in [("from", &s.from), ("to", &s.to)] {
            match contacts.get(name.as_str()) {
                None => {
                    return Err(bad(
                        &format!("{at}.{field}"),
                        format!("no contact named '{name}'"),
                    ));
                }
                Some(c) if c.limb != limb => {
                    return Err(bad(
                        &format!("{at}.{field}"),
                        format!("contact '{name}' belongs to {}, not {limb}", c.limb),
                    ));
                }
                Some(_) => {}
            }
        }
        let mut via = Vec::with_capacity(s.via.len());
        for (j, v) in s.via.iter().enumerate() {
            check_range(&bad, &format!("{at}.via[{j}]"), v, POSITION_RANGE)?;
            via.push(Vector3::from(*v));
        }
        swings.push(SwingSpec {
            limb,
            from: s.from.clone(),
            to: s.to.clone(),
            via,
        });
    }

    let m = 2 * stances.len() - 1;
    let fixed_durations = match &file.durations {
        None => None,
        Some(d) => {
            if d.len() != m {
                return Err(bad(
                    "durations",
                    format!(
                        "{} stances need {m} segment durations (2N − 1), got {}",
                        stances.len(),
                        d.len()
                    ),
                ));
            }
            for (j, &t) in d.iter().enumerate() {
                check_range(&bad, &format!("durations[{j}]"), &[t], DURATION_RANGE)?;
            }
            Some(d.clone())
        }
    };
    // The longest plan the planner may check, before anything is allocated for it.
    let (longest, what) = match &fixed_durations {
        Some(d) => (d.iter().sum::<f64>(), "the fixed durations sum to"),
        None => (
            m as f64 * params.t_max,
            "the search may draw plans of M · T_max =",
        ),
    };
    let samples = longest / params.dt + 1.0;
    if samples > MAX_SAMPLES as f64 {
        return Err(bad(
            "planner.dt",
            format!(
                "Δt = {} s is too fine for this plan: {what} {} s, which gives {} samples, \
                 more than the limit of {MAX_SAMPLES} (raise planner.dt{})",
                num(params.dt),
                num(longest),
                samples as u64,
                if fixed_durations.is_some() {
                    " or shorten the durations"
                } else {
                    ", lower planner.t_max or use fewer stances"
                }
            ),
        ));
    }

    let mut used: Vec<(Contact, [f64; 2], [f64; 2])> = Vec::new();
    for c in stances.iter().flat_map(|s| &s.contacts) {
        if !used.iter().any(|(u, _, _)| u.name == c.name) {
            let l = robot.limb(c.limb);
            used.push((c.clone(), l.cop_min, l.cop_max));
        }
    }
    let warnings = overlap_warnings(&used, &environment);

    // VRPs the scenario leaves out are placed where the stance's static margin is largest, the
    // CoM that high above each stance's support as x_0 is above the first one's (Δz_vrp
    // without x0); every VRP gets its static margin.
    let com_height = match file.x0 {
        Some(v) => v[2] - support_height(&stances[0]),
        None => robot.dz_vrp,
    };
    let placed = place_vrps(&robot, &stances, &vrps, com_height).map_err(|(i, e)| {
        let names: Vec<&str> = stances[i]
            .contacts
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        bad(
            &format!("stances[{i}]"),
            format!(
                "σ{} ({}) has no vrp and none can be placed: {e}; give it a vrp",
                i + 1,
                names.join(", ")
            ),
        )
    })?;
    let vrps = placed.vrps;

    // x0 and ξ_T default to the first and last VRP, placed or given.
    let x0 = file.x0.map_or(vrps[0], Vector3::from);
    let xi_end = file.xi_end.map_or(vrps[vrps.len() - 1], Vector3::from);

    Ok(Scenario {
        name: file.name,
        path: path.to_path_buf(),
        robot,
        robot_path,
        params,
        seed: file.seed,
        environment,
        stances,
        vrps,
        vrp_auto: placed.auto,
        static_margins: placed.static_margins,
        x0,
        xi_end,
        swings,
        fixed_durations,
        warnings,
    })
}

/// A number as people read it: plain for moderate magnitudes, in exponent form otherwise.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn finite(
    bad: &dyn Fn(&str, String) -> ConfigError,
    field: &str,
    values: &[f64],
) -> Result<(), ConfigError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(bad(field, format!("must be finite, got {v}"))),
        None => Ok(()),
    }
}

fn rotation_from_rows(
    r: &[f64],
    field: &str,
    bad: &dyn Fn(&str, String) -> ConfigError,
) -> Result<Matrix3<f64>, ConfigError> {
    if r.len() != 9 {
        return Err(bad(
            field,
            format!("needs 9 numbers (row-major 3×3), got {}", r.len()),
        ));
    }
    finite(bad, field, r)?;
    let m = Matrix3::from_row_slice(r);
    let err = (m.transpose() * m - Matrix3::identity()).abs().max();
    if err > 1e-6 {
        return Err(bad(
            field,
            format!("is not orthonormal (|RᵀR − I| = {err:.2e})"),
        ));
    }
    if m.determinant() < 0.0 {
        return Err(bad(
            field,
            "is a reflection (det = −1), not a rotation".into(),
        ));
    }
    Ok(m)
}

fn planner_params(
    p: &PlannerSpec,
    bad: &dyn Fn(&str, String) -> ConfigError,
) -> Result<PlannerParams, ConfigError> {
    let d = PlannerParams::default();
    let out = PlannerParams {
        dt: p.dt.unwrap_or(d.dt),
        t_min: p.t_min.unwrap_or(d.t_min),
        t_max: p.t_max.unwrap_or(d.t_max),
        w_div_max: p.w_div_max.unwrap_or(d.w_div_max),
        i_max: p.i_max.unwrap_or(d.i_max),
        q_diag: p.q_diag.unwrap_or(d.q_diag),
        candidates: p.candidates.unwrap_or(d.candidates),
        elites: p.elites.unwrap_or(d.elites),
        mutation: p.mutation.unwrap_or(d.mutation),
        improve: p.improve.unwrap_or(d.improve),
        improve_order: match p.improve_order {
            None => d.improve_order,
            Some(ImproveOrderSpec::Sequential) => ImproveOrder::Sequential,
            Some(ImproveOrderSpec::LongestFirst) => ImproveOrder::LongestFirst,
        },
        improve_mode: match p.improve_mode {
            None => d.improve_mode,
            Some(ImproveModeSpec::Paper) => ImproveMode::Paper,
            Some(ImproveModeSpec::FixedPoint) => ImproveMode::FixedPoint,
        },
        starts: p.starts.unwrap_or(d.starts),
        margin: p.margin.unwrap_or(d.margin),
    };
    check_range(bad, "planner.dt", &[out.dt], DT_RANGE)?;
    check_range(bad, "planner.t_min", &[out.t_min], DURATION_RANGE)?;
    check_range(bad, "planner.t_max", &[out.t_max], DURATION_RANGE)?;
    check_range(bad, "planner.w_div_max", &[out.w_div_max], W_DIV_MAX_RANGE)?;
    check_range(bad, "planner.mutation", &[out.mutation], MUTATION_RANGE)?;
    check_range(bad, "planner.q_diag", &out.q_diag, Q_DIAG_RANGE)?;
    check_range(bad, "planner.margin", &[out.margin], MARGIN_RANGE)?;
    if out.t_max < out.t_min {
        return Err(bad("planner.t_max", "must be ≥ t_min".into()));
    }
    if !(1..=MAX_STARTS).contains(&out.starts) {
        return Err(bad(
            "planner.starts",
            format!("must be in 1 ..= {MAX_STARTS}, got {}", out.starts),
        ));
    }
    if !(1..=MAX_ITERATIONS).contains(&out.i_max) {
        return Err(bad(
            "planner.i_max",
            format!("must be in 1 ..= {MAX_ITERATIONS}, got {}", out.i_max),
        ));
    }
    if !(1..=MAX_CANDIDATES).contains(&out.candidates) {
        return Err(bad(
            "planner.candidates",
            format!("must be in 1 ..= {MAX_CANDIDATES}, got {}", out.candidates),
        ));
    }
    if out.elites == 0 || out.elites > out.candidates {
        return Err(bad("planner.elites", "must be in 1 ..= candidates".into()));
    }
    Ok(out)
}

/// Rejects stances no CoM position can realise: two contacts farther apart than the two limbs
/// can span, |p_a − p_b| > d_max,a + d_max,b + |Δp_a − Δp_b| (a necessary condition of eq. 23).
fn check_reach(
    robot: &RobotModel,
    contacts: &[Contact],
    at: &str,
    bad: &dyn Fn(&str, String) -> ConfigError,
) -> Result<(), ConfigError> {
    for (a, ca) in contacts.iter().enumerate() {
        for cb in &contacts[a + 1..] {
            let (la, lb) = (robot.limb(ca.limb), robot.limb(cb.limb));
            let span = la.q_max[2] + lb.q_max[2] + (la.joint_offset - lb.joint_offset).norm();
            let dist = (ca.position - cb.position).norm();
            if dist > span {
                return Err(bad(
                    &format!("{at}.contacts"),
                    format!(
                        "the robot cannot reach contacts '{}' ({}) and '{}' ({}) at once: they \
                         are {dist:.3} m apart, the limbs span at most {span:.3} m",
                        ca.name, ca.limb, cb.name, cb.limb
                    ),
                ));
            }
        }
    }
    Ok(())
}
