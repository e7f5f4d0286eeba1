//! With the CoM 30 cm ahead of the toes and no hand, the feet cannot cancel the gravity moment:
//! the static w_d is infeasible and w_div equals the closed-form optimum
//! (0.27, 0, −0.09, 0, 0.03, 0)·m g (|w_div| = m g √0.0819 ≈ 214.5, objective 4.5 (m g)²) to 1e-8
//! relative.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::{Vector3, Vector6};

#[test]
fn closed_form_for_a_thirty_centimetre_overhang_is_the_clean_one() {
    // For c = 0.3, h = 0.9 the determinant is exactly 10⁵, so the optimum is a round multiple of
    // m g; this checks the general helper against the numbers worked out by hand.
    let expected = Vector6::new(0.27, 0.0, -0.09, 0.0, 0.03, 0.0) * weight();
    let helper = toe_overhang_optimum(0.3, COM_HEIGHT);
    assert!(max_abs_diff(&helper, &expected) <= 1e-9 * weight());
    assert!((weighted_half_square(&expected) - 4.5 * weight() * weight()).abs() <= 1e-6);
}

#[test]
fn com_thirty_centimetres_ahead_of_the_toes_diverges_by_the_analytic_optimum() {
    let feet = two_feet();
    let com = Vector3::new(0.41, 0.0, COM_HEIGHT);
    let solution = solve(&feet, com, static_w_d());
    let mg = weight();
    let expected = Vector6::new(0.27, 0.0, -0.09, 0.0, 0.03, 0.0) * mg;

    assert_eq!(solution.status, SolveStatus::Solved);
    assert!(!solution.is_feasible(W_DIV_MAX));
    let err = max_abs_diff(&solution.w_div, &expected);
    assert!(
        err <= REL_TOL * mg,
        "w_div = {:?}, expected {expected:?}",
        solution.w_div
    );
    let norm = mg * 0.0819_f64.sqrt();
    assert!((solution.w_div_norm() - norm).abs() <= REL_TOL * norm);
    let objective = 4.5 * mg * mg;
    assert!((solution.objective - objective).abs() <= REL_TOL * objective);

    // The optimum puts both CoPs on the toe line x = 0.11.
    for w in &solution.wrenches[..2] {
        let cop_x = -w[4] / w[2];
        assert!((cop_x - 0.11).abs() <= 1e-6, "CoP x = {cop_x} m");
    }
    assert!(max_violation(&feet, &solution) <= 1e-7);
}
