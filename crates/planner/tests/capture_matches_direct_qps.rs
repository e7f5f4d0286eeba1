//! s_max of `mcdcm_planner::capture` re-checked by brute force, with clarabel QPs built here
//! from (12) directly: on the step_over plan (default options), at four planned times (the
//! middle of σ1, σ3 and σ4's fixed segments, and the sweep's single-support onset 2.0 s) and
//! eight directions, the VRP ν = ξ_d(t) + s u is checked on a 1 mm grid of s ∈ [0, 0.5] m with
//! the CoM acceleration ẍ = (x_d − ν)/b² (horizontal; the planned ẍ_z), the wrench
//! w = (m ẍ + m g e_z, 0) about x_d(t), the stance at t and the controller's contact limits
//! (`mcdcm_control::conservative_limits`, default gains), feasible when clarabel solves with
//! |w_div| ≤ w_div,max. Expected: the feasible grid points form an interval starting at 0 (the
//! convexity argument of the module docs), its largest point agrees with the bisection's s_max
//! within one grid step plus the resolution, clarabel accepts s_max itself and refuses
//! s_max + 2 × resolution. And a hand-derived case: in σ1 (both feet) a push to the right
//! (−y) is held until the ground CoP the VRP implies reaches the furthest the feet can put it,
//! the right sole's outer edge less the controller's 1 cm with the left foot at its f_z,min on
//! its own inner edge, to 2 mm (w_div,max = 1 N of slack).

mod common;

use std::f64::consts::PI;

use mcdcm_control::{BalanceGains, conservative_limits};
use mcdcm_dcm::Trajectory;
use mcdcm_planner::capture::{Capture, S_RESOLUTION, S_UPPER, default_times};
use mcdcm_planner::{
    PlanOptions, PlanOutcome, Scenario, SolverKind, plan, plan_segments, stance_wrench_contacts,
};
use mcdcm_robot::Limb;
use mcdcm_wrench::{ClarabelSolver, WrenchContact, WrenchProblem, WrenchSolver};
use nalgebra::{Vector3, Vector6};

/// Grid step of the brute force (m).
const GRID: f64 = 1e-3;

fn gains() -> BalanceGains {
    BalanceGains::default()
}

fn controller_limits(limb: Limb, l: mcdcm_wrench::ContactLimits) -> mcdcm_wrench::ContactLimits {
    conservative_limits(l, &gains(), !limb.is_foot())
}

/// The direct check, independent of `capture`: contacts, trajectory, stance and wrench built
/// here.
struct Direct<'s> {
    scenario: &'s Scenario,
    traj: Trajectory,
    transitions: Vec<f64>,
    contacts: Vec<Vec<WrenchContact>>,
    solver: ClarabelSolver,
}

impl<'s> Direct<'s> {
    fn new(scenario: &'s Scenario, outcome: &PlanOutcome) -> Self {
        let mut segments = Vec::new();
        plan_segments(scenario, &outcome.durations, &mut segments).unwrap();
        let b = scenario.robot.time_constant();
        let traj = Trajectory::new(b, scenario.x0, scenario.xi_end, &segments).unwrap();
        let mut contacts = stance_wrench_contacts(scenario);
        for (stance, cs) in scenario.stances.iter().zip(contacts.iter_mut()) {
            for (c, w) in stance.contacts.iter().zip(cs.iter_mut()) {
                w.limits = controller_limits(c.limb, w.limits);
            }
        }
        Direct {
            scenario,
            traj,
            transitions: outcome.transitions.clone(),
            contacts,
            solver: ClarabelSolver::new(),
        }
    }

    fn stance(&self, t: f64) -> usize {
        self.transitions.iter().filter(|&&tr| tr <= t).count()
    }

    /// Whether ν = ξ_d(t) + s (cos θ, sin θ) is feasible by clarabel.
    fn feasible(&mut self, t: f64, theta: f64, s: f64) -> bool {
        let r = &self.scenario.robot;
        let b = r.time_constant();
        let st = self.traj.eval(t);
        let nu = Vector3::new(
            st.dcm.x + s * theta.cos(),
            st.dcm.y + s * theta.sin(),
            st.vrp.z,
        );
        let acc = (st.com - nu) / (b * b);
        let w = Vector6::new(
            r.mass * acc.x,
            r.mass * acc.y,
            r.mass * (st.com_acc.z + r.gravity),
            0.0,
            0.0,
            0.0,
        );
        let stance = self.stance(t);
        let problem = WrenchProblem {
            contacts: &self.contacts[stance],
            com: st.com,
            w_d: w,
            q_diag: self.scenario.params.q_diag,
        };
        self.solver
            .solve(&problem)
            .is_feasible(self.scenario.params.w_div_max)
    }
}

fn planned() -> (Scenario, PlanOutcome) {
    let scenario = common::shipped("step_over.yaml");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{:?}", outcome.failure);
    (scenario, outcome)
}

#[test]
fn s_max_is_the_largest_feasible_s_of_direct_qps() {
    let (scenario, outcome) = planned();
    let mid = default_times(&outcome.durations);
    assert_eq!(mid.len(), scenario.stances.len());
    let times = [mid[0], mid[2], mid[3], 2.0];
    let mut capture = Capture::new(
        &scenario,
        &outcome.durations,
        &outcome.transitions,
        &controller_limits,
        SolverKind::ActiveSet,
    )
    .unwrap();
    let mut direct = Direct::new(&scenario, &outcome);
    let n_grid = (S_UPPER / GRID).round() as usize;
    let mut positive = 0;
    for &t in &times {
        assert_eq!(capture.stance_at(t), direct.stance(t), "t = {t}");
        for k in 0..8 {
            let theta = 2.0 * PI * k as f64 / 8.0;
            let p = capture.point(t, theta);
            let what = format!(
                "t = {t:.3} s (σ{}), θ = {:.1}°, s_max = {:.5} m",
                p.stance + 1,
                theta.to_degrees(),
                p.s_max
            );
            let r = &scenario.robot;
            assert!(
                (p.j_max - r.mass * p.s_max / r.time_constant()).abs() < 1e-12,
                "{what}"
            );
            let grid: Vec<bool> = (0..=n_grid)
                .map(|i| direct.feasible(t, theta, i as f64 * GRID))
                .collect();
            let last = grid.iter().rposition(|&ok| ok);
            if let Some(i) = last {
                let gaps: Vec<usize> = (0..=i).filter(|&j| !grid[j]).collect();
                assert!(
                    gaps.is_empty(),
                    "{what}: the feasible grid points are not an interval from 0, \
                     infeasible below the last feasible one at {gaps:?} mm"
                );
            }
            assert_eq!(
                p.holds_at_zero, grid[0],
                "{what}: active set and clarabel differ at s = 0"
            );
            assert!(!p.at_upper, "{what}: feasible at S_UPPER");
            let Some(i) = last else {
                assert_eq!(p.s_max, 0.0, "{what}");
                continue;
            };
            let s_grid = i as f64 * GRID;
            assert!(
                (p.s_max - s_grid).abs() <= GRID + S_RESOLUTION,
                "{what}: the largest feasible grid point is {s_grid:.3} m"
            );
            assert!(
                direct.feasible(t, theta, p.s_max),
                "{what}: clarabel refuses s_max"
            );
            assert!(
                !direct.feasible(t, theta, p.s_max + 2.0 * S_RESOLUTION),
                "{what}: clarabel accepts s_max + 2 resolutions"
            );
            positive += usize::from(p.s_max > 0.0);
        }
    }
    // The check must have something to find: most points hold a push.
    assert!(
        positive >= 24,
        "only {positive} of 32 points have s_max > 0"
    );
}

#[test]
fn sigma1_right_push_stops_at_the_shrunk_sole_edge() {
    let (scenario, outcome) = planned();
    let t = default_times(&outcome.durations)[0];
    let mut capture = Capture::new(
        &scenario,
        &outcome.durations,
        &outcome.transitions,
        &controller_limits,
        SolverKind::ActiveSet,
    )
    .unwrap();
    let p = capture.point(t, -PI / 2.0);
    assert_eq!(p.stance, 0);
    let g = gains();
    let right = scenario.robot.limb(Limb::FootR);
    let left = scenario.robot.limb(Limb::FootL);
    let stance = &scenario.stances[0];
    let y_r = stance.contact_of(Limb::FootR).unwrap().position.y;
    let y_l = stance.contact_of(Limb::FootL).unwrap().position.y;
    // The soles are level (contact frames = world axes): the outer edge of the right sole and
    // the inner edge of the left one, each 1 cm in.
    let edge_r = y_r + right.cop_min[1] + g.cop_margin;
    let edge_l = y_l + left.cop_min[1] + g.cop_margin;
    // With ẍ_z = 0 the total normal force is m g, the left foot carries at least f_z,min.
    let f = scenario.robot.mass * (p.state.com_acc.z + scenario.robot.gravity);
    let cop = ((f - left.fz_min) * edge_r + left.fz_min * edge_l) / f;
    // The VRP at the CoM's height: the CoP of a torque-free wrench is ν's ground point.
    assert!((p.state.com.z - p.state.vrp.z).abs() < 1e-9);
    let s_expected = p.state.dcm.y - cop;
    assert!(
        (p.s_max - s_expected).abs() < 2e-3,
        "s_max {:.4} m, expected {s_expected:.4} m (J_max {:.1} N·s)",
        p.s_max,
        p.j_max
    );
}
