//! Model errors of the simulated robot: what the plant may differ in from the nominal model the
//! planner and the controller use. Only the plant is built with them.
//!
//! From a nominal [`PlantConfig`] with masses m_i, inertias I_i and torso CoM c (torso frame),
//! [`ModelError::apply`] gives the plant's configuration with
//!
//! m_i' = s m_i,   I_i' = s I_i,   c' = c + Δc,   μ' = μ_err
//!
//! for every body i (the torso and each limb link; the joints' armature is a property of the
//! drives, not of a body, and stays), s = `mass_scale`, Δc = `com_offset` and μ_err =
//! `friction` on every end-effector box and environment object. The defaults (μ = 0.4, s = 1,
//! Δc = 0) leave [`PlantConfig::toro`] exactly as it is: s = 1 multiplies exactly and a zero
//! offset is not added.

use nalgebra::Vector3;

use crate::config::PlantConfig;
use crate::error::PlantError;

/// Allowed Coulomb friction μ (−): (0, 2].
pub const FRICTION_RANGE: (f64, f64) = (0.0, 2.0);
/// Allowed mass scale s (−): [0.5, 2].
pub const MASS_SCALE_RANGE: (f64, f64) = (0.5, 2.0);
/// Largest magnitude of each torso CoM offset component (m).
pub const COM_OFFSET_MAX: f64 = 0.1;

/// How the simulated robot differs from the nominal model. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelError {
    /// Coulomb friction μ of every contact (−), in (0, 2].
    pub friction: f64,
    /// Factor on every body's mass and inertia (−), in [0.5, 2].
    pub mass_scale: f64,
    /// Shift of the torso's centre of mass in the torso frame (m), each component within
    /// ±0.1 m.
    pub com_offset: Vector3<f64>,
}

impl Default for ModelError {
    /// No error: μ = 0.4 (the built-in plant's), s = 1, Δc = 0.
    fn default() -> Self {
        Self {
            friction: 0.4,
            mass_scale: 1.0,
            com_offset: Vector3::zeros(),
        }
    }
}

impl ModelError {
    /// Whether this is the nominal model (the defaults).
    pub fn is_nominal(&self) -> bool {
        *self == Self::default()
    }

    /// Checks every value against its range: the first one outside (or not finite) is
    /// [`PlantError::InvalidModelError`] with its field and value.
    pub fn validate(&self) -> Result<(), PlantError> {
        let bad = |field, value, allowed| {
            Err(PlantError::InvalidModelError {
                field,
                value,
                allowed,
            })
        };
        let f = self.friction;
        if !(f.is_finite() && f > FRICTION_RANGE.0 && f <= FRICTION_RANGE.1) {
            return bad("friction", f, "(0, 2]");
        }
        let s = self.mass_scale;
        if !(s.is_finite() && s >= MASS_SCALE_RANGE.0 && s <= MASS_SCALE_RANGE.1) {
            return bad("mass_scale", s, "[0.5, 2]");
        }
        for (field, c) in ["com_offset.x", "com_offset.y", "com_offset.z"]
            .into_iter()
            .zip(self.com_offset.iter())
        {
            if !(c.is_finite() && c.abs() <= COM_OFFSET_MAX) {
                return bad(field, *c, "[-0.1, 0.1] m");
            }
        }
        Ok(())
    }

    /// The plant's configuration: `nominal` with this error (see the module docs). Checks the
    /// values first.
    pub fn apply(&self, nominal: &PlantConfig) -> Result<PlantConfig, PlantError> {
        self.validate()?;
        let mut c = nominal.clone();
        c.friction = self.friction;
        let s = self.mass_scale;
        c.total_mass *= s;
        c.torso_inertia *= s;
        for link in c.limbs.iter_mut().flat_map(|l| l.links.iter_mut()) {
            link.mass *= s;
            link.inertia *= s;
        }
        c.torso_com_offset += self.com_offset;
        Ok(c)
    }

    /// The simulated tree: `nominal` with every body's mass and inertia times
    /// [`Self::mass_scale`], and the base body's CoM moved by (M / m_base) · `com_offset` (base
    /// frame), which moves the whole-body CoM by `com_offset` — the planner's and controller's
    /// CoM error this error stands for, whatever the base weighs (TORO's plant moves its torso's
    /// CoM by `com_offset` instead: the torso is most of TORO). Friction is the world's
    /// ([`crate::TreeWorldSettings::friction`]). Checks the values first; a massless base with a
    /// nonzero offset is [`PlantError::NoTorsoMass`].
    pub fn apply_to_tree(
        &self,
        nominal: &mcdcm_urdf::Tree,
    ) -> Result<mcdcm_urdf::Tree, PlantError> {
        self.validate()?;
        let mut tree = nominal.clone();
        let total = tree.mass();
        for body in &mut tree.bodies {
            body.mass *= self.mass_scale;
            body.inertia *= self.mass_scale;
        }
        if self.com_offset != Vector3::zeros() {
            let base = &mut tree.bodies[0];
            if base.mass <= 0.0 {
                return Err(PlantError::NoTorsoMass {
                    limbs: total,
                    total,
                });
            }
            let scale = total / nominal.bodies[0].mass;
            base.com += scale * self.com_offset;
        }
        Ok(tree)
    }
}
