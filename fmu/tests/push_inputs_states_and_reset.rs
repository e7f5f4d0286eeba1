//! The perturbation variables of issue 15 in the Rust API: the `push.*` history is part of an
//! FMU state (a state taken mid-push continues bit-identically, in memory and serialized into a
//! fresh instance, after the instance ran other pushes; a later state of another push history
//! is not continued from the wrong loop), fmi2Reset followed by the same initialization gives a
//! fresh instance's outputs bit for bit with the plant parameters set, and the ModelStructure
//! declares no output directly dependent on `push.*` and the `metrics.*` on no input.

mod common;

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::instance::Instance;
use MultiContactDcm::model_description::{DefaultExperiment, model_description};
use MultiContactDcm::snapshot::Snapshot;
use MultiContactDcm::variables::{by_name, variables};
use common::{instance, vr};

const H: f64 = 0.001;

fn outputs() -> Vec<u32> {
    let mut names: Vec<String> = ["plant.com.x", "plant.com.y", "plant.com.z", "torso.tilt"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    names.extend(
        variables()
            .iter()
            .filter(|v| v.name.starts_with("metrics."))
            .map(|v| v.name.clone()),
    );
    names.iter().map(|n| vr(n)).collect()
}

fn init(inst: &mut Instance) {
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let params = [
        vr("plant.massScale"),
        vr("plant.friction"),
        vr("plant.comOffset.x"),
    ];
    assert_eq!(inst.set_real(&params, &[1.05, 0.7, 0.01]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
}

/// Steps ticks from..to with `push(k)` (N, y) before the doStep that runs tick k; the outputs
/// after each.
fn trace(inst: &mut Instance, from: u64, to: u64, push: impl Fn(u64) -> f64) -> Vec<f64> {
    let vrs = outputs();
    let mut out = vec![0.0; vrs.len()];
    let mut all = Vec::new();
    for k in from..to {
        let f = push(k);
        assert_eq!(inst.set_real(&[vr("push.fy")], &[f]), Status::Ok);
        assert_eq!(inst.do_step((k - 1) as f64 * H, H), Status::Ok);
        assert_eq!(inst.get_real(&vrs, &mut out), Status::Ok);
        all.extend_from_slice(&out);
    }
    all
}

fn schedule(k: u64) -> f64 {
    if (250..350).contains(&k) { 120.0 } else { 0.0 }
}

#[test]
fn push_history_is_part_of_the_state() {
    let mut inst = instance();
    init(&mut inst);
    let _ = trace(&mut inst, 1, 301, schedule); // tick 300: in the push
    let at_300 = inst.get_fmu_state(None).unwrap().expect("state");
    let bytes = at_300.serialize();
    let want = trace(&mut inst, 301, 600, schedule);

    // Another history from tick 300 on: no push.
    let mut s = at_300.clone();
    assert_eq!(inst.set_fmu_state(&mut s), Status::Ok);
    let other = trace(&mut inst, 301, 600, |_| 0.0);
    assert_ne!(other, want, "the push acts");
    let other_end = inst.get_fmu_state(None).unwrap().expect("state");
    let other_more = trace(&mut inst, 600, 700, |_| 0.0);

    // Back to tick 300 (a checkpoint, then the logged pushes replayed), on with the schedule.
    let mut s = at_300.clone();
    assert_eq!(inst.set_fmu_state(&mut s), Status::Ok);
    assert_eq!(trace(&mut inst, 301, 600, schedule), want, "in memory");

    // The later state of the other history: its own pushes, not this loop's.
    let mut s = other_end.clone();
    assert_eq!(inst.set_fmu_state(&mut s), Status::Ok);
    assert_eq!(
        trace(&mut inst, 600, 700, |_| 0.0),
        other_more,
        "the other history"
    );

    // Serialized into a fresh instance: rebuilt and replayed from tick 0 with the saved pushes.
    let mut fresh = instance();
    let mut restored = Snapshot::deserialize(&bytes).unwrap();
    assert_eq!(fresh.set_fmu_state(&mut restored), Status::Ok);
    assert_eq!(trace(&mut fresh, 301, 600, schedule), want, "deserialized");
}

#[test]
fn reset_and_the_same_initialization_give_a_fresh_instances_outputs() {
    let mut fresh = instance();
    init(&mut fresh);
    let want = trace(&mut fresh, 1, 400, schedule);
    let mut inst = instance();
    init(&mut inst);
    let _ = trace(&mut inst, 1, 200, |_| 50.0);
    assert_eq!(inst.reset(), Status::Ok);
    init(&mut inst);
    assert_eq!(trace(&mut inst, 1, 400, schedule), want);
}

#[test]
fn model_structure_has_no_push_feedthrough() {
    let xml = model_description(&DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: H,
    });
    let index = |name: &str| (by_name(name).unwrap().vr + 1).to_string();
    let pushes: Vec<String> = ["push.fx", "push.fy", "push.fz"].map(index).to_vec();
    let outputs = xml
        .split("<Outputs>")
        .nth(1)
        .unwrap()
        .split("</Outputs>")
        .next()
        .unwrap();
    for line in outputs.lines().filter(|l| l.contains("<Unknown")) {
        let deps = line
            .split("dependencies=\"")
            .nth(1)
            .map_or("", |d| d.split('"').next().unwrap());
        for d in deps.split_whitespace() {
            assert!(!pushes.iter().any(|p| p == d), "{line}");
        }
    }
    for v in variables()
        .iter()
        .filter(|v| v.name.starts_with("metrics."))
    {
        let i = (v.vr + 1).to_string();
        let line = outputs
            .lines()
            .find(|l| l.contains(&format!("index=\"{i}\"")))
            .unwrap_or_else(|| panic!("{} is an output", v.name));
        assert!(line.contains("dependencies=\"\""), "{line}");
    }
}
