//! The model errors act on the plant only: with `mass_scale` 1.1 the closed loop's plant weighs
//! 1.1 × 76.4 kg while its controller keeps the nominal model (the same `PlantConfig`, the same
//! plan and reference, bit for bit), and the measured CoM trace differs from the nominal run's.
//! A push with a vertical component reaches the plant: 300 N down on the torso in double support
//! (wall_lean's σ1) for 0.5 s presses the contacts harder (over the push's second half their
//! vertical force is up by at least 80 % of the push: the observer's vertical channel takes up
//! most of it, the DCM law the rest as the CoM sinks) and lowers the CoM, which stays put
//! horizontally.

mod common;

use mcdcm_plant::ModelError;
use mcdcm_sim::{ClosedLoop, Push, SimOptions, plant_config};
use nalgebra::Vector3;

/// Per tick: measured CoM, reference CoM (m), sum of the measured vertical contact forces (N).
type Trace = Vec<(Vector3<f64>, Vector3<f64>, f64)>;

fn run(options: SimOptions, ticks: usize) -> (ClosedLoop, Trace) {
    run_plan("step_over", options, ticks)
}

fn run_plan(name: &str, options: SimOptions, ticks: usize) -> (ClosedLoop, Trace) {
    let plan = common::planned(name);
    let mut sim = ClosedLoop::new(plan, options).expect("closed loop");
    let mut trace = Vec::with_capacity(ticks);
    for _ in 0..ticks {
        let s = sim.step().expect("tick");
        let fz: f64 = s.wrench.iter().map(|w| w[2]).sum();
        trace.push((s.com, s.com_ref, fz));
    }
    (sim, trace)
}

#[test]
fn mass_error_changes_the_run_but_not_the_controllers_model() {
    let heavy = SimOptions {
        model_error: ModelError {
            mass_scale: 1.1,
            ..ModelError::default()
        },
        ..SimOptions::default()
    };
    let (a, nominal) = run(SimOptions::default(), 1500);
    let (b, perturbed) = run(heavy, 1500);
    let robot = &b.plan().scenario.robot;
    assert_eq!(
        b.controller().config(),
        &plant_config(robot),
        "the controller's model"
    );
    assert_eq!(a.controller().config(), b.controller().config());
    assert_eq!(a.plan().durations, b.plan().durations, "the same plan");
    assert!((b.plant().total_mass() - 1.1 * 76.4).abs() < 1e-9);
    assert!((a.plant().total_mass() - 76.4).abs() < 1e-9);
    let same_ref = nominal.iter().zip(&perturbed).all(|(n, p)| n.1 == p.1);
    assert!(same_ref, "the reference x_d is the plan's, bit for bit");
    let diff = nominal
        .iter()
        .zip(&perturbed)
        .map(|(n, p)| (n.0 - p.0).norm())
        .fold(0.0, f64::max);
    eprintln!(
        "mass scale 1.1: largest CoM difference over 1.5 s {:.2} mm",
        diff * 1e3
    );
    assert!(
        diff > 1e-4,
        "a 10 % heavier robot moves differently ({diff} m)"
    );
}

#[test]
fn a_vertical_push_reaches_the_feet() {
    let push = Push {
        start: 0.5,
        force: [0.0, 0.0, -300.0],
        duration: 0.5,
    };
    assert!((push.impulse() - 150.0).abs() < 1e-12);
    let pushed = SimOptions {
        push: Some(push),
        ..SimOptions::default()
    };
    // wall_lean's hand-fixed durations keep both feet alone on the ground until 1.75 s
    // whatever the planner does (step_over's planned σ2 may end before 1 s and its single
    // support caps the force at the foot's f_z,max).
    let (_, nominal) = run_plan("wall_lean", SimOptions::default(), 1000);
    let (_, perturbed) = run_plan("wall_lean", pushed, 1000);
    // Mean over 0.8–1.0 s, once the contact forces settled under the push.
    let mean = |t: &Trace| t[800..1000].iter().map(|x| x.2).sum::<f64>() / 200.0;
    let extra = mean(&perturbed) - mean(&nominal);
    let d = perturbed[999].0 - nominal[999].0;
    eprintln!("300 N down: the contacts carry {extra:.1} N more; CoM moved by {d:?} m at 1 s");
    assert!(extra > 240.0 && extra < 900.0, "{extra} N");
    assert!(d.z < -1e-3, "the CoM is pressed down: {d:?}");
    assert!(
        d.x.hypot(d.y) < 0.2 * d.z.abs(),
        "the push is vertical: {d:?}"
    );
}
