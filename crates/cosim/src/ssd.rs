//! The SystemStructureDescription (SSP 1.0 `SystemStructure.ssd`) as the master reads it: one
//! `ssd:System` with its `ssd:Component`s (FMUs, `source` inside the archive), their
//! `ssd:Connector`s (kind and optional type), the `ssd:Connection`s, the inline parameter
//! values of `ssd:ParameterBindings` (on a component, or on the system for its parameter
//! connectors) and the optional `ssd:DefaultExperiment`. Elements are matched by local name;
//! nested systems, signal dictionaries and external parameter files are refused by name.

use roxmltree::Node;

use crate::error::{CosimError, Pos, Result};
use crate::value::{ScalarType, Value};
use crate::xml;

/// A connector's kind (SSP `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `inout` (refused when connected).
    Inout,
}

impl Kind {
    fn parse(text: &str) -> Option<Kind> {
        Some(match text {
            "input" => Kind::Input,
            "output" => Kind::Output,
            "parameter" => Kind::Parameter,
            "calculatedParameter" => Kind::CalculatedParameter,
            "inout" => Kind::Inout,
            _ => return None,
        })
    }

    /// The SSP spelling.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Input => "input",
            Kind::Output => "output",
            Kind::Parameter => "parameter",
            Kind::CalculatedParameter => "calculatedParameter",
            Kind::Inout => "inout",
        }
    }
}

/// An `ssd:Connector`.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// Its name (for an FMU: the variable's name).
    pub name: String,
    /// Its kind.
    pub kind: Kind,
    /// Its type, when the connector declares one (`ssc:Real`, …).
    pub ty: Option<ScalarType>,
    /// Where it is.
    pub pos: Pos,
}

/// A parameter value from an inline `ssv:ParameterSet`.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The name (with the binding's `prefix` removed).
    pub name: String,
    /// The value.
    pub value: Value,
    /// Where it is.
    pub pos: Pos,
}

/// An `ssd:Component`.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Its name, unique in the system.
    pub name: String,
    /// The FMU's path inside the SSP (or relative to the unpacked directory).
    pub source: String,
    /// Its connectors.
    pub connectors: Vec<Connector>,
    /// Its parameter values.
    pub parameters: Vec<Parameter>,
    /// Where it is.
    pub pos: Pos,
}

/// An `ssd:Connection`; a missing element is the system itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    /// `startElement` (None: the system's connector).
    pub start_element: Option<String>,
    /// `startConnector`.
    pub start_connector: String,
    /// `endElement` (None: the system's connector).
    pub end_element: Option<String>,
    /// `endConnector`.
    pub end_connector: String,
    /// Where it is.
    pub pos: Pos,
}

/// The SSD's `ssd:DefaultExperiment`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    /// `startTime` (s).
    pub start: Option<f64>,
    /// `stopTime` (s).
    pub stop: Option<f64>,
}

/// A parsed SystemStructureDescription.
#[derive(Debug, Clone, PartialEq)]
pub struct Ssd {
    /// The file name used in messages.
    pub file: String,
    /// The system's name.
    pub name: String,
    /// The system's own connectors.
    pub connectors: Vec<Connector>,
    /// Values of the system's parameter connectors.
    pub parameters: Vec<Parameter>,
    /// The components, in document order.
    pub components: Vec<Component>,
    /// The connections, in document order.
    pub connections: Vec<Connection>,
    /// The default experiment, if any.
    pub experiment: Experiment,
}

impl Ssd {
    /// Parses the SSD text `text`, naming `file` in errors.
    pub fn parse(file: &str, text: &str) -> Result<Ssd> {
        let doc = xml::parse(file, text)?;
        let root = doc.root_element();
        if root.tag_name().name() != "SystemStructureDescription" {
            return Err(xml::invalid(
                file,
                root,
                "the root element must be ssd:SystemStructureDescription",
            ));
        }
        let systems: Vec<Node> = xml::children(root, "System").collect();
        let system = match systems.as_slice() {
            [s] => *s,
            [] => return Err(xml::invalid(file, root, "no ssd:System")),
            [_, s, ..] => return Err(xml::invalid(file, *s, "more than one ssd:System")),
        };
        let mut experiment = Experiment::default();
        if let Some(e) = xml::child(root, "DefaultExperiment") {
            experiment.start = xml::parsed(file, e, "startTime")?;
            experiment.stop = xml::parsed(file, e, "stopTime")?;
        }
        let mut ssd = Ssd {
            file: file.to_string(),
            name: xml::required(file, system, "name")?.to_string(),
            connectors: connectors(file, system)?,
            parameters: bindings(file, system)?,
            components: Vec::new(),
            connections: Vec::new(),
            experiment,
        };
        if let Some(elements) = xml::child(system, "Elements") {
            for e in elements.children().filter(|n| n.is_element()) {
                match e.tag_name().name() {
                    "Component" => ssd.components.push(component(file, e)?),
                    other => {
                        return Err(CosimError::Unsupported {
                            file: file.to_string(),
                            pos: xml::pos(e),
                            message: format!(
                                "<{other}> in ssd:Elements (only ssd:Component, flat systems)"
                            ),
                        });
                    }
                }
            }
        }
        for (i, c) in ssd.components.iter().enumerate() {
            if let Some(first) = ssd.components[..i].iter().find(|d| d.name == c.name) {
                return Err(CosimError::Invalid {
                    file: file.to_string(),
                    pos: c.pos,
                    element: "Component".to_string(),
                    message: format!(
                        "a second component named `{}` (the first at {})",
                        c.name, first.pos
                    ),
                });
            }
        }
        if let Some(cs) = xml::child(system, "Connections") {
            for c in xml::children(cs, "Connection") {
                ssd.connections.push(Connection {
                    start_element: c.attribute("startElement").map(str::to_string),
                    start_connector: xml::required(file, c, "startConnector")?.to_string(),
                    end_element: c.attribute("endElement").map(str::to_string),
                    end_connector: xml::required(file, c, "endConnector")?.to_string(),
                    pos: xml::pos(c),
                });
            }
        }
        if let Some(s) = xml::child(system, "SignalDictionaries") {
            return Err(CosimError::Unsupported {
                file: file.to_string(),
                pos: xml::pos(s),
                message: "signal dictionaries".to_string(),
            });
        }
        Ok(ssd)
    }

    /// The component named `name`, with its index.
    pub fn component(&self, name: &str) -> Option<(usize, &Component)> {
        self.components
            .iter()
            .enumerate()
            .find(|(_, c)| c.name == name)
    }
}

fn connectors(file: &str, owner: Node) -> Result<Vec<Connector>> {
    let mut out: Vec<Connector> = Vec::new();
    let Some(list) = xml::child(owner, "Connectors") else {
        return Ok(out);
    };
    for c in xml::children(list, "Connector") {
        let name = xml::required(file, c, "name")?.to_string();
        let kind_text = xml::required(file, c, "kind")?;
        let kind = Kind::parse(kind_text).ok_or_else(|| {
            xml::invalid(
                file,
                c,
                format!(
                    "kind = \"{kind_text}\" is not one of input, output, parameter, calculatedParameter, inout"
                ),
            )
        })?;
        let mut ty = None;
        for t in c.children().filter(|n| n.is_element()) {
            let local = t.tag_name().name();
            if let Some(s) = ScalarType::from_element(local) {
                ty = Some(s);
            } else if !matches!(local, "Annotations" | "ConnectorGeometry" | "Binary") {
                return Err(xml::invalid(
                    file,
                    t,
                    format!("unknown type element <{local}> in connector `{name}`"),
                ));
            }
        }
        if let Some(d) = out.iter().find(|d| d.name == name) {
            return Err(xml::invalid(
                file,
                c,
                format!("a second connector named `{name}` (the first at {})", d.pos),
            ));
        }
        out.push(Connector {
            name,
            kind,
            ty,
            pos: xml::pos(c),
        });
    }
    Ok(out)
}

fn component(file: &str, c: Node) -> Result<Component> {
    match c.attribute("type") {
        None | Some("application/x-fmu-sharedlibrary") => {}
        Some(t) => {
            return Err(CosimError::Unsupported {
                file: file.to_string(),
                pos: xml::pos(c),
                message: format!("component type \"{t}\" (only application/x-fmu-sharedlibrary)"),
            });
        }
    }
    Ok(Component {
        name: xml::required(file, c, "name")?.to_string(),
        source: xml::required(file, c, "source")?.to_string(),
        connectors: connectors(file, c)?,
        parameters: bindings(file, c)?,
        pos: xml::pos(c),
    })
}

/// The inline parameter values of `owner`'s `ssd:ParameterBindings`.
fn bindings(file: &str, owner: Node) -> Result<Vec<Parameter>> {
    let mut out = Vec::new();
    let Some(list) = xml::child(owner, "ParameterBindings") else {
        return Ok(out);
    };
    for b in xml::children(list, "ParameterBinding") {
        if let Some(src) = b.attribute("source") {
            return Err(CosimError::Unsupported {
                file: file.to_string(),
                pos: xml::pos(b),
                message: format!(
                    "parameter values from a file (source = \"{src}\"): give them inline"
                ),
            });
        }
        let prefix = b.attribute("prefix").unwrap_or("");
        let values = xml::child(b, "ParameterValues")
            .ok_or_else(|| xml::invalid(file, b, "no ssd:ParameterValues"))?;
        let set = xml::child(values, "ParameterSet")
            .ok_or_else(|| xml::invalid(file, values, "no inline ssv:ParameterSet"))?;
        let Some(params) = xml::child(set, "Parameters") else {
            continue;
        };
        for p in xml::children(params, "Parameter") {
            let full = xml::required(file, p, "name")?;
            let name = full.strip_prefix(prefix).unwrap_or(full).to_string();
            let v = p
                .children()
                .find(|n| n.is_element() && ScalarType::from_element(n.tag_name().name()).is_some())
                .ok_or_else(|| {
                    xml::invalid(
                        file,
                        p,
                        format!("parameter `{full}` has no ssv:Real/Integer/Boolean/String value"),
                    )
                })?;
            let value = match ScalarType::from_element(v.tag_name().name()) {
                Some(ScalarType::Real) => Value::Real(
                    xml::parsed::<f64>(file, v, "value")?
                        .ok_or_else(|| xml::invalid(file, v, "missing attribute `value`"))?,
                ),
                Some(ScalarType::Integer) => Value::Integer(
                    xml::parsed::<i32>(file, v, "value")?
                        .ok_or_else(|| xml::invalid(file, v, "missing attribute `value`"))?,
                ),
                Some(ScalarType::Boolean) => Value::Boolean(
                    xml::boolean(file, v, "value")?
                        .ok_or_else(|| xml::invalid(file, v, "missing attribute `value`"))?,
                ),
                Some(ScalarType::String) => {
                    Value::String(xml::required(file, v, "value")?.to_string())
                }
                _ => {
                    return Err(CosimError::Unsupported {
                        file: file.to_string(),
                        pos: xml::pos(v),
                        message: format!(
                            "an ssv:Enumeration value for `{full}` (give the item's ssv:Integer value)"
                        ),
                    });
                }
            };
            out.push(Parameter {
                name,
                value,
                pos: xml::pos(p),
            });
        }
    }
    Ok(out)
}
