//! The rapier multibody of a URDF tree (`TreePlant::with_world`, no armature, no damping, no
//! contacts) driven by joint torques τ moves as the tree's own dynamics say: one step of Δt from
//! rest gives joint rates q̇ = Δt [M⁻¹ (Sᵀ τ − g)]_joints, with M and g from `mcdcm-urdf`
//! (checked against Pinocchio in `tests/fmu/test_urdf_robots.py`). This checks the torque
//! application (each τ_j an equal and opposite pair on the joint's child and parent, about or
//! along its world axis) on TORO's URDF, whose joints are revolute and prismatic, at random
//! configurations. The same comparison with a tree whose one link is 1 % heavier fails.

use std::path::Path;

use mcdcm_plant::{Environment, TreePlant, TreeWorldSettings};
use mcdcm_robot::rng::SplitMix64;
use mcdcm_urdf::{BASE_DOF, Tree, read_urdf};
use nalgebra::DVector;

fn toro_tree() -> Tree {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro.urdf");
    let urdf = read_urdf(&path).expect("toro.urdf");
    Tree::new(&urdf, None, &[]).expect("tree")
}

/// The largest relative difference between rapier's joint accelerations after one step and the
/// tree's, over `cases` random configurations and torques.
fn worst_difference(plant_tree: &Tree, model: &Tree, cases: usize) -> f64 {
    let settings = TreeWorldSettings {
        armature: 0.0,
        damping: 0.0,
        ..TreeWorldSettings::default()
    };
    let mut plant =
        TreePlant::with_world(plant_tree, 9.81, &[], &Environment::empty(), settings).unwrap();
    let n = model.joint_count();
    let mut rng = SplitMix64::new(7);
    let dt = 1e-3;
    let mut worst: f64 = 0.0;
    for _ in 0..cases {
        let q: Vec<f64> = model
            .bodies
            .iter()
            .skip(1)
            .map(|b| {
                let j = b.joint.as_ref().unwrap();
                let (lo, hi) = (j.lower.max(-2.0), j.upper.min(2.0));
                lo + (0.1 + 0.8 * rng.uniform()) * (hi - lo)
            })
            .collect();
        let base = mcdcm_testkit::random_base_pose(&mut rng);
        let tau: Vec<f64> = (0..n).map(|_| rng.range(-20.0, 20.0)).collect();
        plant.set_configuration(&base, &q).unwrap();
        plant.step(&tau, dt).unwrap();
        let mut q_dot = vec![0.0; n];
        plant.joint_velocities_into(&mut q_dot);

        let poses = model.body_poses(&base, &q);
        let m = model.mass_matrix(&poses);
        let mut rhs = -model.gravity(&poses, 9.81);
        for j in 0..n {
            rhs[BASE_DOF + j] += tau[j];
        }
        let accel: DVector<f64> = m.lu().solve(&rhs).expect("M is positive definite");
        let reference = accel.rows(BASE_DOF, n);
        let scale = reference.amax();
        for j in 0..n {
            worst = worst.max((q_dot[j] / dt - reference[j]).abs() / scale);
        }
    }
    worst
}

#[test]
fn joint_torques_accelerate_the_tree_as_its_mass_matrix_says() {
    let tree = toro_tree();
    let worst = worst_difference(&tree, &tree, 10);
    eprintln!("rapier against the tree: {worst:e}");
    assert!(worst < 1e-6, "rapier against M⁻¹(Sᵀτ − g): {worst:e}");

    // A plant whose one limb link is 1 % heavier is told apart.
    let mut heavier = tree.clone();
    let k = heavier.bodies.len() / 2;
    heavier.bodies[k].mass *= 1.01;
    heavier.bodies[k].inertia *= 1.01;
    let mutant = worst_difference(&heavier, &tree, 10);
    eprintln!("with a 1 % heavier link: {mutant:e}");
    assert!(
        mutant > 1e-4,
        "a 1 % heavier link went unnoticed: {mutant:e}"
    );
}
