//! The posture the closed loop starts from: every limb at its first pose of the schedule, the
//! whole-body CoM at the plan's x₀, torso upright, at rest.

use mcdcm_control::{MeasuredState, WholeBodyCom};
use mcdcm_plant::{JOINTS_PER_LIMB, Plant, PlantConfig, Posture, limb_inverse_kinematics};
use mcdcm_robot::Limb;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::SimError;
use crate::schedule::Schedule;

/// The starting posture: limbs at [`Schedule::initial_pose`] (free limbs at the nominal joint
/// posture), the base upright and translated until the whole-body CoM of the controller's
/// kinematics ([`WholeBodyCom`]) equals `x0` to 10⁻¹⁰ m (a few fixed-point iterations, the limb
/// joints re-solved each time so the end effectors stay put). Needs no simulator: an external
/// plant starts from the same numbers.
pub fn initial_posture(
    config: &PlantConfig,
    schedule: &Schedule,
    x0: &Vector3<f64>,
) -> Result<Posture, SimError> {
    let model = WholeBodyCom::new(config);
    let mut base = Isometry3::from_parts(Translation3::from(*x0), UnitQuaternion::identity());
    let mut q = config.nominal_posture().q;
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
        let (com, _) = model.com(&MeasuredState::at_rest(base, q));
        let error = x0 - com;
        if error.norm() < 1e-10 {
            break;
        }
        base.translation.vector += error;
    }
    Ok(Posture { base, q })
}

/// Puts `plant` in [`initial_posture`] at rest and returns the posture.
pub fn place_robot(
    plant: &mut Plant,
    config: &PlantConfig,
    schedule: &Schedule,
    x0: &Vector3<f64>,
) -> Result<Posture, SimError> {
    let posture = initial_posture(config, schedule, x0)?;
    plant.set_configuration(&posture.base, &posture.q)?;
    Ok(posture)
}
