//! `plant = internal` (the default): an instance stepped by 1 ms through the first
//! 1.5 s of step_over outputs exactly (bit for bit) the samples of `mcdcm_sim::ClosedLoop` run
//! on the same plan with K_ξ = `mcdcm_sim::DEFAULT_K_XI` — the loop `mcdcm run` runs — and an
//! FMU state saved mid-run continues bit-identically, in memory and serialized into a fresh
//! instance (which rebuilds the loop and replays the ticks). Prints the cost of a doStep, its
//! allocations (rapier's; not asserted) and the replay cost.

use std::ffi::CString;
use std::path::PathBuf;
use std::time::Instant;

use MultiContactDcm::fmi2_types::{Fmi2CallbackFunctions, Status};
use MultiContactDcm::instance::Instance;
use MultiContactDcm::logger::Logger;
use MultiContactDcm::snapshot::Snapshot;
use MultiContactDcm::variables::{JOINT_NAMES, VarType, by_name, variables};
use mcdcm_planner::{PlanOptions, plan};
use mcdcm_robot::Limb;
use mcdcm_sim::{ClosedLoop, ExecutionPlan, Sample, SimOptions};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

const H: f64 = 0.001;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn instance(name: &str) -> Instance {
    let callbacks = Fmi2CallbackFunctions::with_logger(None);
    let log = Logger::new(callbacks, CString::new(name).unwrap(), false);
    Instance::new(log, Some(root()))
}

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("variable {name}"))
        .vr
}

/// The outputs of a sample, in the order of [`sample_names`].
fn sample_values(s: &Sample) -> Vec<f64> {
    let mut v = vec![];
    for x in [
        s.com_ref,
        s.dcm_ref,
        s.vrp_ref,
        s.com,
        s.com_vel,
        s.dcm,
        s.vrp,
        s.base_position,
    ] {
        v.extend(x.iter());
    }
    let q = s.torso.quaternion();
    v.extend([q.w, q.i, q.j, q.k, s.torso_tilt]);
    v.extend(s.q.iter().chain(s.tau.iter()));
    for l in 0..4 {
        v.extend(s.wrench[l].iter());
        v.push(s.normal_force[l]);
        v.extend(s.wrench_cmd[l].iter());
    }
    v.push(s.w_div);
    v
}

fn sample_names() -> Vec<u32> {
    let mut n = vec![];
    for g in [
        "x_d",
        "xi_d",
        "nu_d",
        "plant.com",
        "plant.comdot",
        "xi",
        "plant.nu",
        "plant.base",
    ] {
        n.extend(["x", "y", "z"].map(|a| format!("{g}.{a}")));
    }
    n.extend(
        [
            "torso.q.w",
            "torso.q.x",
            "torso.q.y",
            "torso.q.z",
            "torso.tilt",
        ]
        .map(String::from),
    );
    for kind in ["q", "tau"] {
        for l in Limb::ALL {
            n.extend(JOINT_NAMES.map(|j| format!("{kind}.{}.{j}", l.name())));
        }
    }
    for l in Limb::ALL {
        let l = l.name();
        n.extend(["fx", "fy", "fz", "tx", "ty", "tz", "fn"].map(|c| format!("{l}.measured.{c}")));
        n.extend(["fx", "fy", "fz", "tx", "ty", "tz"].map(|c| format!("{l}.wrench.{c}")));
    }
    n.push("w_div".into());
    n.iter().map(|s| vr(s)).collect()
}

/// All Real and Boolean outputs and the Integer ones, after `n` steps from tick `k0`.
fn trace(inst: &mut Instance, k0: usize, n: usize) -> Vec<(Vec<f64>, Vec<bool>, Vec<i32>)> {
    let of = |ty| -> Vec<u32> {
        variables()
            .iter()
            .filter(|v| v.causality == "output" && v.ty == ty)
            .map(|v| v.vr)
            .collect()
    };
    let (reals, bools, ints) = (
        of(VarType::Real),
        of(VarType::Boolean),
        of(VarType::Integer),
    );
    let mut rows = vec![];
    for k in k0..k0 + n {
        assert_eq!(inst.do_step(k as f64 * H, H), Status::Ok);
        let mut r = vec![0.0; reals.len()];
        let mut b = vec![false; bools.len()];
        let mut i = vec![0; ints.len()];
        assert_eq!(inst.get_real(&reals, &mut r), Status::Ok);
        assert_eq!(inst.get_boolean(&bools, &mut b), Status::Ok);
        assert_eq!(inst.get_integer(&ints, &mut i), Status::Ok);
        rows.push((r, b, i));
    }
    rows
}

#[test]
fn the_fmu_runs_the_closed_loop_bit_identically_and_restores_it() {
    // The reference: the closed loop of the sim crate on the FMU's default scenario and gain.
    let scenario = mcdcm_script::load_any(
        &root().join("scenarios/step_over.yaml"),
        &mcdcm_script::Params::new(),
    )
    .unwrap();
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    let exec = ExecutionPlan::from_outcome(scenario, &outcome).unwrap();
    let mut sim = ClosedLoop::new(exec, SimOptions::default()).unwrap();
    assert_eq!(SimOptions::default().gains.k_xi.x, mcdcm_sim::DEFAULT_K_XI);

    let mut inst = instance("internal");
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok); // defaults: internal plant, tick 0
    let names = sample_names();
    let mut got = vec![0.0; names.len()];
    let fallen = [vr("fallen")];
    let n = 1500;
    let mut allocations = 0;
    let mut wall = 0.0;
    for k in 0..=n {
        let want = sample_values(sim.step().unwrap());
        assert_eq!(inst.get_real(&names, &mut got), Status::Ok);
        for (i, (a, b)) in got.iter().zip(&want).enumerate() {
            assert!(
                a.to_bits() == b.to_bits(),
                "tick {k}: {} = {a}, sim {b}",
                variables()[names[i] as usize].name
            );
        }
        let mut f = [true];
        assert_eq!(inst.get_boolean(&fallen, &mut f), Status::Ok);
        assert!(!f[0], "fallen at tick {k}");
        if k < n {
            let before = mcdcm_testkit::allocations();
            let start = Instant::now();
            assert_eq!(inst.do_step(k as f64 * H, H), Status::Ok);
            wall += start.elapsed().as_secs_f64();
            allocations += mcdcm_testkit::allocations() - before;
        }
    }
    eprintln!(
        "internal plant: {:.1} us per 1 ms doStep (one closed-loop tick), {:.1} allocations per \
         doStep (rapier's and the controller's; the external-plant tick allocates none)",
        wall / n as f64 * 1e6,
        allocations as f64 / n as f64
    );

    // States: save at tick 1500, run 300 more ticks, restore, run them again.
    let saved = inst.get_fmu_state(None).unwrap().expect("a new state");
    let bytes = saved.serialize();
    let want = trace(&mut inst, n, 300);
    let mut snap = saved.clone();
    let start = Instant::now();
    assert_eq!(inst.set_fmu_state(&mut snap), Status::Ok); // backwards: from the checkpoint
    let replay = start.elapsed().as_secs_f64();
    assert!(
        trace(&mut inst, n, 300) == want,
        "in-memory state continues identically"
    );
    // Serialized into a fresh instance (no plan, no loop): rebuilt from the bytes.
    let mut fresh = instance("fresh");
    let mut restored = Snapshot::deserialize(&bytes).unwrap();
    let start = Instant::now();
    assert_eq!(fresh.set_fmu_state(&mut restored), Status::Ok);
    let fresh_replay = start.elapsed().as_secs_f64();
    assert!(
        trace(&mut fresh, n, 300) == want,
        "deserialized state continues identically"
    );
    // Forwards: a state later than the loop continues it without a rebuild.
    let later = fresh.get_fmu_state(None).unwrap().expect("a new state");
    let mut snap = saved.clone();
    assert_eq!(fresh.set_fmu_state(&mut snap), Status::Ok);
    let mut later = later;
    let start = Instant::now();
    assert_eq!(fresh.set_fmu_state(&mut later), Status::Ok);
    let forward = start.elapsed().as_secs_f64();
    eprintln!(
        "FMU state at tick {n}: set in memory (from the checkpoint taken with the state) in {replay:.3} s \
         ({:.1} us per tick of the state); into a fresh instance (plan rebuilt too) {fresh_replay:.3} s; \
         forwards by 300 ticks {forward:.3} s",
        replay / n as f64 * 1e6
    );
    // Reset and Terminate release the loop.
    assert_eq!(fresh.terminate(), Status::Ok);
    assert_eq!(fresh.reset(), Status::Ok);
}
