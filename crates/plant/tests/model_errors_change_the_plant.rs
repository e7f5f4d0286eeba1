//! The plant-only model errors ([`ModelError`]): a mass scale of 1.1 makes rapier's bodies weigh
//! 1.1 × 76.4 kg and carry 1.1 × the nominal inertias; a CoM offset moves rapier's torso CoM by
//! the offset (rotated with the torso); the friction μ decides whether the standing robot's
//! feet slide under a 10 N push on the torso (μ N = 3.7 N < |F| slides about 0.1 m in 1.5 s,
//! μ N = 75 N > |F| holds within 0.5 mm); out-of-range
//! values are errors naming the field and value; the defaults build exactly today's plant.

mod common;

use common::StandingPd;
use mcdcm_plant::{Environment, ModelError, Plant, PlantConfig, PlantError};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn plant_with(e: ModelError) -> Plant {
    let config = e.apply(&PlantConfig::toro()).expect("valid model error");
    Plant::new(&config, &Environment::default()).expect("plant")
}

#[test]
fn defaults_build_the_nominal_plant() {
    let nominal = PlantConfig::toro();
    assert_eq!(ModelError::default().apply(&nominal).unwrap(), nominal);
    assert!(ModelError::default().is_nominal());
}

#[test]
fn mass_scale_scales_every_body_as_rapier_sees_it() {
    let nominal = plant_with(ModelError::default());
    let heavy = plant_with(ModelError {
        mass_scale: 1.1,
        ..ModelError::default()
    });
    let m = heavy.total_mass();
    assert!((m - 1.1 * 76.4).abs() < 1e-9, "rapier mass {m} kg");
    assert!((nominal.total_mass() - 76.4).abs() < 1e-9);
    let (c0, i0) = nominal.torso_mass_properties();
    let (c1, i1) = heavy.torso_mass_properties();
    assert!((i1 - 1.1 * i0).amax() < 1e-9, "torso inertia {i1} vs {i0}");
    assert!((c1 - c0).amax() < 1e-12, "the CoM stays: {c1} vs {c0}");
    // The whole-body CoM stays at the planning CoM (every mass scales alike).
    assert!((heavy.com() - Vector3::new(0.03, 0.0, 0.9)).amax() < 1e-9);
}

#[test]
fn com_offset_moves_rapiers_torso_com_in_the_torso_frame() {
    let offset = Vector3::new(0.02, -0.01, 0.03);
    let e = ModelError {
        com_offset: offset,
        ..ModelError::default()
    };
    let (mut nominal, mut shifted) = (plant_with(ModelError::default()), plant_with(e));
    let (c0, _) = nominal.torso_mass_properties();
    let (c1, _) = shifted.torso_mass_properties();
    assert!((c1 - c0 - offset).amax() < 1e-12, "{c1} - {c0}");
    // Turned 90° about z, the offset turns with the torso: (x, y) → (−y, x).
    let q = PlantConfig::toro().nominal_posture().q;
    let turned = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 1.2),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
    );
    nominal.set_configuration(&turned, &q).unwrap();
    shifted.set_configuration(&turned, &q).unwrap();
    let d = shifted.torso_mass_properties().0 - nominal.torso_mass_properties().0;
    assert!((d - Vector3::new(0.01, 0.02, 0.03)).amax() < 1e-12, "{d}");
}

/// How far the feet move (m) in 1.5 s of standing under a 10 N push along +x on the torso.
fn feet_drift(friction: f64) -> f64 {
    let e = ModelError {
        friction,
        ..ModelError::default()
    };
    let config = e.apply(&PlantConfig::toro()).unwrap();
    let mut plant = Plant::new(&config, &Environment::default()).unwrap();
    let controller = StandingPd::new(&config, &plant);
    for _ in 0..200 {
        let tau = controller.torques(&plant);
        plant.step(&tau, 1e-3).unwrap();
    }
    let start = plant.end_effector_pose(0).translation.x;
    plant.set_base_external_force(Vector3::new(10.0, 0.0, 0.0));
    for _ in 0..1500 {
        let tau = controller.torques(&plant);
        plant.step(&tau, 1e-3).unwrap();
    }
    plant.end_effector_pose(0).translation.x - start
}

#[test]
fn friction_decides_whether_the_feet_slide() {
    // N ≈ 76.4 kg · 9.81 m/s² = 749 N: μ = 0.005 gives 3.7 N < 10 N, μ = 0.1 gives 75 N > 10 N.
    // (Near μ N = 10 N the sway of the PD-held body adds tangential force: μ = 0.03 still
    // creeps 4.5 mm, μ = 0.05 1.9 mm; from μ = 0.1 the feet move as little as at μ = 0.4.)
    let slides = feet_drift(0.005);
    let holds = feet_drift(0.1);
    eprintln!("10 N push: feet drift {slides:.4} m at mu 0.005, {holds:.6} m at mu 0.1");
    assert!(
        slides > 0.05,
        "μ N = 3.7 N < 10 N: the feet slide ({slides} m)"
    );
    assert!(
        holds.abs() < 5e-4,
        "μ N = 75 N > 10 N: the feet hold ({holds} m)"
    );
}

#[test]
fn bad_values_are_errors_with_field_and_value() {
    let cases: [(ModelError, &str, f64); 6] = [
        (
            ModelError {
                friction: 0.0,
                ..ModelError::default()
            },
            "friction",
            0.0,
        ),
        (
            ModelError {
                friction: 2.5,
                ..ModelError::default()
            },
            "friction",
            2.5,
        ),
        (
            ModelError {
                mass_scale: 3.0,
                ..ModelError::default()
            },
            "mass_scale",
            3.0,
        ),
        (
            ModelError {
                mass_scale: 0.4,
                ..ModelError::default()
            },
            "mass_scale",
            0.4,
        ),
        (
            ModelError {
                com_offset: Vector3::new(0.0, 0.2, 0.0),
                ..ModelError::default()
            },
            "com_offset.y",
            0.2,
        ),
        (
            ModelError {
                com_offset: Vector3::new(0.0, 0.0, -0.11),
                ..ModelError::default()
            },
            "com_offset.z",
            -0.11,
        ),
    ];
    for (e, field, value) in cases {
        match e.apply(&PlantConfig::toro()) {
            Err(PlantError::InvalidModelError {
                field: f, value: v, ..
            }) => {
                assert_eq!((f, v), (field, value));
            }
            other => panic!("{field} = {value}: {other:?}"),
        }
    }
    let nan = ModelError {
        mass_scale: f64::NAN,
        ..ModelError::default()
    };
    assert!(matches!(
        nan.validate(),
        Err(PlantError::InvalidModelError {
            field: "mass_scale",
            ..
        })
    ));
}
