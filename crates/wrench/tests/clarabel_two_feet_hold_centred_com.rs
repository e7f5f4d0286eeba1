//! Two flat feet under a CoM centred over their CoP boxes carry gravity compensation exactly:
//! |w_div| ≤ 1e-6, every contact constraint holds to 1e-7 N (N·m), and Σ G_k w_k = w_d to 1e-6.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::Vector3;

#[test]
fn two_feet_carry_the_weight_of_a_centred_com() {
    let feet = two_feet();
    let com = Vector3::new(0.03, 0.0, COM_HEIGHT);
    let w_d = static_w_d();
    let solution = solve(&feet, com, w_d);

    assert_eq!(solution.status, SolveStatus::Solved);
    assert_eq!(solution.count, 2);
    assert!(
        solution.w_div_norm() <= 1e-6,
        "|w_div| = {:e}",
        solution.w_div_norm()
    );
    assert!(solution.is_feasible(W_DIV_MAX));

    let violation = max_violation(&feet, &solution);
    assert!(violation <= 1e-7, "constraint violated by {violation:e}");

    let total = wrench_at_com(&feet, &com, &solution);
    assert!(
        max_abs_diff(&total, &w_d) <= 1e-6,
        "Σ G_k w_k = {total:?}, w_d = {w_d:?}"
    );
}

#[test]
fn each_foot_carries_half_the_weight_with_its_cop_under_the_com() {
    // The scene is symmetric under the mirror y → −y, which swaps the feet; clarabel's
    // interior-point iterates of a mirror-symmetric QP stay symmetric, so the feet share the load
    // equally (f_z = m g / 2); no net f_x and equal f_x per foot then give f_x = 0, and the y
    // moment balance puts each CoP under the CoM at x = 0.03 (τ_y = −0.03 f_z).
    let feet = two_feet();
    let solution = solve(&feet, Vector3::new(0.03, 0.0, COM_HEIGHT), static_w_d());
    let half = weight() / 2.0;
    for w in &solution.wrenches[..2] {
        assert!(
            (w[2] - half).abs() <= 1e-4,
            "f_z = {} N, expected {half} N",
            w[2]
        );
        let cop_x = -w[4] / w[2];
        assert!((cop_x - 0.03).abs() <= 1e-6, "CoP x = {cop_x} m");
    }
    for w in &solution.wrenches[2..] {
        assert_eq!(w.norm(), 0.0, "unused wrench slots must be zero");
    }
}
