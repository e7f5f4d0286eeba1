//! The tree's dynamics against independent references on a small URDF with every joint kind:
//! - mass and CoM against a direct sum over the URDF's links, each placed by walking its joints
//!   (no merging);
//! - the generalized gravity against central differences of the potential energy m g c_z along
//!   each coordinate (the base moved in its own frame);
//! - the mass matrix against the kinetic energy of body velocities found by central differences
//!   of the body poses: M_ij = T(e_i + e_j) − T(e_i) − T(e_j).

mod common;

use common::{Rng, SMALL};
use mcdcm_urdf::{BASE_DOF, JointType, Tree, Urdf, parse_urdf};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::path::Path;

const G: f64 = 9.81;

fn random_state(tree: &Tree, rng: &mut Rng) -> (Isometry3<f64>, Vec<f64>) {
    let base = Isometry3::from_parts(
        Translation3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(0.5, 1.5),
        ),
        UnitQuaternion::from_euler_angles(
            rng.range(-3.0, 3.0),
            rng.range(-1.5, 1.5),
            rng.range(-3.0, 3.0),
        ),
    );
    let q = tree.bodies[1..]
        .iter()
        .map(|b| {
            let j = b.joint.as_ref().unwrap();
            if j.continuous {
                rng.range(-3.0, 3.0)
            } else {
                rng.range(j.lower, j.upper)
            }
        })
        .collect();
    (base, q)
}

/// The configuration moved by ε along generalized velocity `v` (base twist in the base frame).
fn moved(base: &Isometry3<f64>, q: &[f64], v: &[f64], eps: f64) -> (Isometry3<f64>, Vec<f64>) {
    let lin = Vector3::new(v[0], v[1], v[2]) * eps;
    let ang = Vector3::new(v[3], v[4], v[5]) * eps;
    let b = base
        * Isometry3::from_parts(
            Translation3::from(lin),
            UnitQuaternion::from_scaled_axis(ang),
        );
    let q = q
        .iter()
        .zip(&v[BASE_DOF..])
        .map(|(q, v)| q + eps * v)
        .collect();
    (b, q)
}

/// Every URDF link's world pose by walking joints from the root, joint values by name.
fn link_poses(
    urdf: &Urdf,
    tree: &Tree,
    base: &Isometry3<f64>,
    q: &[f64],
) -> Vec<(String, Isometry3<f64>)> {
    let value = |name: &str| {
        tree.bodies[1..]
            .iter()
            .position(|b| b.joint.as_ref().unwrap().name == name)
            .map(|k| q[k])
            .unwrap_or(0.0)
    };
    let mut out = vec![(tree.bodies[0].link.clone(), *base)];
    let mut i = 0;
    while i < out.len() {
        let (parent, pose) = out[i].clone();
        for j in urdf.joints.iter().filter(|j| j.parent == parent) {
            let motion = match j.kind {
                JointType::Revolute | JointType::Continuous => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&j.axis, value(&j.name)),
                ),
                JointType::Prismatic => Isometry3::from_parts(
                    Translation3::from(j.axis.into_inner() * value(&j.name)),
                    UnitQuaternion::identity(),
                ),
                _ => Isometry3::identity(),
            };
            out.push((j.child.clone(), pose * j.origin * motion));
        }
        i += 1;
    }
    out
}

fn setup() -> (Urdf, Tree) {
    let urdf = parse_urdf(SMALL, Path::new("small.urdf")).unwrap();
    let tree = Tree::new(&urdf, None, &[]).unwrap();
    (urdf, tree)
}

#[test]
fn the_tree_merges_fixed_joints_and_numbers_bodies_depth_first() {
    let (_, tree) = setup();
    let names: Vec<&str> = tree.bodies.iter().map(|b| b.link.as_str()).collect();
    assert_eq!(names, ["trunk", "thigh", "shin", "foot", "arm", "wrist"]);
    assert_eq!(tree.merged, ["neck", "sole_joint"]);
    assert_eq!(tree.frames.len(), 8);
    let parents: Vec<Option<usize>> = tree.bodies.iter().map(|b| b.parent).collect();
    assert_eq!(parents, [None, Some(0), Some(1), Some(2), Some(0), Some(4)]);
}

#[test]
fn mass_and_com_equal_a_sum_over_the_links() {
    let (urdf, tree) = setup();
    let mut rng = Rng::new(11);
    let total: f64 = urdf
        .links
        .iter()
        .filter_map(|l| l.inertial)
        .map(|i| i.mass)
        .sum();
    assert!((tree.mass() - total).abs() < 1e-12 * total);
    for _ in 0..20 {
        let (base, q) = random_state(&tree, &mut rng);
        let poses = tree.body_poses(&base, &q);
        let mut h = Vector3::zeros();
        for (name, pose) in link_poses(&urdf, &tree, &base, &q) {
            if let Some(i) = urdf.links.iter().find(|l| l.name == name).unwrap().inertial {
                h += (pose * Point3::from(i.com)).coords * i.mass;
            }
        }
        let reference = h / total;
        let com = tree.com(&poses);
        assert!((com - reference).norm() < 1e-12, "{com} vs {reference}");
    }
}

#[test]
fn gravity_is_the_gradient_of_the_potential() {
    let (_, tree) = setup();
    let mut rng = Rng::new(12);
    let dof = BASE_DOF + tree.joint_count();
    let potential =
        |b: &Isometry3<f64>, q: &[f64]| tree.mass() * G * tree.com(&tree.body_poses(b, q)).z;
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let (base, q) = random_state(&tree, &mut rng);
        let g = tree.gravity(&tree.body_poses(&base, &q), G);
        for i in 0..dof {
            let mut e = vec![0.0; dof];
            e[i] = 1.0;
            let h = 1e-6;
            let (bp, qp) = moved(&base, &q, &e, h);
            let (bm, qm) = moved(&base, &q, &e, -h);
            let fd = (potential(&bp, &qp) - potential(&bm, &qm)) / (2.0 * h);
            worst = worst.max((g[i] - fd).abs() / g.amax());
        }
    }
    assert!(
        worst < 1e-7,
        "gravity vs finite differences: {worst:e} relative"
    );
}

#[test]
fn the_mass_matrix_is_the_kinetic_energy_of_the_body_velocities() {
    let (_, tree) = setup();
    let mut rng = Rng::new(13);
    let dof = BASE_DOF + tree.joint_count();
    // 2 T(v) from central differences of every body's CoM and orientation.
    let twice_kinetic = |base: &Isometry3<f64>, q: &[f64], v: &[f64]| {
        let h = 1e-6;
        let (bp, qp) = moved(base, q, v, h);
        let (bm, qm) = moved(base, q, v, -h);
        let (pp, pm) = (tree.body_poses(&bp, &qp), tree.body_poses(&bm, &qm));
        let mut t = 0.0;
        for (k, body) in tree.bodies.iter().enumerate() {
            let c = |p: &Isometry3<f64>| (p * Point3::from(body.com)).coords;
            let vel = (c(&pp[k]) - c(&pm[k])) / (2.0 * h);
            let omega = (pp[k].rotation * pm[k].rotation.inverse()).scaled_axis() / (2.0 * h);
            let mid = tree.body_poses(base, q)[k].rotation.to_rotation_matrix();
            let inertia = mid.matrix() * body.inertia * mid.matrix().transpose();
            t += body.mass * vel.norm_squared() + omega.dot(&(inertia * omega));
        }
        t
    };
    let mut worst = 0.0f64;
    for _ in 0..5 {
        let (base, q) = random_state(&tree, &mut rng);
        let m = tree.mass_matrix(&tree.body_poses(&base, &q));
        assert!((m.clone() - m.transpose()).amax() < 1e-12 * m.amax());
        let unit = |i: usize| {
            let mut e = vec![0.0; dof];
            e[i] = 1.0;
            e
        };
        let diag: Vec<f64> = (0..dof)
            .map(|i| twice_kinetic(&base, &q, &unit(i)))
            .collect();
        for i in 0..dof {
            for j in 0..dof {
                let mut e = unit(i);
                e[j] += 1.0;
                let fd = if i == j {
                    diag[i]
                } else {
                    0.5 * (twice_kinetic(&base, &q, &e) - diag[i] - diag[j])
                };
                worst = worst.max((m[(i, j)] - fd).abs() / m.amax());
            }
        }
        // Positive definite: a Cholesky factor exists.
        assert!(m.cholesky().is_some());
    }
    assert!(
        worst < 1e-7,
        "mass matrix vs finite differences: {worst:e} relative"
    );
}

#[test]
fn a_locked_joint_is_merged_at_its_value() {
    let urdf = parse_urdf(SMALL, Path::new("small.urdf")).unwrap();
    let free = Tree::new(&urdf, None, &[]).unwrap();
    let locked = Tree::new(&urdf, None, &[("knee".to_string(), 0.15)]).unwrap();
    assert_eq!(locked.joint_count(), free.joint_count() - 1);
    assert!(locked.merged.contains(&"knee".to_string()));
    // Same CoM as the free tree with the knee at 0.15.
    let base = Isometry3::identity();
    let knee = free.bodies[1..]
        .iter()
        .position(|b| b.joint.as_ref().unwrap().name == "knee")
        .unwrap();
    let mut q_free = vec![0.3; free.joint_count()];
    q_free[knee] = 0.15;
    let q_locked: Vec<f64> = q_free
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != knee)
        .map(|(_, v)| *v)
        .collect();
    let a = free.com(&free.body_poses(&base, &q_free));
    let b = locked.com(&locked.body_poses(&base, &q_locked));
    assert!((a - b).norm() < 1e-13, "{a} vs {b}");
    let ga = free.gravity(&free.body_poses(&base, &q_free), G);
    let gb = locked.gravity(&locked.body_poses(&base, &q_locked), G);
    assert!((ga[0] - gb[0]).abs() < 1e-12 && (ga[4] - gb[4]).abs() < 1e-12);
}

#[test]
fn rrp_coordinates_round_trip_eq_23() {
    let mut rng = Rng::new(14);
    for _ in 0..1000 {
        let q = [
            rng.range(-3.1, 3.1),
            rng.range(-1.5, 1.5),
            rng.range(0.1, 1.5),
        ];
        let back = mcdcm_urdf::rrp_of(&mcdcm_urdf::rrp_point(q));
        for k in 0..3 {
            assert!((back[k] - q[k]).abs() < 1e-12, "{q:?} -> {back:?}");
        }
    }
    // Eq. (23) at α = β = 0: straight down; α > 0 swings the point to −x; β > 0 to +y.
    let p = mcdcm_urdf::rrp_point([0.0, 0.0, 0.9]);
    assert!((p - Vector3::new(0.0, 0.0, -0.9)).norm() < 1e-15);
    assert!(mcdcm_urdf::rrp_point([0.3, 0.0, 0.9]).x < 0.0);
    assert!(mcdcm_urdf::rrp_point([0.0, 0.3, 0.9]).y > 0.0);
}

#[test]
fn frame_jacobians_match_finite_differences_of_the_poses() {
    let (_, tree) = setup();
    let mut rng = Rng::new(15);
    let joints: Vec<usize> = (0..tree.joint_count()).collect();
    let placement = Isometry3::from_parts(
        Translation3::new(0.03, -0.02, -0.05),
        UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    );
    let mut j = nalgebra::DMatrix::zeros(6, joints.len());
    for _ in 0..10 {
        let (base, q) = random_state(&tree, &mut rng);
        for body in 0..tree.bodies.len() {
            tree.frame_jacobian(
                &tree.body_poses(&base, &q),
                body,
                &placement,
                &joints,
                &mut j,
            );
            for c in 0..joints.len() {
                let h = 1e-6;
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[c] += h;
                qm[c] -= h;
                let fp = tree.body_poses(&base, &qp)[body] * placement;
                let fm = tree.body_poses(&base, &qm)[body] * placement;
                let v = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
                let w = (fp.rotation * fm.rotation.inverse()).scaled_axis() / (2.0 * h);
                let col = j.column(c);
                assert!(
                    (col.fixed_rows::<3>(0) - v).norm() < 1e-7,
                    "linear, body {body}, joint {c}"
                );
                assert!(
                    (col.fixed_rows::<3>(3) - w).norm() < 1e-7,
                    "angular, body {body}, joint {c}"
                );
            }
        }
    }
}
