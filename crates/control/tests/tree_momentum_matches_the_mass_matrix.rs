//! The tree controller's whole-body CoM velocity and angular momentum (body twists propagated
//! down the tree, `TreeBalanceController::update_kinematics`) equal the momentum of the tree's
//! mass matrix (`mcdcm-urdf`, checked against Pinocchio): in free-flyer coordinates
//! ν = (R_bᵀ v_b, R_bᵀ ω_b, q̇), M ν holds the linear momentum and the angular momentum about
//! the base origin in the base frame, so m ẋ = R_b (M ν)₀..₃ and
//! L = R_b (M ν)₃..₆ − (x − o_b) × m ẋ. TORO's URDF, random states.

use std::path::Path;

use mcdcm_control::{BalanceGains, TreeBalanceController, TreeJointGains, TreeMeasured, TreeRobot};
use mcdcm_robot::rng::SplitMix64;
use mcdcm_urdf::{BASE_DOF, load_urdf_robot};
use nalgebra::{DVector, Vector3};

#[test]
fn com_velocity_and_angular_momentum_are_the_mass_matrix_momentum() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro_urdf.yaml");
    let robot = load_urdf_robot(&path, &[]).expect("TORO's description");
    let tree = robot.tree.clone();
    let mut controller = TreeBalanceController::new(
        TreeRobot::from_urdf(&robot),
        BalanceGains::default(),
        TreeJointGains::default(),
    )
    .unwrap();
    let n = tree.joint_count();
    let mut rng = SplitMix64::new(3);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let base = mcdcm_testkit::random_base_pose(&mut rng);
        let q: Vec<f64> = (0..n).map(|_| rng.range(-0.5, 0.5)).collect();
        let mut m = TreeMeasured::at_rest(base, q.clone());
        m.base_linear_velocity = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        m.base_angular_velocity = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        for v in m.q_dot.iter_mut() {
            *v = rng.range(-2.0, 2.0);
        }
        controller.update_kinematics(&m);

        let poses = tree.body_poses(&base, &q);
        let mass = tree.mass();
        let rt = base.rotation.inverse();
        let mut nu = DVector::zeros(BASE_DOF + n);
        nu.fixed_rows_mut::<3>(0)
            .copy_from(&(rt * m.base_linear_velocity));
        nu.fixed_rows_mut::<3>(3)
            .copy_from(&(rt * m.base_angular_velocity));
        nu.rows_mut(BASE_DOF, n).copy_from_slice(&m.q_dot);
        let h = tree.mass_matrix(&poses) * nu;
        let p = base.rotation * Vector3::new(h[0], h[1], h[2]);
        let x = tree.com(&poses);
        let l = base.rotation * Vector3::new(h[3], h[4], h[5])
            - (x - base.translation.vector).cross(&p);
        let dv = (controller.com_velocity() - p / mass).norm() / (p / mass).norm();
        let dl = (controller.angular_momentum() - l).norm() / l.norm();
        worst = worst.max(dv).max(dl);
        assert!((controller.com() - x).norm() < 1e-12);
    }
    eprintln!("largest relative difference: {worst:e}");
    assert!(worst < 1e-9, "{worst:e}");
}
