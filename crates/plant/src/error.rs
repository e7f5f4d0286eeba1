//! The plant's error enum.

use thiserror::Error;

/// Why a plant could not be built or driven.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlantError {
    /// A configuration value is out of its valid range.
    #[error("invalid plant configuration: {field} = {value} ({reason})")]
    InvalidConfig {
        /// Field path, e.g. `limbs[2].links[1].mass`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A model error of the simulated robot is outside its range.
    #[error("invalid plant model error: {field} = {value} (allowed {allowed})")]
    InvalidModelError {
        /// `friction`, `mass_scale` or `com_offset.x`/`.y`/`.z`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The link masses leave no (or a non-positive) torso mass.
    #[error("limb masses sum to {limbs} kg, leaving no torso mass out of {total} kg")]
    NoTorsoMass {
        /// Sum of all limb link masses (kg).
        limbs: f64,
        /// Configured whole-body mass (kg).
        total: f64,
    },
    /// An environment object is degenerate (non-positive size or radius, non-finite pose).
    #[error("environment object {index} ({kind}) is invalid: {reason}")]
    InvalidEnvironment {
        /// Index in its list (boxes or spheres).
        index: usize,
        /// `box` or `sphere`.
        kind: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// The time step is not a positive finite number.
    #[error("time step {dt} s is not positive and finite")]
    InvalidTimeStep {
        /// The rejected step (s).
        dt: f64,
    },
    /// A joint torque or configuration value is not finite.
    #[error("joint {joint} input {value} is not finite")]
    NonFiniteInput {
        /// Joint index (see `Plant` docs for the order).
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A moving body of a URDF tree has mass but a principal moment of inertia that is zero
    /// (a point mass, or a rod): rapier's multibody cannot carry it faithfully (measured: the
    /// joint-space mass matrix 3e-4 relative off on iCub's point-mass right leg), and MuJoCo
    /// refuses such bodies too.
    #[error(
        "body of link {link}: {mass} kg with principal moments {moments:?} kg·m²: every moving body needs a positive inertia"
    )]
    DegenerateInertia {
        /// The URDF link that starts the body.
        link: String,
        /// Its mass (kg).
        mass: f64,
        /// Its principal moments (kg·m²).
        moments: [f64; 3],
    },
    /// The rapier multibody refused a joint (internal error; should not happen).
    #[error("rapier refused the multibody joint of link {link}")]
    JointRejected {
        /// Link name.
        link: String,
    },
}
