//! The patched rapier (`third_party/rapier3d-f64/PATCHED.md`) assembles the multibody mass
//! matrix over each link's ancestor joints only. Against rapier's released dense assembly, kept
//! behind [`Plant::set_dense_mass_matrix`], it must give bitwise the same matrix at every step
//! and so bitwise the same motion: two plants, one of each, standing under a PD with the arms
//! swinging and a push on the torso (contacts sliding and re-forming, velocities large enough
//! for rapier's implicit-Coriolis guard), 1 500 steps of 1 ms, compared bit for bit.

mod common;

use common::StandingPd;
use mcdcm_plant::{Environment, NUM_JOINTS, Plant, PlantConfig};
use nalgebra::Vector3;

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Everything the step changes that the plant exposes, as bits.
fn state(p: &Plant) -> Vec<u64> {
    let pose = p.base_pose();
    let (v, w) = p.base_twist();
    let mut x: Vec<f64> = pose.translation.vector.iter().copied().collect();
    x.extend(pose.rotation.coords.iter());
    x.extend(v.iter().chain(w.iter()));
    x.extend(p.joint_positions());
    x.extend(p.joint_velocities());
    for limb in 0..4 {
        let c = p.contact_wrench(limb);
        x.extend(c.force.iter().chain(c.torque.iter()));
        x.push(c.normal_force);
    }
    bits(&x)
}

#[test]
fn sparse_and_dense_assembly_give_the_same_bits() {
    let config = PlantConfig::toro();
    let env = Environment::default();
    let mut dense = Plant::new(&config, &env).expect("plant");
    let mut sparse = Plant::new(&config, &env).expect("plant");
    dense.set_dense_mass_matrix(true);
    let pd = StandingPd::new(&config, &sparse);
    let mut moved = 0.0_f64;
    let start = sparse.base_pose().translation.vector;
    for k in 0..1500 {
        let t = k as f64 * 1e-3;
        let mut tau = pd.torques(&sparse);
        // Arms (limbs 2 and 3) swing; a 0.2 s push of 60 N on the torso from 0.5 s.
        for j in 2 * 6..NUM_JOINTS {
            tau[j] += 15.0 * (7.0 * t + j as f64).sin();
        }
        let push = if (0.5..0.7).contains(&t) {
            Vector3::new(60.0, -40.0, 0.0)
        } else {
            Vector3::zeros()
        };
        for p in [&mut dense, &mut sparse] {
            p.set_base_external_force(push);
            p.step(&tau, 1e-3).expect("step");
        }
        let (md, ms) = (
            dense.assembled_mass_matrix().expect("multibody"),
            sparse.assembled_mass_matrix().expect("multibody"),
        );
        assert_eq!(md.shape(), (30, 30));
        assert_eq!(
            bits(md.as_slice()),
            bits(ms.as_slice()),
            "mass matrices differ at step {k}"
        );
        assert_eq!(
            state(&dense),
            state(&sparse),
            "states differ after step {k}"
        );
        moved = moved.max((sparse.base_pose().translation.vector - start).norm());
    }
    // The comparison covered real motion, not a robot at rest.
    assert!(moved > 0.01, "the torso moved only {moved} m");
    let m = sparse.assembled_mass_matrix().expect("multibody");
    // The matrix is the full coupled one (base–limb blocks filled), not a block diagonal.
    assert!(m[(0, 20)] != 0.0 || m[(3, 20)] != 0.0 || m[(5, 20)] != 0.0);
    assert!((0..30).all(|i| m[(i, i)] > 0.0));
}
