//! The control loop of an initialized instance with the external plant (`plant = com`) — set the measured CoM, read every output (which
//! runs the tick: reference, eq. (13), wrench QP), fmi2DoStep — allocates nothing once warm,
//! through a whole plan including its stance transitions. A counting global allocator checks it;
//! the measured cost per 1 ms step is printed. So does the joint-level tick (`plant = joints`:
//! set the 61 `sensor.*` inputs of the rapier plant's run, read every output, doStep) over 3000
//! ticks through stance changes.

use std::ffi::CString;
use std::path::PathBuf;
use std::time::Instant;

use mcdcm_sim::{ClosedLoop, SimOptions};

use MultiContactDcm::fmi2_types::{Fmi2CallbackFunctions, Status};
use MultiContactDcm::instance::Instance;
use MultiContactDcm::logger::Logger;
use MultiContactDcm::variables::{VarType, by_name, variables};

mod common;

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

#[test]
fn control_tick_allocates_nothing_and_costs_microseconds() {
    let callbacks = Fmi2CallbackFunctions::with_logger(None);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let log = Logger::new(callbacks, CString::new("alloc").unwrap(), false);
    let mut inst = Instance::new(log, Some(root));
    let h = 0.001;
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let scenario = by_name("scenario").unwrap().vr;
    assert_eq!(
        inst.set_string(&[scenario], &[Some(b"scenarios/step_over.yaml".as_slice())]),
        Status::Ok
    );
    // The external plant: the tick runs on the measured-CoM inputs.
    let plant = by_name("plant").unwrap().vr;
    assert_eq!(inst.set_integer(&[plant], &[2]), Status::Ok); // com
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let inputs: Vec<u32> = ["x.x", "x.y", "x.z", "xdot.x", "xdot.y", "xdot.z"]
        .iter()
        .map(|n| by_name(n).unwrap().vr)
        .collect();
    let reals: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let stance = by_name("stance").unwrap().vr;
    let mut out = vec![0.0; reals.len()];
    let mut s = [0];
    let mut step = |inst: &mut Instance, k: usize| {
        let t = k as f64 * h;
        let u = [0.03 + 0.01 * t.sin(), 0.01 * t.cos(), 0.9, 0.0, 0.01, 0.0];
        assert_eq!(inst.set_real(&inputs, &u), Status::Ok);
        assert_eq!(inst.get_real(&reals, &mut out), Status::Ok);
        assert_eq!(inst.get_integer(&[stance], &mut s), Status::Ok);
        assert_eq!(inst.do_step(t, h), Status::Ok);
        s[0]
    };
    // Warm up in the first stance (the solver sizes its scratch).
    for k in 0..10 {
        step(&mut inst, k);
    }
    let before = mcdcm_testkit::allocations();
    let start = Instant::now();
    let n = 7400;
    let mut stances = [false; 8];
    for k in 10..n {
        stances[step(&mut inst, k) as usize] = true;
    }
    let elapsed = start.elapsed().as_secs_f64();
    let allocations = mcdcm_testkit::allocations() - before;
    eprintln!(
        "control loop: {:.2} us per 1 ms step (set 6 inputs, get {} outputs with the tick, \
         doStep), {allocations} allocations, stances {stances:?}",
        elapsed / (n - 10) as f64 * 1e6,
        reals.len()
    );
    assert_eq!(
        stances,
        [true, true, true, true, true, true, true, false],
        "every stance"
    );
    assert_eq!(allocations, 0);
}

#[test]
fn the_joint_level_tick_allocates_nothing() {
    // The states first (rapier allocates), then only the FMU's ticks are counted.
    let mut sim = ClosedLoop::new(common::executed_plan(), SimOptions::default()).unwrap();
    let mut states = Vec::with_capacity(3000);
    for _ in 0..3000 {
        states.push(common::sensor_values(
            &mcdcm_control::MeasuredState::from_plant(sim.plant()),
        ));
        sim.step().unwrap();
    }
    let mut joints = common::initialized(3);
    let sensors = common::sensor_names();
    let reals: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut out = vec![0.0; reals.len()];
    let stance = [by_name("stance").unwrap().vr];
    let mut s = [0];
    let mut stances = [false; 8];
    let mut step = |inst: &mut Instance, k: usize| {
        assert_eq!(inst.set_real(&sensors, &states[k]), Status::Ok);
        assert_eq!(inst.get_real(&reals, &mut out), Status::Ok);
        assert_eq!(inst.get_integer(&stance, &mut s), Status::Ok);
        assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
        s[0] as usize
    };
    for k in 0..10 {
        step(&mut joints, k);
    }
    let before = mcdcm_testkit::allocations();
    let start = std::time::Instant::now();
    for k in 10..3000 {
        stances[step(&mut joints, k)] = true;
    }
    let elapsed = start.elapsed().as_secs_f64();
    let allocations = mcdcm_testkit::allocations() - before;
    eprintln!(
        "plant = joints: {:.1} us per 1 ms step (set 67 inputs, get {} outputs with the tick, \
         doStep), {allocations} allocations, stances {stances:?}",
        elapsed / 2990.0 * 1e6,
        reals.len()
    );
    assert!(
        stances.iter().filter(|&&x| x).count() >= 3,
        "stance changes"
    );
    assert_eq!(allocations, 0);
}
