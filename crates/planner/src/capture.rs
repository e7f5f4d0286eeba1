//! The physical limit of push recovery without a new contact: the largest impulse J_max(t, u)
//! that the stance planned at time t can absorb in the horizontal direction u.
//!
//! # The capture VRP
//!
//! By (9) and (10) the DCM ξ = x + b ẋ obeys ξ̇ = (ξ − ν)/b: a VRP held on the DCM, ν = ξ,
//! stops it (ξ̇ = 0), and the CoM then converges to ξ by (9). A horizontal impulse J (N·s) on
//! the CoM at time t changes its velocity by J u / m and leaves its position, so it moves the
//! DCM by Δξ = s u with
//!
//! s = b J / m,   i.e.   J = (m / b) s.
//!
//! The pushed robot stops without a new contact when the VRP ν = ξ_d(t) + s u is dynamically
//! feasible for the stance active at t with the CoM at x_d(t). Let s_max(t, u) be the largest
//! such s; then
//!
//! J_max(t, u) = (m / b) · s_max(t, u)   (N·s; m the robot's mass, b = √(Δz_vrp/g) (s)).
//!
//! # The check at one s
//!
//! With the VRP at ν, (12) gives ẍ = (x_d − ν)/b². Relative to the planned VRP ν_d(t) this is
//! the VRP offset of [`crate::margin`],
//!
//! δ(s) = ξ_d(t) + s u − ν_d(t)   (horizontal part; the vertical VRP is the planned one),
//!
//! so the reference wrench at x_d(t) is [`shifted_wrench`]`(w_d, m, b, δ(s))`, w_d the planned
//! one (Sec. V-C). The check is the planner's: the wrench QP of Sec. V-C for the stance at t
//! (the stance after every transition ≤ t, as in the checker), feasible when it solves with
//! |w_div| ≤ w_div,max (the scenario's w_div,max and Q). The contact limits are not Table I's
//! but the ones the whole-body controller gives its own QP (CoP boxes shrunk, μ and τ_z,max
//! scaled): the caller passes that map ([`Capture::new`]; `mcdcm capture` passes
//! `mcdcm_control::conservative_limits` with the default gains), so the limit is what the
//! controller would let the contacts exert, not what the planner assumes. The controller's
//! force ramps at touch-down and lift-off are not modelled: J_max is the stance's with every
//! contact fully loaded.
//!
//! # Monotonicity along a ray, and the bisection
//!
//! As in [`crate::margin`], the Q-distance D(w) = min { ‖G w' − w‖_Q : A w' ≤ b } from the
//! reference wrench to the stance's realisable wrenches is convex, and w_d(δ(s)) is affine in
//! s, so D(s) is convex along the ray. For any c the set {s ≥ 0 : D(s) ≤ c} is therefore an
//! interval [0, a(c)] when it contains s = 0. The planner's criterion uses the 2-norm of the
//! Q-optimal divergence, and ‖w_div‖_Q / √λ_max(Q) ≤ ‖w_div‖₂ ≤ ‖w_div‖_Q / √λ_min(Q), so the
//! set F of feasible s lies between two such intervals:
//!
//! [0, a_in] ⊆ F ⊆ [0, a_out],   a_in = a(√λ_min(Q) w_div,max),   a_out = a(√λ_max(Q) w_div,max).
//!
//! F itself need not be an interval for Q ≠ cI, but only in the band (a_in, a_out]: the width
//! of that band is that of a change of D by (√λ_max − √λ_min) w_div,max (21.6 with Table I's
//! Q and w_div,max = 1 N), and beyond the polytope D grows with s at about √q_F m/b² (≈ 8 300
//! 1/m for TORO), so the band is a few millimetres at most. The bisection on [0, [`S_UPPER`]]
//! keeps a feasible lower end and an infeasible upper end; its result lies in
//! [a_in − [`S_RESOLUTION`], a_out], and it is exact to [`S_RESOLUTION`] wherever F is an
//! interval (on the paper scenarios, checked by `crates/planner/tests/capture_matches_direct_qps.rs`
//! on a 1 mm grid of direct clarabel QPs). When s = 0 itself is infeasible under the
//! controller's tighter limits (ν = ξ_d is not the planned VRP, and the controller's limits are
//! smaller than the planner's), s_max = 0 and [`CapturePoint::holds_at_zero`] says so. When
//! [`S_UPPER`] itself is feasible, s_max = [`S_UPPER`] and [`CapturePoint::at_upper`] says so.

use std::f64::consts::PI;

use mcdcm_dcm::{DcmError, DcmState, Trajectory};
use mcdcm_robot::Limb;
use mcdcm_wrench::{ContactLimits, WrenchContact, WrenchProblem, WrenchSolver};
use nalgebra::Vector2;

use crate::checker::{plan_segments, reference_wrench, segment_midpoints, wrench_contact};
use crate::margin::shifted_wrench;
use crate::planner::SolverKind;
use crate::scenario::Scenario;

/// Upper end of the bisection on s (m): 0.5 m is J = 126 N·s on TORO; a horizontal force of
/// m s / b² = 416 N, twice what the controller's friction (0.7 μ on 750 N of weight) allows any
/// stance of the paper's, so no stance holds it.
pub const S_UPPER: f64 = 0.5;

/// Resolution of s_max (m): the bisection stops when its bracket is narrower (0.025 N·s of
/// J_max on TORO).
pub const S_RESOLUTION: f64 = 1e-4;

/// The limits of a contact of `limb` as some controller uses them, from the planner's.
pub type LimitsMap<'a> = &'a dyn Fn(Limb, ContactLimits) -> ContactLimits;

/// The contacts of every stance as the wrench QP takes them, with each contact's limits
/// mapped by `limits` (e.g. the controller's conservative ones).
pub fn mapped_stance_contacts(scenario: &Scenario, limits: LimitsMap) -> Vec<Vec<WrenchContact>> {
    scenario
        .stances
        .iter()
        .map(|s| {
            s.contacts
                .iter()
                .map(|c| {
                    let mut w = wrench_contact(&scenario.robot, c);
                    w.limits = limits(c.limb, w.limits);
                    w
                })
                .collect()
        })
        .collect()
}

/// δ(s) = ξ_d + s u − ν_d, horizontal (m): the offset from the planned VRP of the VRP that
/// holds the DCM pushed by s along `u` (a unit vector) at the reference `state`.
pub fn capture_offset(state: &DcmState, u: &Vector2<f64>, s: f64) -> Vector2<f64> {
    Vector2::new(
        state.dcm.x + s * u.x - state.vrp.x,
        state.dcm.y + s * u.y - state.vrp.y,
    )
}

/// J = (m / b) s (N·s): the impulse that moves the DCM by s (m); `mass` (kg), `b` (s).
pub fn impulse(mass: f64, b: f64, s: f64) -> f64 {
    mass * s / b
}

/// The default times (s) of `mcdcm capture`: the middle of each stance's fixed segment
/// (segment 2i of the VRP plan, held by stance σ_{i+1} throughout, away from the transitions'
/// force ramps), one per stance.
pub fn default_times(durations: &[f64]) -> Vec<f64> {
    segment_midpoints(durations, 0)
}

/// `n` horizontal directions θ_k = 2π k / n (rad, from +x towards +y), k = 0 … n − 1.
pub fn directions(n: usize) -> Vec<f64> {
    (0..n).map(|k| 2.0 * PI * k as f64 / n as f64).collect()
}

/// s_max and J_max at one (t, u).
#[derive(Debug, Clone, PartialEq)]
pub struct CapturePoint {
    /// Plan time t (s).
    pub t: f64,
    /// Index of the stance active at t (0-based: σ_{stance+1}).
    pub stance: usize,
    /// Direction θ of u = (cos θ, sin θ) (rad, from +x towards +y).
    pub direction: f64,
    /// The largest s (m) found feasible, to [`S_RESOLUTION`]; 0 when s = 0 is not.
    pub s_max: f64,
    /// J_max = (m / b) s_max (N·s).
    pub j_max: f64,
    /// Whether ν = ξ_d(t) itself (s = 0) is feasible under the limits used.
    pub holds_at_zero: bool,
    /// Whether s = [`S_UPPER`] is feasible (then s_max = [`S_UPPER`], a lower bound).
    pub at_upper: bool,
    /// The planned reference at t (x_d, ξ_d, ν_d, …).
    pub state: DcmState,
}

/// s_max by bisection on the plan of a scenario, with one warm-started wrench solver per
/// stance and the contact limits of a controller.
pub struct Capture<'s> {
    scenario: &'s Scenario,
    trajectory: Trajectory,
    transitions: Vec<f64>,
    contacts: Vec<Vec<WrenchContact>>,
    solvers: Vec<Box<dyn WrenchSolver>>,
    qp_count: u64,
}

impl<'s> Capture<'s> {
    /// The probe of the plan of `scenario` with segment `durations` and `transitions` (the
    /// outcome of [`crate::plan`]), each contact's limits mapped by `limits`, QPs solved by
    /// solvers of `kind`. Fails only for a plan whose trajectory cannot be built (durations or
    /// coefficients that are not finite).
    pub fn new(
        scenario: &'s Scenario,
        durations: &[f64],
        transitions: &[f64],
        limits: LimitsMap,
        kind: SolverKind,
    ) -> Result<Self, DcmError> {
        let mut segments = Vec::new();
        plan_segments(scenario, durations, &mut segments)?;
        let b = scenario.robot.time_constant();
        let trajectory = Trajectory::new(b, scenario.x0, scenario.xi_end, &segments)?;
        let contacts = mapped_stance_contacts(scenario, limits);
        Ok(Capture {
            scenario,
            trajectory,
            transitions: transitions.to_vec(),
            solvers: contacts.iter().map(|_| kind.make()).collect(),
            contacts,
            qp_count: 0,
        })
    }

    /// The plan's duration (s).
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }

    /// The index of the stance active at `t` (s): the one after every transition ≤ t.
    pub fn stance_at(&self, t: f64) -> usize {
        self.transitions.iter().filter(|&&tr| t >= tr).count()
    }

    /// The planned reference at `t` (s).
    pub fn state(&self, t: f64) -> DcmState {
        self.trajectory.eval(t)
    }

    /// The contacts of every stance with the mapped limits.
    pub fn contacts(&self) -> &[Vec<WrenchContact>] {
        &self.contacts
    }

    /// Wrench QPs solved so far.
    pub fn qp_count(&self) -> u64 {
        self.qp_count
    }

    /// The check at one s: whether the VRP ν = ξ_d(t) + s u, u = (cos θ, sin θ) for
    /// `direction` θ (rad), is feasible for the stance at `t` with the CoM at x_d(t) (the wrench
    /// QP with |w_div| ≤ w_div,max at the reference wrench shifted by (12)).
    pub fn holds(&mut self, t: f64, direction: f64, s: f64) -> bool {
        let state = self.state(t);
        let stance = self.stance_at(t);
        let u = Vector2::new(direction.cos(), direction.sin());
        self.holds_at(stance, &state, &u, s)
    }

    fn holds_at(&mut self, stance: usize, state: &DcmState, u: &Vector2<f64>, s: f64) -> bool {
        let robot = &self.scenario.robot;
        let p = &self.scenario.params;
        let w_d = reference_wrench(robot.mass, robot.gravity, &state.com_acc);
        let delta = capture_offset(state, u, s);
        let problem = WrenchProblem {
            contacts: &self.contacts[stance],
            com: state.com,
            w_d: shifted_wrench(&w_d, robot.mass, robot.time_constant(), &delta),
            q_diag: p.q_diag,
        };
        self.qp_count += 1;
        self.solvers[stance]
            .solve(&problem)
            .is_feasible(p.w_div_max)
    }

    /// s_max and J_max at `t` (s, in [0, [`Self::duration`]]) in `direction` θ (rad), by
    /// bisection on [0, [`S_UPPER`]] to [`S_RESOLUTION`] (see the module docs).
    pub fn point(&mut self, t: f64, direction: f64) -> CapturePoint {
        let state = self.state(t);
        let stance = self.stance_at(t);
        let u = Vector2::new(direction.cos(), direction.sin());
        let holds_at_zero = self.holds_at(stance, &state, &u, 0.0);
        let at_upper = holds_at_zero && self.holds_at(stance, &state, &u, S_UPPER);
        let s_max = if !holds_at_zero {
            0.0
        } else if at_upper {
            S_UPPER
        } else {
            let (mut lo, mut hi) = (0.0, S_UPPER);
            while hi - lo > S_RESOLUTION {
                let mid = 0.5 * (lo + hi);
                if self.holds_at(stance, &state, &u, mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        let robot = &self.scenario.robot;
        CapturePoint {
            t,
            stance,
            direction,
            s_max,
            j_max: impulse(robot.mass, robot.time_constant(), s_max),
            holds_at_zero,
            at_upper,
            state,
        }
    }
}
