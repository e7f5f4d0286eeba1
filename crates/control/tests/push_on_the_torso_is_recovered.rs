//! Issue 6 acceptance: a 15 N·s horizontal push on the torso (150 N along +x for 0.1 s, after
//! 1 s of standing) in double support is recovered by the balance controller with K_ξ = 2 1/s
//! (the DCM error decays at K_ξ, so the paper's 0.3 1/s would need ≈ 4 s to bring the CoM back
//! within 2 cm): not fallen, the CoM is back within 2 cm of x_d = (0.03, 0, 0.9) m no later than
//! 3 s after the push starts and stays there to the end (6 s), and the feet stay put (each foot
//! moves less than 5 mm and turns less than 1°); also a push along +y. With the paper's
//! K_ξ = 0.3 1/s the same forward push is survived too, but the CoM needs about 4 s (asserted:
//! at most 5 s) to come back within 2 cm: the slow pole of the closed loop is −K_ξ, and
//! 0.065 m · e^(−0.3 t) falls below 2 cm at t ≈ 3.9 s.

mod common;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::Vector3;

fn push(direction: Vector3<f64>, k_xi: f64, seconds: f64, max_recovery: f64) {
    let (_config, mut plant, mut controller) = common::setup(BalanceGains::with_k_xi(k_xi));
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let dt = 1e-3;
    let steps = (seconds / dt).round() as usize;
    let (t_push, t_end_push) = (1.0, 1.1);
    let mut last_out = t_push;
    let mut max_err: f64 = 0.0;
    let mut max_tilt: f64 = 0.0;
    let feet0 = [plant.end_effector_pose(0), plant.end_effector_pose(1)];
    let (mut foot_shift, mut foot_turn): (f64, f64) = (0.0, 0.0);
    for i in 0..steps {
        let t = i as f64 * dt;
        let force = if (t_push..t_end_push).contains(&t) {
            150.0 * direction
        } else {
            Vector3::zeros()
        };
        plant.set_base_external_force(force);
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, dt).expect("step");
        let err = (plant.com() - reference.position).norm();
        max_err = max_err.max(err);
        max_tilt = max_tilt.max(plant.base_pose().rotation.angle());
        for (l, f0) in feet0.iter().enumerate() {
            let f = plant.end_effector_pose(l);
            foot_shift = foot_shift.max((f.translation.vector - f0.translation.vector).norm());
            foot_turn = foot_turn.max(f.rotation.angle_to(&f0.rotation));
        }
        if err >= 0.02 {
            last_out = t + dt;
        }
    }
    let recovery = last_out - t_push;
    eprintln!(
        "push {direction:?}, K_xi {k_xi}: max CoM error {max_err:.4} m, max tilt {:.2} deg, back within 2 cm \
         {recovery:.3} s after the push started, final error {:.2e} m, base z {:.4} m, feet moved \
         {foot_shift:.2e} m and turned {:.3} deg",
        max_tilt.to_degrees(),
        (plant.com() - reference.position).norm(),
        plant.base_pose().translation.z,
        foot_turn.to_degrees()
    );
    assert!(plant.base_pose().translation.z > 0.85, "fallen");
    assert!(foot_shift < 5e-3, "a foot slid {foot_shift} m");
    assert!(
        foot_turn < 1f64.to_radians(),
        "a foot turned {foot_turn} rad"
    );
    assert!(recovery <= max_recovery, "recovery took {recovery} s");
}

#[test]
fn push_forward_is_recovered_within_three_seconds() {
    push(Vector3::x(), 2.0, 6.0, 3.0);
}

#[test]
fn push_sideways_is_recovered_within_three_seconds() {
    push(Vector3::y(), 2.0, 6.0, 3.0);
}

#[test]
fn push_forward_with_the_papers_gain_is_recovered_slowly() {
    push(Vector3::x(), 0.3, 9.0, 5.0);
}
