//! The dual lower bound that refutes trials of Algorithm 1 without a QP
//! (`certificate::divergence_lower_bound`, from the closed-form support function
//! `certificate::support`) against clarabel, the reference QP: on every stance of both paper
//! scenarios, at CoM positions around the plan and reference wrenches from feasible to far
//! outside, the bound never exceeds the optimum's ‖w_div‖_Q from any direction, and from the
//! optimum's own dual direction y = −Q w_div it is tight. The support function itself is checked
//! against the vertices of each contact's wrench polytope.

mod common;

use mcdcm_planner::certificate::{divergence_lower_bound, support};
use mcdcm_planner::rng::SplitMix64;
use mcdcm_wrench::{ClarabelSolver, SolveStatus, WrenchProblem, WrenchSolver, contact_constraints};
use nalgebra::{Vector3, Vector6};

fn q_norm(q: &[f64; 6], v: &Vector6<f64>) -> f64 {
    (0..6).map(|i| q[i] * v[i] * v[i]).sum::<f64>().sqrt()
}

#[test]
fn the_bound_never_exceeds_the_optimum_and_is_tight_at_its_dual() {
    let mut rng = SplitMix64::new(11);
    let (mut checked, mut tight, mut far) = (0, 0, 0);
    for file in ["step_over.yaml", "wall_lean.yaml"] {
        let s = common::shipped(file);
        let q = s.params.q_diag;
        let mass = s.robot.mass;
        let mut solver = ClarabelSolver::new();
        for contacts in mcdcm_planner::stance_wrench_contacts(&s) {
            for _ in 0..150 {
                let com = s.x0
                    + Vector3::new(
                        rng.range(-0.1, 0.35),
                        rng.range(-0.1, 0.15),
                        rng.range(-0.05, 0.05),
                    );
                // From well inside to far outside the realisable set.
                let scale = [0.0, 5.0, 50.0, 300.0][(rng.range(0.0, 4.0) as usize).min(3)];
                let w_d = Vector6::new(
                    rng.range(-1.0, 1.0) * scale,
                    rng.range(-1.0, 1.0) * scale,
                    mass * s.robot.gravity + rng.range(-1.0, 1.0) * scale,
                    rng.range(-0.2, 0.2) * scale,
                    rng.range(-0.2, 0.2) * scale,
                    rng.range(-0.05, 0.05) * scale,
                );
                let problem = WrenchProblem {
                    contacts: &contacts,
                    com,
                    w_d,
                    q_diag: q,
                };
                let sol = solver.solve(&problem);
                assert_eq!(sol.status, SolveStatus::Solved);
                let opt = q_norm(&q, &sol.w_div);
                // Any direction: a valid lower bound (to rounding and clarabel's tolerance).
                for _ in 0..5 {
                    let y = Vector6::from_fn(|_, _| rng.range(-1.0, 1.0));
                    let lb = divergence_lower_bound(&contacts, &com, &w_d, &y, &q);
                    assert!(lb <= opt + 1e-6 * (1.0 + opt), "{lb} > {opt} ({file})");
                }
                // The optimum's own dual direction: tight.
                let y = -Vector6::from_fn(|r, _| q[r] * sol.w_div[r]);
                let lb = divergence_lower_bound(&contacts, &com, &w_d, &y, &q);
                assert!(lb <= opt + 1e-6 * (1.0 + opt), "{lb} > {opt} ({file})");
                if opt > 1.0 {
                    far += 1;
                    assert!(
                        lb >= 0.999 * opt - 1e-6,
                        "not tight: {lb} vs {opt} ({file})"
                    );
                    tight += 1;
                }
                checked += 1;
            }
        }
    }
    eprintln!("{checked} problems, {far} outside the realisable set, {tight} tight");
    assert!(
        far > 200 && checked - far > 100,
        "both inside and outside are exercised"
    );
}

#[test]
fn the_support_function_is_the_best_vertex_of_each_contact() {
    let s = common::shipped("step_over.yaml");
    let mut rng = SplitMix64::new(4);
    for contacts in mcdcm_planner::stance_wrench_contacts(&s) {
        for c in &contacts {
            let l = c.limits;
            let (a, b) = contact_constraints(&l);
            // The 64 vertices: f_z at a bound, every other component at an end of its range.
            let mut vertices = Vec::new();
            for fz in [l.fz_min, l.fz_max] {
                for bits in 0..32u32 {
                    let pick = |i: u32, lo: f64, hi: f64| if bits >> i & 1 == 0 { lo } else { hi };
                    vertices.push(Vector6::new(
                        pick(0, -l.mu * fz, l.mu * fz),
                        pick(1, -l.mu * fz, l.mu * fz),
                        fz,
                        pick(2, l.cop_min[1] * fz, l.cop_max[1] * fz),
                        pick(3, -l.cop_max[0] * fz, -l.cop_min[0] * fz),
                        pick(4, -l.tau_z_max, l.tau_z_max),
                    ));
                }
            }
            for v in &vertices {
                let ok = a.iter().zip(&b).all(|(row, &bound)| {
                    (0..6).map(|i| row[i] * v[i]).sum::<f64>() <= bound + 1e-9
                });
                assert!(ok, "a vertex leaves the rows: {v:?}");
            }
            let com = s.x0;
            for _ in 0..200 {
                let y = Vector6::from_fn(|_, _| rng.range(-1.0, 1.0));
                // yᵀ G_k w over the vertices.
                let g = mcdcm_wrench::grasp_block(c, &com);
                let best = vertices
                    .iter()
                    .map(|v| y.dot(&(g * v)))
                    .fold(f64::NEG_INFINITY, f64::max);
                let sigma = support(std::slice::from_ref(c), &com, &y);
                assert!(
                    (sigma - best).abs() <= 1e-9 * (1.0 + best.abs()),
                    "{sigma} vs {best}"
                );
            }
        }
    }
}
