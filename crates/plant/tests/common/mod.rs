//! A joint-space PD about the nominal posture plus static feed-forward, shared by the standing
//! tests (a stand-in for the whole-body controller, which does not exist yet).

use mcdcm_plant::{JOINTS_PER_LIMB, LimbKind, NUM_JOINTS, Plant, PlantConfig, limb_link_frames};
use nalgebra::{Point3, Vector3};

/// Generalized force of the gravity on the distal links and the contact wrench (f, t about the
/// end effector) on joint `k` of a limb, for link frames in the world.
pub fn static_torques(
    config: &PlantConfig,
    q: &[f64; NUM_JOINTS],
    base: Vector3<f64>,
) -> [f64; NUM_JOINTS] {
    let g = Vector3::new(0.0, 0.0, -config.gravity);
    let weight = config.total_mass * config.gravity;
    let com = base; // nominal posture: whole-body CoM at the base origin
    let mut tau = [0.0; NUM_JOINTS];
    for (l, limb) in config.limbs.iter().enumerate() {
        let ql: [f64; JOINTS_PER_LIMB] = q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)]
            .try_into()
            .unwrap();
        let frames = limb_link_frames(limb, ql);
        let world = |i: usize| frames[i].translation.vector + base;
        let ee = world(5);
        let (f, t) = match limb.kind {
            LimbKind::Foot => {
                let f = Vector3::new(0.0, 0.0, 0.5 * weight);
                let cop = Vector3::new(com.x, ee.y, ee.z);
                (f, (cop - ee).cross(&f))
            }
            LimbKind::Hand => (Vector3::zeros(), Vector3::zeros()),
        };
        for k in 0..JOINTS_PER_LIMB {
            // Axis of joint k in the world: the parent's (= child's) rotated unit axis.
            let rot = frames[k].rotation;
            let (revolute, axis) = match k {
                0 | 4 => (true, rot * Vector3::y()),
                1 | 3 => (true, rot * Vector3::x()),
                5 => (true, rot * Vector3::z()),
                _ => (false, rot * -Vector3::z()),
            };
            let origin = world(k);
            let mut generalized = 0.0;
            for i in k..JOINTS_PER_LIMB {
                let c = (frames[i] * Point3::from(limb.links[i].com)).coords + base;
                let fg = limb.links[i].mass * g;
                generalized += if revolute {
                    axis.dot(&(c - origin).cross(&fg))
                } else {
                    axis.dot(&fg)
                };
            }
            generalized += if revolute {
                axis.dot(&((ee - origin).cross(&f) + t))
            } else {
                axis.dot(&f)
            };
            tau[JOINTS_PER_LIMB * l + k] = -generalized;
        }
    }
    tau
}

/// The standing controller: τ = τ_ff + K_p (q_nom − q) − K_d q̇.
pub struct StandingPd {
    q_nom: [f64; NUM_JOINTS],
    ff: [f64; NUM_JOINTS],
    kp: [f64; NUM_JOINTS],
    kd: [f64; NUM_JOINTS],
}

impl StandingPd {
    /// Gains per joint kind: leg α β, leg d, leg γ, arm α β, arm d, arm γ.
    pub fn new(config: &PlantConfig, plant: &Plant) -> Self {
        let nominal = config.nominal_posture();
        let ff = static_torques(config, &nominal.q, plant.base_pose().translation.vector);
        let (mut kp, mut kd) = ([0.0; NUM_JOINTS], [0.0; NUM_JOINTS]);
        for j in 0..NUM_JOINTS {
            let foot = config.limbs[j / JOINTS_PER_LIMB].kind == LimbKind::Foot;
            (kp[j], kd[j]) = match (foot, j % JOINTS_PER_LIMB) {
                (true, 0 | 1) => (2000.0, 50.0),
                (true, 2) => (30000.0, 500.0),
                (true, _) => (500.0, 10.0),
                (false, 0 | 1) => (300.0, 10.0),
                (false, 2) => (3000.0, 50.0),
                (false, _) => (50.0, 1.0),
            };
        }
        Self {
            q_nom: nominal.q,
            ff,
            kp,
            kd,
        }
    }

    /// Joint torques for the plant's current state.
    pub fn torques(&self, plant: &Plant) -> [f64; NUM_JOINTS] {
        let q = plant.joint_positions();
        let qd = plant.joint_velocities();
        let mut tau = [0.0; NUM_JOINTS];
        for j in 0..NUM_JOINTS {
            tau[j] = self.ff[j] + self.kp[j] * (self.q_nom[j] - q[j]) - self.kd[j] * qd[j];
        }
        tau
    }
}
