//! The plan file written by `mcdcm plan --json` (documented in `docs/plan-format.md`).
//! All quantities SI: m, s, rad, kg, N, N·m.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Version of the plan format.
pub const PLAN_FORMAT_VERSION: u32 = 1;

/// A whole plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanJson {
    /// Always `"mcdcm-plan"`.
    pub format: String,
    /// [`PLAN_FORMAT_VERSION`].
    pub version: u32,
    /// Scenario name.
    pub scenario: String,
    /// Seed of the randomized search.
    pub seed: u64,
    /// Wrench QP solver used (`clarabel` or `active-set`).
    pub solver: String,
    /// Whether the plan is feasible.
    pub feasible: bool,
    /// The first failure of an infeasible plan.
    pub failure: Option<FailureJson>,
    /// The robot model used.
    pub robot: RobotJson,
    /// The planner parameters used.
    pub planner: PlannerJson,
    /// The stance sequence.
    pub stances: Vec<StanceJson>,
    /// Initial CoM x_0 (m).
    pub x0: [f64; 3],
    /// Final DCM ξ_{d,T} (m).
    pub xi_end: [f64; 3],
    /// DCM time constant b (s).
    pub b: f64,
    /// Trajectory segments (M = 2N − 1).
    pub segments: Vec<SegmentJson>,
    /// Transition times t_{σi→σi+1} (N − 1, s).
    pub transitions: Vec<f64>,
    /// Swings of the limbs between contacts.
    pub swings: Vec<SwingJson>,
    /// Durations found by the randomized search, or fixed by the scenario (s).
    pub initial_durations: Vec<f64>,
    /// Their sum (s).
    pub initial_total: f64,
    /// Total duration of the plan (s).
    pub total: f64,
    /// Wall-clock time of the two planning phases.
    pub timing: TimingJson,
    /// Wrench QPs solved while planning.
    pub qp_count: u64,
    /// Statistics of the search.
    pub search: SearchJson,
    /// One sample per planner Δt from 0 to `total`.
    pub samples: Vec<SampleJson>,
    /// The scenario's environment objects (empty in files written without it).
    #[serde(default)]
    pub environment: Vec<EnvObjectJson>,
    /// The smallest per-sample margin h_k (m), `None` when the margins were not computed.
    #[serde(default)]
    pub min_margin: Option<f64>,
    /// The time of the sample with [`PlanJson::min_margin`] (s).
    #[serde(default)]
    pub min_margin_time: Option<f64>,
}

/// An environment object of the scenario (m; `rotation` row-major, the box axes as columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EnvObjectJson {
    /// The ground plane z = `height`.
    Ground {
        /// Height (m).
        height: f64,
    },
    /// An oriented box.
    Box {
        /// Name.
        name: String,
        /// Centre (m).
        center: [f64; 3],
        /// Edge lengths along the box axes (m).
        size: [f64; 3],
        /// Orientation, row-major.
        rotation: [f64; 9],
    },
    /// A sphere.
    Sphere {
        /// Name.
        name: String,
        /// Centre (m).
        center: [f64; 3],
        /// Radius (m).
        radius: f64,
    },
}

/// Why a plan is infeasible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureJson {
    /// Time of the failure (s).
    pub time: f64,
    /// Index of the stance active then.
    pub stance: usize,
    /// The limb at fault, if any.
    pub limb: Option<String>,
    /// `joint_limit`, `swing_speed`, `wrench` or `transition`.
    pub constraint: String,
    /// The joint, for `joint_limit` (`alpha`, `beta`, `d`).
    pub joint: Option<String>,
    /// The failing value (rad, m, s or |w_div|), where there is one.
    pub value: Option<f64>,
    /// The limit it crosses, where there is one.
    pub limit: Option<f64>,
    /// A sentence for people.
    pub message: String,
}

/// Robot parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotJson {
    /// Name.
    pub name: String,
    /// Total mass (kg).
    pub mass: f64,
    /// Gravitational acceleration (m/s², along −z).
    pub gravity: f64,
    /// Δz_vrp (m).
    pub dz_vrp: f64,
    /// Limbs keyed by name.
    pub limbs: BTreeMap<String, LimbJson>,
}

/// One limb's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimbJson {
    /// Hip or shoulder relative to the CoM (m).
    pub joint_offset: [f64; 3],
    /// Lower limits (rad, rad, m).
    pub q_min: [f64; 3],
    /// Upper limits (rad, rad, m).
    pub q_max: [f64; 3],
    /// Speed limit per axis (m/s).
    pub v_max: [f64; 3],
    /// Friction coefficient.
    pub mu: f64,
    /// Minimum normal force (N).
    pub fz_min: f64,
    /// Maximum normal force (N).
    pub fz_max: f64,
    /// Maximum normal torque (N·m).
    pub tau_z_max: f64,
    /// CoP box lower corner (m).
    pub cop_min: [f64; 2],
    /// CoP box upper corner (m).
    pub cop_max: [f64; 2],
}

/// Planner parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannerJson {
    /// Δt (s).
    pub dt: f64,
    /// T_min (s).
    pub t_min: f64,
    /// T_max (s).
    pub t_max: f64,
    /// w_div,max.
    pub w_div_max: f64,
    /// I_max.
    pub i_max: usize,
    /// diag(Q).
    pub q_diag: [f64; 6],
    /// Candidates per search iteration.
    pub candidates: usize,
    /// Candidates kept per iteration.
    pub elites: usize,
    /// Log-normal step of the search.
    pub mutation: f64,
    /// Whether Algorithm 2 ran.
    pub improve: bool,
    /// Order of Algorithm 2: `sequential` (the paper's) or `longest_first`.
    pub improve_order: String,
    /// `paper` (one pass of Algorithm 2) or `fixed_point`; `paper` in older files.
    #[serde(default = "paper_mode")]
    pub improve_mode: String,
    /// Starts of the search and improvement; 1 in older files.
    #[serde(default = "one")]
    pub starts: usize,
    /// Robustness margin (m): half-width of the square of VRP offsets every sample tolerates
    /// (0 in files written before it).
    #[serde(default)]
    pub margin: f64,
}

/// A stance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StanceJson {
    /// Its contacts.
    pub contacts: Vec<ContactJson>,
    /// Its reference VRP (m).
    pub vrp: [f64; 3],
    /// Whether the planner placed `vrp` (the scenario gave none; false in older files).
    #[serde(default)]
    pub vrp_auto: bool,
    /// The static margin of `vrp` (m): half-width of the largest square of VRP offsets the
    /// stance holds at rest there; null when it cannot hold the robot at rest at `vrp` (and in
    /// older files).
    #[serde(default)]
    pub static_margin: Option<f64>,
}

/// A contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactJson {
    /// Name in the scenario.
    pub name: String,
    /// Limb name.
    pub limb: String,
    /// Contact point (m).
    pub position: [f64; 3],
    /// R_c, 9 numbers row-major; its third column is the surface normal.
    pub rotation: [f64; 9],
}

/// A trajectory segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentJson {
    /// Duration T_j (s).
    pub duration: f64,
    /// Start time (s).
    pub start_time: f64,
    /// ν_{d,0} (m).
    pub vrp_start: [f64; 3],
    /// ν_{d,T} (m).
    pub vrp_end: [f64; 3],
}

/// A swing of a limb.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwingJson {
    /// Limb name.
    pub limb: String,
    /// Contact left.
    pub from: String,
    /// Contact reached.
    pub to: String,
    /// Lift-off time (s).
    pub t_start: f64,
    /// Touch-down time (s).
    pub t_end: f64,
    /// Shortest duration v_max allows (s).
    pub min_duration: f64,
    /// Corner points: start, via points, end (m).
    pub points: Vec<[f64; 3]>,
    /// Duration of each piece (s).
    pub piece_durations: Vec<f64>,
}

/// Planning times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingJson {
    /// Randomized search (or the check of fixed durations) (s).
    pub initial_s: f64,
    /// Algorithm 2 (s).
    pub improve_s: f64,
    /// The whole planning run, every start, wall clock (s); absent in older files.
    #[serde(default)]
    pub wall_s: Option<f64>,
    /// Threads the starts ran on; absent in older files.
    #[serde(default)]
    pub threads: Option<usize>,
    /// The per-sample margins of the final plan, not part of the planning time (s); `None`
    /// when they were not computed.
    #[serde(default)]
    pub margins_s: Option<f64>,
}

/// Search statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchJson {
    /// Iterations of the randomized search (0 with fixed durations).
    pub iterations: usize,
    /// Candidates evaluated by the search.
    pub evaluations: usize,
    /// Candidates checked by Algorithm 2.
    pub improve_checks: usize,
    /// Rounds of Algorithm 2 (1: the paper's single pass; 0 in older files).
    #[serde(default)]
    pub improve_rounds: usize,
    /// Transfers between neighbouring segments Algorithm 2 kept.
    #[serde(default)]
    pub transfers: usize,
    /// The seed of the start whose plan was kept (`seed` is the one asked for, the first
    /// start's).
    #[serde(default)]
    pub kept_seed: u64,
    /// Index of the kept start in `starts`.
    #[serde(default)]
    pub kept_start: usize,
    /// Every start, in order (empty in older files).
    #[serde(default)]
    pub starts: Vec<StartJson>,
}

/// One start of the search and improvement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartJson {
    /// Its seed.
    pub seed: u64,
    /// Whether its plan is feasible.
    pub feasible: bool,
    /// Total of the search's durations (s).
    pub initial_total: f64,
    /// Total after Algorithm 2 (s).
    pub total: f64,
}

fn paper_mode() -> String {
    "paper".into()
}

fn one() -> usize {
    1
}

/// One sample of the reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleJson {
    /// Time (s).
    pub t: f64,
    /// Index of the active stance.
    pub stance: usize,
    /// x_d (m).
    pub com: [f64; 3],
    /// ẋ_d (m/s).
    pub com_vel: [f64; 3],
    /// ẍ_d (m/s²).
    pub com_acc: [f64; 3],
    /// ξ_d (m).
    pub dcm: [f64; 3],
    /// ν_d (m).
    pub vrp: [f64; 3],
    /// End-effector reference per limb (m), `null` where a limb has none.
    pub ee: BTreeMap<String, Option<[f64; 3]>>,
    /// The largest half-width h_k (m) of the square of VRP offsets this sample tolerates
    /// under the corner criterion; `None` when the margins were not computed.
    #[serde(default)]
    pub margin: Option<f64>,
}
