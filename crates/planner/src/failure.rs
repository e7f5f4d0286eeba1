//! Why a plan is infeasible: the first failing time, stance, limb and constraint.

use mcdcm_robot::{Joint, Limb};

/// The constraint that fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constraint {
    /// A joint of a limb is outside its limits (Sec. V-B); values in rad or m.
    JointLimit {
        /// The joint.
        joint: Joint,
        /// Its value (rad or m).
        value: f64,
        /// The limit it crosses (rad or m).
        limit: f64,
    },
    /// A swing is faster than v_max allows (Sec. V-B, T_c,min).
    SwingSpeed {
        /// Planned swing duration T_c (s).
        duration: f64,
        /// Shortest duration the speed limit allows (s).
        min_duration: f64,
    },
    /// The reference wrench is not feasible for the stance: |w_div| > w_div,max (Sec. V-C).
    Wrench {
        /// |w_div| at the failing sample.
        w_div: f64,
        /// The tolerance w_div,max.
        w_div_max: f64,
    },
    /// Algorithm 1 found no time at which the wrench is feasible for both stances.
    Transition,
    /// The reference trajectory of the candidate is not finite (a duration or coefficient
    /// overflowed); the scenario's value ranges rule this out, so it is a guard, not a verdict
    /// on the motion.
    NonFinite {
        /// The quantity that is not finite.
        what: &'static str,
    },
}

impl Constraint {
    /// A short machine-readable name: `joint_limit`, `swing_speed`, `wrench`, `transition`,
    /// `non_finite`.
    pub fn kind(&self) -> &'static str {
        match self {
            Constraint::JointLimit { .. } => "joint_limit",
            Constraint::SwingSpeed { .. } => "swing_speed",
            Constraint::Wrench { .. } => "wrench",
            Constraint::Transition => "transition",
            Constraint::NonFinite { .. } => "non_finite",
        }
    }
}

/// The first infeasibility found in a candidate plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Time of the failing sample, or the start of the failing transition or swing (s).
    pub time: f64,
    /// Index of the stance active then (0-based: stance σ_{k+1} has index k; for a transition,
    /// the stance it leaves). Messages say σ_{k+1}, as summaries and plots do.
    pub stance: usize,
    /// The limb at fault, when the constraint belongs to one limb.
    pub limb: Option<Limb>,
    /// The failing constraint.
    pub constraint: Constraint,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "t = {:.3} s, σ{}", self.time, self.stance + 1)?;
        if let Some(l) = self.limb {
            write!(f, ", limb {l}")?;
        }
        match self.constraint {
            Constraint::JointLimit {
                joint,
                value,
                limit,
            } => {
                let side = if value < limit {
                    "below its lower limit"
                } else {
                    "above its upper limit"
                };
                match joint {
                    Joint::D => write!(f, ": joint d = {value:.4} m {side} {limit:.4} m"),
                    _ => write!(
                        f,
                        ": joint {} = {:.2}° {side} {:.2}°",
                        joint.name(),
                        value.to_degrees(),
                        limit.to_degrees()
                    ),
                }
            }
            Constraint::SwingSpeed {
                duration,
                min_duration,
            } => write!(
                f,
                ": swing of {duration:.3} s is faster than v_max allows (needs ≥ {min_duration:.3} s)"
            ),
            Constraint::Wrench { w_div, w_div_max } => write!(
                f,
                ": contact wrenches cannot produce the reference wrench (|w_div| = {w_div:.3} > {w_div_max})"
            ),
            Constraint::Transition => write!(
                f,
                ": no transition time to σ{} where the wrench is feasible for both stances \
                 (Algorithm 1)",
                self.stance + 2
            ),
            Constraint::NonFinite { what } => write!(
                f,
                ": the reference trajectory is not finite ({what}); the durations or VRPs are \
                 outside what the model can represent"
            ),
        }
    }
}
