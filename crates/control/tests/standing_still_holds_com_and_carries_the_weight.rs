//! Issue 6 acceptance: the balance controller (DCM force (13) with the paper's K_ξ = 0.3 1/s,
//! torso PD, wrench QP, τ = −Σ Jᵀ F) keeps the floating TORO plant standing 5 s at 1 kHz on a
//! constant reference x_d = (0.03, 0, 0.9) m: not fallen (base z > 0.85 m), CoM within 1 cm of
//! x_d throughout, torso tilt < 1°, and over the last second the measured ground reaction equals
//! m g within 1 % and each foot's measured normal force equals the commanded one within 5 %
//! (the sign check of τ = −Jᵀ F: the legs push the ground with −F).

mod common;

use std::time::Instant;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::Vector3;

#[test]
fn standing_five_seconds_holds_com_and_carries_the_weight() {
    let (config, mut plant, mut controller) = common::setup(BalanceGains::default());
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let weight = config.total_mass * config.gravity;
    let (dt, steps) = (1e-3, 5000);
    let (mut max_com_err, mut max_tilt): (f64, f64) = (0.0, 0.0);
    let (mut sum_fz, mut sum_measured, mut sum_commanded) = (0.0, [0.0; 2], [0.0; 2]);
    let mut tick_time = 0.0;
    for i in 0..steps {
        let state = RobotState::from_plant(&plant);
        let start = Instant::now();
        let tau = *controller.tick(&state, &reference);
        tick_time += start.elapsed().as_secs_f64();
        plant.step(&tau, dt).expect("step");
        let com_err = (plant.com() - reference.position).norm();
        max_com_err = max_com_err.max(com_err);
        max_tilt = max_tilt.max(plant.base_pose().rotation.angle());
        if i >= steps - 1000 {
            for l in 0..2 {
                let w = plant.contact_wrench(l);
                sum_fz += w.force.z;
                sum_measured[l] += w.force.z;
                sum_commanded[l] += controller.commanded_limb_wrench(l)[2];
            }
        }
    }
    let grf = sum_fz / 1000.0;
    let solution = controller.last_solution().expect("solution");
    eprintln!(
        "standing (K_xi 0.3): GRF / weight = {:.5}, max CoM error {:.2e} m, max tilt {:.3} deg, \
         feet measured {:.1} / {:.1} N vs commanded {:.1} / {:.1} N, |w_div| {:.2e}, \
         base z {:.4} m, tick {:.1} us",
        grf / weight,
        max_com_err,
        max_tilt.to_degrees(),
        sum_measured[0] / 1000.0,
        sum_measured[1] / 1000.0,
        sum_commanded[0] / 1000.0,
        sum_commanded[1] / 1000.0,
        solution.w_div_norm(),
        plant.base_pose().translation.z,
        tick_time / steps as f64 * 1e6
    );
    assert!(plant.base_pose().translation.z > 0.85, "fallen");
    assert!(max_com_err < 0.01, "CoM error {max_com_err} m");
    assert!(max_tilt < 1f64.to_radians(), "tilt {max_tilt} rad");
    assert!(
        (grf / weight - 1.0).abs() < 0.01,
        "GRF {grf} N vs {weight} N"
    );
    for l in 0..2 {
        let (m, c) = (sum_measured[l], sum_commanded[l]);
        assert!(
            (m / c - 1.0).abs() < 0.05,
            "foot {l}: measured {m} vs commanded {c}"
        );
    }
}
