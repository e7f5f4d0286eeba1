//! Cost of one 1 ms plant step of the standing robot (24 joints, two foot contacts), with 1 and 2
//! rapier substeps, under the tests' standing PD.

#[path = "../tests/common/mod.rs"]
#[allow(dead_code)]
mod common;

use common::StandingPd;
use criterion::{Criterion, criterion_group, criterion_main};
use mcdcm_plant::{Environment, Plant, PlantConfig};

fn plant_step(c: &mut Criterion) {
    for substeps in [1, 2] {
        let config = PlantConfig {
            solver_iterations: substeps,
            ..PlantConfig::toro()
        };
        let mut plant = Plant::new(&config, &Environment::default()).expect("plant");
        let controller = StandingPd::new(&config, &plant);
        // Settle first so the contacts are established.
        for _ in 0..200 {
            let tau = controller.torques(&plant);
            plant.step(&tau, 1e-3).expect("step");
        }
        c.bench_function(&format!("standing_step_{substeps}_substeps"), |b| {
            b.iter(|| {
                let tau = controller.torques(&plant);
                plant.step(&tau, 1e-3).expect("step");
            })
        });
    }
}

criterion_group!(benches, plant_step);
criterion_main!(benches);
