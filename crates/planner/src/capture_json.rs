//! The capture file written by `mcdcm capture --json` (documented in `docs/capture-format.md`):
//! s_max and J_max ([`crate::capture`]) per planned time and horizontal direction. All
//! quantities SI: m, s, kg, N, N·s, rad; indices 0-based.

use serde::{Deserialize, Serialize};

use crate::capture::{CapturePoint, S_RESOLUTION, S_UPPER};

/// Version of the capture format.
pub const CAPTURE_FORMAT_VERSION: u32 = 1;

/// A whole capture file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaptureJson {
    /// Always `"mcdcm-capture"`.
    pub format: String,
    /// [`CAPTURE_FORMAT_VERSION`].
    pub version: u32,
    /// Scenario name.
    pub scenario: String,
    /// Seed of the plan's randomized search.
    pub seed: u64,
    /// Whether the plan is feasible; without a feasible plan `records` is empty.
    pub feasible: bool,
    /// The plan's first failure, as `mcdcm plan` prints it, when infeasible.
    pub failure: Option<String>,
    /// Robot mass m (kg).
    pub mass: f64,
    /// DCM time constant b = √(Δz_vrp/g) (s).
    pub b: f64,
    /// Total duration of the plan (s).
    pub total: f64,
    /// Transition times t_{σi→σi+1} (s).
    pub transitions: Vec<f64>,
    /// The contact limits used: the controller's margins on the planner's limits.
    pub margins: MarginsJson,
    /// The feasibility criterion and the bisection.
    pub criterion: CriterionJson,
    /// One record per (t, direction), times outermost, in the order asked.
    pub records: Vec<CaptureRecordJson>,
}

/// How the controller makes each contact's limits conservative (`mcdcm_control::BalanceGains`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginsJson {
    /// Shrink of each CoP box on every side (m), at most 45 % of the box's extent.
    pub cop_margin: f64,
    /// Factor on μ (−).
    pub friction_scale: f64,
    /// Further factor on the hands' μ (−).
    pub hand_friction_scale: f64,
    /// Factor on τ_z,max (−).
    pub tau_z_scale: f64,
}

/// The wrench check and the bisection of s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriterionJson {
    /// w_div,max: largest accepted |w_div| (N, N·m mixed).
    pub w_div_max: f64,
    /// Diagonal of the QP weight Q.
    pub q_diag: [f64; 6],
    /// Upper end of the bisection on s (m), [`S_UPPER`].
    pub s_upper: f64,
    /// Resolution of s_max (m), [`S_RESOLUTION`].
    pub s_resolution: f64,
    /// The wrench QP solver (`active-set` or `clarabel`).
    pub solver: String,
}

impl CriterionJson {
    /// The criterion of `params` with the bisection's constants and `solver`.
    pub fn new(params: &crate::PlannerParams, solver: &str) -> Self {
        CriterionJson {
            w_div_max: params.w_div_max,
            q_diag: params.q_diag,
            s_upper: S_UPPER,
            s_resolution: S_RESOLUTION,
            solver: solver.to_string(),
        }
    }
}

/// s_max and J_max at one (t, u).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaptureRecordJson {
    /// Plan time t (s).
    pub t: f64,
    /// Stance active at t (0-based: 0 is σ1).
    pub stance: usize,
    /// Direction θ of u = (cos θ, sin θ, 0) (rad, from +x towards +y).
    pub direction: f64,
    /// u (−).
    pub u: [f64; 2],
    /// s_max (m).
    pub s_max: f64,
    /// J_max = (m / b) s_max (N·s).
    pub j_max: f64,
    /// Whether ν = ξ_d(t) (s = 0) is feasible; when not, s_max = 0.
    pub holds_at_zero: bool,
    /// Whether s = `s_upper` is feasible; then s_max = `s_upper` is a lower bound.
    pub at_upper: bool,
    /// Planned CoM x_d(t) (m).
    pub com: [f64; 3],
    /// Planned DCM ξ_d(t) (m).
    pub dcm: [f64; 3],
    /// Planned VRP ν_d(t) (m).
    pub vrp: [f64; 3],
}

impl From<&CapturePoint> for CaptureRecordJson {
    fn from(p: &CapturePoint) -> Self {
        let v = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        CaptureRecordJson {
            t: p.t,
            stance: p.stance,
            direction: p.direction,
            u: [p.direction.cos(), p.direction.sin()],
            s_max: p.s_max,
            j_max: p.j_max,
            holds_at_zero: p.holds_at_zero,
            at_upper: p.at_upper,
            com: v(&p.state.com),
            dcm: v(&p.state.dcm),
            vrp: v(&p.state.vrp),
        }
    }
}
