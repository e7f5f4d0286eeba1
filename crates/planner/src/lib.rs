//! # The multi-contact transition planner (Sec. V of Mesesan et al.)
//!
//! Input: a scenario — N stances σ_1 … σ_N, a reference VRP ν_{d,i} (m) for each (given, or
//! placed where the stance's static margin is largest, [`vrp_placement`]), the initial
//! CoM x_0 and the final DCM ξ_{d,T} (m). The VRP plan alternates fixed and transition
//! segments, ν_1, ν_1→ν_2, ν_2, …, ν_N (M = 2N − 1 segments, Sec. V-D), so a candidate plan
//! is just its segment durations (T_j)_{j=1}^M (s). For given durations the DCM crate gives the
//! closed-form reference x_d(t), ẋ_d(t), ẍ_d(t) (eqs. 15-21, backward recursion 19).
//!
//! A candidate is *feasible* when
//! - every transition t_{σi→σi+1} exists: Algorithm 1 finds, inside the transition segment
//!   ν_i → ν_{i+1}, a time at which the wrench w_d = (m ẍ_d − m g, 0) is feasible for both
//!   stances ([`Checker::transition_time`]);
//! - every swing between two contacts respects v_max (T_c ≥ T_c,min, Sec. V-B, [`swing`]);
//! - at every sample t_k = k Δt every limb with a reference p_d(t) reaches it within its
//!   joint limits (IK of eq. 23), and w_d(t_k) is feasible for the stance active at t_k
//!   (the contact-wrench QP, |w_div| ≤ w_div,max, Sec. V-C).
//!
//! [`plan`] finds initial durations with the randomized guided search ([`search`]), then
//! shortens them with Algorithm 2 ([`improve`]). A scenario may fix the durations instead; the
//! planner then only finds the transitions and checks feasibility. Infeasibility is an
//! outcome ([`PlanOutcome::failure`]: time, stance, limb, constraint), never a panic.
//!
//! On a plan, [`capture`] computes the physical limit of push recovery without a new contact:
//! J_max(t, u) = (m / b) s_max, s_max the largest s for which the VRP ν = ξ_d(t) + s u is
//! feasible for the stance at x_d(t) by (12) and the wrench check (`mcdcm capture`).

pub mod bench;
pub mod best_known;
pub mod bound;
pub mod capture;
pub mod capture_json;
pub mod certificate;
pub mod check_stats;
pub mod checker;
pub mod env_spec;
pub mod failure;
pub mod improve;
pub mod margin;
pub mod overlap;
pub mod params;
pub mod plan_json;
pub mod planner;
pub use mcdcm_robot::rng;
pub mod scenario;
pub mod search;
pub mod swing;
pub mod timeline;
pub mod vrp_placement;

pub use capture::{Capture, CapturePoint};
pub use capture_json::CaptureJson;
pub use checker::{
    Candidate, Checker, Evaluation, Mode, plan_segments, reference_wrench, stance_wrench_contacts,
    vrp_segments,
};
pub use failure::{Constraint, Failure};
pub use overlap::Warning;
pub use params::{DEFAULT_STARTS, ImproveMode, ImproveOrder, PlannerParams};
pub use plan_json::PlanJson;
pub use planner::{
    PlanOptions, PlanOutcome, Progress, SolverKind, failure_json, plan, plan_profiled,
    plan_recorded, plan_with_margins,
};
pub use scenario::{
    EnvObject, MAX_SAMPLES, Scenario, ScenarioSpec, SwingSpec, build_scenario, build_scenario_with,
    load_scenario, parse_scenario,
};
pub use vrp_placement::{Placement, PlacementError, place_vrp, static_margin_at};
