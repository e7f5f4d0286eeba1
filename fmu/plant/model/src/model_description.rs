//! ToroPlant's modelDescription.xml, written from the variable table ([`crate::variables`]);
//! the GUID is the hash of the interface ([`mcdcm_fmi2::xml::guid_of`]).
//!
//! ModelStructure: no output depends directly on an input (the state at t is a function of
//! the torques before t), so every output's `dependencies` is empty — a master steps this FMU
//! before the controller that reads it; the initial outputs depend on `scenario`.

use std::sync::OnceLock;

use mcdcm_fmi2::xml::{
    DefaultExperiment, default_experiment, guid_of, header, log_categories, model_structure,
    model_variables, unit_definitions,
};

use crate::logger::LOG_CATEGORIES;
use crate::variables::{Slot, UNITS, variables};

/// The model identifier (and the shared library's name).
pub const MODEL_IDENTIFIER: &str = "ToroPlant";

/// The GUID the library accepts in fmi2Instantiate.
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| guid_of(&write("", None)))
}

/// The whole modelDescription.xml.
pub fn model_description(experiment: &DefaultExperiment) -> String {
    write(guid(), Some(experiment))
}

/// The modelDescription's description attribute.
const DESCRIPTION: &str = "The rapier TORO plant of mcdcm alone: joint torques tau.* in; torso pose and twist, joint state sensor.*, whole-body CoM, measured contact wrenches and fallen out (the plant half of mcdcm run's closed loop)";

fn write(guid: &str, experiment: Option<&DefaultExperiment>) -> String {
    let mut x = String::with_capacity(48 * 1024);
    let tool = format!("mcdcm-fmu {}", env!("CARGO_PKG_VERSION"));
    header(&mut x, MODEL_IDENTIFIER, guid, DESCRIPTION, &tool);
    unit_definitions(&mut x, &UNITS);
    log_categories(&mut x, &LOG_CATEGORIES);
    default_experiment(&mut x, experiment);
    model_variables(&mut x, variables(), |_| None);
    let scenario = variables()
        .iter()
        .find(|v| v.slot == Slot::Scenario)
        .map(|v| v.index().to_string())
        .expect("scenario is in the table");
    let outputs: Vec<(usize, String)> = variables()
        .iter()
        .filter(|v| v.causality == "output")
        .map(|v| (v.index(), String::new()))
        .collect();
    let initial: Vec<(usize, String)> = outputs
        .iter()
        .map(|(i, _)| (*i, scenario.clone()))
        .collect();
    model_structure(&mut x, &outputs, &initial);
    x
}
