//! The step-over via points keep the swing foot's sole clear of the sphere: along the planned
//! swings, sampled every millisecond, the sole rectangle (x from −0.05 to 0.11 m about the
//! ankle, y ±0.035 m, at the reference height) stays at least 1 cm from the sphere's surface (the chosen via points give 1.3 cm;
//! the sole passes closest where it climbs past the sphere's near side).

mod common;

use mcdcm_planner::{EnvObject, PlanOptions, plan};
use nalgebra::Vector3;

/// Distance from the sphere's surface to the nearest point of the sole rectangle at `ankle`.
fn sole_clearance(ankle: &Vector3<f64>, center: &Vector3<f64>, radius: f64) -> f64 {
    let nearest = Vector3::new(
        center.x.clamp(ankle.x - 0.05, ankle.x + 0.11),
        center.y.clamp(ankle.y - 0.035, ankle.y + 0.035),
        ankle.z,
    );
    (nearest - center).norm() - radius
}

#[test]
fn step_over_swings_clear_the_sphere() {
    let scenario = common::shipped("step_over.yaml");
    let (center, radius) = scenario
        .environment
        .iter()
        .find_map(|e| match e {
            EnvObject::Sphere { center, radius, .. } => Some((*center, *radius)),
            _ => None,
        })
        .expect("step_over has a sphere");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible);
    let json = outcome.to_json(&scenario);
    assert_eq!(json.swings.len(), 2, "forward and back");
    let timeline =
        mcdcm_planner::timeline::Timeline::build(&scenario, &outcome.transitions, outcome.total);
    let mut worst = f64::INFINITY;
    for s in &json.swings {
        let n = ((s.t_end - s.t_start) / 1e-3) as usize;
        for k in 0..=n {
            let t = s.t_start + k as f64 * 1e-3;
            if let Some(p) = timeline.reference(mcdcm_robot::Limb::FootR, t) {
                worst = worst.min(sole_clearance(&p, &center, radius));
            }
        }
    }
    eprintln!("smallest sole clearance {worst:.4} m");
    assert!(worst >= 0.01, "sole comes within {worst} m of the sphere");
}
