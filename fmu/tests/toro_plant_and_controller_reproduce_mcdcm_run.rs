//! The two packaged FMUs closed on each other reproduce `mcdcm run`'s closed loop bit for bit:
//! MultiContactDcm (plant = joints) and ToroPlant, loaded with the `fmi` crate and stepped
//! Gauss–Seidel at h = 1 ms in the order of the data flow — at t_k read the plant's `sensor.*`
//! (the state at t_k; no output of ToroPlant depends directly on an input), set them on the
//! controller, read its `tau.*` (the tick at t_k), set them on the plant, then doStep both over
//! [t_k, t_k + h] — over step_over and wall_lean (each plan and 1 s of settling), against `mcdcm_sim`'s
//! `ClosedLoop` (the loop of `mcdcm run` and of `plant = internal`): every `sensor.*`, the CoM
//! and its velocity, the measured contact wrenches and the torso tilt of ToroPlant and every
//! `tau.*` of the controller equal the loop's with ==, tick by tick. The co-simulation
//! master's 1e-9 acceptance rests on this.

mod common;

use std::path::PathBuf;
use std::process::Command;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use mcdcm_control::{MeasuredState, WholeBodyCom};
use mcdcm_sim::{ClosedLoop, SimOptions};

const H: f64 = 0.001;

fn package(dir: &std::path::Path) -> (PathBuf, PathBuf) {
    let (c, p) = (dir.join("MultiContactDcm.fmu"), dir.join("ToroPlant.fmu"));
    let status = Command::new(env!("CARGO_BIN_EXE_mcdcm-fmu-package"))
        .arg("--out")
        .arg(&c)
        .arg("--plant-out")
        .arg(&p)
        .status()
        .expect("run the packager");
    assert!(status.success());
    (c, p)
}

fn vr_of(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .get_model_variables()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("variable {name}"))
        .value_reference
}

fn names(import: &Fmi2Import, prefix: &str, causality: &str) -> Vec<String> {
    import
        .model_description()
        .get_model_variables()
        .filter(|v| {
            v.name.starts_with(prefix) && format!("{:?}", v.causality).to_lowercase() == causality
        })
        .map(|v| v.name.clone())
        .collect()
}

fn start(inst: &mut InstanceCS, set: impl FnOnce(&mut InstanceCS)) {
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter init");
    set(inst);
    inst.exit_initialization_mode().expect("exit init");
}

/// The scenario planned as both FMUs plan it (the scenario's seed and margin), ready for the loop.
fn executed_plan(scenario: &str) -> mcdcm_sim::ExecutionPlan {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let s = mcdcm_script::load_any(&root.join(scenario), &mcdcm_script::Params::new()).unwrap();
    let outcome = mcdcm_planner::plan(&s, &mcdcm_planner::PlanOptions::default(), &mut |_| {});
    mcdcm_sim::ExecutionPlan::from_outcome(s, &outcome).unwrap()
}

#[test]
fn controller_and_plant_fmus_are_mcdcm_run_bit_for_bit_step_over() {
    reproduces("scenarios/step_over.yaml", "step_over");
}

#[test]
fn controller_and_plant_fmus_are_mcdcm_run_bit_for_bit_wall_lean() {
    reproduces("scenarios/wall_lean.yaml", "wall_lean");
}

fn reproduces(scenario: &str, tag: &str) {
    let dir = std::env::temp_dir().join(format!("mcdcm-two-fmus-{tag}-{}", std::process::id()));
    let (cpath, ppath) = package(&dir);
    let cimp: Fmi2Import = fmi::import::from_path(&cpath).expect("import MultiContactDcm");
    let pimp: Fmi2Import = fmi::import::from_path(&ppath).expect("import ToroPlant");

    // The connections of closed_loop.ssp: equal names.
    let sensors = names(&pimp, "sensor.", "output");
    let taus = names(&cimp, "tau.", "output");
    assert_eq!(sensors.len(), 61);
    assert_eq!(taus.len(), 24);
    assert_eq!(
        names(&cimp, "sensor.", "input"),
        sensors,
        "same names, same order"
    );
    assert_eq!(
        names(&pimp, "tau.", "input"),
        taus,
        "same names, same order"
    );
    let vrs =
        |imp: &Fmi2Import, n: &[String]| n.iter().map(|s| vr_of(imp, s)).collect::<Vec<u32>>();
    let (sensor_out, sensor_in) = (vrs(&pimp, &sensors), vrs(&cimp, &sensors));
    let (tau_out, tau_in) = (vrs(&cimp, &taus), vrs(&pimp, &taus));
    let extra: Vec<String> = [
        "com.x", "com.y", "com.z", "comdot.x", "comdot.y", "comdot.z",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(
        ["foot_r", "foot_l", "hand_r", "hand_l"]
            .iter()
            .flat_map(|l| {
                ["fx", "fy", "fz", "tx", "ty", "tz", "fn"].map(|c| format!("{l}.measured.{c}"))
            }),
    )
    .chain(["torso.tilt".to_string()])
    .collect();
    let extra_out = vrs(&pimp, &extra);
    let fallen = vr_of(&pimp, "fallen");

    let mut ctrl = cimp
        .instantiate_cs("controller", false, true)
        .expect("instantiate");
    let mut plant = pimp
        .instantiate_cs("plant", false, true)
        .expect("instantiate");
    let plant_vr = vr_of(&cimp, "plant");
    let (cs, ps) = (vr_of(&cimp, "scenario"), vr_of(&pimp, "scenario"));
    let name = std::ffi::CString::new(scenario).unwrap();
    start(&mut ctrl, |i| {
        i.set_string(&[cs], std::slice::from_ref(&name))
            .expect("scenario");
        i.set_integer(&[plant_vr], &[3]).expect("plant = joints");
    });
    start(&mut plant, |i| {
        i.set_string(&[ps], std::slice::from_ref(&name))
            .expect("scenario");
    });

    // init.* of the controller is the plant's starting state.
    let init: Vec<String> = names(&cimp, "init.", "output");
    let mut init_v = vec![0.0; init.len()];
    ctrl.get_real(&vrs(&cimp, &init), &mut init_v).unwrap();
    let mut s = vec![0.0; sensors.len()];
    plant.get_real(&sensor_out, &mut s).unwrap();
    // The posture is set on rapier's multibody and read back from it, which rounds: equal to
    // 1e-15 (0 for step_over; wall_lean's joints differ by ≈ 2e-18 and in the sign of zeros).
    let read_back = s[..7].iter().chain(&s[13..37]);
    let worst = init_v
        .iter()
        .zip(read_back)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("{tag}: |init.* - initial sensor.*| <= {worst:e}");
    assert!(
        worst <= 1e-15,
        "init.* vs the plant's initial sensor.*: {worst}"
    );

    let mut sim = ClosedLoop::new(executed_plan(scenario), SimOptions::default()).unwrap();
    let com_model = WholeBodyCom::new(sim.controller().config());
    let mut tau = vec![0.0; 24];
    let mut e = vec![0.0; extra.len()];
    let mut ticks = 0u64;
    while !sim.finished() {
        let k = sim.ticks();
        let t = k as f64 * H;
        plant.get_real(&sensor_out, &mut s).expect("plant outputs");
        plant.get_real(&extra_out, &mut e).expect("plant outputs");
        let m = MeasuredState::from_plant(sim.plant());
        let want = common::sensor_values(&m);
        for (i, n) in sensors.iter().enumerate() {
            assert!(
                s[i].to_bits() == want[i].to_bits(),
                "tick {k}: {n} fmu {} loop {}",
                s[i],
                want[i]
            );
        }
        let (com, comdot) = com_model.com(&m);
        let mut want_e: Vec<f64> = com.iter().chain(comdot.iter()).copied().collect();
        for l in 0..4 {
            let w = sim.plant().contact_wrench(l);
            want_e.extend(w.force.iter().chain(w.torque.iter()));
            want_e.push(w.normal_force);
        }
        let z = sim.plant().base_pose().rotation * nalgebra::Vector3::z();
        want_e.push(z.z.clamp(-1.0, 1.0).acos());
        for (i, n) in extra.iter().enumerate() {
            assert!(
                e[i].to_bits() == want_e[i].to_bits(),
                "tick {k}: {n} fmu {} loop {}",
                e[i],
                want_e[i]
            );
        }
        ctrl.set_real(&sensor_in, &s).expect("controller inputs");
        ctrl.get_real(&tau_out, &mut tau).expect("tau");
        plant.set_real(&tau_in, &tau).expect("plant inputs");
        let sample = sim.step().unwrap();
        assert_eq!(
            sample.com, com,
            "tick {k}: the loop's CoM is the plant FMU's com.*"
        );
        for (i, n) in taus.iter().enumerate() {
            assert!(
                tau[i].to_bits() == sample.tau[i].to_bits(),
                "tick {k}: {n} fmu {} loop {}",
                tau[i],
                sample.tau[i]
            );
        }
        ctrl.do_step(t, H, true).expect("controller doStep");
        plant.do_step(t, H, true).expect("plant doStep");
        ticks += 1;
    }
    let mut f = [1];
    plant.get_boolean(&[fallen], &mut f).unwrap();
    eprintln!(
        "{tag}: {ticks} ticks identical (sensor.*, CoM, wrenches, tilt, tau.*); fallen {}",
        f[0] != 0
    );
    assert_eq!(
        ticks,
        sim.total_ticks(),
        "the whole run: the plan and 1 s of settling"
    );
    assert!(ticks > 3000 && !sim.fallen() && f[0] == 0, "standing");
    let _ = std::fs::remove_dir_all(&dir);
}
