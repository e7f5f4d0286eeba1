//! Limb identities and per-limb parameters (Table I).

use nalgebra::Vector3;

/// Number of limbs of the model.
pub const LIMB_COUNT: usize = 4;

/// One of the four limbs, in a fixed order used for arrays and reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Limb {
    /// Right foot (sole contact).
    FootR,
    /// Left foot (sole contact).
    FootL,
    /// Right hand (palm contact).
    HandR,
    /// Left hand (palm contact).
    HandL,
}

impl Limb {
    /// All limbs in their canonical order.
    pub const ALL: [Limb; LIMB_COUNT] = [Limb::FootR, Limb::FootL, Limb::HandR, Limb::HandL];

    /// The name used in files: `foot_r`, `foot_l`, `hand_r`, `hand_l`.
    pub fn name(self) -> &'static str {
        match self {
            Limb::FootR => "foot_r",
            Limb::FootL => "foot_l",
            Limb::HandR => "hand_r",
            Limb::HandL => "hand_l",
        }
    }

    /// Parses a file name of a limb.
    pub fn from_name(name: &str) -> Option<Limb> {
        Limb::ALL.into_iter().find(|l| l.name() == name)
    }

    /// Position in [`Limb::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether the limb is a leg.
    pub fn is_foot(self) -> bool {
        matches!(self, Limb::FootR | Limb::FootL)
    }
}

impl std::fmt::Display for Limb {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A joint of the RRP chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joint {
    /// α, rotation about the body y axis (rad).
    Alpha,
    /// β, rotation about the rotated x axis (rad).
    Beta,
    /// d, prismatic extension along −z (m).
    D,
}

impl Joint {
    /// Name used in reports: `alpha`, `beta`, `d`.
    pub fn name(self) -> &'static str {
        match self {
            Joint::Alpha => "alpha",
            Joint::Beta => "beta",
            Joint::D => "d",
        }
    }
}

/// Parameters of one limb (Table I), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbParams {
    /// Δp_joint: hip or shoulder position relative to the CoM, body axes (m).
    pub joint_offset: Vector3<f64>,
    /// Lower joint limits (α rad, β rad, d m).
    pub q_min: [f64; 3],
    /// Upper joint limits (α rad, β rad, d m).
    pub q_max: [f64; 3],
    /// Maximum end-effector speed per axis v_max (m/s).
    pub v_max: Vector3<f64>,
    /// Friction coefficient μ (−).
    pub mu: f64,
    /// Minimum normal force f_z,min (N).
    pub fz_min: f64,
    /// Maximum normal force f_z,max (N).
    pub fz_max: f64,
    /// Maximum torque about the contact normal τ_z,max (N·m).
    pub tau_z_max: f64,
    /// CoP box lower corner (x, y) in the contact frame (m).
    pub cop_min: [f64; 2],
    /// CoP box upper corner (x, y) in the contact frame (m).
    pub cop_max: [f64; 2],
}
