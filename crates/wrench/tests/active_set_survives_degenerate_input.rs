//! `ActiveSetSolver` never panics on finite input and stays correct on degenerate stances:
//! 20,000 random instances whose limits are often degenerate (μ = 0, f_z,min = f_z,max,
//! τ_z,max = 0, zero-width CoP boxes, and now and then inconsistent: f_z,min > f_z,max or an
//! inverted box), with coincident contacts, zero entries in Q, far-away contacts and large
//! accelerations. Consistent limits must give `Solved` with every row within 1e-7 and warm =
//! cold (|w_div|, or the objective when Q is singular and w_div not unique); inconsistent limits
//! (no feasible wrench) must give `Failed`. On consistent degenerate stances with TORO's Q,
//! |w_div| agrees with `ClarabelSolver` (1e-6 relative or 1e-3 N). About 2 s in a release build.

mod common_active_set;

use common_active_set::{Q_TORO, SplitMix64, consistent, degenerate_limits, max_violation};
use mcdcm_wrench::{
    ActiveSetSolver, ClarabelSolver, SolveStatus, WrenchContact, WrenchProblem, WrenchSolver,
};
use nalgebra::{Vector3, Vector6};

#[test]
fn degenerate_and_inconsistent_stances_are_handled() {
    let mut rng = SplitMix64::new(0xDE6E_4E4A7E);
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    let (mut solved, mut failed) = (0, 0);
    for stance in 0..2000 {
        let k_count = rng.int(1, 4);
        let mut contacts: Vec<WrenchContact> = Vec::with_capacity(k_count);
        for k in 0..k_count {
            let position = if k > 0 && rng.unit() < 0.2 {
                contacts[k - 1].position
            } else {
                let reach = if rng.unit() < 0.1 { 20.0 } else { 1.0 };
                Vector3::new(
                    rng.range(-reach, reach),
                    rng.range(-reach, reach),
                    rng.range(-0.1, 1.5),
                )
            };
            let rotation = if rng.unit() < 0.3 {
                nalgebra::Matrix3::identity()
            } else {
                rng.rotation(3.2)
            };
            contacts.push(WrenchContact {
                position,
                rotation,
                limits: degenerate_limits(&mut rng),
            });
        }
        let mut q_diag = Q_TORO;
        if rng.unit() < 0.2 {
            q_diag[rng.int(0, 5)] = 0.0;
        }
        let expect_solved = contacts.iter().all(|c| consistent(&c.limits));
        for _ in 0..10 {
            let acc = Vector3::new(
                rng.range(-20.0, 20.0),
                rng.range(-20.0, 20.0),
                rng.range(-20.0, 20.0),
            );
            let f = 76.4 * (acc + Vector3::new(0.0, 0.0, 9.81));
            let problem = WrenchProblem {
                contacts: &contacts,
                com: Vector3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(0.0, 1.5),
                ),
                w_d: Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0),
                q_diag,
            };
            let c = cold.solve(&problem);
            let w = warm.solve(&problem);
            if expect_solved {
                assert_eq!(
                    c.status,
                    SolveStatus::Solved,
                    "stance {stance}: iters {} active {} {problem:?}",
                    cold.last_iterations(),
                    cold.last_active_count()
                );
                assert_eq!(w.status, SolveStatus::Solved, "stance {stance} (warm)");
                for sol in [&c, &w] {
                    let violation = max_violation(&contacts, sol);
                    assert!(
                        violation <= 1e-7,
                        "stance {stance}: a row is violated by {violation:e}"
                    );
                }
                // With a zero in Q the divergent wrench is not unique (its unweighted part is
                // free); the objective always is.
                let (a, b) = if q_diag.contains(&0.0) {
                    (c.objective, w.objective)
                } else {
                    (c.w_div_norm(), w.w_div_norm())
                };
                assert!(
                    (a - b).abs() <= 1e-6 + 1e-8 * a,
                    "stance {stance}: cold {a} warm {b}"
                );
                solved += 1;
            } else {
                assert_eq!(
                    c.status,
                    SolveStatus::Failed,
                    "stance {stance}: inconsistent limits solved"
                );
                assert_eq!(w.status, SolveStatus::Failed);
                failed += 1;
            }
        }
    }
    eprintln!("{solved} consistent instances solved, {failed} inconsistent ones failed");
}

#[test]
fn degenerate_stances_agree_with_clarabel() {
    // Consistent degenerate limits, TORO's Q, moderate positions: |w_div| within 1e-6 relative
    // or 1e-3 N of the reference.
    let mut rng = SplitMix64::new(0xDE6E_4E4A7F);
    let mut ours = ActiveSetSolver::new();
    let mut oracle = ClarabelSolver::new();
    let mut compared = 0;
    while compared < 2000 {
        let k_count = rng.int(1, 4);
        let contacts: Vec<WrenchContact> = (0..k_count)
            .map(|_| WrenchContact {
                position: Vector3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-0.1, 1.5),
                ),
                rotation: rng.rotation(3.2),
                limits: degenerate_limits(&mut rng),
            })
            .collect();
        if !contacts.iter().all(|c| consistent(&c.limits)) {
            continue;
        }
        for _ in 0..5 {
            let acc = Vector3::new(
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
            );
            let f = 76.4 * (acc + Vector3::new(0.0, 0.0, 9.81));
            let problem = WrenchProblem {
                contacts: &contacts,
                com: Vector3::new(
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                    rng.range(0.5, 1.0),
                ),
                w_d: Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0),
                q_diag: Q_TORO,
            };
            let a = ours.solve(&problem);
            let r = oracle.solve(&problem);
            assert_eq!(a.status, SolveStatus::Solved);
            if r.status != SolveStatus::Solved {
                continue;
            }
            let (x, y) = (a.w_div_norm(), r.w_div_norm());
            assert!(
                (x - y).abs() <= 1e-3f64.max(1e-6 * y),
                "|w_div| {x} vs clarabel {y}: {problem:?}"
            );
            compared += 1;
        }
    }
}
