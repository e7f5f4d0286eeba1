//! The posture the closed loop starts from: every limb at its first pose of the schedule, the
//! whole-body CoM at the plan's x₀, torso upright, at rest.

use mcdcm_plant::{
    JOINTS_PER_LIMB, NUM_JOINTS, Plant, PlantConfig, Posture, limb_inverse_kinematics,
};
use mcdcm_robot::Limb;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::SimError;
use crate::schedule::Schedule;

/// Puts `plant` in the starting posture and returns it: limbs at
/// [`Schedule::initial_pose`] (free limbs at the nominal joint posture), the base translated
/// until the measured whole-body CoM equals `x0` to 10⁻¹⁰ m (a few fixed-point iterations, the
/// limb joints re-solved each time so the end effectors stay put).
pub fn place_robot(
    plant: &mut Plant,
    config: &PlantConfig,
    schedule: &Schedule,
    x0: &Vector3<f64>,
) -> Result<Posture, SimError> {
    let nominal = config.nominal_posture();
    let mut base = Isometry3::from_parts(Translation3::from(*x0), UnitQuaternion::identity());
    let mut q = nominal.q;
    for _ in 0..20 {
        for limb in Limb::ALL {
            let l = limb.index();
            let Some(target) = schedule.initial_pose(limb) else {
                continue;
            };
            let local = base.inverse() * target;
            let joints =
                limb_inverse_kinematics(&config.limbs[l], &local).ok_or(SimError::Unreachable {
                    limb: limb.name(),
                    target: target.translation.vector.into(),
                })?;
            q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)].copy_from_slice(&joints);
        }
        plant.set_configuration(&base, &q)?;
        let error = x0 - plant.com();
        if error.norm() < 1e-10 {
            break;
        }
        base.translation.vector += error;
    }
    debug_assert_eq!(q.len(), NUM_JOINTS);
    Ok(Posture { base, q })
}
