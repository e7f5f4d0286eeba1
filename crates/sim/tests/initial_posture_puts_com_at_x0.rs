//! The closed loop starts at rest with the measured whole-body CoM at the plan's x₀, the feet on
//! their first contacts and the hands at their stand-off poses (wall_lean: 2 cm off the wall,
//! palms facing it).

mod common;

use mcdcm_robot::Limb;
use mcdcm_sim::{ClosedLoop, SimOptions};
use nalgebra::Vector3;

#[test]
fn robot_starts_where_the_plan_does() {
    let plan = common::planned("wall_lean");
    let x0 = plan.scenario.x0;
    let sim = ClosedLoop::new(plan, SimOptions::default()).expect("loop");
    let plant = sim.plant();
    assert!((plant.com() - x0).norm() < 1e-9, "CoM {:?}", plant.com());
    assert!(plant.com_velocity().norm() < 1e-12);
    for limb in Limb::ALL {
        let want = sim
            .schedule()
            .initial_pose(limb)
            .expect("every limb has contacts");
        let got = plant.end_effector_pose(limb.index());
        let dp = (got.translation.vector - want.translation.vector).norm();
        let dr = got.rotation.angle_to(&want.rotation);
        assert!(dp < 1e-9 && dr < 1e-9, "{limb:?}: {dp} m, {dr} rad");
    }
    let hand = plant.end_effector_pose(Limb::HandL.index());
    assert!((hand.translation.vector - Vector3::new(0.60, 0.30, 1.20)).norm() < 1e-9);
    assert!((hand.rotation * Vector3::z() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-9);
    assert!(plant.base_pose().rotation.angle() < 1e-12, "torso upright");
}
