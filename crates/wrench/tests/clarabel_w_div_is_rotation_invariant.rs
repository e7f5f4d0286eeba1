//! Rotating a whole scene (contacts, their frames, CoM and w_d) rigidly by a random rotation R
//! rotates the optimal divergent wrench to blockdiag(R, R) w_div and leaves |w_div| and the
//! objective unchanged (Q is isotropic within the force and within the torque block), to 1e-8
//! relative.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::SolveStatus;
use nalgebra::{Vector3, Vector6};

/// Scenes with a clearly non-zero optimal divergence, one per kind of binding limit.
fn scenes() -> Vec<(&'static str, Scene)> {
    let mut four = two_feet().to_vec();
    four.extend(two_hands_on_wall());
    vec![
        (
            "two feet, CoM ahead of the toes",
            (
                two_feet().to_vec(),
                Vector3::new(0.41, 0.0, COM_HEIGHT),
                static_w_d(),
            ),
        ),
        (
            "four contacts, hard forward and lateral acceleration",
            (
                four,
                Vector3::new(0.2, 0.05, COM_HEIGHT),
                w_d_for_acceleration(Vector3::new(4.0, -2.0, 1.0)),
            ),
        ),
        (
            "one hand, no demand",
            (
                vec![hand_on_wall(Vector3::new(0.5, -0.2, 1.3))],
                Vector3::new(0.0, 0.0, COM_HEIGHT),
                Vector6::zeros(),
            ),
        ),
    ]
}

#[test]
fn random_rigid_rotations_rotate_w_div_and_keep_its_norm() {
    let mut rng = Lcg(0x5eed_2019);
    for (name, (contacts, com, w_d)) in scenes() {
        let reference = solve(&contacts, com, w_d);
        assert_eq!(reference.status, SolveStatus::Solved, "{name}");
        let norm = reference.w_div_norm();
        assert!(
            norm > 1.0,
            "{name}: the scene must diverge, |w_div| = {norm}"
        );
        for _ in 0..8 {
            let r = rng.rotation();
            let (rotated, com_r, w_d_r) = rotate_scene(&r, &contacts, &com, &w_d);
            let solution = solve(&rotated, com_r, w_d_r);
            assert_eq!(solution.status, SolveStatus::Solved, "{name}");
            assert!(
                (solution.w_div_norm() - norm).abs() <= REL_TOL * norm,
                "{name}: |w_div| {} vs {norm}",
                solution.w_div_norm()
            );
            let expected = rotate_wrench(&r, &reference.w_div);
            assert!(
                max_abs_diff(&solution.w_div, &expected) <= REL_TOL * norm,
                "{name}: w_div {:?} vs rotated {expected:?}",
                solution.w_div
            );
            let objective = reference.objective;
            assert!(
                (solution.objective - objective).abs() <= REL_TOL * objective,
                "{name}"
            );
        }
    }
}

#[test]
fn the_random_rotations_are_proper_and_varied() {
    // Guards the test above against a degenerate generator (e.g. always the identity).
    let mut rng = Lcg(0x5eed_2019);
    let mut smallest_angle = f64::INFINITY;
    for _ in 0..8 {
        let r = rng.rotation();
        assert!((r.transpose() * r - nalgebra::Matrix3::identity()).amax() <= 1e-12);
        assert!((r.determinant() - 1.0).abs() <= 1e-12);
        let angle = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
        smallest_angle = smallest_angle.min(angle);
    }
    assert!(
        smallest_angle > 0.1,
        "a near-identity rotation tests nothing"
    );
}
