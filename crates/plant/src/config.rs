//! The plant's parameters: the simplified TORO model of Sec. V / Table I made into links with mass.

use nalgebra::{Isometry3, UnitQuaternion, Vector2, Vector3};

use crate::error::PlantError;
use crate::kinematics::limb_link_frames;

/// Number of limbs (right foot, left foot, right hand, left hand).
pub const NUM_LIMBS: usize = 4;
/// Joints per limb: α, β (revolute), d (prismatic), then the end-effector rotations γ₁ (x), γ₂ (y),
/// γ₃ (z).
pub const JOINTS_PER_LIMB: usize = 6;
/// Number of actuated joints; joint `6 l + k` is joint `k` of limb `l`.
pub const NUM_JOINTS: usize = NUM_LIMBS * JOINTS_PER_LIMB;

/// Whether a limb ends in a foot or a hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimbKind {
    /// A foot (sole box, Table I foot CoP limits).
    Foot,
    /// A hand (palm box, Table I hand CoP limits).
    Hand,
}

/// Mass properties of one link, in the link's own frame (origin at its joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkSpec {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Principal moments of inertia about the link CoM, along the link axes (kg·m²).
    pub inertia: Vector3<f64>,
}

impl LinkSpec {
    fn new(mass: f64, com: [f64; 3], inertia: [f64; 3]) -> Self {
        Self {
            mass,
            com: Vector3::from(com),
            inertia: Vector3::from(inertia),
        }
    }
}

/// One RRP limb with its end-effector rotations and its contact box.
#[derive(Debug, Clone, PartialEq)]
pub struct LimbSpec {
    /// Name as in `scenarios/robots/toro.yaml` (`foot_r`, `foot_l`, `hand_r`, `hand_l`).
    pub name: String,
    /// Foot or hand.
    pub kind: LimbKind,
    /// Hip or shoulder position relative to the base origin, the planning CoM (m).
    pub joint_offset: Vector3<f64>,
    /// The six links, in joint order (α, β, d, γ₁, γ₂, γ₃). Link 2 (the `d` link) has its origin
    /// at the end-effector point; links 3-5 share that origin.
    pub links: [LinkSpec; JOINTS_PER_LIMB],
    /// Contact box lower corner in the end-effector frame (x, y) (m): Table I's CoP limits.
    pub sole_min: Vector2<f64>,
    /// Contact box upper corner (x, y) (m).
    pub sole_max: Vector2<f64>,
    /// Box thickness (m); the box spans z ∈ [0, thickness] so its contact face z = 0 contains
    /// the end-effector point.
    pub sole_thickness: f64,
}

/// Everything the plant needs. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantConfig {
    /// Whole-body mass (kg); the torso takes what the limbs leave.
    pub total_mass: f64,
    /// Gravity along −z (m/s²).
    pub gravity: f64,
    /// Torso principal inertia about its CoM (kg·m²).
    pub torso_inertia: Vector3<f64>,
    /// The four limbs, in the order right foot, left foot, right hand, left hand.
    pub limbs: [LimbSpec; NUM_LIMBS],
    /// Reflected rotor inertia added to each revolute joint (kg·m²).
    pub armature_revolute: f64,
    /// Reflected rotor mass added to each prismatic joint (kg).
    pub armature_prismatic: f64,
    /// Viscous damping of each revolute joint (N·m·s/rad), integrated implicitly by rapier.
    pub damping_revolute: f64,
    /// Viscous damping of each prismatic joint (N·s/m).
    pub damping_prismatic: f64,
    /// rapier substeps per step (`IntegrationParameters::num_solver_iterations`).
    pub solver_iterations: usize,
    /// Coulomb friction μ of the end-effector boxes and of every environment object.
    pub friction: f64,
    /// Shift of the torso's CoM from [`Self::torso_com`]'s balancing point, in the torso frame
    /// (m): a model error of the simulated robot ([`crate::ModelError`]); zero in the nominal
    /// model.
    pub torso_com_offset: Vector3<f64>,
}

/// A whole-body configuration: base pose and joint positions.
#[derive(Debug, Clone, PartialEq)]
pub struct Posture {
    /// Pose of the base frame (torso frame, origin at the planning CoM) in the world.
    pub base: Isometry3<f64>,
    /// Joint positions (rad for revolute, m for the prismatic `d`), `NUM_JOINTS` long.
    pub q: [f64; NUM_JOINTS],
}

impl PlantConfig {
    /// The simplified TORO: offsets and CoP boxes of `scenarios/robots/toro.yaml` (Table I),
    /// 76.4 kg, 51.8 kg of it in the torso.
    ///
    /// Legs (8.7 kg each): hip α link 1.0 kg, thigh (β link) 4.0 kg 0.2 m below the hip, shank
    /// (d link) 2.5 kg 0.25 m above the ankle, two ankle links 0.2 kg, foot 0.8 kg.
    /// Arms (3.6 kg each): shoulder 0.5 kg, upper arm 1.5 kg 0.15 m below the shoulder, forearm
    /// 1.0 kg 0.12 m above the wrist, two wrist links 0.1 kg, hand 0.4 kg.
    ///
    /// Every revolute joint gets 0.05 kg·m² armature and 0.5 N·m·s/rad damping, every prismatic
    /// `d` 0.5 kg and 5 N·s/m (the floating base none): with one rapier substep per 1 ms step the
    /// lightest distal parts (a free hand: 4e-4 kg·m²) would otherwise make a stiff PD unstable
    /// (rule of thumb K_d Δt / (I_distal + armature) < 2).
    pub fn toro() -> Self {
        let leg = |name: &str, y: f64| LimbSpec {
            name: name.into(),
            kind: LimbKind::Foot,
            joint_offset: Vector3::new(0.0, y, 0.0),
            links: [
                LinkSpec::new(1.0, [0.0, 0.0, 0.0], [0.002, 0.002, 0.002]),
                LinkSpec::new(4.0, [0.0, 0.0, -0.2], [0.06, 0.06, 0.01]),
                LinkSpec::new(2.5, [0.0, 0.0, 0.25], [0.04, 0.04, 0.005]),
                LinkSpec::new(0.2, [0.0, 0.0, 0.0], [2e-4, 2e-4, 2e-4]),
                LinkSpec::new(0.2, [0.0, 0.0, 0.0], [2e-4, 2e-4, 2e-4]),
                LinkSpec::new(0.8, [0.03, 0.0, 0.02], [4e-4, 2e-3, 2e-3]),
            ],
            sole_min: Vector2::new(-0.05, -0.035),
            sole_max: Vector2::new(0.11, 0.035),
            sole_thickness: 0.02,
        };
        let arm = |name: &str, y: f64| LimbSpec {
            name: name.into(),
            kind: LimbKind::Hand,
            joint_offset: Vector3::new(0.0, y, 0.45),
            links: [
                LinkSpec::new(0.5, [0.0, 0.0, 0.0], [1e-3, 1e-3, 1e-3]),
                LinkSpec::new(1.5, [0.0, 0.0, -0.15], [0.012, 0.012, 0.002]),
                LinkSpec::new(1.0, [0.0, 0.0, 0.12], [0.006, 0.006, 0.001]),
                LinkSpec::new(0.1, [0.0, 0.0, 0.0], [1e-4, 1e-4, 1e-4]),
                LinkSpec::new(0.1, [0.0, 0.0, 0.0], [1e-4, 1e-4, 1e-4]),
                LinkSpec::new(0.4, [0.0, 0.0, 0.01], [3e-4, 3e-4, 3e-4]),
            ],
            sole_min: Vector2::new(-0.025, -0.025),
            sole_max: Vector2::new(0.025, 0.025),
            sole_thickness: 0.02,
        };
        Self {
            total_mass: 76.4,
            gravity: 9.81,
            torso_inertia: Vector3::new(3.0, 2.5, 1.0),
            limbs: [
                leg("foot_r", -0.113),
                leg("foot_l", 0.113),
                arm("hand_r", -0.25),
                arm("hand_l", 0.25),
            ],
            armature_revolute: 0.05,
            armature_prismatic: 0.5,
            damping_revolute: 0.5,
            damping_prismatic: 5.0,
            solver_iterations: 1,
            friction: 0.4,
            torso_com_offset: Vector3::zeros(),
        }
    }

    /// Sum of the limb link masses (kg).
    pub fn limb_mass(&self) -> f64 {
        self.limbs
            .iter()
            .flat_map(|l| l.links.iter())
            .map(|l| l.mass)
            .sum()
    }

    /// Torso mass: total minus limbs (kg).
    pub fn torso_mass(&self) -> f64 {
        self.total_mass - self.limb_mass()
    }

    /// The nominal standing posture: CoM at (0.03, 0, 0.9) m, feet flat at (0, ∓0.113, 0) m,
    /// hands hanging straight down (α = β = 0, d = 0.5 m), base upright.
    pub fn nominal_posture(&self) -> Posture {
        let com = Vector3::new(0.03, 0.0, 0.9);
        let mut q = [0.0; NUM_JOINTS];
        for (l, limb) in self.limbs.iter().enumerate() {
            let (alpha, beta, d) = match limb.kind {
                LimbKind::Foot => {
                    let target = Vector3::new(0.0, limb.joint_offset.y, 0.0);
                    // Inverse of eq. (23): r = target − com − Δp, d = |r|, β = asin(r_y/d),
                    // α = atan2(−r_x, −r_z).
                    let r = target - com - limb.joint_offset;
                    let d = r.norm();
                    ((-r.x).atan2(-r.z), (r.y / d).asin(), d)
                }
                LimbKind::Hand => (0.0, 0.0, 0.5),
            };
            // γ₁ = −β, γ₂ = −α, γ₃ = 0 undo the limb rotation R_y(α) R_x(β): the end effector is
            // level with the base.
            q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)]
                .copy_from_slice(&[alpha, beta, d, -beta, -alpha, 0.0]);
        }
        Posture {
            base: Isometry3::from_parts(com.into(), UnitQuaternion::identity()),
            q,
        }
    }

    /// Torso CoM in the base frame (m), chosen so that the whole-body CoM is the base origin (the
    /// planning CoM) in the nominal posture, plus [`Self::torso_com_offset`] (added only when
    /// it is not zero).
    pub fn torso_com(&self) -> Vector3<f64> {
        let balanced = self.balanced_torso_com();
        if self.torso_com_offset == Vector3::zeros() {
            balanced
        } else {
            balanced + self.torso_com_offset
        }
    }

    /// The torso CoM that puts the whole-body CoM at the base origin in the nominal posture.
    fn balanced_torso_com(&self) -> Vector3<f64> {
        let nominal = self.nominal_posture();
        let mut moment = Vector3::zeros();
        for (l, limb) in self.limbs.iter().enumerate() {
            let q = &nominal.q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)];
            let frames = limb_link_frames(limb, q.try_into().expect("six joints"));
            for (frame, link) in frames.iter().zip(&limb.links) {
                moment += link.mass * (frame * nalgebra::Point3::from(link.com)).coords;
            }
        }
        -moment / self.torso_mass()
    }

    /// Checks ranges; called by [`crate::Plant::new`].
    pub fn validate(&self) -> Result<(), PlantError> {
        let positive = |field: String, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(PlantError::InvalidConfig {
                    field,
                    value,
                    reason: "must be positive and finite",
                })
            }
        };
        let non_negative = |field: &str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(PlantError::InvalidConfig {
                    field: field.into(),
                    value,
                    reason: "must be non-negative and finite",
                })
            }
        };
        positive("total_mass".into(), self.total_mass)?;
        non_negative("gravity", self.gravity)?;
        for (i, v) in self.torso_inertia.iter().enumerate() {
            positive(format!("torso_inertia[{i}]"), *v)?;
        }
        for (l, limb) in self.limbs.iter().enumerate() {
            for (k, link) in limb.links.iter().enumerate() {
                positive(format!("limbs[{l}].links[{k}].mass"), link.mass)?;
                for (i, v) in link.inertia.iter().enumerate() {
                    positive(format!("limbs[{l}].links[{k}].inertia[{i}]"), *v)?;
                }
            }
            positive(format!("limbs[{l}].sole_thickness"), limb.sole_thickness)?;
            for i in 0..2 {
                positive(
                    format!("limbs[{l}].sole_max[{i}] - sole_min[{i}]"),
                    limb.sole_max[i] - limb.sole_min[i],
                )?;
            }
        }
        non_negative("armature_revolute", self.armature_revolute)?;
        non_negative("armature_prismatic", self.armature_prismatic)?;
        non_negative("damping_revolute", self.damping_revolute)?;
        non_negative("damping_prismatic", self.damping_prismatic)?;
        non_negative("friction", self.friction)?;
        for (i, v) in self.torso_com_offset.iter().enumerate() {
            if !v.is_finite() {
                return Err(PlantError::InvalidConfig {
                    field: format!("torso_com_offset[{i}]"),
                    value: *v,
                    reason: "must be finite",
                });
            }
        }
        if self.solver_iterations == 0 {
            return Err(PlantError::InvalidConfig {
                field: "solver_iterations".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let limbs = self.limb_mass();
        if self.torso_mass() <= 0.0 {
            return Err(PlantError::NoTorsoMass {
                limbs,
                total: self.total_mass,
            });
        }
        Ok(())
    }
}
