//! `BackgroundRecorder` (batches of samples encoded on a worker thread) writes byte for byte the
//! file `McapRecorder` writes on the caller's thread, also when the run ends inside a batch
//! (300 samples, not a multiple of `BATCH_SAMPLES`) and when it is dropped without `finish`.

mod common;

use common::{planned, temp_file};
use mcdcm_plant::PlantConfig;
use mcdcm_record::{BATCH_SAMPLES, BackgroundRecorder, McapRecorder};
use mcdcm_sim::{ClosedLoop, SimOptions};

#[test]
fn background_writes_the_same_file() {
    let (plan, plan_json) = planned("wall_lean");
    let config = PlantConfig::toro();
    let mut sim = ClosedLoop::new(plan.clone(), SimOptions::default()).expect("closed loop");
    let samples: Vec<_> = (0..300).map(|_| *sim.step().expect("tick")).collect();
    assert_ne!(samples.len() % BATCH_SAMPLES, 0);

    let direct = temp_file("direct");
    let mut rec = McapRecorder::create(&direct, &plan, &plan_json, &config).expect("recorder");
    for s in &samples {
        rec.write(s).expect("write");
    }
    let stats = rec.finish().expect("finish");

    let worker = temp_file("worker");
    let rec = McapRecorder::create(&worker, &plan, &plan_json, &config).expect("recorder");
    let mut rec = BackgroundRecorder::start(rec).expect("worker");
    for s in &samples {
        rec.write(s).expect("write");
    }
    let worker_stats = rec.finish().expect("finish");
    assert_eq!(worker_stats, stats);
    assert_eq!(stats.messages["/com"], 300);
    let bytes = std::fs::read(&direct).expect("direct file");
    assert_eq!(std::fs::read(&worker).expect("worker file"), bytes);

    let dropped = temp_file("dropped");
    let rec = McapRecorder::create(&dropped, &plan, &plan_json, &config).expect("recorder");
    let mut rec = BackgroundRecorder::start(rec).expect("worker");
    for s in &samples {
        rec.write(s).expect("write");
    }
    drop(rec);
    assert_eq!(std::fs::read(&dropped).expect("dropped file"), bytes);
}
