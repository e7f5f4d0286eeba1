//! Forward and inverse kinematics of an RRP limb, eq. (23).

use nalgebra::Vector3;

use crate::limb::{Joint, LimbParams};

/// Below this |cos β| the angle α is undetermined (β = ±90°) and is not checked (Sec. V-B).
const COS_BETA_SINGULAR: f64 = 1e-9;

/// End-effector position of a limb for the CoM `com` and the configuration `q = (α, β, d)`
/// (rad, rad, m), eq. (23). The body is upright, so body and world axes coincide.
pub fn forward_kinematics(com: &Vector3<f64>, params: &LimbParams, q: [f64; 3]) -> Vector3<f64> {
    let [alpha, beta, d] = q;
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    com + params.joint_offset + Vector3::new(-d * sa * cb, d * sb, -d * ca * cb)
}

/// The solution of the inverse kinematics of one limb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// (α, β, d) in (rad, rad, m). α is 0 when it is undetermined.
    pub q: [f64; 3],
    /// False at β = ±90° (or d = 0), where α cannot be determined.
    pub alpha_determined: bool,
}

/// A joint outside its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointViolation {
    /// The joint.
    pub joint: Joint,
    /// Its value (rad or m).
    pub value: f64,
    /// The limit it crosses (rad or m).
    pub limit: f64,
}

/// Inverts eq. (23): the configuration that puts the end effector at `target` for the CoM at
/// `com`. With r = target − com − Δp_joint: d = |r|, β = asin(r_y / d) ∈ [−90°, 90°] and
/// α = atan2(−r_x, −r_z). This is the only solution with cos β ≥ 0; the other branch
/// (α + π, π − β) has |β| > 90°, outside every limb's range of Table I.
pub fn inverse_kinematics(
    com: &Vector3<f64>,
    params: &LimbParams,
    target: &Vector3<f64>,
) -> IkSolution {
    let r = target - com - params.joint_offset;
    let d = r.norm();
    if d == 0.0 {
        return IkSolution {
            q: [0.0, 0.0, 0.0],
            alpha_determined: false,
        };
    }
    let beta = (r.y / d).clamp(-1.0, 1.0).asin();
    let cos_beta = (r.x * r.x + r.z * r.z).sqrt() / d;
    if cos_beta < COS_BETA_SINGULAR {
        return IkSolution {
            q: [0.0, beta, d],
            alpha_determined: false,
        };
    }
    let alpha = (-r.x).atan2(-r.z);
    IkSolution {
        q: [alpha, beta, d],
        alpha_determined: true,
    }
}

impl IkSolution {
    /// The first joint outside `params`' limits, in the order α, β, d; α is skipped when it is
    /// undetermined.
    pub fn violation(&self, params: &LimbParams) -> Option<JointViolation> {
        let joints = [Joint::Alpha, Joint::Beta, Joint::D];
        for (i, joint) in joints.into_iter().enumerate() {
            if i == 0 && !self.alpha_determined {
                continue;
            }
            let v = self.q[i];
            if v < params.q_min[i] {
                return Some(JointViolation {
                    joint,
                    value: v,
                    limit: params.q_min[i],
                });
            }
            if v > params.q_max[i] {
                return Some(JointViolation {
                    joint,
                    value: v,
                    limit: params.q_max[i],
                });
            }
        }
        None
    }
}
