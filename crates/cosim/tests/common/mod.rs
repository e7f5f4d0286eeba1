//! Synthetic systems for the master's tests: SSDs written as text, FMUs that are zip archives
//! holding only a modelDescription.xml (enough for loading, checking and ordering; they
//! cannot be instantiated).

#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};

/// A variable of a synthetic FMU: name, causality, type element, and for an output its
/// `dependencies` attribute (None: absent).
pub struct Var<'a> {
    pub name: &'a str,
    pub causality: &'a str,
    pub ty: &'a str,
    pub deps: Option<&'a str>,
}

pub fn var<'a>(name: &'a str, causality: &'a str, ty: &'a str, deps: Option<&'a str>) -> Var<'a> {
    Var {
        name,
        causality,
        ty,
        deps,
    }
}

/// A modelDescription.xml with these variables (value references 1, 2, …).
pub fn model_description(name: &str, vars: &[Var]) -> String {
    let mut x = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{name}\" guid=\"{{0}}\">\n  <CoSimulation modelIdentifier=\"{name}\"/>\n  <DefaultExperiment stepSize=\"0.001\"/>\n  <ModelVariables>\n"
    );
    for (i, v) in vars.iter().enumerate() {
        let start = if v.causality == "input" || v.causality == "parameter" {
            match v.ty {
                "String" => " start=\"\"",
                "Boolean" => " start=\"false\"",
                _ => " start=\"0\"",
            }
        } else {
            ""
        };
        let variability = if v.causality == "parameter" {
            " variability=\"fixed\""
        } else {
            ""
        };
        x.push_str(&format!(
            "    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\"{variability}><{}{start}/></ScalarVariable>\n",
            v.name,
            i + 1,
            v.causality,
            v.ty
        ));
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for (i, v) in vars.iter().enumerate() {
        if v.causality == "output" {
            match v.deps {
                Some(d) => x.push_str(&format!(
                    "      <Unknown index=\"{}\" dependencies=\"{d}\"/>\n",
                    i + 1
                )),
                None => x.push_str(&format!("      <Unknown index=\"{}\"/>\n", i + 1)),
            }
        }
    }
    x.push_str("    </Outputs>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// Connectors of a component: (name, kind, type element).
pub type Connectors<'a> = &'a [(&'a str, &'a str, &'a str)];

/// A component of a test SSD: (name, source, connectors).
pub type ComponentSpec<'a> = (&'a str, &'a str, Connectors<'a>);

/// A fresh directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcdcm-cosim-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes an unpacked SSP into `dir`: the SSD and, for each (source, modelDescription), a
/// zip at `dir/source`.
pub fn write_ssp(dir: &Path, ssd: &str, fmus: &[(&str, String)]) {
    std::fs::write(dir.join("SystemStructure.ssd"), ssd).unwrap();
    for (source, md) in fmus {
        let path = dir.join(source);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        z.start_file(
            "modelDescription.xml",
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        z.write_all(md.as_bytes()).unwrap();
        z.finish().unwrap();
    }
}

/// An SSD: components (name, source, connectors as (name, kind, type)), connections
/// (startElement, startConnector, endElement, endConnector), extra XML inside the system.
pub fn ssd(components: &[ComponentSpec], connections: &[(&str, &str, &str, &str)]) -> String {
    let mut x = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"test\">\n  <ssd:System name=\"test\">\n    <ssd:Elements>\n",
    );
    for (name, source, connectors) in components {
        x.push_str(&format!(
            "      <ssd:Component name=\"{name}\" source=\"{source}\" type=\"application/x-fmu-sharedlibrary\">\n        <ssd:Connectors>\n"
        ));
        for (c, kind, ty) in connectors.iter() {
            x.push_str(&format!(
                "          <ssd:Connector name=\"{c}\" kind=\"{kind}\"><ssc:{ty}/></ssd:Connector>\n"
            ));
        }
        x.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (a, b, c, d) in connections {
        x.push_str(&format!(
            "      <ssd:Connection startElement=\"{a}\" startConnector=\"{b}\" endElement=\"{c}\" endConnector=\"{d}\"/>\n"
        ));
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"2.5\"/>\n</ssd:SystemStructureDescription>\n");
    x
}
