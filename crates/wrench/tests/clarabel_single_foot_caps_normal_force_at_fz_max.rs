//! A single foot under a CoM above the centre of its CoP box holds m g exactly (the unique wrench
//! f_z = m g, τ_y = −0.03 m g, |w_div| ≤ 1e-6); demanding f_z = m (g + 5) = 1131.484 N > 900 N
//! leaves the hand-derived excess w_div = (0, 0, 900 − 1131.484, 0, 0, 0) N with objective
//! ½·100·231.484², to 1e-8 relative.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::{Vector3, Vector6};

/// Foot at the origin, CoM 0.9 m above the centre (0.03, 0) of its CoP box.
fn scene() -> ([mcdcm_wrench::WrenchContact; 1], Vector3<f64>) {
    (
        [foot_at(Vector3::zeros())],
        Vector3::new(0.03, 0.0, COM_HEIGHT),
    )
}

#[test]
fn single_foot_under_the_com_holds_the_weight() {
    let (foot, com) = scene();
    let solution = solve(&foot, com, static_w_d());
    assert_eq!(solution.status, SolveStatus::Solved);
    assert_eq!(solution.count, 1);
    assert!(
        solution.w_div_norm() <= 1e-6,
        "|w_div| = {:e}",
        solution.w_div_norm()
    );
    assert!(max_violation(&foot, &solution) <= 1e-7);

    // With one contact G is invertible, so the wrench is unique: f_z = m g and the moment of f_z
    // about the CoM, (p − x_d) × f = (0, 0.03 f_z, 0), is cancelled by τ_y = −0.03 f_z.
    let mg = weight();
    let expected = Vector6::new(0.0, 0.0, mg, 0.0, -0.03 * mg, 0.0);
    let err = max_abs_diff(&solution.wrenches[0], &expected);
    assert!(err <= 1e-6, "w = {:?}", solution.wrenches[0]);
}

#[test]
fn upward_acceleration_beyond_fz_max_leaves_the_normal_force_excess() {
    let (foot, com) = scene();
    let w_d = w_d_for_acceleration(Vector3::new(0.0, 0.0, 5.0));
    let demanded = MASS * (GRAVITY + 5.0);
    assert!((w_d[2] - 1131.484).abs() < 1e-9);
    let solution = solve(&foot, com, w_d);
    assert_eq!(solution.status, SolveStatus::Solved);

    // f_z ≤ 900 bounds (w_div)_z ≤ 900 − 1131.484 for every feasible wrench, hence
    // J ≥ ½ Q_fz (1131.484 − 900)²; f_z = 900, τ_y = −0.03·900 attains it with all else zero.
    let excess = 900.0 - demanded;
    let expected = Vector6::new(0.0, 0.0, excess, 0.0, 0.0, 0.0);
    assert!(
        max_abs_diff(&solution.w_div, &expected) <= REL_TOL * excess.abs(),
        "w_div = {:?}",
        solution.w_div
    );
    let objective = 0.5 * Q_DIAG[2] * excess * excess;
    assert!((solution.objective - objective).abs() <= REL_TOL * objective);
    assert!(!solution.is_feasible(W_DIV_MAX));
    assert!((solution.wrenches[0][2] - 900.0).abs() <= 1e-6);
    assert!(max_violation(&foot, &solution) <= 1e-7);
}
