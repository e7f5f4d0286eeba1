//! The regularisation ε = 1e-9 of P = Gᵀ Q G + ε I changes the optimal divergent wrench by far
//! less than 1e-6 (N, N·m) relative to the unregularised QP (ε = 0), in reachable and in
//! diverging scenes with one to four contacts.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::{ClarabelSolver, SolveStatus, WrenchContact};
use nalgebra::{Vector3, Vector6};

fn scenes() -> Vec<(Vec<WrenchContact>, Vector3<f64>, Vector6<f64>)> {
    let mut four: Vec<WrenchContact> = two_feet().to_vec();
    four.extend(two_hands_on_wall());
    vec![
        (
            two_feet().to_vec(),
            Vector3::new(0.03, 0.0, COM_HEIGHT),
            static_w_d(),
        ),
        (
            two_feet().to_vec(),
            Vector3::new(0.41, 0.0, COM_HEIGHT),
            static_w_d(),
        ),
        (
            vec![foot_at(Vector3::zeros())],
            Vector3::new(0.03, 0.0, COM_HEIGHT),
            w_d_for_acceleration(Vector3::new(0.0, 0.0, 5.0)),
        ),
        (
            four.clone(),
            Vector3::new(0.2, 0.0, COM_HEIGHT),
            static_w_d(),
        ),
        (
            four[..3].to_vec(),
            Vector3::new(0.2, 0.05, COM_HEIGHT),
            w_d_for_acceleration(Vector3::new(3.0, -1.0, 2.0)),
        ),
    ]
}

#[test]
fn default_regularisation_is_one_nano() {
    assert_eq!(ClarabelSolver::DEFAULT_REGULARISATION, 1e-9);
    assert_eq!(ClarabelSolver::new().regularisation(), 1e-9);
    assert_eq!(
        ClarabelSolver::with_regularisation(0.0).regularisation(),
        0.0
    );
}

#[test]
fn regularisation_changes_w_div_by_far_less_than_a_micro_unit() {
    let mut regularised = ClarabelSolver::new();
    let mut plain = ClarabelSolver::with_regularisation(0.0);
    for (contacts, com, w_d) in scenes() {
        let a = solve_with(&mut regularised, &contacts, com, w_d);
        let b = solve_with(&mut plain, &contacts, com, w_d);
        assert_eq!(a.status, SolveStatus::Solved);
        assert_eq!(b.status, SolveStatus::Solved);
        let change = max_abs_diff(&a.w_div, &b.w_div);
        assert!(
            change <= 1e-7,
            "K = {}: w_div moved by {change:e}",
            contacts.len()
        );
        assert!((a.w_div_norm() - b.w_div_norm()).abs() <= 1e-7);
    }
}

#[test]
fn regularisation_selects_small_wrenches_when_w_div_is_zero() {
    // With ε = 0 any internal force between the feet is optimal; ε picks the least-norm wrenches,
    // which for the symmetric centred stance carry no tangential force. A large ε shows that the
    // term really acts on w: at ε = 1 it pulls w away from the target by a visible amount.
    let feet = two_feet();
    let com = Vector3::new(0.03, 0.0, COM_HEIGHT);
    let small = solve_with(&mut ClarabelSolver::new(), &feet, com, static_w_d());
    for w in &small.wrenches[..2] {
        assert!(
            w[0].abs() <= 1e-4 && w[1].abs() <= 1e-4,
            "tangential force {w:?}"
        );
    }
    let large = solve_with(
        &mut ClarabelSolver::with_regularisation(1.0),
        &feet,
        com,
        static_w_d(),
    );
    assert!(
        large.w_div_norm() > 1e-3,
        "|w_div| = {:e}",
        large.w_div_norm()
    );
}
