//! # The simplified TORO planning model (Sec. V, Fig. 3, Table I)
//!
//! A point mass `m` (kg) at the CoM `x_d` of an upright cuboid body, with four massless limbs
//! (`foot_r`, `foot_l`, `hand_r`, `hand_l`). Each limb is an RRP chain: a rotation α about the
//! body y axis, a rotation β about the rotated x axis, and a prismatic joint of length d along
//! the resulting −z axis. Its end-effector position is (eq. 23)
//!
//! ```text
//! p = x_d + Δp_joint + ( −d sin α cos β,  d sin β,  −d cos α cos β )ᵀ        (m)
//! ```
//!
//! where `Δp_joint` is the hip or shoulder position relative to the CoM. A configuration
//! `q = (α, β, d)` (rad, rad, m) is feasible when `q_min ≤ q ≤ q_max`; at β = ±90° the angle α
//! is undetermined and is not checked (Sec. V-B).
//!
//! **Left/right convention for β.** Table I gives one range per limb pair. We read the ranges
//! as written for the right limbs and mirror them for the left ones
//! (`β_left ∈ [−β_max, −β_min]`), so a positive β moves a limb towards +y (to the robot's left)
//! on both sides and the ranges are symmetric about the sagittal plane: the right arm may swing
//! out (−y) by 90° and in by 30°, the left arm out (+y) by 90° and in by 30°. The shipped
//! `scenarios/robots/toro.yaml` lists every limb's range explicitly, so the convention is data.
//!
//! A contact is `(p_c, R_c)`, the z axis of `R_c` the surface normal (Sec. V-A); a stance is a
//! set of contacts, at most one per limb.
//!
//! Units: SI throughout (m, rad, s, kg, N, N·m). Degrees appear only in the YAML robot file,
//! in fields whose names end in `_deg`.

mod config;
mod contact;
mod error;
mod kinematics;
mod limb;
mod model;
mod range;
pub mod rng;
mod yaml_input;

pub use config::{
    ANGLE_DEG_RANGE, COP_RANGE, DZ_VRP_RANGE, FORCE_RANGE, GRAVITY_RANGE, JOINT_OFFSET_RANGE,
    LENGTH_RANGE, MASS_RANGE, MU_RANGE, SPEED_RANGE, TORQUE_RANGE, load_robot, parse_robot,
    robot_param_range,
};
pub use contact::{Contact, Stance};
pub use error::{ConfigError, ConfigErrorKind};
pub use kinematics::{
    IkSolution, JointViolation, LimitCheck, forward_kinematics, inverse_kinematics,
};
pub use limb::{Joint, LIMB_COUNT, Limb, LimbParams};
pub use model::RobotModel;
pub use range::{Range, check_range};
pub use yaml_input::{MAX_FILE_BYTES, MAX_NESTING, check_yaml_text, parse_yaml, read_config_text};
