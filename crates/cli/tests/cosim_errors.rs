//! `mcdcm cosim` on broken systems: a missing connector, a wrong type, bad XML, an FMU that
//! cannot be instantiated, a bad `--param` — each exits 1 with a message naming the file and
//! line or the component, and writes nothing (the output folder is not even created).

mod common;

use std::io::Write;
use std::path::Path;

use common::{mcdcm, scratch};

fn md(name: &str, vars: &[(&str, &str, &str)]) -> String {
    let mut x = format!(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{name}\" guid=\"g\">\n  <CoSimulation modelIdentifier=\"{name}\"/>\n  <ModelVariables>\n"
    );
    for (i, (n, c, t)) in vars.iter().enumerate() {
        let start = if *c == "input" || *c == "parameter" {
            " start=\"0\""
        } else {
            ""
        };
        x.push_str(&format!(
            "    <ScalarVariable name=\"{n}\" valueReference=\"{i}\" causality=\"{c}\"><{t}{start}/></ScalarVariable>\n"
        ));
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure><Outputs>\n");
    for (i, (_, c, _)) in vars.iter().enumerate() {
        if *c == "output" {
            x.push_str(&format!(
                "    <Unknown index=\"{}\" dependencies=\"\"/>\n",
                i + 1
            ));
        }
    }
    x.push_str("  </Outputs></ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn fmu(path: &Path, md: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    z.start_file(
        "modelDescription.xml",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    z.write_all(md.as_bytes()).unwrap();
    z.finish().unwrap();
}

const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="s">
  <ssd:System name="s">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/A.fmu">
        <ssd:Connectors>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="resources/B.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#;

/// Writes the system with SSD `ssd` into a fresh folder; returns it.
fn system(name: &str, ssd: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    std::fs::write(dir.join("SystemStructure.ssd"), ssd).unwrap();
    fmu(
        &dir.join("resources/A.fmu"),
        &md("A", &[("y", "output", "Real")]),
    );
    fmu(
        &dir.join("resources/B.fmu"),
        &md(
            "B",
            &[("u", "input", "Real"), ("k", "parameter", "Integer")],
        ),
    );
    dir
}

/// Runs `mcdcm cosim` on the system; checks exit 1, nothing written, and returns stderr.
fn fails(name: &str, ssd: &str, extra: &[&str]) -> String {
    let dir = system(name, ssd);
    let out = dir.join("results");
    let mut args = vec![
        "cosim",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    let o = mcdcm(&args);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{name}: {err}");
    assert!(
        !out.exists(),
        "{name}: nothing is written, not even the folder"
    );
    assert!(err.starts_with("error: "), "{err}");
    let _ = std::fs::remove_dir_all(dir);
    err
}

#[test]
fn a_missing_connector_is_an_error_naming_it_and_its_line() {
    let ssd = GOOD.replace("endConnector=\"u\"", "endConnector=\"v\"");
    let err = fails("missing", &ssd, &[]);
    assert!(err.contains("SystemStructure.ssd:17:"), "{err}");
    assert!(err.contains("no connector `b.v`"), "{err}");
}

#[test]
fn a_wrong_type_is_an_error_naming_the_connector() {
    let ssd = GOOD.replace(
        "<ssd:Connector name=\"u\" kind=\"input\"><ssc:Real/>",
        "<ssd:Connector name=\"u\" kind=\"input\"><ssc:Boolean/>",
    );
    let err = fails("type", &ssd, &[]);
    assert!(err.contains("SystemStructure.ssd:12:"), "{err}");
    assert!(
        err.contains("`b.u` is declared Boolean but the FMU's variable is Real"),
        "{err}"
    );
}

#[test]
fn bad_xml_is_an_error_naming_the_line() {
    let ssd = GOOD.replace("</ssd:Elements>", "</ssd:Element>");
    let err = fails("xml", &ssd, &[]);
    assert!(err.contains("SystemStructure.ssd:15:"), "{err}");
    assert!(err.contains("bad XML"), "{err}");
}

#[test]
fn an_fmu_without_a_binary_is_an_error_naming_the_component() {
    // The SSD is sound; instantiating `a` fails (no binaries/ in the archive).
    let err = fails("nobinary", GOOD, &[]);
    assert!(err.contains("component `a` (resources/A.fmu)"), "{err}");
}

#[test]
fn a_bad_param_is_an_error_naming_it() {
    let err = fails("param", GOOD, &["--param", "b.k=2.5"]);
    assert!(
        err.contains("--param b.k=2.5") && err.contains("not an Integer"),
        "{err}"
    );
    let err = fails("stopon", GOOD, &["--stop-on", "a.nothing", "--stop", "1"]);
    assert!(
        err.contains("--stop-on a.nothing") && err.contains("no variable `nothing`"),
        "{err}"
    );
}
