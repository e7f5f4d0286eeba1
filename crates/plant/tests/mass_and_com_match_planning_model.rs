//! In the nominal posture the plant's links sum to 76.4 kg (to 1e-9 kg, as rapier sees them) and
//! the whole-body CoM sits at the planning CoM (0.03, 0, 0.9) m to 1e-9 m; the feet are at
//! (0, ∓0.113, 0) m and the hands at (0.03, ∓0.25, 0.85) m. The link positions are recomputed here
//! independently with eq. (23) and rotation matrices written out by hand.

use mcdcm_plant::{Environment, JOINTS_PER_LIMB, LimbKind, Plant, PlantConfig};
use nalgebra::{Matrix3, Vector3};

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

#[test]
fn nominal_posture_has_the_planning_mass_and_com() {
    let config = PlantConfig::toro();
    let plant = Plant::new(&config, &Environment::default()).expect("plant");
    let com_plan = Vector3::new(0.03, 0.0, 0.9);

    // Mass: from the configuration and as rapier's bodies carry it.
    let config_mass = config.torso_mass() + config.limb_mass();
    assert!(
        (config_mass - 76.4).abs() < 1e-9,
        "config mass {config_mass}"
    );
    let engine_mass = plant.total_mass();
    assert!(
        (engine_mass - 76.4).abs() < 1e-9,
        "rapier mass {engine_mass}"
    );
    assert!(config.torso_mass() > 0.6 * 76.4, "most mass in the torso");

    // Independent forward kinematics of every limb link (eq. 23 and the end-effector rotations).
    let nominal = config.nominal_posture();
    let mut limb_moment = Vector3::zeros();
    for (l, limb) in config.limbs.iter().enumerate() {
        let q = &nominal.q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)];
        let (alpha, beta, d) = (q[0], q[1], q[2]);
        let hip = com_plan + limb.joint_offset;
        let r_a = rot_y(alpha);
        let r_b = r_a * rot_x(beta);
        let ee = hip + r_b * Vector3::new(0.0, 0.0, -d);
        let p_eq23 = hip
            + Vector3::new(
                -d * alpha.sin() * beta.cos(),
                d * beta.sin(),
                -d * alpha.cos() * beta.cos(),
            );
        assert!((ee - p_eq23).norm() < 1e-12);
        let r_g1 = r_b * rot_x(q[3]);
        let r_g2 = r_g1 * rot_y(q[4]);
        let r_g3 = r_g2 * rot_z(q[5]);
        assert!(
            (r_g3 - Matrix3::identity()).norm() < 1e-12,
            "{}: level end effector",
            limb.name
        );
        let frames = [
            (hip, r_a),
            (hip, r_b),
            (ee, r_b),
            (ee, r_g1),
            (ee, r_g2),
            (ee, r_g3),
        ];
        for ((origin, rot), link) in frames.iter().zip(&limb.links) {
            limb_moment += link.mass * (origin + rot * link.com);
        }
        let expected = match limb.kind {
            LimbKind::Foot => Vector3::new(0.0, limb.joint_offset.y, 0.0),
            LimbKind::Hand => Vector3::new(0.03, limb.joint_offset.y, 0.85),
        };
        assert!((ee - expected).norm() < 1e-12, "{} at {ee}", limb.name);
        let plant_ee = plant.end_effector_pose(l).translation.vector;
        assert!(
            (plant_ee - expected).norm() < 1e-9,
            "{}: plant puts it at {plant_ee}",
            limb.name
        );
    }
    // The torso CoM this implies, and the plant's whole-body CoM from rapier's link poses.
    let torso_com = (76.4 * com_plan - limb_moment) / config.torso_mass();
    let torso_expected = com_plan + config.torso_com();
    assert!(
        (torso_com - torso_expected).norm() < 1e-9,
        "torso CoM {torso_com} vs {torso_expected}"
    );
    let com = plant.com();
    assert!((com - com_plan).norm() < 1e-9, "plant CoM {com}");
    assert!(plant.com_velocity().norm() < 1e-12);
}
