//! Hand-derived instances of the Sec. V-C wrench QP solved by `ActiveSetSolver`.
//!
//! Expected physics: two feet under a centred CoM carry TORO's weight exactly (|w_div| ≤ 1e-6);
//! a CoM 30 cm ahead of the toes cannot be held (|w_div| > w_div,max = 1); with the CoM at the
//! contact point the QP decouples and the divergent wrench is the distance to the clamped limit
//! (f_z cap 900 N, friction pyramid μ = 0.4, hand minimum push 20 N), to 1e-6 relative. Every
//! returned wrench satisfies its 12 inequalities within 1e-7, warm and cold starts agree, and
//! degenerate or broken input never panics.

mod common_active_set;

use common_active_set::{
    GRAVITY, MASS, Q_TORO, W_DIV_MAX, flat, foot_limits, hand_limits, max_violation,
    reference_wrench,
};
use mcdcm_wrench::{
    ActiveSetSolver, ContactLimits, SolveStatus, WrenchContact, WrenchProblem, WrenchSolution,
    WrenchSolver,
};
use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// Solves cold and warm (twice, so the second uses the remembered active set) and checks that
/// all three agree and satisfy the constraints; returns the cold solution.
fn solve_checked(contacts: &[WrenchContact], com: [f64; 3], w_d: Vector6<f64>) -> WrenchSolution {
    let problem = WrenchProblem {
        contacts,
        com: Vector3::from(com),
        w_d,
        q_diag: Q_TORO,
    };
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let sol = cold.solve(&problem);
    assert_eq!(sol.status, SolveStatus::Solved);
    assert_eq!(sol.count, contacts.len());
    let violation = max_violation(contacts, &sol);
    assert!(violation <= 1e-7, "constraint violated by {violation:e}");
    let mut warm = ActiveSetSolver::new();
    warm.solve(&problem);
    let again = warm.solve(&problem);
    assert!(warm.last_warm_started());
    assert_eq!(
        warm.last_iterations(),
        0,
        "the remembered active set is already optimal"
    );
    assert!((again.w_div_norm() - sol.w_div_norm()).abs() <= 1e-9 * (1.0 + sol.w_div_norm()));
    assert!(max_violation(contacts, &again) <= 1e-7);
    // The reported numbers are consistent with the wrenches.
    let q = Vector6::from(Q_TORO);
    assert!(
        (sol.objective - 0.5 * sol.w_div.dot(&q.component_mul(&sol.w_div))).abs()
            <= 1e-9 * (1.0 + sol.objective)
    );
    sol
}

fn two_feet() -> [WrenchContact; 2] {
    [
        flat([0.0, 0.113, 0.0], foot_limits()),
        flat([0.0, -0.113, 0.0], foot_limits()),
    ]
}

fn weight() -> Vector6<f64> {
    reference_wrench(Vector3::zeros())
}

#[test]
fn two_feet_carry_the_weight_under_a_centred_com() {
    let sol = solve_checked(&two_feet(), [0.03, 0.0, 0.9], weight());
    assert!(sol.w_div_norm() <= 1e-6, "|w_div| = {:e}", sol.w_div_norm());
    assert!(sol.is_feasible(W_DIV_MAX));
    // By symmetry each foot carries half the weight, its CoP under the CoM.
    for w in &sol.wrenches[..2] {
        assert!((w[2] - 0.5 * MASS * GRAVITY).abs() < 1e-3, "f_z = {}", w[2]);
        assert!(
            (-w[4] / w[2] - 0.03).abs() < 1e-6,
            "CoP x = {}",
            -w[4] / w[2]
        );
    }
}

#[test]
fn com_30_cm_ahead_of_the_toes_is_infeasible() {
    let sol = solve_checked(&two_feet(), [0.41, 0.0, 0.9], weight());
    assert!(sol.w_div_norm() > 1.0, "|w_div| = {}", sol.w_div_norm());
    assert!(!sol.is_feasible(W_DIV_MAX));
    // The divergence is mostly the tipping torque about y: a lower bound is the torque the
    // weight would need at the toes, reduced by what trading force error for torque can save.
    assert!(sol.w_div_norm() > 10.0);
}

#[test]
fn normal_force_is_capped_at_fz_max() {
    // One foot, CoM above the centre of the CoP box, asked for 1200 N: it gives 900 N.
    let foot = [flat([0.0, 0.0, 0.0], foot_limits())];
    let w_d = Vector6::new(0.0, 0.0, 1200.0, 0.0, 0.0, 0.0);
    let sol = solve_checked(&foot, [0.03, 0.0, 0.9], w_d);
    let expected = Vector6::new(0.0, 0.0, -300.0, 0.0, 0.0, 0.0);
    assert!(
        (sol.w_div - expected).norm() <= 1e-6 * 300.0,
        "w_div = {}",
        sol.w_div
    );
    assert!((sol.wrenches[0][2] - 900.0).abs() <= 1e-9 * 900.0);
    assert!((sol.objective - 0.5 * 1e2 * 300.0 * 300.0).abs() <= 1e-6 * sol.objective);
}

#[test]
fn excess_tangential_force_is_projected_onto_the_friction_pyramid() {
    // CoM at the contact point, so torques decouple from forces. Asked for (f_x, f_z) =
    // (300, 500) N with μ = 0.4: the nearest point of f_x ≤ μ f_z is at distance
    // (300 − 0.4·500)/√(1 + 0.4²).
    let foot = [flat([0.0, 0.0, 0.0], foot_limits())];
    let w_d = Vector6::new(300.0, 0.0, 500.0, 0.0, 0.0, 0.0);
    let sol = solve_checked(&foot, [0.0, 0.0, 0.0], w_d);
    let expected = 100.0 / (1.0f64 + 0.16).sqrt();
    assert!(
        (sol.w_div_norm() - expected).abs() <= 1e-6 * expected,
        "|w_div| = {}",
        sol.w_div_norm()
    );
    let w = sol.wrenches[0];
    assert!((w[0] - 0.4 * w[2]).abs() <= 1e-7, "on the pyramid's edge");
    assert!((w[2] - 620.0 / 1.16).abs() <= 1e-6 * 500.0);
}

#[test]
fn a_free_hand_pushes_at_least_its_minimum_force() {
    // w_d = 0, one hand on a wall (normal −y): it must push 20 N, so |w_div| = 20 N.
    let wall = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let hand = [WrenchContact {
        position: Vector3::new(0.3, 0.4, 1.2),
        rotation: *wall.to_rotation_matrix().matrix(),
        limits: hand_limits(),
    }];
    let sol = solve_checked(&hand, [0.3, 0.4, 1.2], Vector6::zeros());
    assert!(
        (sol.w_div_norm() - 20.0).abs() <= 1e-6 * 20.0,
        "|w_div| = {}",
        sol.w_div_norm()
    );
    assert!((sol.w_div - Vector6::new(0.0, -20.0, 0.0, 0.0, 0.0, 0.0)).norm() <= 1e-5);
    assert!((sol.objective - 0.5 * 1e2 * 400.0).abs() <= 1e-6 * 2e4);
}

#[test]
fn opposing_hands_cancel_their_minimum_forces() {
    // Two hands on facing walls along one line through the CoM: internal forces cancel.
    let into = |sign: f64| {
        *UnitQuaternion::from_axis_angle(&Vector3::x_axis(), sign * std::f64::consts::FRAC_PI_2)
            .to_rotation_matrix()
            .matrix()
    };
    let hands = [
        WrenchContact {
            position: Vector3::new(0.2, 0.4, 1.1),
            rotation: into(1.0),
            limits: hand_limits(),
        },
        WrenchContact {
            position: Vector3::new(0.2, -0.4, 1.1),
            rotation: into(-1.0),
            limits: hand_limits(),
        },
    ];
    let sol = solve_checked(&hands, [0.1, 0.0, 0.9], Vector6::zeros());
    assert!(sol.w_div_norm() <= 1e-6, "|w_div| = {:e}", sol.w_div_norm());
}

#[test]
fn degenerate_limits_are_handled() {
    // f_z,min = f_z,max and a zero-width CoP box make pairs of rows linearly dependent; τ_z,max = 0
    // pins τ_z. The single foot then gives exactly 500 N with its CoP at (0.02, 0).
    let limits = ContactLimits {
        fz_min: 500.0,
        fz_max: 500.0,
        tau_z_max: 0.0,
        cop_min: [0.02, 0.0],
        cop_max: [0.02, 0.0],
        ..foot_limits()
    };
    let foot = [flat([0.0, 0.0, 0.0], limits)];
    let sol = solve_checked(&foot, [0.02, 0.0, 0.9], weight());
    let expected = MASS * GRAVITY - 500.0;
    assert!(
        (sol.w_div_norm() - expected).abs() <= 1e-6 * expected,
        "|w_div| = {}",
        sol.w_div_norm()
    );
}

#[test]
fn a_frictionless_contact_only_pushes_along_its_normal() {
    // μ = 0 turns the four pyramid rows into two pairs of opposite rows (f_x = f_y = 0): asked
    // for 100 N sideways with the CoM at the contact, all 100 N diverge.
    let limits = ContactLimits {
        mu: 0.0,
        ..foot_limits()
    };
    let foot = [flat([0.0, 0.0, 0.0], limits)];
    let w_d = Vector6::new(100.0, 0.0, 500.0, 0.0, 0.0, 0.0);
    let sol = solve_checked(&foot, [0.0, 0.0, 0.0], w_d);
    assert!(
        (sol.w_div - Vector6::new(-100.0, 0.0, 0.0, 0.0, 0.0, 0.0)).norm() <= 1e-6 * 100.0,
        "w_div = {}",
        sol.w_div
    );
}

#[test]
fn inconsistent_or_broken_input_fails_without_panicking() {
    let mut solver = ActiveSetSolver::new();
    let bad_limits = ContactLimits {
        fz_min: 600.0,
        fz_max: 500.0,
        ..foot_limits()
    };
    let contacts = [flat([0.0, 0.0, 0.0], bad_limits)];
    let problem = WrenchProblem {
        contacts: &contacts,
        com: Vector3::new(0.0, 0.0, 0.9),
        w_d: weight(),
        q_diag: Q_TORO,
    };
    assert_eq!(solver.solve(&problem).status, SolveStatus::Failed);
    let nan = [flat([f64::NAN, 0.0, 0.0], foot_limits())];
    let problem = WrenchProblem {
        contacts: &nan,
        ..problem
    };
    assert_eq!(solver.solve(&problem).status, SolveStatus::Failed);
    let five = [flat([0.0, 0.0, 0.0], foot_limits()); 5];
    let problem = WrenchProblem {
        contacts: &five,
        ..problem
    };
    assert_eq!(solver.solve(&problem).status, SolveStatus::Failed);
    let negative_q = WrenchProblem {
        contacts: &two_feet(),
        q_diag: [-1.0; 6],
        ..problem
    };
    assert_eq!(solver.solve(&negative_q).status, SolveStatus::Failed);
    // After all that the solver still works.
    let feet = two_feet();
    let good = WrenchProblem {
        contacts: &feet,
        ..problem
    };
    let sol = solver.solve(&good);
    assert!(sol.is_feasible(W_DIV_MAX));
}

#[test]
fn no_contacts_leave_the_whole_reference_wrench_divergent() {
    let mut solver = ActiveSetSolver::new();
    let problem = WrenchProblem {
        contacts: &[],
        com: Vector3::new(0.0, 0.0, 0.9),
        w_d: weight(),
        q_diag: Q_TORO,
    };
    let sol = solver.solve(&problem);
    assert_eq!(sol.status, SolveStatus::Solved);
    assert_eq!(sol.count, 0);
    assert!((sol.w_div + weight()).norm() == 0.0);
}
