//! Cost of recording per sample, split by what is recorded: step_over's closed loop run once,
//! its samples then written again and again with different options, on this thread; the
//! thread's CPU time (`/proc/thread-self/schedstat`), median of the repeats.

use std::path::Path;

use mcdcm_planner::{PlanOptions, load_scenario, plan};
use mcdcm_plant::PlantConfig;
use mcdcm_record::{Compression, McapRecorder, RecordOptions};
use mcdcm_sim::{ClosedLoop, ExecutionPlan, SimOptions};

fn thread_cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("schedstat");
    s.split_whitespace().next().unwrap().parse::<f64>().unwrap() * 1e-9
}

#[allow(clippy::print_stdout)]
fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "step_over".into());
    let reps: usize = std::env::args().nth(2).map_or(5, |s| s.parse().unwrap());
    let only: Option<String> = std::env::args().nth(3);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{name}.yaml"));
    let scenario = load_scenario(&path).expect("scenario");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    let plan_json = serde_json::to_value(outcome.to_json(&scenario)).expect("json");
    let plan = ExecutionPlan::from_outcome(scenario, &outcome).expect("plan");
    let mut sim = ClosedLoop::new(plan.clone(), SimOptions::default()).expect("sim");
    let mut samples = Vec::new();
    let c0 = thread_cpu();
    while !sim.finished() {
        samples.push(*sim.step().expect("tick"));
    }
    let loop_us = (thread_cpu() - c0) / samples.len() as f64 * 1e6;
    println!(
        "{name}: {} samples, loop {loop_us:.1} µs/tick CPU",
        samples.len()
    );
    let config = PlantConfig::toro();
    // A fourth argument keeps the last file written there (to compare files of two builds).
    let keep = std::env::args().nth(4).map(std::path::PathBuf::from);
    let file = keep.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("mcdcm-record-cost-{}.mcap", std::process::id()))
    });
    let configs: Vec<(&str, RecordOptions)> = vec![
        ("none, scene 50 Hz (default)", RecordOptions::default()),
        (
            "zstd1, scene 50 Hz",
            RecordOptions {
                compression: Compression::Zstd,
                ..RecordOptions::default()
            },
        ),
        (
            "zstd1, scene, no trails",
            RecordOptions {
                compression: Compression::Zstd,
                trail_rate: 1e-6,
                ..RecordOptions::default()
            },
        ),
        (
            "zstd1, no scene",
            RecordOptions {
                compression: Compression::Zstd,
                scene_rate: 1e-6,
                trail_rate: 1e-6,
                ..RecordOptions::default()
            },
        ),
        (
            "none, no scene",
            RecordOptions {
                compression: Compression::None,
                scene_rate: 1e-6,
                trail_rate: 1e-6,
                ..RecordOptions::default()
            },
        ),
    ];
    for (label, options) in &configs {
        if only.as_deref().is_some_and(|o| !label.starts_with(o)) {
            continue;
        }
        let mut per = Vec::new();
        let mut size = 0;
        let mut last = None;
        for _ in 0..reps {
            let mut rec =
                McapRecorder::create_with(&file, &plan, &plan_json, &config, options).unwrap();
            let c0 = thread_cpu();
            for s in &samples {
                rec.write(s).unwrap();
            }
            let stats = rec.finish().unwrap();
            per.push((thread_cpu() - c0) / samples.len() as f64 * 1e6);
            size = stats.file_bytes;
            last = Some(stats);
        }
        per.sort_by(f64::total_cmp);
        println!(
            "{label:<32} {:>6.2} µs/sample (median of {reps}; min {:.2}, max {:.2}), file {:.2} MB",
            per[per.len() / 2],
            per[0],
            per[per.len() - 1],
            size as f64 / 1e6
        );
        if let Some(stats) = last {
            let per: Vec<String> = stats
                .message_bytes
                .iter()
                .map(|(topic, bytes)| {
                    format!("{topic} {:.0}", *bytes as f64 / samples.len() as f64)
                })
                .collect();
            println!("{:<32} payload bytes per sample: {}", "", per.join(", "));
        }
    }
    if keep.is_none() {
        let _ = std::fs::remove_file(&file);
    }
}
