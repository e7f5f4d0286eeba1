//! The real-time contract of `BalanceController::tick` (Model/Data split): after construction
//! and `set_stance`, a tick (kinematics, Jacobians, DCM force, wrench QP, torques) allocates no
//! heap memory, in double support (feet supporting, hands free), on one foot, and with a foot
//! tracking a pose (impedance) while the other's contact ramps; setting limb tasks allocates
//! nothing either. Checked with a counting global allocator on the ticking thread over states
//! recorded from the plant.

mod common;

use mcdcm_control::{BalanceGains, ComReference, LimbTask, PoseReference, RobotState};
use nalgebra::{UnitQuaternion, Vector3};

use mcdcm_testkit::allocations;

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

#[test]
fn ticks_allocate_nothing() {
    let (_config, mut plant, mut controller) = common::setup(BalanceGains::default());
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let mut states = Vec::new();
    for _ in 0..200 {
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, 1e-3).expect("step");
        states.push(state);
    }
    let mut one_foot = controller.clone();
    one_foot
        .set_stance(&common::double_support_limits()[..1])
        .expect("stance");
    let mut swinging = controller.clone();
    let limits = common::double_support_limits()[1].1;
    let mut checksum = 0.0;
    let before = allocations();
    for (k, state) in states.iter().enumerate() {
        checksum += controller.tick(state, &reference).iter().sum::<f64>();
        checksum += one_foot.tick(state, &reference).iter().sum::<f64>();
        let lift = PoseReference {
            position: Vector3::new(0.0, -0.113, 0.001 * k as f64),
            velocity: Vector3::new(0.0, 0.0, 1.0),
            acceleration: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        };
        swinging
            .set_limb_task(0, LimbTask::Track(lift))
            .expect("task");
        let scale = k as f64 / states.len() as f64;
        swinging
            .set_limb_task(1, LimbTask::Contact { limits, scale })
            .expect("task");
        checksum += swinging.tick(state, &reference).iter().sum::<f64>();
    }
    let during = allocations() - before;
    assert!(checksum.is_finite());
    assert_eq!(during, 0, "ticks allocated");
    // The counter does count: one boxed value is one allocation.
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(checksum));
    assert_eq!(allocations() - before, 1);
    drop(boxed);
}
