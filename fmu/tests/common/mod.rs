//! Shared setup of the FMU's Rust tests: an instance without a logger callback whose resources
//! are the repository (so `scenario` names resolve as in the packaged FMU), and value references
//! by variable name.
#![allow(dead_code)]

use std::ffi::CString;
use std::path::PathBuf;

use MultiContactDcm::fmi2_types::{Fmi2CallbackFunctions, Status};
use MultiContactDcm::instance::Instance;
use MultiContactDcm::logger::Logger;
use MultiContactDcm::variables::{JOINT_NAMES, by_name};
use mcdcm_control::MeasuredState;
use mcdcm_planner::{PlanOptions, plan};
use mcdcm_robot::Limb;
use mcdcm_sim::ExecutionPlan;

/// A fresh instance named "t" with the repository as its resources.
pub fn instance() -> Instance {
    let callbacks = Fmi2CallbackFunctions::with_logger(None);
    let log = Logger::new(callbacks, CString::new("t").unwrap(), false);
    Instance::new(
        log,
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")),
    )
}

/// The value reference of the variable `name` (panics on an unknown name).
pub fn vr(name: &str) -> u32 {
    by_name(name).unwrap_or_else(|| panic!("{name}")).vr
}

/// An initialized instance (startTime 0, the default scenario) with `plant` = `plant` (1
/// internal, 2 com, 3 joints).
pub fn initialized(plant: i32) -> Instance {
    let mut inst = instance();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_integer(&[vr("plant")], &[plant]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

/// The FMU's default scenario (step_over) planned as the FMU plans it, ready for a closed loop.
pub fn executed_plan() -> ExecutionPlan {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scenario = mcdcm_script::load_any(
        &root.join("scenarios/step_over.yaml"),
        &mcdcm_script::Params::new(),
    )
    .unwrap();
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    ExecutionPlan::from_outcome(scenario, &outcome).unwrap()
}

/// The value references of the `sensor.*` inputs in the order of [`sensor_values`].
pub fn sensor_names() -> Vec<u32> {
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

/// The `sensor.*` values of a measured state, in the order of [`sensor_names`].
pub fn sensor_values(m: &MeasuredState) -> Vec<f64> {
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
