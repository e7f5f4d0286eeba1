//! Cost of `McapRecorder::write` per sample (all channels, amortized chunk compression) for
//! each compression, cycling through the first second of a real wall_lean closed-loop run. The FMU
//! ticks in ~300 µs at 1 kHz, so recording should stay below ~30 µs per sample.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mcdcm_planner::{PlanOptions, load_scenario, plan};
use mcdcm_plant::PlantConfig;
use mcdcm_record::{Compression, McapRecorder, RecordOptions};
use mcdcm_sim::{ClosedLoop, ExecutionPlan, SimOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = load_scenario(&path).expect("scenario");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    let plan_json = serde_json::to_value(outcome.to_json(&scenario)).expect("json");
    let plan = ExecutionPlan::from_outcome(scenario, &outcome).expect("plan");
    let mut sim = ClosedLoop::new(plan.clone(), SimOptions::default()).expect("sim");
    let samples: Vec<_> = (0..1000).map(|_| *sim.step().expect("tick")).collect();
    let config = PlantConfig::toro();
    let dir = std::env::temp_dir().join(format!("mcdcm-record-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut group = c.benchmark_group("record_write");
    for compression in [Compression::Zstd, Compression::None] {
        let options = RecordOptions {
            compression,
            ..RecordOptions::default()
        };
        let file = dir.join(format!("{compression:?}.mcap"));
        let mut rec = McapRecorder::create_with(&file, &plan, &plan_json, &config, &options)
            .expect("recorder");
        let mut k = 0usize;
        group.bench_function(format!("{compression:?}"), |b| {
            b.iter(|| {
                // The real run over and over, time running on: compression sees real data.
                let mut s = samples[k % samples.len()];
                s.t = k as f64 * 1e-3;
                k += 1;
                rec.write(&s).expect("write");
            })
        });
        rec.finish().expect("finish");
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
