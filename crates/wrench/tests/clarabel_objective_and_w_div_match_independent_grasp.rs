//! The reported w_div equals G w − w_d recomputed with G_k written out from the paper's formula
//! [[R, 0], [[(p − x_d)×] R, R]] (so `grasp_block` is checked too), and the reported objective
//! equals ½ w_divᵀ Q w_div, both to 1e-12 relative, on tilted multi-contact scenes.

mod common_clarabel;

use common_clarabel::*;
use mcdcm_wrench::{SolveStatus, WrenchContact, grasp_block};
use nalgebra::{Matrix6, Vector3};

/// Four contacts with random frames near TORO's stance, a random CoM and a random demand.
fn random_scene(rng: &mut Lcg) -> Scene {
    let mut contacts: Vec<WrenchContact> = two_feet().to_vec();
    contacts.extend(two_hands_on_wall());
    for c in &mut contacts {
        c.rotation = rng.rotation() * c.rotation;
        c.position += Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 0.2;
    }
    let com = Vector3::new(0.4 * rng.uniform(), 0.2 * rng.uniform() - 0.1, COM_HEIGHT);
    let acc = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 6.0
        - Vector3::new(3.0, 3.0, 3.0);
    (contacts, com, w_d_for_acceleration(acc))
}

#[test]
fn hand_written_grasp_matrix_matches_the_library_one() {
    // A concrete block worked by hand: R = wall frame, p − x_d = (0.42, 0.25, 0.45).
    let hand = hand_on_wall(Vector3::new(0.62, 0.25, 1.35));
    let com = Vector3::new(0.2, 0.0, COM_HEIGHT);
    // Columns of R: x_c = e_z, y_c = e_y, z_c = −e_x. Lever block [(a)×] R with a = (0.42,
    // 0.25, 0.45): a × e_z = (0.25, −0.42, 0), a × e_y = (−0.45, 0, 0.42), a × (−e_x) =
    // (0, −0.45, 0.25).
    let mut expected = Matrix6::zeros();
    let rows: [[f64; 6]; 6] = [
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.25, -0.45, 0.0, 0.0, 0.0, -1.0],
        [-0.42, 0.0, -0.45, 0.0, 1.0, 0.0],
        [0.0, 0.42, 0.25, 1.0, 0.0, 0.0],
    ];
    for (i, row) in rows.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            expected[(i, j)] = *v;
        }
    }
    assert!((grasp_by_hand(&hand, &com) - expected).amax() <= 1e-15);
    assert!((grasp_block(&hand, &com) - expected).amax() <= 1e-15);
}

#[test]
fn reported_w_div_and_objective_match_an_independent_recomputation() {
    let mut rng = Lcg(42);
    let mut diverging = 0;
    for _ in 0..20 {
        let (contacts, com, w_d) = random_scene(&mut rng);
        for count in 1..=contacts.len() {
            let stance = &contacts[..count];
            let solution = solve(stance, com, w_d);
            assert_eq!(solution.status, SolveStatus::Solved);
            assert_eq!(solution.count, count);

            let w_div = wrench_at_com(stance, &com, &solution) - w_d;
            let scale = w_d.norm().max(1.0);
            assert!(
                max_abs_diff(&solution.w_div, &w_div) <= 1e-12 * scale,
                "reported {:?} vs recomputed {w_div:?}",
                solution.w_div
            );
            let objective = weighted_half_square(&solution.w_div);
            assert!(
                (solution.objective - objective).abs() <= 1e-12 * objective.max(1.0),
                "reported J = {} vs ½ w_divᵀ Q w_div = {objective}",
                solution.objective
            );
            assert!(max_violation(stance, &solution) <= 1e-7);
            if solution.w_div_norm() > W_DIV_MAX {
                diverging += 1;
            }
        }
    }
    // Make sure the sample is not all trivially reachable demands (w_div = 0).
    assert!(diverging >= 10, "only {diverging} diverging cases");
}
