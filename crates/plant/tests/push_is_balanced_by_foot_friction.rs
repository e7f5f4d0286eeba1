//! A constant 10 N push along +x on the standing robot's torso (PD + feed-forward as in the
//! standing test) is taken up by friction at the feet: over the second second the measured foot
//! forces (normal and friction, averaged) satisfy Newton's law for the whole body,
//! Σ f + f_push + m g = m Δv_CoM / T, within 0.5 N per axis; friction opposes the push
//! (Σ f_x < −5 N), and the robot has not fallen. Run with 1 and 2 rapier substeps per step (the
//! friction readout is scaled from the last substep).

mod common;

use common::StandingPd;
use mcdcm_plant::{Environment, Plant, PlantConfig};
use nalgebra::Vector3;

#[test]
fn push_on_the_torso_is_balanced_by_foot_friction() {
    for substeps in [1, 2] {
        push_with(substeps);
    }
}

fn push_with(substeps: usize) {
    let config = PlantConfig {
        solver_iterations: substeps,
        ..PlantConfig::toro()
    };
    let mut plant = Plant::new(&config, &Environment::default()).expect("plant");
    let controller = StandingPd::new(&config, &plant);
    plant.set_base_external_force(Vector3::new(10.0, 0.0, 0.0));
    let weight = config.total_mass * config.gravity;
    let mut sum = Vector3::zeros();
    let mut v_start = Vector3::zeros();
    let steps = 2000;
    for i in 0..steps {
        let tau = controller.torques(&plant);
        plant.step(&tau, 1e-3).expect("step");
        if i == steps - 1001 {
            v_start = plant.com_velocity();
        }
        if i >= steps - 1000 {
            sum += (0..2)
                .map(|l| plant.contact_wrench(l).force)
                .sum::<Vector3<f64>>();
        }
    }
    let f = sum / 1000.0;
    // Newton over the window: m Δv_CoM / 1 s = push + Σ foot forces + m g.
    let dv = plant.com_velocity() - v_start;
    eprintln!(
        "push ({substeps} substeps): mean foot force {f:?} N, m dv/T {:?} N, base z {:.4} m",
        config.total_mass * dv,
        plant.base_pose().translation.z
    );
    let residual = f + Vector3::new(10.0, 0.0, -weight) - config.total_mass * dv;
    assert!(residual.amax() < 0.5, "Newton residual {residual:?} N");
    assert!(f.x < -5.0, "friction does not oppose the push: {f:?}");
    assert!(plant.base_pose().translation.z > 0.88, "fallen");
}
