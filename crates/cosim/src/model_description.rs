//! What the master needs of an FMU's `modelDescription.xml` (FMI 2.0): the co-simulation
//! interface, the variables (name, value reference, causality, type, index) and the output
//! dependencies of `ModelStructure/Outputs`, read with roxmltree. The master reads the
//! dependencies itself because an absent `dependencies` attribute ("depends on every input")
//! and an empty one ("depends on none") must stay apart.

use roxmltree::Node;

use crate::error::{CosimError, Result};
use crate::value::ScalarType;
use crate::xml;

/// A variable's causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local`.
    Local,
    /// `independent`.
    Independent,
}

impl Causality {
    fn parse(text: &str) -> Option<Causality> {
        Some(match text {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            _ => return None,
        })
    }

    /// The FMI spelling.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// One `ScalarVariable`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub vr: u32,
    /// Its causality.
    pub causality: Causality,
    /// Its type.
    pub ty: ScalarType,
    /// For an output: the indices (1-based, into the variables) of the inputs it depends on
    /// directly at a communication point; `None`: on every input (no `dependencies`).
    pub dependencies: Option<Vec<usize>>,
}

/// The parsed model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `modelName`.
    pub model_name: String,
    /// The variables in document order (index i + 1 is the FMI index).
    pub variables: Vec<Variable>,
    /// `DefaultExperiment stepSize` (s), if given.
    pub step_size: Option<f64>,
    /// `DefaultExperiment stopTime` (s), if given.
    pub stop_time: Option<f64>,
}

impl ModelDescription {
    /// Parses `text`, naming `file` in errors.
    pub fn parse(file: &str, text: &str) -> Result<ModelDescription> {
        let doc = xml::parse(file, text)?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(xml::invalid(
                file,
                root,
                "the root must be fmiModelDescription",
            ));
        }
        let version = xml::required(file, root, "fmiVersion")?;
        if version != "2.0" {
            return Err(CosimError::Unsupported {
                file: file.to_string(),
                pos: xml::pos(root),
                message: format!("fmiVersion = \"{version}\" (this master imports FMI 2.0)"),
            });
        }
        if xml::child(root, "CoSimulation").is_none() {
            return Err(CosimError::Unsupported {
                file: file.to_string(),
                pos: xml::pos(root),
                message: "an FMU without a CoSimulation interface".to_string(),
            });
        }
        let vars = xml::child(root, "ModelVariables")
            .ok_or_else(|| xml::invalid(file, root, "no ModelVariables"))?;
        let mut variables = Vec::new();
        for v in xml::children(vars, "ScalarVariable") {
            variables.push(variable(file, v)?);
        }
        let outputs = xml::child(root, "ModelStructure").and_then(|m| xml::child(m, "Outputs"));
        if let Some(outputs) = outputs {
            for u in xml::children(outputs, "Unknown") {
                let index: usize = xml::parsed(file, u, "index")?
                    .ok_or_else(|| xml::invalid(file, u, "missing attribute `index`"))?;
                if index == 0 || index > variables.len() {
                    return Err(xml::invalid(
                        file,
                        u,
                        format!("index {index} is not a variable (1..{})", variables.len()),
                    ));
                }
                let deps = match u.attribute("dependencies") {
                    None => None,
                    Some(list) => {
                        let mut d = Vec::new();
                        for w in list.split_whitespace() {
                            let i: usize = w.parse().map_err(|_| {
                                xml::invalid(file, u, format!("dependency \"{w}\" is not an index"))
                            })?;
                            if i == 0 || i > variables.len() {
                                return Err(xml::invalid(
                                    file,
                                    u,
                                    format!("dependency {i} is not a variable"),
                                ));
                            }
                            d.push(i);
                        }
                        Some(d)
                    }
                };
                variables[index - 1].dependencies = deps;
            }
        }
        let experiment = xml::child(root, "DefaultExperiment");
        let (step_size, stop_time) = match experiment {
            Some(e) => (
                xml::parsed(file, e, "stepSize")?,
                xml::parsed(file, e, "stopTime")?,
            ),
            None => (None, None),
        };
        Ok(ModelDescription {
            model_name: xml::required(file, root, "modelName")?.to_string(),
            variables,
            step_size,
            stop_time,
        })
    }

    /// The variable named `name`, with its index into [`ModelDescription::variables`].
    pub fn variable(&self, name: &str) -> Option<(usize, &Variable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
    }

    /// Whether output `i` (0-based) depends directly on input `j` (0-based).
    pub fn depends_on(&self, output: usize, input: usize) -> bool {
        match &self.variables[output].dependencies {
            None => true,
            Some(d) => d.contains(&(input + 1)),
        }
    }
}

fn variable(file: &str, v: Node) -> Result<Variable> {
    let name = xml::required(file, v, "name")?.to_string();
    let vr: u32 = xml::parsed(file, v, "valueReference")?
        .ok_or_else(|| xml::invalid(file, v, "missing attribute `valueReference`"))?;
    let causality = match v.attribute("causality") {
        None => Causality::Local,
        Some(c) => Causality::parse(c)
            .ok_or_else(|| xml::invalid(file, v, format!("`{name}`: unknown causality \"{c}\"")))?,
    };
    let ty = v
        .children()
        .filter(|n| n.is_element())
        .find_map(|n| ScalarType::from_element(n.tag_name().name()))
        .ok_or_else(|| xml::invalid(file, v, format!("`{name}` has no type element")))?;
    Ok(Variable {
        name,
        vr,
        causality,
        ty,
        dependencies: None,
    })
}
