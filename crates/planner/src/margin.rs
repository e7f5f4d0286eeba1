//! The robustness margin: every sample stays feasible when the VRP moves anywhere in a square of
//! half-width h (m, in x and y) around the planned ν_d.
//!
//! # The shifted reference wrench
//!
//! By (12), ẍ = (x − ν)/b². A VRP offset δ = (δ_x, δ_y, 0) at the planned CoM x_d therefore
//! changes the CoM acceleration by −δ/b², and the reference wrench of Sec. V-C becomes
//!
//! w_d(δ) = w_d − (m δ_x / b², m δ_y / b², 0, 0, 0, 0)
//!
//! (the torques about the planned CoM are unchanged): w_d is affine in δ ([`shifted_wrench`]).
//!
//! # Why the four corners suffice
//!
//! The planner calls a sample feasible when the Q-optimal divergence w_div = G w* − w_d has
//! ‖w_div‖₂ ≤ w_div,max. For Q ≠ cI that set of w_d need not be convex. Let instead
//!
//! D(w_d) = min { ‖G w − w_d‖_Q : A w ≤ b }   (D² = 2 × the QP's objective ½ w_divᵀ Q w_div),
//!
//! the Q-distance from w_d to the convex polytope {G w : A w ≤ b} of the stance's realisable
//! wrenches. A distance to a convex set is a convex function, and w_d(δ) is affine in δ, so
//! D(w_d(δ)) is convex in δ. The square |δ_x|, |δ_y| ≤ h is the convex hull of its four corners
//! c_1 … c_4, so for δ = Σ λ_i c_i (λ_i ≥ 0, Σ λ_i = 1)
//!
//! D(w_d(δ)) ≤ Σ λ_i D(w_d(c_i)) ≤ max_i D(w_d(c_i)).
//!
//! The **corner criterion** asks D(w_d(c_i)) ≤ √λ_min(Q) · w_div,max at each corner. Then at
//! every δ in the square the Q-optimal divergence has
//!
//! ‖w_div‖₂ ≤ ‖w_div‖_Q / √λ_min(Q) = D / √λ_min(Q) ≤ w_div,max,
//!
//! feasible by the planner's own criterion. The checker's certificates already bound
//! ‖w_div‖_Q by a known distribution, so a certificate decides a corner exactly as it decides
//! a plain sample ([`crate::checker`]). The centre δ = 0 is inside the square and needs no check
//! of its own.
//!
//! With margin 0 the planner keeps the plain check ‖w_div‖₂ ≤ w_div,max at ν_d alone (the plans
//! of before, bit for bit); with margin h > 0 every sample (and every trial of Algorithm 1) is
//! checked at the four corners with the corner criterion.
//!
//! # Per-sample margins
//!
//! Feasibility of the corners of the square h is monotone in h (the corners of a smaller square
//! lie in the larger one, where D is bounded by its corners), so the largest half-width h_k a
//! sample tolerates under the corner criterion is found by bisection on [0, [`MARGIN_UPPER`]] to
//! [`MARGIN_RESOLUTION`] ([`sample_margins`]); h_k = 0 when the corner criterion fails at ν_d
//! itself, and h_k = [`MARGIN_UPPER`] when the square of that size passes. This runs on the final
//! plan only, after the planning clock stops.

use std::time::Instant;

use mcdcm_dcm::Trajectory;
use nalgebra::{Vector2, Vector6};

use mcdcm_wrench::{SolveStatus, WrenchProblem, WrenchSolver};

use crate::checker::{plan_segments, reference_wrench, stance_wrench_contacts};
use crate::planner::SolverKind;
use crate::scenario::Scenario;

/// Largest per-sample margin the bisection looks for (m).
pub const MARGIN_UPPER: f64 = 0.2;

/// Resolution of the per-sample margins (m): the bisection stops when its bracket is narrower.
pub const MARGIN_RESOLUTION: f64 = 1e-5;

/// The four corners (±h, ±h) of the square of VRP offsets of half-width `h` (m), in the order
/// (+,+), (−,+), (−,−), (+,−).
pub fn corner_offsets(h: f64) -> [Vector2<f64>; 4] {
    [
        Vector2::new(h, h),
        Vector2::new(-h, h),
        Vector2::new(-h, -h),
        Vector2::new(h, -h),
    ]
}

/// w_d(δ) = w_d − (m δ_x / b², m δ_y / b², 0, 0, 0, 0): the reference wrench at the planned CoM
/// when the VRP is offset by δ (m) from ν_d; `mass` (kg), `b` (s).
pub fn shifted_wrench(w_d: &Vector6<f64>, mass: f64, b: f64, delta: &Vector2<f64>) -> Vector6<f64> {
    let k = mass / (b * b);
    let mut w = *w_d;
    w[0] -= k * delta.x;
    w[1] -= k * delta.y;
    w
}

/// ‖v‖²_Q = Σ q_i v_i².
pub fn q_norm_sq(q_diag: &[f64; 6], v: &Vector6<f64>) -> f64 {
    (0..6).map(|i| q_diag[i] * v[i] * v[i]).sum()
}

/// The bound of the corner criterion on ‖w_div‖²_Q: λ_min(Q) w²_div,max.
pub fn corner_limit(q_diag: &[f64; 6], w_div_max: f64) -> f64 {
    let q_min = q_diag.iter().copied().fold(f64::INFINITY, f64::min);
    q_min * w_div_max * w_div_max
}

/// The per-sample margins of one plan.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SampleMargins {
    /// h_k for each sample t_k = k Δt (m).
    pub margins: Vec<f64>,
    /// Wrench QPs solved to find them.
    pub qp_count: u64,
    /// Wall-clock time of the bisections (s).
    pub seconds: f64,
}

impl SampleMargins {
    /// The smallest margin with its sample index, `None` without samples.
    pub fn min(&self) -> Option<(usize, f64)> {
        self.margins
            .iter()
            .copied()
            .enumerate()
            .fold(None, |best, (k, h)| match best {
                Some((_, b)) if b <= h => best,
                _ => Some((k, h)),
            })
    }
}

/// The margin h_k of every sample of the plan of `scenario` with segment durations `durations`
/// and transition times `transitions` (the stance at t_k is the one after every transition
/// ≤ t_k, as in the checker), by bisection with solvers of `kind`. Without a finite trajectory
/// the result has no samples.
pub fn sample_margins(
    scenario: &Scenario,
    durations: &[f64],
    transitions: &[f64],
    kind: SolverKind,
) -> SampleMargins {
    let start = Instant::now();
    let mut segments = Vec::new();
    let b = scenario.robot.time_constant();
    let traj = plan_segments(scenario, durations, &mut segments)
        .and_then(|()| Trajectory::new(b, scenario.x0, scenario.xi_end, &segments));
    let Ok(traj) = traj else {
        return SampleMargins::default();
    };
    let mut m = MarginProbe::new(scenario, kind);
    let dt = scenario.params.dt;
    let n = (traj.duration() / dt + 1e-9).floor() as usize + 1;
    let mut margins = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * dt;
        let stance = transitions.iter().filter(|&&tr| t >= tr).count();
        let s = traj.eval(t);
        let robot = &scenario.robot;
        let w_d = reference_wrench(robot.mass, robot.gravity, &s.com_acc);
        margins.push(m.largest(stance, &s.com, &w_d));
    }
    SampleMargins {
        margins,
        qp_count: m.qp_count,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// The corner criterion at one sample, with one warm-started solver per (stance, corner).
struct MarginProbe<'s> {
    scenario: &'s Scenario,
    contacts: Vec<Vec<mcdcm_wrench::WrenchContact>>,
    solvers: Vec<Box<dyn WrenchSolver>>,
    limit: f64,
    qp_count: u64,
}

impl<'s> MarginProbe<'s> {
    fn new(scenario: &'s Scenario, kind: SolverKind) -> Self {
        let contacts = stance_wrench_contacts(scenario);
        let p = &scenario.params;
        MarginProbe {
            scenario,
            solvers: (0..4 * contacts.len()).map(|_| kind.make()).collect(),
            contacts,
            limit: corner_limit(&p.q_diag, p.w_div_max),
            qp_count: 0,
        }
    }

    /// Whether every corner of the square of half-width `h` passes the corner criterion
    /// (h = 0: ν_d itself, one QP).
    fn holds(
        &mut self,
        stance: usize,
        com: &nalgebra::Vector3<f64>,
        w_d: &Vector6<f64>,
        h: f64,
    ) -> bool {
        let robot = &self.scenario.robot;
        let b = robot.time_constant();
        let q_diag = self.scenario.params.q_diag;
        let corners = corner_offsets(h);
        let used = if h == 0.0 {
            &corners[..1]
        } else {
            &corners[..]
        };
        for (c, delta) in used.iter().enumerate() {
            let problem = WrenchProblem {
                contacts: &self.contacts[stance],
                com: *com,
                w_d: shifted_wrench(w_d, robot.mass, b, delta),
                q_diag,
            };
            self.qp_count += 1;
            let sol = self.solvers[4 * stance + c].solve(&problem);
            if sol.status != SolveStatus::Solved || q_norm_sq(&q_diag, &sol.w_div) > self.limit {
                return false;
            }
        }
        true
    }

    /// The largest h in [0, MARGIN_UPPER] whose corners pass, to MARGIN_RESOLUTION.
    fn largest(&mut self, stance: usize, com: &nalgebra::Vector3<f64>, w_d: &Vector6<f64>) -> f64 {
        if !self.holds(stance, com, w_d, 0.0) {
            return 0.0;
        }
        if self.holds(stance, com, w_d, MARGIN_UPPER) {
            return MARGIN_UPPER;
        }
        let (mut lo, mut hi) = (0.0, MARGIN_UPPER);
        while hi - lo > MARGIN_RESOLUTION {
            let mid = 0.5 * (lo + hi);
            if self.holds(stance, com, w_d, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}
