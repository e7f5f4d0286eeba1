//! The balance controller tracks the planner's CoM reference of scenarios/wall_lean.yaml (its
//! hand-fixed durations, eqs. 15-21) in double support, feet only, over the part of the plan
//! the feet alone can carry: the 1 s stand and the lean transition ν1 → ν2 until x_d leaves
//! the reach of the feet (x_d,x ≤ 0.08 m, toes at 0.11 m). Expected: not fallen, feet stay put,
//! CoM RMS error below 2 mm and largest error below 3 mm, with the paper's K_ξ = 0.3 1/s and
//! with K_ξ = 2 1/s (feed-forward m ẍ_d of (13) does most of the work; the rest is the plant's
//! limb dynamics that the centroidal model leaves out).

mod common;

use std::path::Path;

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use mcdcm_dcm::Trajectory;
use mcdcm_planner::{load_scenario, plan_segments};

fn track(k_xi: f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = load_scenario(&path).expect("wall_lean scenario");
    let durations = scenario
        .fixed_durations
        .clone()
        .expect("hand-fixed durations");
    let mut segments = Vec::new();
    plan_segments(&scenario, &durations, &mut segments).unwrap();
    let b = scenario.robot.time_constant();
    let trajectory =
        Trajectory::new(b, scenario.x0, scenario.xi_end, &segments).expect("trajectory");
    let gains = BalanceGains {
        b,
        ..BalanceGains::with_k_xi(k_xi)
    };
    let (_config, mut plant, mut controller) = common::setup(gains);
    let dt = 1e-3;
    let feet0 = [plant.end_effector_pose(0), plant.end_effector_pose(1)];
    let (mut sum_sq, mut max_err, mut n): (f64, f64, usize) = (0.0, 0.0, 0);
    let mut t = 0.0;
    loop {
        let reference = ComReference::from_dcm_state(&trajectory.eval(t));
        if reference.position.x > 0.08 || t > durations[0] + durations[1] {
            break;
        }
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, dt).expect("step");
        t += dt;
        let err = (plant.com() - ComReference::from_dcm_state(&trajectory.eval(t)).position).norm();
        sum_sq += err * err;
        max_err = max_err.max(err);
        n += 1;
    }
    let rms = (sum_sq / n as f64).sqrt();
    let foot_shift = (0..2)
        .map(|l| {
            (plant.end_effector_pose(l).translation.vector - feet0[l].translation.vector).norm()
        })
        .fold(0.0, f64::max);
    eprintln!(
        "wall_lean on two feet, K_xi {k_xi}: tracked {t:.3} s (x_d,x to {:.4} m), CoM RMS error \
         {rms:.2e} m, max {max_err:.2e} m, feet moved {foot_shift:.2e} m, base z {:.4} m",
        trajectory.eval(t).com.x,
        plant.base_pose().translation.z
    );
    assert!(t > 1.5, "the feet-only part of the plan is only {t} s long");
    assert!(plant.base_pose().translation.z > 0.85, "fallen");
    assert!(foot_shift < 5e-3, "a foot slid {foot_shift} m");
    assert!(rms < 2e-3, "CoM RMS error {rms} m");
    assert!(max_err < 3e-3, "CoM error {max_err} m");
}

#[test]
fn wall_lean_start_is_tracked_with_the_papers_gain() {
    track(0.3);
}

#[test]
fn wall_lean_start_is_tracked_with_the_plant_gain() {
    track(2.0);
}
