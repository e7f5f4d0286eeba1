//! # Humanoids from their URDF
//!
//! The planning model and the whole-body controller need a robot's kinematics, its mass
//! distribution and gravity; a URDF holds them. This crate reads a URDF ([`read_urdf`]: links,
//! joints, inertials, collision primitives; every error with file, line and column), builds the
//! rigid-body tree below a floating base with fixed and locked joints merged ([`Tree`]), and
//! computes on it the body poses, total mass, CoM, the generalized gravity g(q) and the mass
//! matrix M(q) in Pinocchio's free-flyer coordinates (module `dynamics`: the formulas, with
//! the Jacobians they come from). [`load_urdf_robot`] reads the robot description that points at
//! a URDF (`scenarios/robots/*.yaml` with a `urdf` key): base link, end effectors with contact
//! frames and limits, locked joints, nominal posture.
//!
//! Checked against Pinocchio on Unitree G1, PAL Talos and TORO's exported URDF at 100 random
//! configurations (`tests/fmu/test_urdf_robots.py`), and within itself: the gravity from
//! subtree sums equals the derivative of the potential energy, and M from the Jacobians equals
//! twice the kinetic energy's second derivative by finite differences of the poses
//! (`tests/dynamics_match_finite_differences.rs`).
//!
//! Units: SI (m, kg, s, rad, N, N·m), Z up, gravity along −z.

mod description;
mod dynamics;
mod error;
mod kinematics;
mod planning_model;
mod read;
mod tree;

pub use description::{
    ANGLE_RANGE_DEG, DescriptionError, END_EFFECTORS, EndEffector, FRAME_OFFSET_RANGE,
    JOINT_VALUE_RANGE, ROBOT_PATH_ENV, UrdfRobot, load_urdf_robot, locate_urdf, search_roots,
};
pub use dynamics::BASE_DOF;
pub use error::{UrdfError, UrdfErrorKind};
pub use planning_model::{
    DeriveOptions, DerivedLimb, DerivedModel, derive_planning_model, planning_model_yaml, rrp_of,
    rrp_point,
};
pub use read::{
    Collision, Geometry, Inertial, Joint, JointType, Limit, Link, MAX_URDF_BYTES, Mimic, Urdf,
    parse_urdf, read_urdf,
};
pub use tree::{Body, Frame, Motion, Tree, TreeJoint};
