//! Torque limits bind as derived by hand, to 1e-8 relative: a 20 N·m yaw demand on a foot whose
//! ankle is straight below the CoM leaves w_div = (0, 0, 0, 0, 0, −11) (τ_z capped at 9 N·m); a
//! CoP demand at x = 0.2 m (beyond the toes at 0.11) with the CoM at the ankle (G = I) leaves the
//! Q-weighted projection residual onto τ_y + 0.11 f_z ≥ 0.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::{Vector3, Vector6};

#[test]
fn yaw_demand_beyond_tau_z_max_leaves_the_excess() {
    // Lever p − x_d = (0, 0, −0.9): [(p − x_d) × f]_z = 0 for every f, so only τ_z ≤ 9 N·m yaws
    // the CoM and (w_div)_τz ≤ 9 − 20 = −11 N·m for every feasible wrench; f_z = m g, τ_z = 9,
    // everything else zero attains it (CoP at x = 0, inside the box).
    let foot = [foot_at(Vector3::zeros())];
    let com = Vector3::new(0.0, 0.0, COM_HEIGHT);
    let mut w_d = static_w_d();
    w_d[5] = 20.0;
    let solution = solve(&foot, com, w_d);

    assert_eq!(solution.status, SolveStatus::Solved);
    let expected = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, -11.0);
    assert!(
        max_abs_diff(&solution.w_div, &expected) <= REL_TOL * 11.0,
        "w_div = {:?}",
        solution.w_div
    );
    let objective = 0.5 * Q_DIAG[5] * 121.0;
    assert!((solution.objective - objective).abs() <= REL_TOL * objective);
    assert!((solution.wrenches[0][5] - 9.0).abs() <= 1e-6);
    assert!(max_violation(&foot, &solution) <= 1e-7);
}

#[test]
fn cop_demand_beyond_the_toes_leaves_the_weighted_projection_residual() {
    // CoM at the ankle point: G = I and the QP is min ½ (w − w_d)ᵀ Q (w − w_d) over the feasible
    // set. w_d = (0, 0, m g, 0, −0.2 m g, 0) asks for the CoP at x = 0.2. The only violated row
    // is c·w ≥ 0 with c = (f_z: 0.11, τ_y: 1), violated by v = c·w_d = −0.09 m g. The Q-weighted
    // projection moves w by d = −v Q⁻¹c / (cᵀ Q⁻¹ c), Q⁻¹c = (0.0011, 0.001),
    // cᵀ Q⁻¹ c = 0.001121; the result (f_z = 1.0883 m g ≤ 900 N) satisfies every other row, so
    // it is the optimum and w_div = d.
    let foot = [foot_at(Vector3::zeros())];
    let com = Vector3::zeros();
    let mg = weight();
    let w_d = Vector6::new(0.0, 0.0, mg, 0.0, -0.2 * mg, 0.0);
    let solution = solve(&foot, com, w_d);

    assert_eq!(solution.status, SolveStatus::Solved);
    let v = 0.11 * mg - 0.2 * mg;
    let (qi_fz, qi_ty) = (0.11 / Q_DIAG[2], 1.0 / Q_DIAG[4]);
    let c_qi_c = 0.11 * qi_fz + qi_ty;
    assert!((c_qi_c - 0.001121).abs() < 1e-15);
    let expected = Vector6::new(0.0, 0.0, -v * qi_fz / c_qi_c, 0.0, -v * qi_ty / c_qi_c, 0.0);
    let scale = expected.norm();
    assert!(
        max_abs_diff(&solution.w_div, &expected) <= REL_TOL * scale,
        "w_div = {:?}, expected {expected:?}",
        solution.w_div
    );
    let objective = 0.5 * v * v / c_qi_c;
    assert!((solution.objective - objective).abs() <= REL_TOL * objective);
    let w = solution.wrenches[0];
    let cop_x = -w[4] / w[2];
    assert!(
        (cop_x - 0.11).abs() <= 1e-7,
        "CoP x = {cop_x} m, expected the toe line"
    );
    assert!(max_violation(&foot, &solution) <= 1e-7);
}
