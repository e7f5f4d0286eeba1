//! A box wall and a sphere of the environment are fixed colliders: a 0.1 m, 1 kg box dropped
//! from 0.2 m onto each comes to rest on top (centre within 2 mm of top + 0.05 m, speed below
//! 1 cm/s after 1.5 s), and a box dropped next to them falls past their tops to the ground.

use mcdcm_plant::{EnvBox, EnvSphere, Environment, NUM_JOINTS, Plant, PlantConfig};
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn boxes_dropped_on_a_wall_and_a_sphere_rest_on_them() {
    let wall_top = 1.5;
    let sphere_top = 0.6;
    let env = Environment {
        ground_height: Some(0.0),
        boxes: vec![EnvBox {
            center: Vector3::new(3.0, 0.0, 0.75),
            size: Vector3::new(0.2, 2.0, 1.5),
            rotation: UnitQuaternion::identity(),
        }],
        spheres: vec![EnvSphere {
            center: Vector3::new(-3.0, 0.0, 0.3),
            radius: 0.3,
        }],
    };
    let mut plant = Plant::new(&PlantConfig::toro(), &env).expect("plant");
    assert_eq!(plant.num_environment_colliders(), 3);
    let size = Vector3::new(0.1, 0.1, 0.1);
    let on_wall = plant
        .add_loose_box(&Vector3::new(3.0, 0.0, wall_top + 0.25), &size, 1.0)
        .expect("box");
    let on_sphere = plant
        .add_loose_box(&Vector3::new(-3.0, 0.0, sphere_top + 0.25), &size, 1.0)
        .expect("box");
    let beside = plant
        .add_loose_box(&Vector3::new(3.0, 1.5, wall_top + 0.25), &size, 1.0)
        .expect("box");
    // The robot is left without torques; it collapses near the origin, far from the objects.
    let tau = [0.0; NUM_JOINTS];
    for _ in 0..1500 {
        plant.step(&tau, 1e-3).expect("step");
    }
    for (index, top) in [(on_wall, wall_top), (on_sphere, sphere_top)] {
        let (p, v) = plant.loose_box_state(index).expect("state");
        eprintln!(
            "box {index}: rests at z = {:.4} m (top {top} m), speed {:.2e} m/s",
            p.z,
            v.norm()
        );
        assert!((p.z - (top + 0.05)).abs() < 2e-3, "box {index} at {p}");
        assert!(v.norm() < 1e-2, "box {index} moving at {v}");
    }
    let (p, _) = plant.loose_box_state(beside).expect("state");
    assert!((p.z - 0.05).abs() < 2e-3, "box beside the wall at {p}");
}
