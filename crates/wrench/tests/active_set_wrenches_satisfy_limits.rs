//! Every contact wrench `ActiveSetSolver` returns on the random set (40,000 instances from two
//! seeds, K = 1..4, tilted frames and walls, limits around TORO's) satisfies its 12 inequalities
//! `A_k w_k ≤ b_k` (Sec. V-C: unilateral, f_z range, friction pyramid, |τ_z|, CoP box) within
//! 1e-7 N or N·m, cold and warm-started, and the reported w_div and objective are those of the
//! returned wrenches. About 1 s in a release build.

mod common_active_set;

use common_active_set::{Q_TORO, max_violation, random_set};
use mcdcm_wrench::{ActiveSetSolver, SolveStatus, WrenchSolver, grasp_block};
use nalgebra::Vector6;

#[test]
fn returned_wrenches_satisfy_every_contact_constraint() {
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    let mut worst = f64::NEG_INFINITY;
    let mut instances = 0;
    for seed in [0x5EC5_0C00_2019, 0xD1CE_F00D] {
        for scenario in random_set(seed, 1000, 20) {
            for i in 0..scenario.len() {
                let problem = scenario.problem(i);
                for solver in [&mut cold, &mut warm] {
                    let sol = solver.solve(&problem);
                    assert_eq!(sol.status, SolveStatus::Solved);
                    assert_eq!(sol.count, scenario.contacts.len());
                    let violation = max_violation(&scenario.contacts, &sol);
                    assert!(
                        violation <= 1e-7,
                        "instance {instances}: a row is violated by {violation:e}"
                    );
                    worst = worst.max(violation);
                    // w_div = Σ G_k w_k − w_d and objective = ½ w_divᵀ Q w_div, recomputed.
                    let mut w_div = -problem.w_d;
                    for (c, w) in scenario.contacts.iter().zip(&sol.wrenches) {
                        w_div += grasp_block(c, &problem.com) * w;
                    }
                    assert!((w_div - sol.w_div).norm() <= 1e-9 * (1.0 + w_div.norm()));
                    let objective = 0.5 * w_div.dot(&Vector6::from(Q_TORO).component_mul(&w_div));
                    assert!((objective - sol.objective).abs() <= 1e-9 * (1.0 + objective));
                    assert!(
                        sol.wrenches[sol.count..]
                            .iter()
                            .all(|w| *w == Vector6::zeros())
                    );
                }
                instances += 1;
            }
        }
    }
    eprintln!("{instances} instances, largest row violation {worst:e}");
}
