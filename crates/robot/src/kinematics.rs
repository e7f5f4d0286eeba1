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

/// A precomputed joint-limit test of one limb that decides "within limits" without inverse
/// trigonometry: d against [d_min, d_max] by squares, β by comparing r_y with d·sin β_lim
/// (asin is monotonic on [−90°, 90°]), and α, when its range is narrower than 180°, by the
/// signs of two cross products with the limit directions. It agrees with
/// [`inverse_kinematics`] + [`IkSolution::violation`], which give the details of a failure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCheck {
    offset: Vector3<f64>,
    d2_min: f64,
    d2_max: f64,
    sin_beta_min: f64,
    sin_beta_max: f64,
    /// (sin, cos) of α_min and α_max when the α range is narrower than 180°.
    alpha_dirs: Option<[(f64, f64); 2]>,
    /// Whether every α is allowed (range of 360° or more).
    alpha_free: bool,
    alpha_min: f64,
    alpha_max: f64,
}

impl LimitCheck {
    /// The test for a limb with `params`.
    pub fn new(params: &LimbParams) -> Self {
        let [a_min, b_min, d_min] = params.q_min;
        let [a_max, b_max, d_max] = params.q_max;
        let width = a_max - a_min;
        LimitCheck {
            offset: params.joint_offset,
            d2_min: d_min * d_min,
            d2_max: d_max * d_max,
            sin_beta_min: b_min.max(-std::f64::consts::FRAC_PI_2).sin(),
            sin_beta_max: b_max.min(std::f64::consts::FRAC_PI_2).sin(),
            alpha_dirs: (width < std::f64::consts::PI).then(|| [a_min.sin_cos(), a_max.sin_cos()]),
            alpha_free: width >= std::f64::consts::TAU,
            alpha_min: a_min,
            alpha_max: a_max,
        }
    }

    /// Whether the limb reaches `target` from the CoM `com` within its limits.
    pub fn reaches(&self, com: &Vector3<f64>, target: &Vector3<f64>) -> bool {
        let r = target - com - self.offset;
        let d2 = r.norm_squared();
        if d2 < self.d2_min || d2 > self.d2_max || d2 == 0.0 {
            return d2 == 0.0 && self.d2_min == 0.0;
        }
        let d = d2.sqrt();
        if r.y < d * self.sin_beta_min || r.y > d * self.sin_beta_max {
            return false;
        }
        let (sa, ca) = (-r.x, -r.z); // ∝ (sin α, cos α), with factor d cos β ≥ 0
        if self.alpha_free || (sa * sa + ca * ca).sqrt() < COS_BETA_SINGULAR * d {
            return true;
        }
        match self.alpha_dirs {
            // α ≥ α_min ⟺ sin(α − α_min) ≥ 0 and α ≤ α_max ⟺ sin(α_max − α) ≥ 0, valid for a
            // range narrower than 180°.
            Some([(s0, c0), (s1, c1)]) => c0 * sa - s0 * ca >= 0.0 && s1 * ca - c1 * sa >= 0.0,
            None => {
                let alpha = sa.atan2(ca);
                alpha >= self.alpha_min && alpha <= self.alpha_max
            }
        }
    }
}
