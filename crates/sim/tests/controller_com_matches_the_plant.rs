//! The controller's whole-body CoM (`mcdcm_control::WholeBodyCom`, a function of the measured
//! base pose/twist and joint state — what an external simulator sends) agrees with the rapier
//! plant's own (summed over its link bodies) to 1e-12 m along a whole step_over run, walking,
//! swinging and landing. The CoM *velocities* differ by up to a few mm/s: rapier 0.36 refreshes
//! its rigid bodies' velocities from the multibody's generalized velocities only before a
//! substep, so after a step `Plant::com_velocity` and `Plant::base_twist` are those at the start
//! of the step while `Plant::joint_velocities` are the new ones (our formula itself is checked
//! against finite differences in `crates/control/tests/whole_body_com_matches_finite_differences.rs`).
//! And the controller half of the loop, `PlanController`, fed with the plant's measured state,
//! gives the closed loop's torques and samples bit for bit.

mod common;

use mcdcm_control::MeasuredState;
use mcdcm_sim::{ClosedLoop, PlanController, Sample, SimOptions};

#[test]
fn our_com_is_rapiers_along_step_over() {
    let mut sim = ClosedLoop::new(common::planned("step_over"), SimOptions::default()).unwrap();
    let model = sim.controller().com_model().clone();
    let (mut worst_x, mut worst_v, mut fastest) = (0.0f64, 0.0f64, 0.0f64);
    while !sim.finished() {
        let plant = sim.plant();
        let (x, v) = model.com(&MeasuredState::from_plant(plant));
        worst_x = worst_x.max((x - plant.com()).amax());
        worst_v = worst_v.max((v - plant.com_velocity()).amax());
        fastest = fastest.max(plant.com_velocity().norm());
        sim.step().unwrap();
    }
    eprintln!(
        "largest |x_ours - x_rapier| {worst_x:.2e} m, |v_ours - v_rapier| {worst_v:.2e} m/s \
         (CoM speeds up to {fastest:.3} m/s) over {} ticks",
        sim.ticks()
    );
    assert!(sim.ticks() > 8000 && !sim.fallen());
    assert!(fastest > 0.05, "the CoM moved");
    assert!(worst_x <= 1e-12, "CoM differs by {worst_x:e} m");
    // One step's change of the CoM velocity at most (see the module docs).
    assert!(worst_v <= 5e-3, "CoM velocity differs by {worst_v:e} m/s");
}

#[test]
fn the_controller_half_on_the_plants_state_is_the_closed_loop() {
    let plan = common::planned("step_over");
    let mut sim = ClosedLoop::new(plan.clone(), SimOptions::default()).unwrap();
    let mut control = PlanController::new(plan, SimOptions::default()).unwrap();
    assert_eq!(
        control.initial_posture(),
        sim.controller().initial_posture()
    );
    let mut sample = Sample::default();
    for k in 0..3000u64 {
        let t = k as f64 * 1e-3;
        let measured = MeasuredState::from_plant(sim.plant());
        let tau = control.tick(t, &measured, &mut sample).unwrap();
        let want = *sim.step().unwrap();
        assert!(tau == want.tau, "tick {k}: torques differ");
        // The simulator's measurements are the loop's; the rest is the controller half's.
        let mut got = sample;
        got.wrench = want.wrench;
        got.normal_force = want.normal_force;
        got.measured_contact = want.measured_contact;
        got.ee_position = want.ee_position;
        got.vrp = want.vrp;
        assert!(got == want, "tick {k}: samples differ");
    }
}
