//! In zero gravity and without contact, a positive torque (or force, for `d`) on one joint,
//! applied for 20 ms from rest, increases that joint's coordinate, and — being an internal torque
//! — leaves the CoM at rest (|v_CoM| < 1e-6 m/s; the integrator drift measured is ~5e-9 m/s). Checked for each of the 24 joints.

use mcdcm_plant::{Environment, NUM_JOINTS, Plant, PlantConfig};

#[test]
fn positive_joint_torque_increases_the_joint_and_keeps_momentum() {
    let config = PlantConfig {
        gravity: 0.0,
        ..PlantConfig::toro()
    };
    let env = Environment {
        ground_height: None,
        ..Environment::default()
    };
    for j in 0..NUM_JOINTS {
        let mut plant = Plant::new(&config, &env).expect("plant");
        let q0 = plant.joint_positions();
        let mut tau = [0.0; NUM_JOINTS];
        tau[j] = if j % 6 == 2 { 20.0 } else { 2.0 };
        for _ in 0..20 {
            plant.step(&tau, 1e-3).expect("step");
        }
        let q = plant.joint_positions();
        let qd = plant.joint_velocities();
        assert!(q[j] - q0[j] > 1e-5, "joint {j}: moved {} ", q[j] - q0[j]);
        assert!(qd[j] > 0.0, "joint {j}: velocity {}", qd[j]);
        let v = plant.com_velocity().norm();
        assert!(v < 1e-6, "joint {j}: CoM velocity {v}");
    }
}
