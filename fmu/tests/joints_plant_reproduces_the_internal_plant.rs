//! `plant = joints` fed with the rapier plant's own measured state (torso pose and twist, joint
//! positions and velocities, read before each tick) reproduces `plant = internal` bit for bit
//! over the whole step_over run (the plan and 1 s of settling): every `tau.*` and every other
//! output equal with ==, except the simulator's contact measurements (`<limb>.measured.*`,
//! `<limb>.measured_contact`, `plant.nu`), which a joint-level plant does not send and which
//! read 0 / false. `init.*` is the posture the internal loop starts from.

mod common;

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::variables::{VarType, variables};
use mcdcm_control::MeasuredState;
use mcdcm_sim::{ClosedLoop, SimOptions};

const H: f64 = 0.001;

fn outputs(ty: VarType) -> Vec<u32> {
    variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == ty)
        .map(|v| v.vr)
        .collect()
}

/// The outputs a joint-level plant cannot have: the simulator's contact measurements and the
/// metrics of the internal plant's run (0 there).
fn measured_only(name: &str) -> bool {
    name.contains(".measured") || name.starts_with("plant.nu.") || name.starts_with("metrics.")
}

#[test]
fn joints_mode_on_the_rapier_state_is_the_internal_plant_bit_for_bit() {
    joints_mode_reproduces_the_internal_plant(false);
}

/// The same with `calibrate` (the standing calibration, 4 s before the plan) in both modes and
/// in the loop: the bow, the vertical estimate and the later plan are the same in all three.
#[test]
fn with_the_calibration_too() {
    joints_mode_reproduces_the_internal_plant(true);
}

fn joints_mode_reproduces_the_internal_plant(calibrate: bool) {
    let options = SimOptions {
        calibration: mcdcm_sim::CalibrationOptions::with_enabled(calibrate),
        ..SimOptions::default()
    };
    let mut sim = ClosedLoop::new(common::executed_plan(), options).unwrap();
    let init = |plant: i32| {
        let mut inst = common::instance();
        assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            inst.set_integer(&[common::vr("plant")], &[plant]),
            Status::Ok
        );
        assert_eq!(
            inst.set_boolean(&[common::vr("calibrate")], &[calibrate]),
            Status::Ok
        );
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        inst
    };
    let mut internal = init(1);
    let mut joints = init(3);
    let sensors = common::sensor_names();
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
        assert_eq!(
            joints.set_real(&sensors, &common::sensor_values(&m)),
            Status::Ok
        );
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
    let whole = if calibrate { 12000 } else { 8000 };
    assert!(ticks > whole && !sim.fallen(), "the whole run");
    assert_eq!(
        sim.controller().calibration().result().is_some(),
        calibrate,
        "the calibration ran exactly when asked for"
    );
    assert!(tau_max > 10.0, "the torques are not trivial");
    let mut fallen = [true];
    assert_eq!(
        joints.get_boolean(&[common::vr("fallen")], &mut fallen),
        Status::Ok
    );
    assert!(!fallen[0]);
}
