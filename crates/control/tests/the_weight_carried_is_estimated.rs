//! Issue 23: the weight the robot actually carries is estimated by the observer's vertical
//! channel and carried. Standing on two feet (the paper's K_ξ = 0.3 1/s), the plant's every body
//! heavier or lighter than the controller's model by a factor s:
//! - s = 1.25 and 0.8: after 3 s the vertical estimate is (1 − s) m g to 3 % of m g (the rest is
//!   what the joint-level gravity compensation of the heavier or lighter links leaves to the
//!   contacts), the CoM is never more than 15 mm off and on its way back (the DCM law returns
//!   it at K_ξ: less off at 3 s than at 2.5 s, and than 60 % of its largest error); with the
//!   vertical channel bounded like the horizontal one (40 N, as before) it falls (more than
//!   0.3 m off), or is more than 25 mm off at 3 s and still moving away;
//! - s = 1.6 (beyond the bound): the estimate stays at its bound −0.35 m g (no windup past
//!   it), and when the plant's weight is back at the model's (an upward force (s − 1) m g on
//!   the torso from 0.5 s, the load taken off before the robot sinks too far) it leaves the
//!   bound within 10 ms and is within 5 %
//!   of m g of zero 0.2 s later;
//! - s = 1: the estimate stays within 5 N of zero (the unmodelled forces of the nominal plant,
//!   2–3 N), far below any bound, so the nominal model is controlled as before the bound.

mod common;

use mcdcm_control::{BalanceController, BalanceGains, ComReference, RobotState};
use mcdcm_plant::{Environment, ModelError, Plant, PlantConfig};
use nalgebra::Vector3;

const DT: f64 = 1e-3;

/// A plant with every body `s` times as heavy, a controller with the nominal model in double
/// support.
fn setup(s: f64, gains: BalanceGains) -> (PlantConfig, Plant, BalanceController) {
    let nominal = PlantConfig::toro();
    let plant_config = ModelError {
        mass_scale: s,
        ..ModelError::default()
    }
    .apply(&nominal)
    .expect("model error");
    let plant = Plant::new(&plant_config, &Environment::default()).expect("plant");
    let mut controller = BalanceController::new(&nominal, gains).expect("controller");
    controller
        .set_stance(&common::double_support_limits())
        .expect("stance");
    (nominal, plant, controller)
}

/// Runs `seconds`; `force(t)` on the torso. Returns the vertical estimate (N) and the largest
/// CoM error (m) over [0, T] and over [0.5 s, T], per tick.
struct Run {
    d_z: Vec<f64>,
    error: Vec<f64>,
}

fn run(s: f64, seconds: f64, force: impl Fn(f64) -> Vector3<f64>) -> (f64, Run) {
    run_with(s, seconds, BalanceGains::with_k_xi(0.3), force)
}

fn run_with(
    s: f64,
    seconds: f64,
    gains: BalanceGains,
    force: impl Fn(f64) -> Vector3<f64>,
) -> (f64, Run) {
    let (config, mut plant, mut controller) = setup(s, gains);
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let mut out = Run {
        d_z: Vec::new(),
        error: Vec::new(),
    };
    let n = (seconds / DT).round() as usize;
    for i in 0..n {
        plant.set_base_external_force(force(i as f64 * DT));
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, DT).expect("step");
        out.d_z.push(controller.disturbance_estimate().z);
        out.error.push((plant.com() - reference.position).norm());
        if *out.error.last().unwrap() > 0.3 {
            break; // fallen
        }
    }
    (config.total_mass * config.gravity, out)
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

#[test]
fn a_heavier_or_lighter_robot_is_carried() {
    for s in [1.25, 0.8] {
        let (weight, r) = run(s, 3.0, |_| Vector3::zeros());
        let d = *r.d_z.last().unwrap();
        let expected = (1.0 - s) * weight;
        let worst = max(&r.error);
        let last = *r.error.last().unwrap();
        let before = r.error[2499];
        eprintln!(
            "s = {s}: estimate {d:.1} N ((1 − s) m g = {expected:.1} N), CoM error ≤ {:.1} mm, \
             {:.1} mm at 2.5 s, {:.1} mm at 3 s",
            1e3 * worst,
            1e3 * before,
            1e3 * last
        );
        assert!(
            (d - expected).abs() < 0.03 * weight,
            "s = {s}: {d} N vs {expected} N"
        );
        assert!(worst < 0.015, "s = {s}: {worst} m");
        assert!(
            last < 0.6 * worst && last < before,
            "s = {s}: {last} m of {worst} m"
        );
        // The bound of before (40 N, like the horizontal one) cannot carry it.
        let old = BalanceGains {
            observer_max_vertical: 40.0 / weight,
            ..BalanceGains::with_k_xi(0.3)
        };
        let (_, r) = run_with(s, 3.0, old, |_| Vector3::zeros());
        let last = *r.error.last().unwrap();
        let ticks = r.error.len();
        eprintln!(
            "  with a 40 N bound: {:.1} mm at {:.3} s",
            1e3 * last,
            ticks as f64 * DT
        );
        assert!(
            last > 0.3 || (last > 0.025 && last > r.error[2499]),
            "s = {s}: {last} m at the end"
        );
    }
}

#[test]
fn beyond_its_bound_the_estimate_saturates_and_recovers() {
    let s = 1.6;
    let nominal = PlantConfig::toro();
    let extra = (s - 1.0) * nominal.total_mass * nominal.gravity;
    let (weight, r) = run(s, 1.5, |t| {
        if t >= 0.5 {
            Vector3::new(0.0, 0.0, extra)
        } else {
            Vector3::zeros()
        }
    });
    let bound = BalanceGains::default().observer_max_vertical * weight;
    let lowest = r.d_z.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        lowest >= -bound - 1e-9,
        "windup past the bound: {lowest} N < −{bound} N"
    );
    assert_eq!(r.d_z.len(), 1500, "s = {s}: fell");
    let at_bound = r.d_z[499];
    eprintln!("s = {s}: estimate at 0.5 s {at_bound:.1} N");
    assert!(
        (at_bound + bound).abs() < 1e-9,
        "saturated at 0.5 s: {at_bound} N"
    );
    // The load taken off: the estimate leaves the bound within 10 ms and is near zero 0.2 s
    // later.
    assert!(
        r.d_z[510] > -bound,
        "still at the bound 10 ms after the load is gone"
    );
    let after = r.d_z[700];
    eprintln!(
        "s = {s}: bound {bound:.1} N, lowest {lowest:.1} N, 0.2 s after unloading {after:.1} N"
    );
    assert!(
        after.abs() < 0.05 * weight,
        "0.2 s after unloading: {after} N"
    );
}

#[test]
fn the_nominal_model_gets_no_vertical_correction() {
    let (_weight, r) = run(1.0, 2.0, |_| Vector3::zeros());
    let worst = r.d_z.iter().map(|d| d.abs()).fold(0.0, f64::max);
    eprintln!("s = 1: |d̂_z| ≤ {worst:.3} N");
    assert!(worst < 5.0, "{worst} N");
}
