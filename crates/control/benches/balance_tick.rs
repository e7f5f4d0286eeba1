//! Cost of one balance-controller tick (kinematics and Jacobians of four limbs, DCM force,
//! wrench QP, torques) in double support on states recorded from the standing plant, and of a
//! whole closed-loop second (1000 ticks plus plant steps).

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mcdcm_control::{BalanceController, BalanceGains, ComReference, RobotState};
use mcdcm_planner::{load_scenario, stance_wrench_contacts};
use mcdcm_plant::{Environment, Plant, PlantConfig};
use nalgebra::Vector3;

fn setup() -> (Plant, BalanceController) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = load_scenario(&path).expect("wall_lean scenario");
    let contacts = stance_wrench_contacts(&scenario);
    let stance: Vec<_> = scenario.stances[0]
        .contacts
        .iter()
        .zip(&contacts[0])
        .map(|(c, w)| (c.limb.index(), w.limits))
        .collect();
    let config = PlantConfig::toro();
    let plant = Plant::new(&config, &Environment::default()).expect("plant");
    let mut controller = BalanceController::new(&config, BalanceGains::default()).expect("ctl");
    controller.set_stance(&stance).expect("stance");
    (plant, controller)
}

fn bench(c: &mut Criterion) {
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let (mut plant, mut controller) = setup();
    let mut states = Vec::new();
    for _ in 0..100 {
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, 1e-3).expect("step");
        states.push(state);
    }
    let mut i = 0;
    c.bench_function("balance_tick_double_support", |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            black_box(*controller.tick(black_box(&states[i]), &reference))
        })
    });
    let mut group = c.benchmark_group("closed_loop");
    group.sample_size(10);
    group.bench_function("stand_one_second", |b| {
        b.iter(|| {
            let (mut plant, mut controller) = setup();
            for _ in 0..1000 {
                let state = RobotState::from_plant(&plant);
                let tau = *controller.tick(&state, &reference);
                plant.step(&tau, 1e-3).expect("step");
            }
            black_box(plant.com())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
