//! Pieces of modelDescription.xml every model writes the same way: escaping, the GUID of an
//! interface, the header and CoSimulation element, the UnitDefinitions and LogCategories
//! elements, the DefaultExperiment, the ModelVariables of a variable table and the
//! ModelStructure.

use std::fmt::Write as _;

use crate::variable::Var;

/// The suggested experiment of the DefaultExperiment element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time (s).
    pub start_time: f64,
    /// Stop time (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step_size: f64,
}

/// `s` with the five XML special characters escaped (`'` needs none inside "…").
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The 128-bit FNV-1a hash of `bytes` (see the crate docs).
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

/// The GUID of the interface described by `document` (the modelDescription written with an
/// empty GUID and no DefaultExperiment), as `{8-4-4-4-12}` hex digits.
pub fn guid_of(document: &str) -> String {
    let hex = format!("{:032x}", fnv1a_128(document.as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Appends `<UnitDefinitions>`: each unit with its SI base-unit exponents (kg, m, s, rad).
pub fn unit_definitions(x: &mut String, units: &[(&str, [i32; 4])]) {
    x.push_str("  <UnitDefinitions>\n");
    for (name, [kg, m, s, rad]) in units {
        let mut attrs = String::new();
        for (sym, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if *e != 0 {
                let _ = write!(attrs, r#" {sym}="{e}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{name}"><BaseUnit{attrs}/></Unit>"#);
    }
    x.push_str("  </UnitDefinitions>\n");
}

/// Appends `<LogCategories>` of a category table (name, description).
pub fn log_categories(x: &mut String, table: &[(&str, &str)]) {
    x.push_str("  <LogCategories>\n");
    for (name, d) in table {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            esc(d)
        );
    }
    x.push_str("  </LogCategories>\n");
}

/// Appends `<DefaultExperiment>` when there is one (times written with `{:?}`, so they read
/// back bit for bit).
pub fn default_experiment(x: &mut String, experiment: Option<&DefaultExperiment>) {
    if let Some(e) = experiment {
        let _ = writeln!(
            x,
            r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" stepSize="{:?}"/>"#,
            e.start_time, e.stop_time, e.step_size
        );
    }
}

/// The space-separated 1-based indices of a ModelStructure `dependencies` attribute.
pub fn join_indices(ix: &[usize]) -> String {
    ix.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The opening of a co-simulation modelDescription.xml: the XML declaration, the
/// `fmiModelDescription` element (structured names, no event indicators) and the
/// `CoSimulation` element of the capabilities every model of the project has (variable step
/// size, FMU states got, set and serialized, no interpolation, no directional derivatives).
/// `generation_tool` is the tool's name and version.
pub fn header(
    x: &mut String,
    model_identifier: &str,
    guid: &str,
    description: &str,
    generation_tool: &str,
) {
    header_with(
        x,
        model_identifier,
        guid,
        description,
        generation_tool,
        true,
    );
}

/// [`header`] for a model that gets and sets FMU states but serializes them only when
/// `can_serialize` (the `canSerializeFMUstate` flag).
pub fn header_with(
    x: &mut String,
    model_identifier: &str,
    guid: &str,
    description: &str,
    generation_tool: &str,
    can_serialize: bool,
) {
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{model_identifier}" guid="{guid}" description="{}" generationTool="{generation_tool}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(description)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{model_identifier}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="{can_serialize}" providesDirectionalDerivative="false"/>"#
    );
}

/// The ModelVariables element of a variable table, each variable after a comment with its
/// ModelStructure index; `declared_type` names the declaredType of a variable that has one.
pub fn model_variables<S, D>(
    x: &mut String,
    table: &[Var<S, D>],
    declared_type: impl Fn(&Var<S, D>) -> Option<&'static str>,
) {
    x.push_str("  <ModelVariables>\n");
    for v in table {
        let _ = writeln!(
            x,
            r#"    <!-- index {} -->
    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{}>"#,
            v.index(),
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
        if let Some(t) = declared_type(v) {
            let _ = write!(attrs, r#" declaredType="{t}""#);
        }
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{u}""#);
        }
        if let Some(m) = v.min {
            let _ = write!(attrs, r#" min="{m:?}""#);
        }
        if let Some(m) = v.max {
            let _ = write!(attrs, r#" max="{m:?}""#);
        }
        if let Some(s) = &v.start {
            let _ = write!(attrs, r#" start="{}""#, esc(s));
        }
        let _ = writeln!(x, "      <{}{attrs}/>\n    </ScalarVariable>", v.ty.name());
    }
    x.push_str("  </ModelVariables>\n");
}

/// The ModelStructure element and the document's end: `outputs` and `initial_unknowns` as
/// (index, dependencies) pairs, the dependencies written as they are (space-separated
/// indices, empty for none).
pub fn model_structure(
    x: &mut String,
    outputs: &[(usize, String)],
    initial_unknowns: &[(usize, String)],
) {
    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    for (i, deps) in outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (i, deps) in initial_unknowns {
        let _ = writeln!(x, r#"      <Unknown index="{i}" dependencies="{deps}"/>"#);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_and_guid_and_escaping() {
        // FNV-1a 128 of the empty input is its offset basis.
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_ne!(fnv1a_128(b"a"), fnv1a_128(b"b"));
        let g = guid_of("x");
        assert_eq!(g.len(), 38);
        assert_ne!(g, guid_of("y"));
        assert_eq!(esc(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
