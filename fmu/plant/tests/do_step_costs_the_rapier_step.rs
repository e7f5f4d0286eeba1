//! A ToroPlant step through the FMU layer — set the 24 `tau.*`, fmi2DoStep of 1 ms, read every
//! Real output and `fallen` — allocates exactly what the bare rapier plant step allocates (the
//! FMU adds no allocation: the torque history is sized from the stop time) and costs about the
//! same time; both are measured in the same run on the same scenario and printed.

use std::ffi::CString;
use std::path::PathBuf;
use std::time::Instant;

use ToroPlant::instance::Instance;
use ToroPlant::logger::Logger;
use ToroPlant::simulation::Simulation;
use ToroPlant::variables::{VarType, by_name, out, variables};
use mcdcm_fmi2::types::Fmi2CallbackFunctions;
use mcdcm_fmi2::{Model, Status};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

const H: f64 = 0.001;
const N: usize = 1500;

fn tau(k: usize) -> [f64; 24] {
    std::array::from_fn(|i| 5.0 * (0.01 * k as f64 + i as f64).sin())
}

#[test]
fn do_step_allocates_what_rapier_allocates_and_costs_about_a_rapier_step() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let callbacks = Fmi2CallbackFunctions::with_logger(None);
    let mut inst = Instance::new(
        Logger::new(callbacks, CString::new("cost").unwrap(), false),
        Some(root.clone()),
    );
    assert_eq!(inst.setup_experiment(0.0, Some(N as f64 * H)), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let taus: Vec<u32> = variables()
        .iter()
        .filter(|v| v.name.starts_with("tau."))
        .map(|v| v.vr)
        .collect();
    let reals: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let fallen = [by_name("fallen").unwrap().vr];
    let mut sim = Simulation::build(&root.join("scenarios/step_over.yaml")).unwrap();
    let (mut o, mut b) = (vec![0.0; reals.len()], [false]);
    let mut bare_out = [0.0; out::COUNT];

    let (mut fmu_alloc, mut bare_alloc) = (0, 0);
    let (mut fmu_s, mut bare_s) = (0.0, 0.0);
    for k in 0..N {
        let u = tau(k);
        // Alternate which runs first, so neither always finds the caches warm.
        for first in [k % 2 == 0, k % 2 == 1] {
            if first {
                let (a, t) = (mcdcm_testkit::allocations(), Instant::now());
                assert_eq!(inst.set_real(&taus, &u), Status::Ok);
                assert_eq!(inst.do_step(k as f64 * H, H), Status::Ok);
                assert_eq!(inst.get_real(&reals, &mut o), Status::Ok);
                assert_eq!(inst.get_boolean(&fallen, &mut b), Status::Ok);
                fmu_s += t.elapsed().as_secs_f64();
                fmu_alloc += mcdcm_testkit::allocations() - a;
            } else {
                let (a, t) = (mcdcm_testkit::allocations(), Instant::now());
                sim.step(&u, H).unwrap();
                sim.outputs(&mut bare_out);
                bare_s += t.elapsed().as_secs_f64();
                bare_alloc += mcdcm_testkit::allocations() - a;
            }
        }
        assert!(
            o == bare_out[..],
            "step {k}: the FMU's outputs are the plant's"
        );
    }
    let (fmu_us, bare_us) = (fmu_s / N as f64 * 1e6, bare_s / N as f64 * 1e6);
    eprintln!(
        "{N} steps of 1 ms: ToroPlant (set tau.*, doStep, get every output) {fmu_us:.0} us, bare \
         rapier step + outputs {bare_us:.0} us (ratio {:.3}); allocations {fmu_alloc} vs \
         {bare_alloc}",
        fmu_us / bare_us
    );
    assert_eq!(
        fmu_alloc, bare_alloc,
        "the FMU layer allocates nothing of its own"
    );
    assert!(fmu_us < 1.5 * bare_us + 50.0, "{fmu_us} us vs {bare_us} us");
}
