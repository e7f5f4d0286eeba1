//! The closed loop as an SSP 1.0 system (`closed_loop.ssp`): a zip of `SystemStructure.ssd`
//! and both FMUs under resources/.
//!
//! The SSD has one `ssd:System` with two components, `controller`
//! (`resources/MultiContactDcm.fmu`) and `plant` (`resources/ToroPlant.fmu`), each listing every
//! parameter, input and output of its modelDescription as an `ssd:Connector` (`kind` its
//! causality, an `ssc:Real`/`ssc:Integer`/`ssc:Boolean`/`ssc:String` child; the Enumeration
//! `plant` is an `ssc:Integer`, set by its value). The connections: every `sensor.*` output of
//! `plant` to the controller's input of the same name, every `tau.*` output of `controller` to
//! the plant's input of the same name. Parameter values inline (`ssv:ParameterSet`): the
//! controller `plant` = 3 (joints), `scenario`, `K_xi` = `mcdcm run`'s default; the plant the
//! same `scenario` and `step` = 0.001 s. `ssd:DefaultExperiment`: startTime 0, stopTime the
//! scenario's plan duration plus `mcdcm run`'s 1 s of settling (the packager plans the
//! scenario), the communication step being the controller's `controlPeriod` (its
//! defaultExperiment's stepSize, 1 ms).

use std::fmt::Write as _;

use mcdcm_fmi2::xml::esc;

use crate::variables::{DEFAULT_CONTROL_PERIOD, DEFAULT_K_XI, VarType, variables};

/// SSD namespace of SystemStructureDescription.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// SSD namespace of SystemStructureCommon.
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// SSD namespace of SystemStructureParameterValues.
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The controller's value of `plant` in the system: 3, joints.
pub const PLANT_JOINTS: i32 = 3;

/// A connector: name, kind and SSC type element.
struct Connector {
    name: String,
    kind: &'static str,
    ty: &'static str,
}

/// The connectors of a variable table (an Enumeration connects as an Integer).
fn connectors<S, D>(table: &[mcdcm_fmi2::variable::Var<S, D>]) -> Vec<Connector> {
    table
        .iter()
        .map(|v| Connector {
            name: v.name.clone(),
            kind: v.causality,
            ty: match v.ty {
                VarType::Real => "Real",
                VarType::Integer | VarType::Enumeration => "Integer",
                VarType::Boolean => "Boolean",
                VarType::String => "String",
            },
        })
        .collect()
}

fn controller_connectors() -> Vec<Connector> {
    connectors(variables())
}

fn plant_connectors() -> Vec<Connector> {
    connectors(mcdcm_toro_plant::variables::variables())
}

/// A parameter value of a binding.
enum Value {
    Real(f64),
    Integer(i32),
    String(String),
}

fn component(
    x: &mut String,
    name: &str,
    source: &str,
    connectors: &[Connector],
    params: &[(&str, Value)],
) {
    let _ = writeln!(
        x,
        r#"      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="{source}">"#
    );
    x.push_str("        <ssd:Connectors>\n");
    for c in connectors {
        let _ = writeln!(
            x,
            r#"          <ssd:Connector name="{}" kind="{}"><ssc:{}/></ssd:Connector>"#,
            esc(&c.name),
            c.kind,
            c.ty
        );
    }
    x.push_str("        </ssd:Connectors>\n");
    x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
    let _ = writeln!(
        x,
        r#"              <ssv:ParameterSet version="1.0" name="{name}">"#
    );
    x.push_str("                <ssv:Parameters>\n");
    for (p, v) in params {
        let value = match v {
            Value::Real(r) => format!(r#"<ssv:Real value="{r:?}"/>"#),
            Value::Integer(i) => format!(r#"<ssv:Integer value="{i}"/>"#),
            Value::String(s) => format!(r#"<ssv:String value="{}"/>"#, esc(s)),
        };
        let _ = writeln!(
            x,
            r#"                  <ssv:Parameter name="{p}">{value}</ssv:Parameter>"#
        );
    }
    x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n      </ssd:Component>\n");
}

/// SystemStructure.ssd of the closed loop on `scenario` (a path relative to the FMUs'
/// resources/, e.g. `scenarios/step_over.yaml`), with the default experiment ending at
/// `stop_time` (s).
pub fn system_structure(scenario: &str, stop_time: f64) -> String {
    let controller = controller_connectors();
    let plant = plant_connectors();
    let mut x = String::with_capacity(128 * 1024);
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<ssd:SystemStructureDescription xmlns:ssd="{NS_SSD}" xmlns:ssc="{NS_SSC}" xmlns:ssv="{NS_SSV}" version="1.0" name="closed_loop" generationTool="mcdcm-fmu {}">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <ssd:System name="closed_loop" description="The multi-contact DCM controller (MultiContactDcm, plant = joints) closed on the rapier TORO plant (ToroPlant) at the joint level: sensor.* plant to controller, tau.* controller to plant, at the controller's controlPeriod = {DEFAULT_CONTROL_PERIOD:?} s">"#
    );
    x.push_str("    <ssd:Elements>\n");
    component(
        &mut x,
        "controller",
        "resources/MultiContactDcm.fmu",
        &controller,
        &[
            ("plant", Value::Integer(PLANT_JOINTS)),
            ("scenario", Value::String(scenario.into())),
            ("K_xi", Value::Real(DEFAULT_K_XI)),
        ],
    );
    component(
        &mut x,
        "plant",
        "resources/ToroPlant.fmu",
        &plant,
        &[
            ("scenario", Value::String(scenario.into())),
            (
                "step",
                Value::Real(mcdcm_toro_plant::variables::DEFAULT_STEP),
            ),
        ],
    );
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    let has = |list: &[Connector], name: &str, kind: &str| {
        list.iter().any(|c| c.name == name && c.kind == kind)
    };
    for c in plant.iter().filter(|c| c.kind == "output") {
        if c.name.starts_with("sensor.") && has(&controller, &c.name, "input") {
            let _ = writeln!(
                x,
                r#"      <ssd:Connection startElement="plant" startConnector="{0}" endElement="controller" endConnector="{0}"/>"#,
                esc(&c.name)
            );
        }
    }
    for c in controller.iter().filter(|c| c.kind == "output") {
        if c.name.starts_with("tau.") && has(&plant, &c.name, "input") {
            let _ = writeln!(
                x,
                r#"      <ssd:Connection startElement="controller" startConnector="{0}" endElement="plant" endConnector="{0}"/>"#,
                esc(&c.name)
            );
        }
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    let _ = writeln!(
        x,
        r#"  <ssd:DefaultExperiment startTime="0.0" stopTime="{stop_time:?}"/>"#
    );
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sensor_and_torque_is_connected_once() {
        let ssd = system_structure("scenarios/step_over.yaml", 9.5);
        let connections = ssd.matches("<ssd:Connection ").count();
        assert_eq!(connections, 61 + 24);
        assert_eq!(ssd.matches(r#"startConnector="sensor."#).count(), 61);
        assert_eq!(ssd.matches(r#"startConnector="tau."#).count(), 24);
        assert!(ssd.contains(r#"<ssv:Parameter name="plant"><ssv:Integer value="3"/>"#));
        assert!(ssd.contains(r#"stopTime="9.5""#));
    }
}
