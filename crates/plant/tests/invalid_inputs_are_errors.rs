//! Bad inputs are `Err` values naming what is wrong, never panics or NaN states: limbs heavier
//! than the robot, a non-positive time step, a NaN torque, a degenerate wall, sphere or loose box.

use mcdcm_plant::{EnvBox, EnvSphere, Environment, NUM_JOINTS, Plant, PlantConfig, PlantError};
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn invalid_configuration_and_inputs_are_rejected() {
    let heavy = PlantConfig {
        total_mass: 20.0,
        ..PlantConfig::toro()
    };
    assert!(matches!(
        Plant::new(&heavy, &Environment::default()),
        Err(PlantError::NoTorsoMass { .. })
    ));
    let wall = Environment {
        boxes: vec![EnvBox {
            center: Vector3::zeros(),
            size: Vector3::new(0.0, 1.0, 1.0),
            rotation: UnitQuaternion::identity(),
        }],
        ..Environment::default()
    };
    assert!(matches!(
        Plant::new(&PlantConfig::toro(), &wall),
        Err(PlantError::InvalidEnvironment { kind: "box", .. })
    ));
    let ball = Environment {
        spheres: vec![EnvSphere {
            center: Vector3::zeros(),
            radius: -1.0,
        }],
        ..Environment::default()
    };
    assert!(matches!(
        Plant::new(&PlantConfig::toro(), &ball),
        Err(PlantError::InvalidEnvironment { kind: "sphere", .. })
    ));

    let mut plant = Plant::new(&PlantConfig::toro(), &Environment::default()).expect("plant");
    let tau = [0.0; NUM_JOINTS];
    assert_eq!(
        plant.step(&tau, 0.0),
        Err(PlantError::InvalidTimeStep { dt: 0.0 })
    );
    let mut bad = tau;
    bad[7] = f64::NAN;
    assert!(matches!(
        plant.step(&bad, 1e-3),
        Err(PlantError::NonFiniteInput { joint: 7, .. })
    ));
    assert!(
        plant
            .add_loose_box(&Vector3::zeros(), &Vector3::new(0.1, 0.1, 0.1), 0.0)
            .is_err()
    );
    assert_eq!(plant.time(), 0.0, "rejected steps do not advance time");
}
