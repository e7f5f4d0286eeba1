//! modelDescription.xml, written from the variable table ([`crate::variables`]).
//!
//! The GUID is a 128-bit FNV-1a hash ([`mcdcm_fmi2::xml::guid_of`]) of the document written with an empty GUID and without
//! its DefaultExperiment: it identifies the interface (variables, units, capabilities, log
//! categories, structure), which the library knows at compile time, while the default stop
//! time (the default scenario's plan duration + 1 s) is measured when the FMU is packaged.

use std::fmt::Write as _;
use std::sync::OnceLock;

use mcdcm_fmi2::xml::{
    default_experiment, esc, guid_of, header, join_indices, log_categories, model_structure,
    model_variables, unit_definitions,
};

use crate::logger::LOG_CATEGORIES;
use crate::variables::{
    Feedthrough, PLANT_INTERFACE, PLANT_INTERFACE_TYPE, Param, ParamDeps, Slot, UNITS, Var,
    VarType, input, variables,
};

/// The model identifier (and the shared library's name).
pub const MODEL_IDENTIFIER: &str = "MultiContactDcm";

/// The suggested experiment of the DefaultExperiment element: the stop time is the default
/// scenario's plan duration plus `mcdcm run`'s settling time.
pub use mcdcm_fmi2::xml::DefaultExperiment;

/// The GUID the library accepts in fmi2Instantiate.
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| guid_of(&write("", None)))
}

/// The whole modelDescription.xml.
pub fn model_description(experiment: &DefaultExperiment) -> String {
    write(guid(), Some(experiment))
}

fn param_index(p: Param) -> usize {
    variables()
        .iter()
        .find(|v| v.slot == Slot::Param(p))
        .map(Var::index)
        .expect("every parameter is in the table")
}

fn input_indices(ft: Feedthrough) -> Vec<usize> {
    variables()
        .iter()
        .filter_map(|v| match (v.slot, ft) {
            // The push acts on the plant's next ticks: no output depends on it directly.
            (Slot::Input(i), Feedthrough::All) if i < input::PUSH => Some(v.index()),
            (Slot::Input(i), Feedthrough::Axis(a)) if i < input::COM_COUNT && i % 3 == a => {
                Some(v.index())
            }
            (Slot::Input(i), Feedthrough::Axis(_) | Feedthrough::Sensors)
                if input::SENSORS.contains(&i) =>
            {
                Some(v.index())
            }
            _ => None,
        })
        .collect()
}

/// The modelDescription's description attribute.
const DESCRIPTION: &str = "Multi-contact DCM planner (Mesesan et al., ICRA 2017) and DCM tracking controller, eqs. (7), (13), (14), with the desired contact wrenches, closed loop on a built-in rapier TORO (plant = internal), on an external plant's CoM (com) or as the whole-body controller of an external plant's joints (joints)";

fn write(guid: &str, experiment: Option<&DefaultExperiment>) -> String {
    let mut x = String::with_capacity(64 * 1024);
    let tool = format!("mcdcm-fmu {}", env!("CARGO_PKG_VERSION"));
    header(&mut x, MODEL_IDENTIFIER, guid, DESCRIPTION, &tool);
    unit_definitions(&mut x, &UNITS);
    x.push_str("  <TypeDefinitions>\n");
    let _ = writeln!(
        x,
        r#"    <SimpleType name="{PLANT_INTERFACE_TYPE}" description="The plant the FMU closes the loop with">"#
    );
    x.push_str("      <Enumeration>\n");
    for (i, (name, d)) in PLANT_INTERFACE.iter().enumerate() {
        let _ = writeln!(
            x,
            r#"        <Item name="{name}" value="{}" description="{}"/>"#,
            i + 1,
            esc(d)
        );
    }
    x.push_str("      </Enumeration>\n    </SimpleType>\n  </TypeDefinitions>\n");
    log_categories(&mut x, &LOG_CATEGORIES);
    default_experiment(&mut x, experiment);
    model_variables(&mut x, variables(), |v| {
        (v.ty == VarType::Enumeration).then_some(PLANT_INTERFACE_TYPE)
    });
    let outputs: Vec<&Var> = variables()
        .iter()
        .filter(|v| v.causality == "output")
        .collect();
    let direct: Vec<(usize, String)> = outputs
        .iter()
        .map(|v| (v.index(), join_indices(&input_indices(v.deps.feedthrough))))
        .collect();
    let initial: Vec<(usize, String)> = outputs
        .iter()
        .map(|v| {
            let mut deps: Vec<usize> = match v.deps.param_deps {
                ParamDeps::Plan => vec![
                    param_index(Param::Scenario),
                    param_index(Param::Seed),
                    param_index(Param::ScriptParams),
                    param_index(Param::Margin),
                ],
                ParamDeps::Measured => vec![
                    param_index(Param::Scenario),
                    param_index(Param::Seed),
                    param_index(Param::ScriptParams),
                    param_index(Param::Margin),
                    param_index(Param::KXi),
                    param_index(Param::Plant),
                    param_index(Param::Friction),
                    param_index(Param::MassScale),
                    param_index(Param::ComOffset(0)),
                    param_index(Param::ComOffset(1)),
                    param_index(Param::ComOffset(2)),
                ],
            };
            deps.extend(input_indices(v.deps.feedthrough));
            deps.sort_unstable();
            (v.index(), join_indices(&deps))
        })
        .collect();
    model_structure(&mut x, &direct, &initial);
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_ignores_the_default_experiment_but_not_the_interface() {
        let a = model_description(&DefaultExperiment {
            start_time: 0.0,
            stop_time: 7.0,
            step_size: 1e-3,
        });
        let b = model_description(&DefaultExperiment {
            start_time: 0.0,
            stop_time: 8.0,
            step_size: 1e-3,
        });
        assert_ne!(a, b);
        assert!(a.contains(guid()) && b.contains(guid()));
    }
}
