//! `plant = joints` fed with the rapier plant's own measured state (torso pose and twist, joint
//! positions and velocities, read before each tick) reproduces `plant = internal` bit for bit
//! over the whole step_over run (the plan and 1 s of settling): every `tau.*` and every other
//! output equal with ==, except the simulator's contact measurements (`<limb>.measured.*`,
//! `<limb>.measured_contact`, `plant.nu`), which a joint-level plant does not send and which
//! read 0 / false. `init.*` is the posture the internal loop starts from. The joint-level tick
//! allocates nothing (a counting allocator over 3000 ticks through stance changes).

mod common;

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::instance::Instance;
use MultiContactDcm::variables::{JOINT_NAMES, VarType, by_name, variables};
use mcdcm_control::MeasuredState;
use mcdcm_planner::{PlanOptions, plan};
use mcdcm_robot::Limb;
use mcdcm_sim::{ClosedLoop, ExecutionPlan, SimOptions};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

const H: f64 = 0.001;

fn vr(name: &str) -> u32 {
    common::vr(name)
}

fn initialized(plant: i32) -> Instance {
    let mut inst = common::instance();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_integer(&[vr("plant")], &[plant]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

/// The value references of the `sensor.*` inputs in the order of [`sensor_values`].
fn sensor_names() -> Vec<u32> {
    let mut n: Vec<String> = vec![];
    n.extend(["x", "y", "z"].map(|a| format!("sensor.base.p.{a}")));
    n.extend(["w", "x", "y", "z"].map(|c| format!("sensor.base.q.{c}")));
    for g in ["v", "omega"] {
        n.extend(["x", "y", "z"].map(|a| format!("sensor.base.{g}.{a}")));
    }
    for kind in ["q", "qd"] {
        for l in Limb::ALL {
            n.extend(JOINT_NAMES.map(|j| format!("sensor.{kind}.{}.{j}", l.name())));
        }
    }
    n.iter().map(|s| vr(s)).collect()
}

fn sensor_values(m: &MeasuredState) -> Vec<f64> {
    let q = m.base.rotation.quaternion();
    let mut v: Vec<f64> = m.base.translation.vector.iter().copied().collect();
    v.extend([q.w, q.i, q.j, q.k]);
    v.extend(
        m.base_linear_velocity
            .iter()
            .chain(m.base_angular_velocity.iter()),
    );
    v.extend(m.q.iter().chain(m.q_dot.iter()));
    v
}

fn outputs(ty: VarType) -> Vec<u32> {
    variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == ty)
        .map(|v| v.vr)
        .collect()
}

/// The outputs a joint-level plant cannot have: the simulator's contact measurements.
fn measured_only(name: &str) -> bool {
    name.contains(".measured") || name.starts_with("plant.nu.")
}

fn executed_plan() -> ExecutionPlan {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scenario = mcdcm_script::load_any(
        &root.join("scenarios/step_over.yaml"),
        &mcdcm_script::Params::new(),
    )
    .unwrap();
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    ExecutionPlan::from_outcome(scenario, &outcome).unwrap()
}

#[test]
fn joints_mode_on_the_rapier_state_is_the_internal_plant_bit_for_bit() {
    let mut sim = ClosedLoop::new(executed_plan(), SimOptions::default()).unwrap();
    let mut internal = initialized(1);
    let mut joints = initialized(3);
    let sensors = sensor_names();
    let (reals, bools, ints) = (
        outputs(VarType::Real),
        outputs(VarType::Boolean),
        outputs(VarType::Integer),
    );
    let name = |v: u32| variables()[v as usize].name.as_str();
    // init.*: the internal loop's starting posture.
    let posture = sim.controller().initial_posture().clone();
    let init: Vec<u32> = reals
        .iter()
        .copied()
        .filter(|&v| name(v).starts_with("init."))
        .collect();
    assert_eq!(init.len(), 31);
    let (mut a, mut b) = (vec![0.0; 31], vec![0.0; 31]);
    assert_eq!(internal.get_real(&init, &mut a), Status::Ok);
    assert_eq!(joints.get_real(&init, &mut b), Status::Ok);
    assert!(a == b, "init.* differ");
    assert_eq!(a[0..3], posture.base.translation.vector.as_slice()[..]);
    assert_eq!(a[7..31], posture.q[..]);

    let mut ticks = 0;
    let mut tau_max = 0.0f64;
    let (mut ra, mut rb) = (vec![0.0; reals.len()], vec![0.0; reals.len()]);
    let (mut ba, mut bb) = (vec![false; bools.len()], vec![false; bools.len()]);
    let (mut ia, mut ib) = (vec![0; ints.len()], vec![0; ints.len()]);
    while !sim.finished() {
        let k = sim.ticks();
        let m = MeasuredState::from_plant(sim.plant());
        assert_eq!(joints.set_real(&sensors, &sensor_values(&m)), Status::Ok);
        assert_eq!(internal.get_real(&reals, &mut ra), Status::Ok);
        assert_eq!(joints.get_real(&reals, &mut rb), Status::Ok);
        assert_eq!(internal.get_boolean(&bools, &mut ba), Status::Ok);
        assert_eq!(joints.get_boolean(&bools, &mut bb), Status::Ok);
        assert_eq!(internal.get_integer(&ints, &mut ia), Status::Ok);
        assert_eq!(joints.get_integer(&ints, &mut ib), Status::Ok);
        for (i, &v) in reals.iter().enumerate() {
            if measured_only(name(v)) {
                assert!(
                    rb[i] == 0.0,
                    "tick {k}: {} = {} with plant = joints",
                    name(v),
                    rb[i]
                );
            } else {
                assert!(
                    ra[i].to_bits() == rb[i].to_bits(),
                    "tick {k}: {} internal {} joints {}",
                    name(v),
                    ra[i],
                    rb[i]
                );
            }
            if name(v).starts_with("tau.") {
                tau_max = tau_max.max(rb[i].abs());
            }
        }
        for (i, &v) in bools.iter().enumerate() {
            if measured_only(name(v)) {
                assert!(!bb[i], "tick {k}: {}", name(v));
            } else {
                assert_eq!(ba[i], bb[i], "tick {k}: {}", name(v));
            }
        }
        assert_eq!(ia, ib, "tick {k}: stance, status");
        sim.step().unwrap();
        let t = k as f64 * H;
        assert_eq!(internal.do_step(t, H), Status::Ok);
        assert_eq!(joints.do_step(t, H), Status::Ok);
        ticks += 1;
    }
    eprintln!("{ticks} ticks identical, largest |tau| {tau_max:.1} N.m / N");
    assert!(ticks > 8000 && !sim.fallen(), "the whole run");
    assert!(tau_max > 10.0, "the torques are not trivial");
    let mut fallen = [true];
    assert_eq!(joints.get_boolean(&[vr("fallen")], &mut fallen), Status::Ok);
    assert!(!fallen[0]);
}

#[test]
fn the_joint_level_tick_allocates_nothing() {
    // The states first (rapier allocates), then only the FMU's ticks are counted.
    let mut sim = ClosedLoop::new(executed_plan(), SimOptions::default()).unwrap();
    let mut states = Vec::with_capacity(3000);
    for _ in 0..3000 {
        states.push(sensor_values(&MeasuredState::from_plant(sim.plant())));
        sim.step().unwrap();
    }
    let mut joints = initialized(3);
    let sensors = sensor_names();
    let reals = outputs(VarType::Real);
    let mut out = vec![0.0; reals.len()];
    let stance = [by_name("stance").unwrap().vr];
    let mut s = [0];
    let mut stances = [false; 8];
    let mut step = |inst: &mut Instance, k: usize| {
        assert_eq!(inst.set_real(&sensors, &states[k]), Status::Ok);
        assert_eq!(inst.get_real(&reals, &mut out), Status::Ok);
        assert_eq!(inst.get_integer(&stance, &mut s), Status::Ok);
        assert_eq!(inst.do_step(k as f64 * H, H), Status::Ok);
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
