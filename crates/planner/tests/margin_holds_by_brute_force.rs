//! The robustness margin re-checked by brute force, with clarabel (not the checker): both paper
//! scenarios planned with the default margin; at 200 random samples of each plan, 100 VRP
//! offsets δ uniformly in the square |δx|, |δy| ≤ margin (the four corners among them), the
//! clarabel QP with the shifted reference wrench w_d(δ) = w_d − (m δ/b², 0) is feasible by the
//! planner's criterion |w_div| ≤ w_div,max every time. And the per-sample margin h_k of the plan
//! file is tight: at h_k every corner passes the corner criterion with clarabel, at 1.05 h_k
//! some point of the square's border fails it.

mod common;

use mcdcm_dcm::Trajectory;
use mcdcm_planner::margin::{
    MARGIN_RESOLUTION, MARGIN_UPPER, corner_limit, corner_offsets, q_norm_sq, shifted_wrench,
};
use mcdcm_planner::params::DEFAULT_MARGIN;
use mcdcm_planner::rng::SplitMix64;
use mcdcm_planner::{
    PlanOptions, Scenario, plan_segments, plan_with_margins, reference_wrench,
    stance_wrench_contacts,
};
use mcdcm_wrench::{ClarabelSolver, SolveStatus, WrenchContact, WrenchProblem, WrenchSolver};
use nalgebra::{Vector2, Vector3, Vector6};

struct Oracle<'s> {
    scenario: &'s Scenario,
    contacts: Vec<Vec<WrenchContact>>,
    solver: ClarabelSolver,
}

impl Oracle<'_> {
    /// The clarabel QP at sample (stance, com, w_d) with the VRP offset by δ: (solved, w_div).
    fn solve(
        &mut self,
        stance: usize,
        com: &Vector3<f64>,
        w_d: &Vector6<f64>,
        delta: &Vector2<f64>,
    ) -> (bool, Vector6<f64>) {
        let robot = &self.scenario.robot;
        let problem = WrenchProblem {
            contacts: &self.contacts[stance],
            com: *com,
            w_d: shifted_wrench(w_d, robot.mass, robot.time_constant(), delta),
            q_diag: self.scenario.params.q_diag,
        };
        let sol = self.solver.solve(&problem);
        (sol.status == SolveStatus::Solved, sol.w_div)
    }

    fn corner_ok(
        &mut self,
        stance: usize,
        com: &Vector3<f64>,
        w_d: &Vector6<f64>,
        delta: &Vector2<f64>,
    ) -> bool {
        let p = &self.scenario.params;
        let (solved, w_div) = self.solve(stance, com, w_d, delta);
        solved && q_norm_sq(&p.q_diag, &w_div) <= corner_limit(&p.q_diag, p.w_div_max)
    }
}

fn brute_force(file: &str, seed: u64) {
    let scenario = common::shipped(file);
    let margin = scenario.params.margin;
    assert_eq!(
        margin, DEFAULT_MARGIN,
        "{file} plans with the default margin"
    );
    assert!(margin > 0.0, "the default margin is a margin");
    let outcome = plan_with_margins(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{file}: {:?}", outcome.failure);
    let margins = &outcome.margins.as_ref().expect("computed").margins;

    let mut segments = Vec::new();
    plan_segments(&scenario, &outcome.durations, &mut segments).unwrap();
    let b = scenario.robot.time_constant();
    let traj = Trajectory::new(b, scenario.x0, scenario.xi_end, &segments).unwrap();
    let dt = scenario.params.dt;
    let n = (outcome.total / dt + 1e-9).floor() as usize + 1;
    assert_eq!(margins.len(), n, "{file}: one margin per sample");
    // Every sample tolerates the planned margin (to the bisection's resolution).
    let (k_min, h_min) = margins
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        h_min >= margin - MARGIN_RESOLUTION,
        "{file}: sample {k_min} tolerates only {h_min} m < {margin} m"
    );

    let mut oracle = Oracle {
        scenario: &scenario,
        contacts: stance_wrench_contacts(&scenario),
        solver: ClarabelSolver::new(),
    };
    let w_div_max = scenario.params.w_div_max;
    let robot = &scenario.robot;
    let mut rng = SplitMix64::new(seed);
    let (mut checked, mut tight, mut capped) = (0, 0, 0);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let k = (rng.uniform() * n as f64) as usize % n;
        let t = k as f64 * dt;
        let stance = outcome.transitions.iter().filter(|&&tr| t >= tr).count();
        let s = traj.eval(t);
        let w_d = reference_wrench(robot.mass, robot.gravity, &s.com_acc);
        let corners = corner_offsets(margin);
        for i in 0..100 {
            let delta = if i < 4 {
                corners[i]
            } else {
                Vector2::new(rng.range(-margin, margin), rng.range(-margin, margin))
            };
            let (solved, w_div) = oracle.solve(stance, &s.com, &w_d, &delta);
            assert!(
                solved && w_div.norm() <= w_div_max,
                "{file}: t = {t:.2} s, δ = ({:.4}, {:.4}) m: |w_div| = {} > {w_div_max}",
                delta.x,
                delta.y,
                w_div.norm()
            );
            worst = worst.max(w_div.norm());
            checked += 1;
        }

        // Tightness of h_k.
        let h = margins[k];
        if h >= MARGIN_UPPER {
            capped += 1;
            continue;
        }
        for c in corner_offsets(h) {
            assert!(
                oracle.corner_ok(stance, &s.com, &w_d, &c),
                "{file}: t = {t:.2} s: a corner of its margin {h} m fails"
            );
        }
        // 5 % beyond (at least two bisection steps beyond): the corners and 12 more points on
        // each side of the square's border.
        let h_out = (1.05 * h).max(h + 2.0 * MARGIN_RESOLUTION);
        let border = (0..4).flat_map(|side| {
            (0..13).map(move |j| {
                let u = -1.0 + 2.0 * j as f64 / 12.0;
                let (x, y) = match side {
                    0 => (1.0, u),
                    1 => (-1.0, u),
                    2 => (u, 1.0),
                    _ => (u, -1.0),
                };
                Vector2::new(h_out * x, h_out * y)
            })
        });
        let mut fails = false;
        for delta in border {
            if !oracle.corner_ok(stance, &s.com, &w_d, &delta) {
                fails = true;
                break;
            }
        }
        assert!(
            fails,
            "{file}: t = {t:.2} s: the whole border at 1.05 × its margin {h} m passes"
        );
        tight += 1;
    }
    eprintln!(
        "{file}: margin {margin} m, min h_k {h_min:.5} m at t = {:.2} s; {checked} offsets \
         feasible (largest |w_div| {worst:.3}); {tight} samples tight, {capped} at the upper \
         bound {MARGIN_UPPER} m",
        k_min as f64 * dt
    );
    assert!(tight > 0, "{file}: tightness was checked somewhere");
}

#[test]
fn step_over_holds_its_margin() {
    brute_force("step_over.yaml", 11);
}

#[test]
fn wall_lean_holds_its_margin() {
    brute_force("wall_lean.yaml", 12);
}
