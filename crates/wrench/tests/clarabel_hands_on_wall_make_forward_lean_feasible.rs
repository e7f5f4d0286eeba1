//! Leaning forward with the CoM at (0.2, 0, 0.9), 9 cm ahead of the toes: with both hands pushing
//! on a wall at x = 0.62 (normal −x) the static w_d is feasible (|w_div| ≤ 1e-6, constraints to
//! 1e-7); without the hands it is infeasible with the closed-form toe-overhang optimum
//! (|w_div| ≈ 66.9 N) to 1e-8 relative.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::{SolveStatus, WrenchContact};
use nalgebra::Vector3;

fn com() -> Vector3<f64> {
    Vector3::new(0.2, 0.0, COM_HEIGHT)
}

#[test]
fn two_feet_and_two_hands_hold_the_forward_lean() {
    let mut contacts: Vec<WrenchContact> = two_feet().to_vec();
    contacts.extend(two_hands_on_wall());
    let solution = solve(&contacts, com(), static_w_d());

    assert_eq!(solution.status, SolveStatus::Solved);
    assert_eq!(solution.count, 4);
    assert!(
        solution.w_div_norm() <= 1e-6,
        "|w_div| = {:e}",
        solution.w_div_norm()
    );
    assert!(solution.is_feasible(W_DIV_MAX));
    assert!(max_violation(&contacts, &solution) <= 1e-7);
    let total = wrench_at_com(&contacts, &com(), &solution);
    assert!(max_abs_diff(&total, &static_w_d()) <= 1e-6);
    // The hands really push (at least 20 N each along −x) and the feet supply the opposing
    // friction: the total foot force along x equals the total hand push.
    let push: f64 = solution.wrenches[2..4].iter().map(|w| w[2]).sum();
    let friction: f64 = solution.wrenches[..2].iter().map(|w| w[0]).sum();
    assert!(push >= 40.0 - 1e-7);
    assert!(
        (friction - push).abs() <= 1e-6,
        "feet {friction} N vs hands {push} N"
    );
}

#[test]
fn without_the_hands_the_forward_lean_diverges_by_the_analytic_optimum() {
    let feet = two_feet();
    let solution = solve(&feet, com(), static_w_d());
    let expected = toe_overhang_optimum(0.2 - 0.11, COM_HEIGHT);

    assert_eq!(solution.status, SolveStatus::Solved);
    assert!(!solution.is_feasible(W_DIV_MAX));
    let norm = expected.norm();
    assert!(
        (66.0..68.0).contains(&norm),
        "hand-derived |w_div| = {norm}"
    );
    assert!(
        max_abs_diff(&solution.w_div, &expected) <= REL_TOL * norm,
        "w_div = {:?}, expected {expected:?}",
        solution.w_div
    );
    assert!((solution.w_div_norm() - norm).abs() <= REL_TOL * norm);
}
