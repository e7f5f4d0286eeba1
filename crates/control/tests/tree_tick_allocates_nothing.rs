//! The real-time contract of `TreeBalanceController::tick` on a URDF tree (TORO's URDF): after
//! construction, a tick (tree kinematics and twists, CoM and momentum, contact Jacobians,
//! gravity, DCM force, wrench QP, torques) allocates no heap memory — in double support, on one
//! foot with the other tracking a pose, with a contact's force ramp, and after the fallback is
//! entered; setting limb tasks allocates nothing either. Checked with a counting global
//! allocator over states recorded from the tree's rapier plant standing on its soles.

use std::path::Path;

use mcdcm_control::{
    BalanceGains, ComReference, LimbTask, PoseReference, TreeBalanceController, TreeJointGains,
    TreeMeasured, TreeRobot, end_effector_limits,
};
use mcdcm_plant::{Environment, TreeContactBox, TreePlant, TreeWorldSettings};
use mcdcm_testkit::allocations;
use mcdcm_urdf::load_urdf_robot;
use nalgebra::{Translation3, UnitQuaternion, Vector3};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

#[test]
fn tree_ticks_allocate_nothing() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro_urdf.yaml");
    let robot = load_urdf_robot(&path, &[]).expect("TORO's description");
    let boxes: Vec<TreeContactBox> = robot
        .end_effectors
        .iter()
        .map(|ee| TreeContactBox::of(ee, 0.01))
        .collect();
    let mut plant = TreePlant::with_world(
        &robot.tree,
        robot.gravity,
        &boxes,
        &Environment::default(),
        TreeWorldSettings::default(),
    )
    .unwrap();
    // Standing: the feet's contact frames on the ground.
    let poses = robot.tree.body_poses(&robot.upright, &robot.nominal);
    let foot_z = (poses[robot.end_effectors[0].body] * robot.end_effectors[0].placement)
        .translation
        .z;
    let base = Translation3::new(0.0, 0.0, -foot_z) * robot.upright;
    plant.set_configuration(&base, &robot.nominal).unwrap();
    let mut gains = BalanceGains::default();
    (gains.d_contact_linear, gains.d_contact_angular) = (500.0, 10.0);
    let mut controller = TreeBalanceController::new(
        TreeRobot::from_urdf(&robot),
        gains,
        TreeJointGains::default(),
    )
    .unwrap();
    let limits = |l: usize| end_effector_limits(&robot.end_effectors[l]);
    for l in 0..2 {
        let task = LimbTask::Contact {
            limits: limits(l),
            scale: 1.0,
        };
        controller.set_limb_task(l, task).unwrap();
    }
    let com0 = robot
        .tree
        .com(&robot.tree.body_poses(&base, &robot.nominal));
    let reference = ComReference::constant(com0);
    let n = robot.tree.joint_count();
    let mut m = TreeMeasured::at_rest(base, vec![0.0; n]);
    let mut states = Vec::new();
    for _ in 0..200 {
        m.base = plant.base_pose();
        (m.base_linear_velocity, m.base_angular_velocity) = plant.base_twist();
        plant.joint_positions_into(&mut m.q);
        plant.joint_velocities_into(&mut m.q_dot);
        let tau = controller.tick(&m, &reference).to_vec();
        plant.step(&tau, 1e-3).unwrap();
        states.push(m.clone());
    }
    let last = &states[states.len() - 1];
    assert!(
        (controller.com() - com0).norm() < 0.01 && last.base.rotation.angle() < 0.05,
        "the robot stands: CoM {:?} off, base turned {} rad",
        controller.com() - com0,
        last.base.rotation.angle()
    );
    let mut swinging = controller.clone();
    let mut fallen = controller.clone();
    fallen.enter_fallback(&states[0].q).unwrap();
    let foot = controller.end_effector_pose(0);
    let mut checksum = 0.0;
    let before = allocations();
    for (k, state) in states.iter().enumerate() {
        checksum += controller.tick(state, &reference).iter().sum::<f64>();
        let lift = PoseReference {
            position: foot.translation.vector + Vector3::new(0.0, 0.0, 0.001 * k as f64),
            velocity: Vector3::new(0.0, 0.0, 1.0),
            acceleration: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        };
        swinging.set_limb_task(0, LimbTask::Track(lift)).unwrap();
        let scale = k as f64 / states.len() as f64;
        swinging
            .set_limb_task(
                1,
                LimbTask::Contact {
                    limits: limits(1),
                    scale,
                },
            )
            .unwrap();
        checksum += swinging.tick(state, &reference).iter().sum::<f64>();
        checksum += fallen.tick(state, &reference).iter().sum::<f64>();
    }
    let during = allocations() - before;
    assert!(checksum.is_finite());
    assert_eq!(during, 0, "tree ticks allocated");
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(checksum));
    assert!(allocations() > before, "the counter counts");
    drop(boxed);
}
