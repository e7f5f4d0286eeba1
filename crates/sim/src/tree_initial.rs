//! The posture a URDF robot starts a plan from: each limb with a first contact at its first
//! pose of the schedule (its contact frame on the contact's frame), free limbs and the posture
//! joints at the nominal posture, the base upright and translated until the whole-body CoM is
//! the plan's x₀, at rest — as [`crate::initial_posture`] does for TORO.
//!
//! Each limb is solved on its own joints by damped least squares on the 6-D pose error
//! e = (p_t − p, log(R_t Rᵀ)): δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e, λ = 0.01, joints clamped to their
//! limits, each step at most 0.1 rad, until |e| < 10⁻⁹; the base is then moved by the CoM's error and the limbs solved
//! again (a fixed point: the limbs' masses move with their joints).

use mcdcm_robot::Limb;
use mcdcm_urdf::UrdfRobot;
use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Translation3, Vector3, Vector6};

use crate::error::SimError;
use crate::schedule::Schedule;

/// Largest position error (m) and angle (rad) a limb's start may be off its first contact.
const START_TOLERANCE: (f64, f64) = (1e-4, 1e-3);

/// Largest joint step of one damped least-squares iteration (rad or m).
const MAX_STEP: f64 = 0.1;

/// The starting base pose and joint positions of `robot` for `schedule`, the CoM at `x0`.
/// A first contact no limb reaches is [`SimError::Unreachable`].
pub fn tree_initial_posture(
    robot: &UrdfRobot,
    schedule: &Schedule,
    x0: &Vector3<f64>,
) -> Result<(Isometry3<f64>, Vec<f64>), SimError> {
    let tree = &robot.tree;
    let mut q = robot.nominal.clone();
    let com = tree.com(&tree.body_poses(&robot.upright, &q));
    let mut base = Translation3::from(x0 - com) * robot.upright;
    for _ in 0..30 {
        for limb in Limb::ALL {
            let Some(target) = schedule.initial_pose(limb) else {
                continue;
            };
            let reached = solve_limb(robot, limb, &base, &mut q, &target);
            // A limb that holds a contact at the start must be on it; one that starts on its
            // way to a first contact starts as near its path's start as its joints allow, and
            // its impedance takes it on from there.
            if !reached && schedule.command(limb, 0.0).holding {
                return Err(SimError::Unreachable {
                    limb: limb.name(),
                    target: target.translation.vector.into(),
                });
            }
        }
        let error = x0 - tree.com(&tree.body_poses(&base, &q));
        if error.norm() < 1e-10 {
            break;
        }
        base.translation.vector += error;
    }
    Ok((base, q))
}

/// Moves `limb`'s own joints in `q` towards putting its contact frame at `target` (base at
/// `base`); whether it got there within [`START_TOLERANCE`].
fn solve_limb(
    robot: &UrdfRobot,
    limb: Limb,
    base: &Isometry3<f64>,
    q: &mut [f64],
    target: &Isometry3<f64>,
) -> bool {
    let tree = &robot.tree;
    let ee = &robot.end_effectors[limb.index()];
    let mut jacobian = DMatrix::zeros(6, ee.chain.len());
    let mut error = Vector6::zeros();
    for _ in 0..2000 {
        let poses = tree.body_poses(base, q);
        let pose = poses[ee.body] * ee.placement;
        let dp = target.translation.vector - pose.translation.vector;
        let dr = (target.rotation * pose.rotation.inverse()).scaled_axis();
        error = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        if error.norm() < 1e-9 {
            break;
        }
        tree.frame_jacobian(&poses, ee.body, &ee.placement, &ee.chain, &mut jacobian);
        let jjt: Matrix6<f64> = (&jacobian * jacobian.transpose())
            .fixed_view::<6, 6>(0, 0)
            .into();
        let Some(inv) = (jjt + Matrix6::identity() * 1e-4).try_inverse() else {
            break;
        };
        let mut step: DVector<f64> =
            jacobian.transpose() * DVector::from_column_slice((inv * error).as_slice());
        // Steps of at most MAX_STEP rad: near a singularity the damped solve still jumps.
        let largest = step.amax();
        if largest > MAX_STEP {
            step *= MAX_STEP / largest;
        }
        for (c, &j) in ee.chain.iter().enumerate() {
            let joint = tree.bodies[j + 1]
                .joint
                .as_ref()
                .expect("a joint per body but the base");
            q[j] = (q[j] + step[c]).clamp(joint.lower, joint.upper);
        }
    }
    let (dp, dr) = (
        error.fixed_rows::<3>(0).norm(),
        error.fixed_rows::<3>(3).norm(),
    );
    dp <= START_TOLERANCE.0 && dr <= START_TOLERANCE.1
}
