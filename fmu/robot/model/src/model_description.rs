//! A RobotDcm FMU's modelDescription.xml, written from its robot's variable table
//! ([`crate::variables`]); the GUID is the hash of the interface
//! ([`mcdcm_fmi2::xml::guid_of`]), so it differs from robot to robot.
//!
//! ModelStructure: the tick's outputs depend directly on every input (the torques of t_k are a
//! function of the state measured at t_k), `init.*` and `total` on none; initially, the tick's
//! outputs depend on the parameters and the inputs, `init.*` and `total` on the parameters.

use mcdcm_fmi2::xml::{
    DefaultExperiment, default_experiment, header_with, join_indices, log_categories,
    model_structure, model_variables, unit_definitions,
};

use crate::logger::LOG_CATEGORIES;
use crate::robot::RobotInfo;
use crate::variables::{PLANT_ITEMS, PLANT_TYPE, Slot, UNITS};

/// The model identifier (and the shared library's name).
pub const MODEL_IDENTIFIER: &str = "RobotDcm";

/// The whole modelDescription.xml of `robot`'s FMU.
pub fn model_description(robot: &RobotInfo, experiment: &DefaultExperiment) -> String {
    write(robot, &robot.guid, Some(experiment))
}

/// Whether an output is one of the plan's (fixed after initialization, no input dependence).
fn of_the_plan(slot: Slot, robot: &RobotInfo) -> bool {
    let l = robot.layout;
    matches!(slot, Slot::Real(i) if (l.init_p()..l.init_q() + l.joints).contains(&i) || i == l.total())
}

pub(crate) fn write(
    robot: &RobotInfo,
    guid: &str,
    experiment: Option<&DefaultExperiment>,
) -> String {
    let mut x = String::with_capacity(64 * 1024);
    let tool = format!("mcdcm-fmu {}", env!("CARGO_PKG_VERSION"));
    let description = format!(
        "mcdcm's multi-contact DCM planner and whole-body controller for {} ({} joints, from its URDF), for an external plant: measured base and joint state sensor.* in, joint torques tau.* and the plan's references out",
        robot.robot.name,
        robot.joints.len()
    );
    header_with(
        &mut x,
        crate::model_description::MODEL_IDENTIFIER,
        guid,
        &description,
        &tool,
        false,
    );
    unit_definitions(&mut x, &UNITS);
    x.push_str("  <TypeDefinitions>\n");
    x.push_str(&format!(
        "    <SimpleType name=\"{PLANT_TYPE}\" description=\"The plant the FMU closes the loop with\">\n      <Enumeration>\n"
    ));
    for (name, value, d) in PLANT_ITEMS {
        x.push_str(&format!(
            "        <Item name=\"{name}\" value=\"{value}\" description=\"{}\"/>\n",
            mcdcm_fmi2::xml::esc(d)
        ));
    }
    x.push_str("      </Enumeration>\n    </SimpleType>\n  </TypeDefinitions>\n");
    log_categories(&mut x, &LOG_CATEGORIES);
    default_experiment(&mut x, experiment);
    model_variables(&mut x, &robot.table, |v| {
        (v.slot == Slot::Plant).then_some(PLANT_TYPE)
    });
    let t = &robot.table;
    let params: Vec<usize> = t
        .iter()
        .filter(|v| v.causality == "parameter")
        .map(|v| v.index())
        .collect();
    let inputs: Vec<usize> = t
        .iter()
        .filter(|v| v.causality == "input")
        .map(|v| v.index())
        .collect();
    let knowns: Vec<usize> = params.iter().chain(&inputs).copied().collect();
    let (inputs, params, knowns) = (
        join_indices(&inputs),
        join_indices(&params),
        join_indices(&knowns),
    );
    let mut outputs = Vec::new();
    let mut initial = Vec::new();
    for v in t.iter().filter(|v| v.causality == "output") {
        if of_the_plan(v.slot, robot) {
            outputs.push((v.index(), String::new()));
            initial.push((v.index(), params.clone()));
        } else {
            outputs.push((v.index(), inputs.clone()));
            initial.push((v.index(), knowns.clone()));
        }
    }
    model_structure(&mut x, &outputs, &initial);
    x
}
