//! `limb_inverse_kinematics` inverts `limb_link_frames`: for random joint values inside the
//! ranges the limbs use (|γ₂| < 80°) the end-effector pose of the returned joints equals the
//! target to 1e-12, and the joints themselves are recovered (the x-y-z angles are unique there);
//! the singular cases return None.

use mcdcm_plant::{PlantConfig, limb_inverse_kinematics, limb_link_frames};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

#[test]
fn inverse_kinematics_round_trips() {
    let config = PlantConfig::toro();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst: f64 = 0.0;
    for limb in &config.limbs {
        for _ in 0..5000 {
            let q = [
                uniform(-1.2, 1.2),
                uniform(-1.2, 1.2),
                uniform(0.3, 1.1),
                uniform(-1.5, 1.5),
                uniform(-1.4, 1.4),
                uniform(-3.0, 3.0),
            ];
            let target = limb_link_frames(limb, q)[5];
            let got = limb_inverse_kinematics(limb, &target).expect("regular pose");
            let pose = limb_link_frames(limb, got)[5];
            let dp = (pose.translation.vector - target.translation.vector).norm();
            let dr = pose.rotation.angle_to(&target.rotation);
            worst = worst.max(dp).max(dr);
            for k in 0..6 {
                assert!(
                    (got[k] - q[k]).abs() < 1e-9,
                    "joint {k}: {} vs {}",
                    got[k],
                    q[k]
                );
            }
        }
    }
    assert!(worst < 1e-12, "worst pose error {worst}");
    // The point at the hip and γ₂ = ±90° are singular.
    let limb = &config.limbs[0];
    let at_hip = Isometry3::from_parts(
        Translation3::from(limb.joint_offset),
        UnitQuaternion::identity(),
    );
    assert_eq!(limb_inverse_kinematics(limb, &at_hip), None);
    let mut q = [0.2, 0.1, 0.8, 0.3, std::f64::consts::FRAC_PI_2, 0.0];
    let singular = limb_link_frames(limb, q)[5];
    assert_eq!(limb_inverse_kinematics(limb, &singular), None);
    q[4] = 1.0;
    let regular = limb_link_frames(limb, q)[5];
    assert!(limb_inverse_kinematics(limb, &regular).is_some());
    let _ = Vector3::<f64>::zeros();
}
