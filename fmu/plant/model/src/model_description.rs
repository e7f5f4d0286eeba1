//! ToroPlant's modelDescription.xml, written from the variable table ([`crate::variables`]);
//! the GUID is the hash of the interface ([`mcdcm_fmi2::xml::guid_of`]).
//!
//! ModelStructure: no output depends directly on an input (the state at t is a function of
//! the torques before t), so every output's `dependencies` is empty — a master steps this FMU
//! before the controller that reads it; the initial outputs depend on `scenario`.

use std::fmt::Write as _;
use std::sync::OnceLock;

use mcdcm_fmi2::xml::{
    DefaultExperiment, default_experiment, esc, guid_of, log_categories, unit_definitions,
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

fn write(guid: &str, experiment: Option<&DefaultExperiment>) -> String {
    let mut x = String::with_capacity(48 * 1024);
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="The rapier TORO plant of mcdcm alone: joint torques tau.* in; torso pose and twist, joint state sensor.*, whole-body CoM, measured contact wrenches and fallen out (the plant half of mcdcm run's closed loop)" generationTool="mcdcm-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    unit_definitions(&mut x, &UNITS);
    log_categories(&mut x, &LOG_CATEGORIES);
    default_experiment(&mut x, experiment);
    x.push_str("  <ModelVariables>\n");
    for v in variables() {
        let _ = writeln!(
            x,
            r#"    <!-- index {} -->
    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{}>"#,
            v.vr + 1,
            esc(&v.name),
            v.vr,
            esc(&v.description),
            v.causality,
            v.variability,
            v.initial
                .map(|i| format!(r#" initial="{i}""#))
                .unwrap_or_default()
        );
        let mut attrs = String::new();
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{u}""#);
        }
        if let Some(s) = &v.start {
            let _ = write!(attrs, r#" start="{}""#, esc(s));
        }
        let _ = writeln!(x, "      <{}{attrs}/>\n    </ScalarVariable>", v.ty.name());
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let scenario = variables()
        .iter()
        .find(|v| v.slot == Slot::Scenario)
        .map(|v| v.vr + 1)
        .expect("scenario is in the table");
    let outputs: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output")
        .map(|v| v.vr + 1)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies=""/>"#);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(
            x,
            r#"      <Unknown index="{i}" dependencies="{scenario}"/>"#
        );
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}
