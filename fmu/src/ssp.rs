//! The closed loop as an SSP 1.0 system (`closed_loop.ssp`): a zip of `SystemStructure.ssd`
//! and both FMUs under resources/.
//!
//! The SSD has one `ssd:System` with two components, `controller`
//! (`resources/MultiContactDcm.fmu`) and `plant` (`resources/ToroPlant.fmu`). The connections:
//! every `sensor.*` output of `plant` to the controller's input of the same name, every `tau.*`
//! output of `controller` to the plant's input of the same name. Parameter values inline
//! (`ssv:ParameterSet`): the controller `plant` = 3 (joints), `scenario`, `K_xi` = `mcdcm run`'s
//! default; the plant the same `scenario` and `step` = 0.001 s. Each component declares as an
//! `ssd:Connector` exactly the variables the system connects or binds, in its modelDescription's
//! value-reference order (`kind` its causality, an `ssc:Real`/`ssc:Integer`/`ssc:Boolean`/
//! `ssc:String` child; the Enumeration `plant` is an `ssc:Integer`, set by its value): an input
//! connector nobody feeds would be an input a master must invent a value for (fmpy's
//! `simulate_ssp` stops on one), and the other variables stay reachable through each FMU's
//! modelDescription. `ssd:DefaultExperiment`: startTime 0, stopTime the scenario's plan
//! duration plus `mcdcm run`'s 1 s of settling (the packager plans the scenario), the
//! communication step being the controller's `controlPeriod` (its defaultExperiment's
//! stepSize, 1 ms).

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

/// The variables of a table as connectors, in table (value-reference) order (an Enumeration
/// connects as an Integer).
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

/// The connections `(from, to, name)` of the closed loop between the variables of `plant` and
/// `controller`, each from an output to the input of the same name: every `sensor.*` output of
/// the plant to the controller, then every `tau.*` output of the controller to the plant.
fn connections<'a>(
    plant: &'a [Connector],
    controller: &'a [Connector],
) -> Vec<(Side, Side, &'a str)> {
    let mut out = Vec::new();
    for (from, to, outputs, inputs, prefix) in [
        (Side::Plant, Side::Controller, plant, controller, "sensor."),
        (Side::Controller, Side::Plant, controller, plant, "tau."),
    ] {
        for c in outputs
            .iter()
            .filter(|c| c.kind == "output" && c.name.starts_with(prefix))
        {
            if inputs.iter().any(|i| i.name == c.name && i.kind == "input") {
                out.push((from, to, c.name.as_str()));
            }
        }
    }
    out
}

/// A component of the system.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Controller,
    Plant,
}

impl Side {
    fn name(self) -> &'static str {
        match self {
            Side::Controller => "controller",
            Side::Plant => "plant",
        }
    }
}

/// The connectors of `side` the system uses: the variables some connection starts or ends at,
/// and the parameters `params` binds; the rest of `all` is left out.
fn used<'a>(
    all: &'a [Connector],
    side: Side,
    links: &[(Side, Side, &str)],
    params: &[(&str, Value)],
) -> Vec<&'a Connector> {
    all.iter()
        .filter(|c| {
            let connected = links
                .iter()
                .any(|&(from, to, name)| (from == side || to == side) && name == c.name);
            let bound = c.kind == "parameter" && params.iter().any(|(p, _)| *p == c.name);
            connected || bound
        })
        .collect()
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
    connectors: &[&Connector],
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
    let links = connections(&plant, &controller);
    let controller_params = [
        ("plant", Value::Integer(PLANT_JOINTS)),
        ("scenario", Value::String(scenario.into())),
        ("K_xi", Value::Real(DEFAULT_K_XI)),
    ];
    let plant_params = [
        ("scenario", Value::String(scenario.into())),
        (
            "step",
            Value::Real(mcdcm_toro_plant::variables::DEFAULT_STEP),
        ),
    ];
    let mut x = String::with_capacity(64 * 1024);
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
        Side::Controller.name(),
        "resources/MultiContactDcm.fmu",
        &used(&controller, Side::Controller, &links, &controller_params),
        &controller_params,
    );
    component(
        &mut x,
        Side::Plant.name(),
        "resources/ToroPlant.fmu",
        &used(&plant, Side::Plant, &links, &plant_params),
        &plant_params,
    );
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (from, to, name) in &links {
        let _ = writeln!(
            x,
            r#"      <ssd:Connection startElement="{from}" startConnector="{name}" endElement="{to}" endConnector="{name}"/>"#,
            from = from.name(),
            name = esc(name),
            to = to.name(),
        );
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

    /// The `(kind, name)` of every connector of component `name` in `ssd`.
    fn declared(ssd: &str, name: &str) -> Vec<(String, String)> {
        let start = ssd
            .find(&format!(r#"<ssd:Component name="{name}""#))
            .unwrap();
        let block = &ssd[start..start + ssd[start..].find("</ssd:Connectors>").unwrap()];
        block
            .split(r#"<ssd:Connector name=""#)
            .skip(1)
            .map(|c| {
                let (n, rest) = c.split_once('"').unwrap();
                let kind = rest.split(r#"kind=""#).nth(1).unwrap();
                (kind[..kind.find('"').unwrap()].to_string(), n.to_string())
            })
            .collect()
    }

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

    #[test]
    fn only_connected_and_bound_variables_are_connectors() {
        let ssd = system_structure("scenarios/step_over.yaml", 9.5);
        for (comp, params, inputs, outputs) in [
            (
                "controller",
                vec!["plant", "scenario", "K_xi"],
                "sensor.",
                "tau.",
            ),
            ("plant", vec!["scenario", "step"], "tau.", "sensor."),
        ] {
            let list = declared(&ssd, comp);
            let kinds = |k: &str| list.iter().filter(|(kind, _)| kind == k).count();
            assert_eq!(list.len(), params.len() + 61 + 24, "{comp}");
            let bound: Vec<&str> = list
                .iter()
                .filter(|(k, _)| k == "parameter")
                .map(|(_, n)| n.as_str())
                .collect();
            let mut want = params.clone();
            want.sort_unstable();
            let mut got = bound.clone();
            got.sort_unstable();
            assert_eq!(got, want, "{comp}: the bound parameters");
            let (n_in, n_out) = if comp == "controller" {
                (61, 24)
            } else {
                (24, 61)
            };
            assert_eq!((kinds("input"), kinds("output")), (n_in, n_out), "{comp}");
            for (kind, name) in &list {
                match kind.as_str() {
                    "input" => {
                        assert!(name.starts_with(inputs), "{comp}.{name}");
                        let end = format!(r#"endElement="{comp}" endConnector="{name}"/>"#);
                        assert_eq!(ssd.matches(&end).count(), 1, "{comp}.{name} fed once");
                    }
                    "output" => {
                        assert!(name.starts_with(outputs), "{comp}.{name}");
                        let start = format!(r#"startElement="{comp}" startConnector="{name}""#);
                        assert_eq!(ssd.matches(&start).count(), 1, "{comp}.{name} read");
                    }
                    _ => assert_eq!(kind, "parameter"),
                }
            }
        }
        // The controller's other inputs (plant = com, pushes) are not declared.
        for gone in [
            "x.x", "xdot.z", "push.fx", "seed", "margin", "com.x", "fallen",
        ] {
            assert!(
                !ssd.contains(&format!(r#"<ssd:Connector name="{gone}""#)),
                "{gone}"
            );
        }
    }
}
