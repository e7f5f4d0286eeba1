//! Issue 12: a steady force on the robot besides the commanded contact forces (here 20 N along
//! +x on the torso from t = 0.5 s, standing on two feet, the paper's K_ξ = 0.3 1/s) is
//! estimated by the controller's force observer and cancelled: after 5 s the estimate is the
//! force to 1 N and the CoM is within 3 mm of its reference. Without the observer
//! (`observer_rate` = 0) the DCM law alone leaves the steady error b d / (m K_ξ) ≈ 26 cm in
//! theory — here more than 5 cm after 5 s, the defect that let step_over fall with K_ξ = 0.3
//! (a 2–3.5 N shortfall of the contact forces in σ3).

mod common;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::Vector3;

/// CoM error (m) and the observer's estimate (N) after 5.5 s with a 20 N push from 0.5 s.
fn steady_force(observer_rate: f64) -> (f64, Vector3<f64>) {
    let gains = BalanceGains {
        observer_rate,
        ..BalanceGains::with_k_xi(0.3)
    };
    let (_config, mut plant, mut controller) = common::setup(gains);
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let dt = 1e-3;
    for i in 0..5500 {
        let t = i as f64 * dt;
        plant.set_base_external_force(if t >= 0.5 {
            Vector3::new(20.0, 0.0, 0.0)
        } else {
            Vector3::zeros()
        });
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, dt).expect("step");
        if (plant.com() - reference.position).norm() > 0.3 {
            break;
        }
    }
    let err = (plant.com() - reference.position).norm();
    let d = controller.disturbance_estimate();
    eprintln!("observer rate {observer_rate}: CoM error {err:.4} m, estimate {d:?} N");
    (err, d)
}

#[test]
fn a_steady_push_is_estimated_and_cancelled() {
    let (err, d) = steady_force(BalanceGains::default().observer_rate);
    assert!(
        (d - Vector3::new(20.0, 0.0, 0.0)).norm() < 1.0,
        "estimate {d:?}"
    );
    assert!(err < 0.003, "CoM error {err} m");
}

#[test]
fn without_the_observer_the_dcm_law_leaves_a_large_error() {
    let (err, d) = steady_force(0.0);
    assert_eq!(d, Vector3::zeros());
    assert!(err > 0.05, "CoM error {err} m");
}
