//! A tangential demand of 0.6 m g against m g normal on a μ = 0.4 contact exceeds the friction
//! pyramid: w_div is the Euclidean projection residual onto f_x = μ f_z,
//! (−0.2, 0, 0.08)·m g / 1.16 (|w_div| = 0.2 m g / √1.16 ≈ 139.2 N), on a flat foot and, rotated
//! by −90° about y, on a wall contact whose normal points along −x; to 1e-8 relative.
//!
//! The CoM is placed in the contact plane (0.03 m from the ankle along the sole's x axis, above
//! the CoP box centre) so that the tangential force has no lever arm and friction alone binds.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::{SolveStatus, WrenchContact};
use nalgebra::{Rotation3, Vector3, Vector6};
use std::f64::consts::FRAC_PI_2;

const MU: f64 = 0.4;
const TANGENTIAL_RATIO: f64 = 0.6;

/// The residual of projecting (0.6 m g, m g) onto the ray f_x = μ f_z, in (x, z) of the contact:
/// −(F_x − μ F_z)/(1 + μ²) · (1, −μ).
fn expected_contact_frame_residual() -> (f64, f64) {
    let mg = weight();
    let violation = (TANGENTIAL_RATIO - MU) * mg;
    let scale = violation / (1.0 + MU * MU);
    (-scale, MU * scale)
}

fn check(solution: &mcdcm_wrench::WrenchSolution, expected: &Vector6<f64>) {
    assert_eq!(solution.status, SolveStatus::Solved);
    let tolerance = REL_TOL * expected.norm();
    assert!(
        max_abs_diff(&solution.w_div, expected) <= tolerance,
        "w_div = {:?}, expected {expected:?}",
        solution.w_div
    );
    let norm = 0.2 * weight() / (1.0 + MU * MU).sqrt();
    assert!((solution.w_div_norm() - norm).abs() <= REL_TOL * norm);
    assert!(
        (solution.objective - weighted_half_square(expected)).abs() <= REL_TOL * solution.objective
    );
}

#[test]
fn flat_foot_friction_excess_is_the_cone_projection_residual() {
    let foot = [foot_at(Vector3::zeros())];
    let com = Vector3::new(0.03, 0.0, 0.0);
    let mg = weight();
    let w_d = Vector6::new(TANGENTIAL_RATIO * mg, 0.0, mg, 0.0, 0.0, 0.0);
    let solution = solve(&foot, com, w_d);

    let (ex, ez) = expected_contact_frame_residual();
    check(&solution, &Vector6::new(ex, 0.0, ez, 0.0, 0.0, 0.0));
    // The optimal force sits on the pyramid's edge: f_x = μ f_z with f_z = 1.24 m g / 1.16.
    let w = solution.wrenches[0];
    assert!(
        (w[0] - MU * w[2]).abs() <= 1e-6,
        "f_x = {}, f_z = {}",
        w[0],
        w[2]
    );
    assert!((w[2] - 1.24 * mg / 1.16).abs() <= 1e-4);
    assert!(max_violation(&foot, &solution) <= 1e-7);
}

#[test]
fn wall_contact_friction_excess_is_the_rotated_residual() {
    // Wall contact at the origin, normal −x (contact x = world z). The demand is a push of m g
    // along −x (normal) with 0.6 m g upward (tangential, along contact x); the CoM lies in the
    // wall plane 0.03 m above the contact point. The residual in world axes is the flat-foot
    // residual (e_x, 0, e_z) of the contact frame mapped by R: (−e_z, 0, e_x).
    let wall = [WrenchContact {
        position: Vector3::zeros(),
        rotation: wall_rotation(),
        limits: foot_limits(),
    }];
    let com = Vector3::new(0.0, 0.0, 0.03);
    let mg = weight();
    let w_d = Vector6::new(-mg, 0.0, TANGENTIAL_RATIO * mg, 0.0, 0.0, 0.0);
    let solution = solve(&wall, com, w_d);

    let (ex, ez) = expected_contact_frame_residual();
    check(&solution, &Vector6::new(-ez, 0.0, ex, 0.0, 0.0, 0.0));
    assert!(max_violation(&wall, &solution) <= 1e-7);
}

#[test]
fn wall_frame_is_the_flat_frame_rotated_minus_ninety_degrees_about_y() {
    // The fixture used above: normal (contact z) along −x, contact x along world z.
    let r = wall_rotation();
    let about_y = Rotation3::from_axis_angle(&Vector3::y_axis(), -FRAC_PI_2).into_inner();
    assert!((r - about_y).amax() <= 1e-15, "R = {r}");
    assert_eq!(r * Vector3::z(), -Vector3::x());
    assert_eq!(r * Vector3::x(), Vector3::z());
}
