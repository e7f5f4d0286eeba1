//! RobotDcm with `plant = joints` fed with the rapier tree plant's own measured state (base
//! pose and twist, joint positions and velocities, read before each tick), and with
//! `plant = internal` (its own tree, no inputs), gives the torques of `mcdcm run
//! --urdf-robot`'s loop (`mcdcm_sim::TreePlanLoop`) bit for bit over the whole of TORO's
//! step_over on its own URDF (the plan and 1 s of settling), and `init.*` is the posture that
//! loop starts from. With a model error (`plant.massScale`, `plant.comOffset.*`,
//! `plant.friction`) and a push (`push.*` set before the doSteps it acts over) on the internal
//! tree, the same as the loop with `SimOptions::model_error` and `push`. Resources: a folder holding `robot.txt` and the repository's `scenarios/`
//! and `scripts/` (links), as the packager lays them out.

use std::ffi::CString;
use std::path::{Path, PathBuf};

use mcdcm_control::TreeMeasured;
use mcdcm_fmi2::Model;
use mcdcm_fmi2::types::{Fmi2CallbackFunctions, Status};
use mcdcm_robot_dcm::instance::Instance;
use mcdcm_robot_dcm::logger::Logger;
use mcdcm_robot_dcm::robot::{ROBOT_FILE, robot_file};
use mcdcm_sim::{ExecutionPlan, SimOptions, TreePlanLoop, measure};

/// The outputs compared with the loop's summary.json, and its keys.
const METRICS: [(&str, &str); 8] = [
    ("metrics.comRms", "com_rms_m"),
    ("metrics.comMax", "com_max_m"),
    ("metrics.finalComError", "final_com_error_m"),
    ("metrics.maxTilt", "max_torso_tilt_deg"),
    ("metrics.footSlip", "max_foot_slip_m"),
    ("metrics.handSlip", "max_hand_slip_m"),
    ("metrics.fallTime", "fall_time_s"),
    ("retiming.delay", "retiming.delay_s"),
];

fn resources(tag: &str) -> PathBuf {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..");
    let repo = repo.canonicalize().unwrap();
    let dir = std::env::temp_dir().join(format!("mcdcm-robot-fmu-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for d in ["scenarios", "scripts"] {
        std::os::unix::fs::symlink(repo.join(d), dir.join(d)).unwrap();
    }
    std::fs::write(
        dir.join(ROBOT_FILE),
        robot_file(
            "scenarios/robots/toro_urdf.yaml",
            "scenarios/step_over.yaml",
        ),
    )
    .unwrap();
    dir
}

#[test]
fn the_fmu_on_the_rapier_state_is_the_tree_loop_bit_for_bit() {
    same_torques_as_the_loop(3, "joints", SimOptions::default());
}

#[test]
fn the_fmus_internal_tree_is_the_tree_loop_bit_for_bit() {
    same_torques_as_the_loop(1, "internal", SimOptions::default());
}

#[test]
fn model_errors_and_pushes_act_on_the_internal_tree_as_in_the_loop() {
    let options = SimOptions {
        model_error: mcdcm_plant::ModelError {
            friction: 0.6,
            mass_scale: 1.07,
            com_offset: nalgebra::Vector3::new(0.004, -0.003, 0.002),
        },
        push: Some(mcdcm_sim::Push {
            start: 2.0,
            force: [30.0, -20.0, 5.0],
            duration: 0.1,
        }),
        ..SimOptions::default()
    };
    same_torques_as_the_loop(1, "perturbed", options);
}

/// The standing calibration (`calibrate`, the loop's `SimOptions::calibration`) with the CoM
/// 2 cm high: the bow, the fit and the later plan are the loop's, in both plant modes.
#[test]
fn the_calibration_is_the_loops_in_both_modes() {
    let options = SimOptions {
        model_error: mcdcm_plant::ModelError {
            com_offset: nalgebra::Vector3::new(0.0, 0.0, 0.02),
            ..Default::default()
        },
        calibration: mcdcm_sim::CalibrationOptions::with_enabled(true),
        ..SimOptions::default()
    };
    same_torques_as_the_loop(1, "calibrated", options.clone());
    // With `plant = joints` the FMU reads the offset robot's state from the loop.
    same_torques_as_the_loop(3, "calibrated-joints", options);
}

/// Runs the FMU with `plant` beside the loop with `options` (its model error and push given to
/// the FMU as `plant.*` and `push.*`) and compares every tick's torques.
fn same_torques_as_the_loop(plant: i32, tag: &str, options: SimOptions) {
    let dir = resources(tag);
    let log = Logger::new(
        Fmi2CallbackFunctions::with_logger(None),
        CString::new("t").unwrap(),
        false,
    );
    let mut fmu = Instance::new(log, Some(dir.clone()));
    let info = fmu.robot().unwrap().clone();
    let vr = |name: &str| {
        info.table
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name}"))
            .vr
    };
    assert_eq!(fmu.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Status::Ok);
    assert_eq!(fmu.set_integer(&[vr("plant")], &[plant]), Status::Ok);
    let e = options.model_error;
    let errors = [
        ("plant.friction", e.friction),
        ("plant.massScale", e.mass_scale),
        ("plant.comOffset.x", e.com_offset.x),
        ("plant.comOffset.y", e.com_offset.y),
        ("plant.comOffset.z", e.com_offset.z),
    ];
    for (name, value) in errors {
        assert_eq!(fmu.set_real(&[vr(name)], &[value]), Status::Ok, "{name}");
    }
    let calibrate = options.calibration.enabled;
    let options_offset_z = options.model_error.com_offset.z;
    assert_eq!(
        fmu.set_boolean(&[vr("calibrate")], &[calibrate]),
        Status::Ok
    );
    assert_eq!(fmu.exit_initialization_mode(), Status::Ok);

    // The loop of `mcdcm run scenarios/step_over.yaml --urdf-robot toro_urdf.yaml`.
    let scenario = mcdcm_script::load_any(
        &dir.join("scenarios/step_over.yaml"),
        &mcdcm_script::Params::new(),
    )
    .unwrap();
    let outcome = mcdcm_planner::plan(
        &scenario,
        &mcdcm_planner::PlanOptions::default(),
        &mut |_| {},
    );
    let plan = ExecutionPlan::from_outcome(scenario, &outcome).unwrap();
    let robot = &info.robot;
    let push = options.push;
    let mut sim = TreePlanLoop::new(
        plan,
        options,
        robot,
        mcdcm_plant::TreeWorldSettings::default(),
    )
    .unwrap();

    let joints: Vec<&str> = info.joints.iter().map(|(n, _)| n.as_str()).collect();
    let n = joints.len();
    // init.*: the loop's starting posture.
    let init: Vec<u32> = ["x", "y", "z"]
        .iter()
        .map(|a| vr(&format!("init.base.p.{a}")))
        .chain(
            ["w", "x", "y", "z"]
                .iter()
                .map(|c| vr(&format!("init.base.q.{c}"))),
        )
        .chain(joints.iter().map(|j| vr(&format!("init.q.{j}"))))
        .collect();
    let mut got = vec![0.0; init.len()];
    assert_eq!(fmu.get_real(&init, &mut got), Status::Ok);
    let (base0, q0) = sim.plan_controller().initial_posture();
    let r = base0.rotation.quaternion();
    let mut want = base0.translation.vector.as_slice().to_vec();
    want.extend([r.w, r.i, r.j, r.k]);
    want.extend_from_slice(q0);
    assert!(got == want, "init.* is not the loop's start");

    let sensors: Vec<u32> = ["x", "y", "z"]
        .iter()
        .map(|a| vr(&format!("sensor.base.p.{a}")))
        .chain(
            ["w", "x", "y", "z"]
                .iter()
                .map(|c| vr(&format!("sensor.base.q.{c}"))),
        )
        .chain(
            ["x", "y", "z"]
                .iter()
                .map(|a| vr(&format!("sensor.base.v.{a}"))),
        )
        .chain(
            ["x", "y", "z"]
                .iter()
                .map(|a| vr(&format!("sensor.base.omega.{a}"))),
        )
        .chain(joints.iter().map(|j| vr(&format!("sensor.q.{j}"))))
        .chain(joints.iter().map(|j| vr(&format!("sensor.qd.{j}"))))
        .collect();
    let taus: Vec<u32> = joints.iter().map(|j| vr(&format!("tau.{j}"))).collect();
    let mut m = TreeMeasured::at_rest(*base0, q0.to_vec());
    let (mut values, mut tau) = (vec![0.0; sensors.len()], vec![0.0; n]);
    let mut ticks = 0;
    while !sim.finished() {
        measure(sim.plant(), &mut m);
        let q = m.base.rotation.quaternion();
        values.clear();
        values.extend(m.base.translation.vector.iter());
        values.extend([q.w, q.i, q.j, q.k]);
        values.extend(m.base_linear_velocity.iter());
        values.extend(m.base_angular_velocity.iter());
        values.extend(m.q.iter());
        values.extend(m.q_dot.iter());
        if plant == 3 {
            assert_eq!(fmu.set_real(&sensors, &values), Status::Ok);
        }
        if let Some(p) = &push {
            let f = p.force_on_tick(ticks, 1e-3);
            let push_vr = [vr("push.fx"), vr("push.fy"), vr("push.fz")];
            assert_eq!(fmu.set_real(&push_vr, f.as_slice()), Status::Ok);
        }
        assert_eq!(fmu.get_real(&taus, &mut tau), Status::Ok);
        sim.step().unwrap();
        let from_loop = sim.plan_controller().torques();
        assert!(
            tau == from_loop,
            "{tag}, tick {ticks}: the FMU's torques differ from the loop's"
        );
        if plant == 1 && (ticks % 997 == 0 || sim.finished()) {
            // metrics.* and retiming.delay at this point: the loop's summary after the same
            // ticks, bit for bit.
            let names = METRICS.iter().map(|(n, _)| vr(n)).collect::<Vec<_>>();
            let mut got = vec![0.0; names.len()];
            assert_eq!(fmu.get_real(&names, &mut got), Status::Ok);
            let s = sim.summary(0.0);
            let want = [
                s.com_rms_m,
                s.com_max_m,
                s.final_com_error_m,
                s.max_torso_tilt_deg.to_radians(),
                s.max_foot_slip_m,
                s.max_hand_slip_m,
                s.fall_time_s.unwrap_or(-1.0),
                s.retiming.delay_s,
            ];
            for (k, ((name, _), (g, w))) in METRICS.iter().zip(got.iter().zip(want)).enumerate() {
                // max_torso_tilt_deg went through degrees and back: one rounding each way.
                let tol = if k == 3 {
                    4.0 * f64::EPSILON * w.abs()
                } else {
                    0.0
                };
                assert!(
                    (g - w).abs() <= tol,
                    "{tag}, tick {ticks}: {name} = {g}, the loop's summary {w}"
                );
            }
        }
        let t = ticks as f64 * 1e-3;
        assert_eq!(fmu.do_step(t, 1e-3), Status::Ok, "doStep at {t}");
        ticks += 1;
    }
    assert!(ticks > 8000, "{ticks} ticks");
    let found = sim.plan_controller().calibration().result().copied();
    assert_eq!(
        found.is_some(),
        calibrate,
        "the calibration ran when asked for"
    );
    if let Some(r) = found {
        let want = options_offset_z;
        let z = r.vertical_offset_m.expect("excited");
        assert!((z - want).abs() < 2e-3, "δ̂_z {z} for {want}");
    }
    let mut fallen = [true];
    assert_eq!(fmu.get_boolean(&[vr("fallen")], &mut fallen), Status::Ok);
    assert!(!fallen[0]);
    let _ = std::fs::remove_dir_all(&dir);
}
