//! Clarabel's failures come back as SolveStatus::Failed, never as a panic: contradictory limits
//! (f_z,min > f_z,max, an empty feasible set) are Failed, and absurd but finite inputs (forces of
//! 1e150 N, a zero weight matrix) return without panicking and with finite outputs when Solved.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::{ClarabelSolver, SolveStatus, WrenchProblem, WrenchSolver};
use nalgebra::{Vector3, Vector6};

#[test]
fn contradictory_normal_force_limits_are_reported_as_failed() {
    let mut foot = foot_at(Vector3::zeros());
    foot.limits.fz_min = 1000.0; // above f_z,max = 900: no feasible wrench exists
    let solution = solve(&[foot], Vector3::new(0.03, 0.0, COM_HEIGHT), static_w_d());
    assert_eq!(solution.status, SolveStatus::Failed);
    assert!(!solution.is_feasible(W_DIV_MAX));
}

#[test]
fn absurd_finite_inputs_do_not_panic() {
    let mut solver = ClarabelSolver::new();
    let feet = two_feet();
    let cases = [
        (
            Vector3::new(0.03, 0.0, COM_HEIGHT),
            Vector6::repeat(1e150),
            Q_DIAG,
        ),
        (Vector3::repeat(1e100), static_w_d(), Q_DIAG),
        (Vector3::new(0.03, 0.0, COM_HEIGHT), static_w_d(), [0.0; 6]),
        (
            Vector3::new(0.03, 0.0, COM_HEIGHT),
            Vector6::repeat(-1e300),
            [1e300; 6],
        ),
    ];
    for (com, w_d, q_diag) in cases {
        let problem = WrenchProblem {
            contacts: &feet,
            com,
            w_d,
            q_diag,
        };
        let solution = solver.solve(&problem);
        if solution.status == SolveStatus::Solved {
            assert!(solution.w_div.iter().all(|v| v.is_finite()), "{solution:?}");
            assert!(solution.wrenches.iter().flatten().all(|v| v.is_finite()));
        }
    }
    // The solver is still usable afterwards.
    let solution = solve_with(
        &mut solver,
        &feet,
        Vector3::new(0.03, 0.0, COM_HEIGHT),
        static_w_d(),
    );
    assert_eq!(solution.status, SolveStatus::Solved);
    assert!(solution.w_div_norm() <= 1e-6);
}
