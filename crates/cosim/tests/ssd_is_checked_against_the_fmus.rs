//! SSD parsing and checking: a good system with parameter bindings and a default experiment
//! loads with everything resolved; each kind of broken SSD (bad XML, a missing connector, a
//! connector for no FMU variable, a wrong type, a Real-to-Integer connection, a connection
//! from an input, an unknown component, a bad parameter value, a bad `--param`) is an error
//! that names the file, line and element or signal.

mod common;

use common::{model_description, scratch, ssd, var, write_ssp};
use mcdcm_cosim::value::{ScalarType, Value};
use mcdcm_cosim::{CosimError, System};

fn plant_md() -> String {
    model_description(
        "Plant",
        &[
            var("scenario", "parameter", "String", None),
            var("tau", "input", "Real", None),
            var("x", "output", "Real", Some("")),
            var("fallen", "output", "Boolean", Some("")),
            var("mode", "output", "Integer", Some("")),
        ],
    )
}

fn controller_md() -> String {
    model_description(
        "Controller",
        &[
            var("x", "input", "Real", None),
            var("gain", "parameter", "Real", None),
            var("tau", "output", "Real", Some("1")),
            var("k", "input", "Integer", None),
        ],
    )
}

const PLANT: &[(&str, &str, &str)] = &[
    ("tau", "input", "Real"),
    ("x", "output", "Real"),
    ("scenario", "parameter", "String"),
];
const CONTROLLER: &[(&str, &str, &str)] = &[("x", "input", "Real"), ("tau", "output", "Real")];

fn good_ssd() -> String {
    let s = ssd(
        &[
            ("controller", "resources/C.fmu", CONTROLLER),
            ("plant", "resources/P.fmu", PLANT),
        ],
        &[
            ("plant", "x", "controller", "x"),
            ("controller", "tau", "plant", "tau"),
        ],
    );
    // Parameter values on the plant and the controller.
    s.replace(
        "      </ssd:Component>\n      <ssd:Component name=\"plant\"",
        "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"c\"><ssv:Parameters><ssv:Parameter name=\"gain\"><ssv:Real value=\"2.5\"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n      </ssd:Component>\n      <ssd:Component name=\"plant\"",
    )
    .replace(
        "<ssd:Connector name=\"scenario\" kind=\"parameter\"><ssc:String/></ssd:Connector>\n        </ssd:Connectors>",
        "<ssd:Connector name=\"scenario\" kind=\"parameter\"><ssc:String/></ssd:Connector>\n        </ssd:Connectors>\n        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters><ssv:Parameter name=\"scenario\"><ssv:String value=\"scenarios/a.yaml\"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>",
    )
}

fn fmus() -> Vec<(&'static str, String)> {
    vec![
        ("resources/C.fmu", controller_md()),
        ("resources/P.fmu", plant_md()),
    ]
}

fn load(name: &str, text: &str) -> (std::path::PathBuf, Result<System, CosimError>) {
    let dir = scratch(name);
    write_ssp(&dir, text, &fmus());
    let r = System::load(&dir);
    (dir, r)
}

#[test]
fn a_good_system_loads_with_connections_parameters_and_experiment() {
    let (dir, r) = load("good", &good_ssd());
    let system = r.expect("the good SSD loads");
    assert_eq!(system.name, "test");
    let names: Vec<&str> = system.units.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["controller", "plant"]);
    assert_eq!(system.stop, Some(2.5));
    assert_eq!(system.start, Some(0.0));
    assert_eq!(system.links.len(), 2);
    let l = system.links[0];
    assert_eq!(
        (
            system.signal_name(l.from, l.from_var),
            system.signal_name(l.to, l.to_var)
        ),
        ("plant.x".to_string(), "controller.x".to_string())
    );
    assert_eq!(l.ty, ScalarType::Real);
    let gain = &system.units[0].parameters;
    assert_eq!(gain.len(), 1);
    assert_eq!(gain[0].1, Value::Real(2.5));
    let scen = &system.units[1].parameters;
    assert_eq!(scen[0].1, Value::String("scenarios/a.yaml".to_string()));

    // --param overrides by the variable's type.
    let mut s2 = system.clone();
    s2.set_param("plant.scenario=scenarios/b.yaml").unwrap();
    s2.set_param("controller.gain=0.25").unwrap();
    assert_eq!(
        s2.units[1].parameters[0].1,
        Value::String("scenarios/b.yaml".into())
    );
    assert_eq!(s2.units[0].parameters[0].1, Value::Real(0.25));
    assert_eq!(s2.units[0].parameters.len(), 1, "replaced, not added");
    for (bad, says) in [
        ("controller.gain=fast", "is not a Real"),
        ("robot.gain=1", "no component `robot`"),
        ("controller.nope=1", "no variable `nope`"),
        ("controller.tau=1", "causality output"),
        ("gain=1", "COMPONENT.NAME=VALUE"),
    ] {
        let e = s2.clone().set_param(bad).unwrap_err().to_string();
        assert!(e.contains(says) && e.contains(bad), "{bad}: {e}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The error of loading `text`, with the SSD's path in it checked.
fn broken(name: &str, text: &str) -> (CosimError, String) {
    let (dir, r) = load(name, text);
    let e = r.expect_err("a broken SSD is an error");
    let msg = e.to_string();
    assert!(
        msg.contains(&format!("{}/SystemStructure.ssd", dir.display())),
        "the message names the SSD: {msg}"
    );
    let _ = std::fs::remove_dir_all(dir);
    (e, msg)
}

fn line_of(text: &str, needle: &str) -> u32 {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle") as u32
        + 1
}

#[test]
fn bad_xml_names_the_line() {
    let text = good_ssd().replace("<ssd:Connections>", "<ssd:Connections><oops>");
    let (e, msg) = broken("badxml", &text);
    let CosimError::Xml { pos, .. } = e else {
        panic!("{msg}")
    };
    assert!(pos.line >= line_of(&text, "<oops>"), "{msg}");
    assert!(msg.contains("bad XML"), "{msg}");
}

#[test]
fn a_connection_to_a_missing_connector_names_it_and_its_line() {
    let text = good_ssd().replace(
        "endElement=\"plant\" endConnector=\"tau\"",
        "endElement=\"plant\" endConnector=\"torque\"",
    );
    let (e, msg) = broken("missing", &text);
    let CosimError::MissingConnector { pos, .. } = &e else {
        panic!("{msg}")
    };
    assert_eq!(pos.line, line_of(&text, "endConnector=\"torque\""), "{msg}");
    assert!(msg.contains("no connector `plant.torque`"), "{msg}");
}

#[test]
fn a_connector_for_no_fmu_variable_is_an_error() {
    let text = good_ssd().replace(
        "<ssd:Connector name=\"x\" kind=\"input\"><ssc:Real/></ssd:Connector>",
        "<ssd:Connector name=\"x\" kind=\"input\"><ssc:Real/></ssd:Connector><ssd:Connector name=\"ghost\" kind=\"input\"><ssc:Real/></ssd:Connector>",
    );
    let (e, msg) = broken("ghost", &text);
    assert!(matches!(e, CosimError::MissingConnector { .. }), "{msg}");
    assert!(
        msg.contains("`controller.ghost`") && msg.contains("resources/C.fmu"),
        "{msg}"
    );
}

#[test]
fn a_connector_of_the_wrong_type_is_an_error() {
    let text = good_ssd().replace(
        "<ssd:Connector name=\"tau\" kind=\"output\"><ssc:Real/>",
        "<ssd:Connector name=\"tau\" kind=\"output\"><ssc:Integer/>",
    );
    let (e, msg) = broken("wrongtype", &text);
    let CosimError::TypeMismatch { pos, .. } = &e else {
        panic!("{msg}")
    };
    assert_eq!(pos.line, line_of(&text, "<ssc:Integer/>"), "{msg}");
    assert!(
        msg.contains("`controller.tau` is declared Integer but the FMU's variable is Real"),
        "{msg}"
    );
}

#[test]
fn a_real_to_integer_connection_is_an_error() {
    let text = good_ssd()
        .replace(
            "<ssd:Connector name=\"x\" kind=\"input\"><ssc:Real/></ssd:Connector>",
            "<ssd:Connector name=\"x\" kind=\"input\"><ssc:Real/></ssd:Connector><ssd:Connector name=\"k\" kind=\"input\"><ssc:Integer/></ssd:Connector>",
        )
        .replace(
            "    </ssd:Connections>",
            "      <ssd:Connection startElement=\"plant\" startConnector=\"x\" endElement=\"controller\" endConnector=\"k\"/>\n    </ssd:Connections>",
        );
    let (e, msg) = broken("realint", &text);
    assert!(matches!(e, CosimError::TypeMismatch { .. }), "{msg}");
    assert!(
        msg.contains("`plant.x` is Real but `controller.k` is Integer"),
        "{msg}"
    );
}

#[test]
fn a_connection_from_an_input_is_a_causality_error() {
    let text = good_ssd().replace(
        "startElement=\"plant\" startConnector=\"x\" endElement=\"controller\" endConnector=\"x\"",
        "startElement=\"controller\" startConnector=\"x\" endElement=\"plant\" endConnector=\"tau\"",
    );
    let (e, msg) = broken("frominput", &text);
    assert!(matches!(e, CosimError::CausalityMismatch { .. }), "{msg}");
    assert!(msg.contains("`controller.x` is input"), "{msg}");
    // A connector whose kind contradicts the FMU's causality.
    let text = good_ssd().replace(
        "<ssd:Connector name=\"x\" kind=\"output\"><ssc:Real/>",
        "<ssd:Connector name=\"x\" kind=\"input\"><ssc:Real/>",
    );
    let (e, msg) = broken("kind", &text);
    assert!(matches!(e, CosimError::CausalityMismatch { .. }), "{msg}");
    assert!(
        msg.contains("`plant.x` has kind input but the FMU's variable has causality output"),
        "{msg}"
    );
}

#[test]
fn an_unknown_component_is_named_with_the_known_ones() {
    let text = good_ssd().replace("startElement=\"plant\"", "startElement=\"robot\"");
    let (e, msg) = broken("unknown", &text);
    assert!(matches!(e, CosimError::UnknownComponent { .. }), "{msg}");
    assert!(
        msg.contains("`robot`") && msg.contains("controller, plant"),
        "{msg}"
    );
}

#[test]
fn a_parameter_of_the_wrong_type_or_an_input_fed_twice_is_an_error() {
    let text = good_ssd().replace("<ssv:Real value=\"2.5\"/>", "<ssv:String value=\"2.5\"/>");
    let (e, msg) = broken("paramtype", &text);
    assert!(matches!(e, CosimError::TypeMismatch { .. }), "{msg}");
    assert!(
        msg.contains("`controller.gain` is Real but the value is String"),
        "{msg}"
    );
    let text = good_ssd().replace("<ssv:Real value=\"2.5\"/>", "<ssv:Real value=\"fast\"/>");
    let (e, msg) = broken("paramvalue", &text);
    assert!(matches!(e, CosimError::Invalid { .. }), "{msg}");
    assert!(msg.contains("\"fast\""), "{msg}");
    let text = good_ssd().replace(
        "    </ssd:Connections>",
        "      <ssd:Connection startElement=\"plant\" startConnector=\"x\" endElement=\"plant\" endConnector=\"tau\"/>\n    </ssd:Connections>",
    );
    let (_, msg) = broken("twice", &text);
    assert!(
        msg.contains("input `plant.tau` already has a source"),
        "{msg}"
    );
}
