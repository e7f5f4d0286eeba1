//! A single hand must push with at least f_z,min = 20 N, so w_d = 0 is infeasible: with the CoM
//! on the hand's normal line the optimum is the minimum push along the normal,
//! w_div = (−20, 0, 0, 0, 0, 0) N (|w_div| = 20, objective ½·100·20² = 2e4), to 1e-8 relative.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::{Vector3, Vector6};

#[test]
fn single_hand_cannot_push_less_than_its_minimum_force() {
    // Hand on a wall (normal −x) 0.3 m in front of the CoM at the CoM's height. For every
    // feasible wrench |force part of w_div| = |R f| = |f| ≥ f_z ≥ 20 N, so J ≥ ½·100·20²;
    // f = (0, 0, 20) in the contact frame, τ = 0 attains it because its line of action passes
    // through the CoM (no moment).
    let hand = [hand_on_wall(Vector3::new(0.3, 0.0, COM_HEIGHT))];
    let com = Vector3::new(0.0, 0.0, COM_HEIGHT);
    let solution = solve(&hand, com, Vector6::zeros());

    assert_eq!(solution.status, SolveStatus::Solved);
    assert!(!solution.is_feasible(W_DIV_MAX));
    let expected = Vector6::new(-20.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(
        max_abs_diff(&solution.w_div, &expected) <= REL_TOL * 20.0,
        "w_div = {:?}",
        solution.w_div
    );
    assert!((solution.w_div_norm() - 20.0).abs() <= REL_TOL * 20.0);
    assert!((solution.objective - 2e4).abs() <= REL_TOL * 2e4);
    assert!((solution.wrenches[0][2] - 20.0).abs() <= 1e-6);
    assert!(max_violation(&hand, &solution) <= 1e-7);
}

#[test]
fn single_hand_off_its_normal_line_diverges_at_least_as_much() {
    // Off the normal line the 20 N push also has a moment about the CoM; the force part alone
    // still bounds J ≥ ½·100·20² (and the hand's small CoP box cannot cancel the moment).
    let hand = [hand_on_wall(Vector3::new(0.5, -0.25, COM_HEIGHT + 0.45))];
    let com = Vector3::new(0.0, 0.0, COM_HEIGHT);
    let solution = solve(&hand, com, Vector6::zeros());
    assert_eq!(solution.status, SolveStatus::Solved);
    assert!(
        solution.objective > 2e4 * (1.0 + 1e-3),
        "J = {}",
        solution.objective
    );
    assert!(max_violation(&hand, &solution) <= 1e-7);
}
