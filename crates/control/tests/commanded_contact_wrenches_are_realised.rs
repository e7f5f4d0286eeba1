//! Sign check of τ = −Σ J_kᵀ F_k: with the CoM reference 3 cm towards the left foot,
//! x_d = (0.03, 0.03, 0.9) m, the QP loads the feet unequally; after 3 s of standing the wrench
//! the plant measures on each foot (force, torque about the end-effector point, mean of the last
//! second) equals the commanded F_k within 1 % of the weight per force component and 0.5 N·m
//! per torque component; the left foot carries more (by > 10 N) and both feet roll their CoP
//! towards +y (τ_x > 5 N·m: the least-norm regularisation shares the shift between load and
//! CoP), so the combined CoP lies under the CoM, y within 2 mm of 0.03 m; the CoM is within
//! 1 cm of x_d. Pushing with +F_k instead of −F_k would invert the loads and fall.

mod common;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::{Vector3, Vector6};

#[test]
fn feet_carry_the_commanded_unequal_wrenches() {
    let (config, mut plant, mut controller) = common::setup(BalanceGains::with_k_xi(2.0));
    let reference = ComReference::constant(Vector3::new(0.03, 0.03, 0.9));
    let weight = config.total_mass * config.gravity;
    let steps = 3000;
    let (mut measured, mut commanded) = ([Vector6::zeros(); 2], [Vector6::zeros(); 2]);
    for i in 0..steps {
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, 1e-3).expect("step");
        if i >= steps - 1000 {
            for l in 0..2 {
                let w = plant.contact_wrench(l);
                measured[l] += Vector6::new(
                    w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z,
                ) / 1000.0;
                commanded[l] += controller.commanded_limb_wrench(l) / 1000.0;
            }
        }
    }
    let com_err = (plant.com() - reference.position).norm();
    for l in 0..2 {
        eprintln!(
            "foot {l}: measured {:.2?}, commanded {:.2?}",
            measured[l].as_slice(),
            commanded[l].as_slice()
        );
    }
    // Combined CoP y = Σ (p_y f_z + τ_x) / Σ f_z over the two feet.
    let (mut moment, mut fz) = (0.0, 0.0);
    for l in 0..2 {
        let p = plant.end_effector_pose(l).translation.vector;
        moment += p.y * measured[l][2] + measured[l][3];
        fz += measured[l][2];
    }
    let cop_y = moment / fz;
    eprintln!(
        "left foot share {:.3}, combined CoP y {cop_y:.4} m, CoM {:.4?} m",
        measured[1][2] / weight,
        plant.com().as_slice()
    );
    for l in 0..2 {
        let d = measured[l] - commanded[l];
        assert!(
            d.fixed_rows::<3>(0).amax() < 0.01 * weight,
            "foot {l} force: measured {:?} vs commanded {:?}",
            measured[l],
            commanded[l]
        );
        assert!(
            d.fixed_rows::<3>(3).amax() < 0.5,
            "foot {l} torque: measured {:?} vs commanded {:?}",
            measured[l],
            commanded[l]
        );
    }
    assert!(
        measured[1][2] > measured[0][2] + 10.0,
        "left foot does not carry more"
    );
    assert!(
        measured[0][3] > 5.0 && measured[1][3] > 5.0,
        "CoP not rolled towards +y"
    );
    assert!((cop_y - 0.03).abs() < 2e-3, "combined CoP y {cop_y} m");
    assert!(com_err < 0.01, "CoM error {com_err} m");
}
