//! A system checked against its FMUs: every connector names a variable of its FMU with the
//! matching causality and type, every connection runs from an output to an input of the same
//! type (or from a system parameter to a component parameter), every input has at most one
//! source, parameter values fit their variables. Reads each FMU's `modelDescription.xml` only;
//! nothing is instantiated, so this is all the checking a broken SSP gets before anything runs.

use std::path::Path;

use crate::archive::{FmuFile, Ssp};
use crate::error::{CosimError, Pos, Result};
use crate::model_description::{Causality, ModelDescription};
use crate::ssd::{Kind, Ssd};
use crate::value::{ScalarType, Value};

/// One component: its FMU and model description, and the parameter values to apply.
#[derive(Debug, Clone)]
pub struct Unit {
    /// The component's name (also the FMU instance name).
    pub name: String,
    /// The FMU's path inside the SSP.
    pub source: String,
    /// The FMU.
    pub fmu: FmuFile,
    /// Its model description.
    pub md: ModelDescription,
    /// Parameter values: variable index, value, where it came from (for messages).
    pub parameters: Vec<(usize, Value, String)>,
}

/// A connection between two components: output `from_var` of `from` to input `to_var` of
/// `to` (indices into [`System::units`] and their variables).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    /// Source component.
    pub from: usize,
    /// Source output variable.
    pub from_var: usize,
    /// Destination component.
    pub to: usize,
    /// Destination input variable.
    pub to_var: usize,
    /// The type both ends share.
    pub ty: ScalarType,
}

/// A checked system, ready to instantiate.
#[derive(Debug, Clone)]
pub struct System {
    /// The SSD's file name, for messages.
    pub file: String,
    /// The system's name.
    pub name: String,
    /// The components in document order.
    pub units: Vec<Unit>,
    /// The component-to-component connections in document order.
    pub links: Vec<Link>,
    /// `DefaultExperiment startTime` (s), if any.
    pub start: Option<f64>,
    /// `DefaultExperiment stopTime` (s), if any.
    pub stop: Option<f64>,
}

fn causality_of(kind: Kind) -> Option<Causality> {
    match kind {
        Kind::Input => Some(Causality::Input),
        Kind::Output => Some(Causality::Output),
        Kind::Parameter => Some(Causality::Parameter),
        Kind::CalculatedParameter => Some(Causality::CalculatedParameter),
        Kind::Inout => None,
    }
}

/// Whether a connector declared as `declared` may stand for a variable of type `var`: the
/// same type, or `ssc:Integer` for an Enumeration (set by its value, an fmi2Integer).
fn types_agree(declared: ScalarType, var: ScalarType) -> bool {
    declared == var || (declared == ScalarType::Integer && var == ScalarType::Enumeration)
}

impl System {
    /// Reads and checks the SSP (zip or unpacked directory) at `path`.
    pub fn load(path: &Path) -> Result<System> {
        let mut ssp = Ssp::open(path)?;
        let file = ssp.display("SystemStructure.ssd");
        let ssd = Ssd::parse(&file, &ssp.ssd_text()?)?;
        let mut units = Vec::new();
        for c in &ssd.components {
            let fmu = ssp.fmu(&c.source)?;
            let md_file = format!("{}/modelDescription.xml", ssp.display(&c.source));
            let md = ModelDescription::parse(&md_file, &fmu.model_description(&md_file)?)?;
            units.push(Unit {
                name: c.name.clone(),
                source: c.source.clone(),
                fmu,
                md,
                parameters: Vec::new(),
            });
        }
        Self::check(ssd, units)
    }

    /// Checks the parsed `ssd` against the model descriptions of `units` (one per component,
    /// in order) and resolves connections and parameter values.
    pub fn check(ssd: Ssd, mut units: Vec<Unit>) -> Result<System> {
        let file = ssd.file.clone();
        // Every declared connector against its FMU variable.
        for (ci, c) in ssd.components.iter().enumerate() {
            let md = &units[ci].md;
            for k in &c.connectors {
                let Some((_, v)) = md.variable(&k.name) else {
                    return Err(CosimError::MissingConnector {
                        file: file.clone(),
                        pos: k.pos,
                        what: "no variable in the FMU for connector",
                        component: c.name.clone(),
                        connector: k.name.clone(),
                        detail: format!(" ({} declares no such variable)", c.source),
                    });
                };
                if causality_of(k.kind) != Some(v.causality) {
                    return Err(CosimError::CausalityMismatch {
                        file: file.clone(),
                        pos: k.pos,
                        message: format!(
                            "connector `{}.{}` has kind {} but the FMU's variable has causality {}",
                            c.name,
                            k.name,
                            k.kind.name(),
                            v.causality.name()
                        ),
                    });
                }
                if let Some(t) = k.ty.filter(|t| !types_agree(*t, v.ty)) {
                    return Err(CosimError::TypeMismatch {
                        file: file.clone(),
                        pos: k.pos,
                        message: format!(
                            "connector `{}.{}` is declared {} but the FMU's variable is {}",
                            c.name,
                            k.name,
                            t.name(),
                            v.ty.name()
                        ),
                    });
                }
            }
        }
        let known = || {
            ssd.components
                .iter()
                .map(|c| c.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        // A connection end: Ok(None) is the system itself.
        let end = |element: &Option<String>,
                   connector: &str,
                   pos: Pos|
         -> Result<Option<(usize, usize, Kind)>> {
            let Some(e) = element else {
                return match ssd.connectors.iter().find(|k| k.name == connector) {
                    Some(_) => Ok(None),
                    None => Err(CosimError::MissingConnector {
                        file: file.clone(),
                        pos,
                        what: "no connector",
                        component: ssd.name.clone(),
                        connector: connector.to_string(),
                        detail: " (the system's own connectors)".to_string(),
                    }),
                };
            };
            let (ci, c) = ssd
                .component(e)
                .ok_or_else(|| CosimError::UnknownComponent {
                    file: file.clone(),
                    pos,
                    component: e.clone(),
                    known: known(),
                })?;
            let k = c
                .connectors
                .iter()
                .find(|k| k.name == connector)
                .ok_or_else(|| CosimError::MissingConnector {
                    file: file.clone(),
                    pos,
                    what: "no connector",
                    component: e.clone(),
                    connector: connector.to_string(),
                    detail: format!(" (declared at {} has no such ssd:Connector)", c.pos),
                })?;
            let (vi, _) = units[ci].md.variable(connector).expect("checked above");
            Ok(Some((ci, vi, k.kind)))
        };
        let mut links: Vec<Link> = Vec::new();
        let mut fed: Vec<(usize, usize, Pos)> = Vec::new();
        let mut system_params: Vec<(usize, usize, &str, Pos)> = Vec::new();
        for conn in &ssd.connections {
            let a = end(&conn.start_element, &conn.start_connector, conn.pos)?;
            let b = end(&conn.end_element, &conn.end_connector, conn.pos)?;
            let describe = |el: &Option<String>, k: &str| match el {
                Some(e) => format!("{e}.{k}"),
                None => format!("{}.{k} (system)", ssd.name),
            };
            let from = describe(&conn.start_element, &conn.start_connector);
            let to = describe(&conn.end_element, &conn.end_connector);
            match (a, b) {
                (Some((fc, fv, fk)), Some((tc, tv, tk))) => {
                    if fk != Kind::Output || tk != Kind::Input {
                        return Err(CosimError::CausalityMismatch {
                            file: file.clone(),
                            pos: conn.pos,
                            message: format!(
                                "a connection runs from an output to an input; `{from}` is {} and `{to}` is {}",
                                fk.name(),
                                tk.name()
                            ),
                        });
                    }
                    let (ft, tt) = (units[fc].md.variables[fv].ty, units[tc].md.variables[tv].ty);
                    if ft != tt {
                        return Err(CosimError::TypeMismatch {
                            file: file.clone(),
                            pos: conn.pos,
                            message: format!(
                                "`{from}` is {} but `{to}` is {}",
                                ft.name(),
                                tt.name()
                            ),
                        });
                    }
                    if ft == ScalarType::String {
                        return Err(CosimError::Unsupported {
                            file: file.clone(),
                            pos: conn.pos,
                            message: format!("String connection `{from}` -> `{to}`"),
                        });
                    }
                    if let Some((_, _, first)) = fed.iter().find(|(c, v, _)| (*c, *v) == (tc, tv)) {
                        return Err(CosimError::Invalid {
                            file: file.clone(),
                            pos: conn.pos,
                            element: "Connection".to_string(),
                            message: format!(
                                "input `{to}` already has a source (the connection at {first})"
                            ),
                        });
                    }
                    fed.push((tc, tv, conn.pos));
                    links.push(Link {
                        from: fc,
                        from_var: fv,
                        to: tc,
                        to_var: tv,
                        ty: ft,
                    });
                }
                (None, Some((tc, tv, tk))) => {
                    let sys = ssd
                        .connectors
                        .iter()
                        .find(|k| k.name == conn.start_connector)
                        .expect("resolved");
                    if sys.kind != Kind::Parameter || tk != Kind::Parameter {
                        return Err(CosimError::Unsupported {
                            file: file.clone(),
                            pos: conn.pos,
                            message: format!(
                                "a connection from the system's {} connector `{from}` to {} `{to}` (only system parameters to component parameters)",
                                sys.kind.name(),
                                tk.name()
                            ),
                        });
                    }
                    system_params.push((tc, tv, &conn.start_connector, conn.pos));
                }
                (_, None) => {
                    return Err(CosimError::Unsupported {
                        file: file.clone(),
                        pos: conn.pos,
                        message: format!(
                            "a connection to the system's own connector `{to}` (a top-level system has nothing to feed)"
                        ),
                    });
                }
            }
        }
        // Parameter values: the system's (through connections), then each component's own.
        for (tc, tv, name, pos) in system_params {
            if let Some(p) = ssd.parameters.iter().find(|p| p.name == name) {
                push_parameter(&mut units[tc], tv, p.value.clone(), "SSD".to_string()).map_err(
                    |message| CosimError::TypeMismatch {
                        file: file.clone(),
                        pos: p.pos,
                        message: format!(
                            "system parameter `{name}` (connected at {pos}): {message}"
                        ),
                    },
                )?;
            }
        }
        for (ci, c) in ssd.components.iter().enumerate() {
            for p in &c.parameters {
                let Some((vi, _)) = units[ci].md.variable(&p.name) else {
                    return Err(CosimError::MissingConnector {
                        file: file.clone(),
                        pos: p.pos,
                        what: "no variable in the FMU for parameter",
                        component: c.name.clone(),
                        connector: p.name.clone(),
                        detail: format!(" ({})", c.source),
                    });
                };
                push_parameter(&mut units[ci], vi, p.value.clone(), "SSD".to_string()).map_err(
                    |message| CosimError::TypeMismatch {
                        file: file.clone(),
                        pos: p.pos,
                        message,
                    },
                )?;
            }
        }
        Ok(System {
            file,
            name: ssd.name,
            units,
            links,
            start: ssd.experiment.start,
            stop: ssd.experiment.stop,
        })
    }

    /// Overrides (or adds) the value of `component.variable` with `text`, parsed by the
    /// variable's type (`--param`).
    pub fn set_param(&mut self, assignment: &str) -> Result<()> {
        let bad = |m: String| CosimError::BadOption(format!("--param {assignment}: {m}"));
        let (target, text) = assignment
            .split_once('=')
            .ok_or_else(|| bad("expected COMPONENT.NAME=VALUE".to_string()))?;
        let (comp, name) = target
            .split_once('.')
            .ok_or_else(|| bad("expected COMPONENT.NAME=VALUE".to_string()))?;
        let names = || {
            self.units
                .iter()
                .map(|u| u.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let ui = self
            .units
            .iter()
            .position(|u| u.name == comp)
            .ok_or_else(|| {
                bad(format!(
                    "no component `{comp}` (the system has: {})",
                    names()
                ))
            })?;
        let unit = &mut self.units[ui];
        let (vi, v) = unit.md.variable(name).ok_or_else(|| {
            bad(format!(
                "`{comp}` ({}) has no variable `{name}`",
                unit.source
            ))
        })?;
        let value = Value::parse(v.ty, text).map_err(|m| bad(format!("`{name}`: {m}")))?;
        unit.parameters.retain(|(i, _, _)| *i != vi);
        push_parameter(unit, vi, value, "--param".to_string()).map_err(bad)
    }

    /// The index of component `name`.
    pub fn unit(&self, name: &str) -> Option<usize> {
        self.units.iter().position(|u| u.name == name)
    }

    /// `component.variable` of variable `var` of unit `unit`.
    pub fn signal_name(&self, unit: usize, var: usize) -> String {
        format!(
            "{}.{}",
            self.units[unit].name, self.units[unit].md.variables[var].name
        )
    }
}

/// Adds a value for variable `vi` of `unit` (replacing an earlier one), checking that the
/// variable takes a value (parameter or input) of this type; `origin` is kept for messages.
fn push_parameter(
    unit: &mut Unit,
    vi: usize,
    value: Value,
    origin: String,
) -> std::result::Result<(), String> {
    let v = &unit.md.variables[vi];
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        return Err(format!(
            "`{}.{}` has causality {} and takes no value",
            unit.name,
            v.name,
            v.causality.name()
        ));
    }
    if !value.fits(v.ty) {
        return Err(format!(
            "`{}.{}` is {} but the value is {}",
            unit.name,
            v.name,
            v.ty.name(),
            value.type_name()
        ));
    }
    unit.parameters.retain(|(i, _, _)| *i != vi);
    unit.parameters.push((vi, value, origin));
    Ok(())
}
