//! Floating base on flat ground, nominal posture, 5 s at dt = 1 ms under a joint-space PD about
//! the nominal posture plus a static feed-forward (gravity of the distal links and the feet's
//! share of the weight, −Jᵀw): the robot does not fall (base height within 1 cm), the base drifts
//! less than 1 cm and tilts less than 0.01 rad, the sum of the foot normal forces averaged over
//! the last second equals m g within 1 %, and the feet's combined centre of pressure (from the
//! measured torques) lies under the CoM within 5 mm.

mod common;

use std::time::Instant;

use common::StandingPd;
use mcdcm_plant::{Environment, Plant, PlantConfig};

#[test]
fn floating_robot_stands_five_seconds_and_feet_carry_the_weight() {
    let config = PlantConfig::toro();
    let mut plant = Plant::new(&config, &Environment::default()).expect("plant");
    let controller = StandingPd::new(&config, &plant);
    let base0 = plant.base_pose();
    let dt = 1e-3;
    let steps = 5000;
    let weight = config.total_mass * config.gravity;
    let (mut sum_fz, mut sum_mx, mut sum_my, mut n) = (0.0, 0.0, 0.0, 0);
    let mut max_drift: f64 = 0.0;
    let start = Instant::now();
    for i in 0..steps {
        let tau = controller.torques(&plant);
        plant.step(&tau, dt).expect("step");
        let base = plant.base_pose();
        max_drift = max_drift.max((base.translation.vector - base0.translation.vector).norm());
        if i >= steps - 1000 {
            for l in 0..2 {
                let w = plant.contact_wrench(l);
                let p = plant.end_effector_pose(l).translation.vector;
                // Moment of the foot wrench about the world origin's z axis lines: CoP from
                // Σ (p_x f_z − t_y) / Σ f_z and Σ (p_y f_z + t_x) / Σ f_z.
                sum_fz += w.force.z;
                sum_mx += p.x * w.force.z - w.torque.y;
                sum_my += p.y * w.force.z + w.torque.x;
            }
            n += 1;
        }
    }
    let per_step_ms = start.elapsed().as_secs_f64() * 1e3 / steps as f64;
    let base = plant.base_pose();
    let tilt = base.rotation.angle();
    let fz = sum_fz / n as f64;
    let cop = (sum_mx / sum_fz, sum_my / sum_fz);
    let com = plant.com();
    eprintln!(
        "standing: ground reaction / weight = {:.5} ({:.2} N vs {:.2} N), CoP ({:.4}, {:.4}) m vs \
         CoM ({:.4}, {:.4}) m, max base drift {:.2e} m, final tilt {:.2e} rad, base z {:.4} m, \
         {:.3} ms/step incl. controller",
        fz / weight,
        fz,
        weight,
        cop.0,
        cop.1,
        com.x,
        com.y,
        max_drift,
        tilt,
        base.translation.z,
        per_step_ms
    );
    assert!(
        base.translation.z > 0.89,
        "fallen: base z {}",
        base.translation.z
    );
    assert!(max_drift < 0.01, "base drift {max_drift} m");
    assert!(tilt < 0.01, "tilt {tilt} rad");
    assert!(
        (fz / weight - 1.0).abs() < 0.01,
        "ground reaction {fz} N vs weight {weight} N"
    );
    assert!(
        (cop.0 - com.x).abs() < 5e-3 && (cop.1 - com.y).abs() < 5e-3,
        "CoP {cop:?}"
    );
}
