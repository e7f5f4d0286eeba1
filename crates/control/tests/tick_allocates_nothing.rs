//! The real-time contract of `BalanceController::tick` (Model/Data split): after construction
//! and `set_stance`, a tick (kinematics, Jacobians, DCM force, wrench QP, torques) allocates no
//! heap memory, in double support (feet supporting, hands free) and on one foot. Checked with a
//! counting global allocator on the ticking thread over states recorded from the plant.

mod common;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::Vector3;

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
    let mut checksum = 0.0;
    let before = allocations();
    for state in &states {
        checksum += controller.tick(state, &reference).iter().sum::<f64>();
        checksum += one_foot.tick(state, &reference).iter().sum::<f64>();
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
