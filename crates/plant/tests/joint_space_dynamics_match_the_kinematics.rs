//! `Plant::joint_space_dynamics` (read from rapier's own multibody) against an independent
//! computation at seeded random configurations, the base at a random pose:
//!
//! - g_q against central differences of the potential energy U = m g z_com(q), z_com from the
//!   plant's own CoM after `set_configuration` (rapier's forward kinematics): 1e-7 relative;
//! - M_qq against Σᵢ mᵢ J_{v,i}ᵀ J_{v,i} + J_{ω,i}ᵀ Rᵢ Iᵢ Rᵢᵀ J_{ω,i} + diag(armature), with the
//!   link Jacobians taken by central differences of `limb_link_frames` (the plant's kinematics,
//!   no rapier): 1e-7 relative; blocks between different limbs are zero;
//! - asking for them changes nothing: the plant steps on bit for bit as a copy that was not asked.

use mcdcm_plant::{
    Environment, JOINTS_PER_LIMB, NUM_JOINTS, NUM_LIMBS, Plant, PlantConfig, limb_link_frames,
};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn random_configuration(rng: &mut Rng) -> (Isometry3<f64>, [f64; NUM_JOINTS]) {
    let axis = Vector3::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    );
    let rotation = UnitQuaternion::from_scaled_axis(axis);
    let base = Isometry3::from_parts(
        Translation3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(0.5, 1.5),
        ),
        rotation,
    );
    let mut q = [0.0; NUM_JOINTS];
    for (j, v) in q.iter_mut().enumerate() {
        *v = match j % JOINTS_PER_LIMB {
            2 => rng.range(0.3, 1.0),
            _ => rng.range(-1.0, 1.0),
        };
    }
    (base, q)
}

fn empty() -> Environment {
    Environment {
        ground_height: None,
        boxes: Vec::new(),
        spheres: Vec::new(),
    }
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// M_qq of limb `l` from finite differences of the link frames (base frame; the block does
/// not depend on the base pose).
fn limb_mass_matrix(config: &PlantConfig, l: usize, q: &[f64]) -> [[f64; 6]; 6] {
    let limb = &config.limbs[l];
    let q0: [f64; 6] = q.try_into().unwrap();
    let h = 1e-5;
    let frames = |dq: Option<(usize, f64)>| {
        let mut qq = q0;
        if let Some((k, d)) = dq {
            qq[k] += d;
        }
        limb_link_frames(limb, qq)
    };
    let f0 = frames(None);
    let mut m = [[0.0; 6]; 6];
    for (i, link) in limb.links.iter().enumerate() {
        let mut jv = [Vector3::zeros(); 6];
        let mut jw = [Vector3::zeros(); 6];
        for k in 0..6 {
            let (fp, fm) = (frames(Some((k, h)))[i], frames(Some((k, -h)))[i]);
            let c = |f: &Isometry3<f64>| (f * nalgebra::Point3::from(link.com)).coords;
            jv[k] = (c(&fp) - c(&fm)) / (2.0 * h);
            jw[k] = (fp.rotation * fm.rotation.inverse()).scaled_axis() / (2.0 * h);
        }
        let r = f0[i].rotation.to_rotation_matrix().into_inner();
        let inertia: Matrix3<f64> = r * Matrix3::from_diagonal(&link.inertia) * r.transpose();
        for a in 0..6 {
            for b in 0..6 {
                m[a][b] += link.mass * jv[a].dot(&jv[b]) + jw[a].dot(&(inertia * jw[b]));
            }
        }
    }
    for (k, row) in m.iter_mut().enumerate() {
        row[k] += if k == 2 {
            config.armature_prismatic
        } else {
            config.armature_revolute
        };
    }
    m
}

#[test]
fn gravity_torques_and_mass_matrix_match_the_kinematics() {
    let config = PlantConfig::toro();
    let mut plant = Plant::new(&config, &empty()).expect("plant");
    plant.step(&[0.0; NUM_JOINTS], 1e-3).expect("step");
    let mut rng = Rng(7);
    let (mut worst_g, mut worst_m) = (0.0f64, 0.0f64);
    for _ in 0..10 {
        let (base, q) = random_configuration(&mut rng);
        plant.set_configuration(&base, &q).expect("configuration");
        let dynamics = plant.joint_space_dynamics().expect("dynamics");

        let h = 1e-6;
        let mut fd = [0.0; NUM_JOINTS];
        for j in 0..NUM_JOINTS {
            let mut energy = |d: f64| {
                let mut qq = q;
                qq[j] += d;
                plant.set_configuration(&base, &qq).expect("configuration");
                config.total_mass * config.gravity * plant.com().z
            };
            fd[j] = (energy(h) - energy(-h)) / (2.0 * h);
        }
        plant.set_configuration(&base, &q).expect("configuration");
        worst_g = worst_g.max(rel(&dynamics.gravity_torques, &fd));

        let mut expected = [[0.0; NUM_JOINTS]; NUM_JOINTS];
        for l in 0..NUM_LIMBS {
            let s = JOINTS_PER_LIMB * l;
            let block = limb_mass_matrix(&config, l, &q[s..s + JOINTS_PER_LIMB]);
            for a in 0..JOINTS_PER_LIMB {
                for b in 0..JOINTS_PER_LIMB {
                    expected[s + a][s + b] = block[a][b];
                }
            }
        }
        let got: Vec<f64> = dynamics.mass_matrix.iter().flatten().copied().collect();
        let want: Vec<f64> = expected.iter().flatten().copied().collect();
        worst_m = worst_m.max(rel(&got, &want));
    }
    assert!(worst_g < 1e-7, "gravity torques: {worst_g:e}");
    assert!(worst_m < 1e-7, "mass matrix: {worst_m:e}");
}

#[test]
fn reading_the_dynamics_changes_nothing() {
    let config = PlantConfig::toro();
    let mut a = Plant::new(&config, &Environment::default()).expect("plant");
    let mut tau = [0.0; NUM_JOINTS];
    tau[1] = 3.0;
    tau[8] = -20.0;
    for _ in 0..20 {
        a.step(&tau, 1e-3).expect("step");
    }
    let mut b = a.clone();
    let _ = a.joint_space_dynamics().expect("dynamics");
    for _ in 0..50 {
        a.step(&tau, 1e-3).expect("step");
        b.step(&tau, 1e-3).expect("step");
    }
    assert_eq!(a.joint_positions(), b.joint_positions());
    assert_eq!(a.joint_velocities(), b.joint_velocities());
    assert_eq!(a.base_pose(), b.base_pose());
}
