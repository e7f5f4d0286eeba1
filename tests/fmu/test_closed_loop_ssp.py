"""closed_loop.ssp: the SSD validates against fmpy's SSP 1.0 schemas, names both FMUs under
resources/ (which are the packaged FMUs), connects every sensor.* of the plant to the controller
and every tau.* back, binds plant = 3 (joints), the scenario and mcdcm run's K_xi, and declares as
connectors (of their causality and type) exactly the variables it connects or binds, so no input
connector is left unfed; a broken SSD fails the same schema check; the packager's --scenario
writes the wall_lean system.

The SSP comes from MCDCM_SSP (tests/run exports it) or $CARGO_TARGET_DIR/fmu/."""

import os
import subprocess
import zipfile
from pathlib import Path

import pytest

from conftest import REPO, target_dir


def read(path):
    from fmpy.ssp.ssd import read_ssd

    return read_ssd(str(path), validate=True)


def parameters(component):
    return {p.name: (p.type, p.value)
            for b in component.parameterBindings for s in b.parameterValues for p in s.parameters}


def test_the_ssd_validates_and_connects_sensors_and_torques(ssp_path, tmp_path):
    from fmpy import read_model_description

    ssd = read(ssp_path)
    assert ssd.version == "1.0"
    comps = {e.name: e for e in ssd.system.elements}
    assert set(comps) == {"controller", "plant"}
    assert comps["controller"].source == "resources/MultiContactDcm.fmu"
    assert comps["plant"].source == "resources/ToroPlant.fmu"
    with zipfile.ZipFile(ssp_path) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/MultiContactDcm.fmu",
                                        "resources/ToroPlant.fmu"]
        z.extractall(tmp_path)
    md = {n: read_model_description(str(tmp_path / comps[n].source)) for n in comps}
    conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in ssd.system.connections}
    sensors = [v.name for v in md["plant"].modelVariables
               if v.causality == "output" and v.name.startswith("sensor.")]
    taus = [v.name for v in md["controller"].modelVariables
            if v.causality == "output" and v.name.startswith("tau.")]
    assert len(sensors) == 61 and len(taus) == 24
    want = {("plant", s, "controller", s) for s in sensors} | {
        ("controller", t, "plant", t) for t in taus}
    assert conns == want and len(ssd.system.connections) == len(want)
    ends = {(a, x) for a, x, _, _ in conns} | {(b, y) for _, _, b, y in conns}
    for n, c in comps.items():
        # Exactly the connected variables and the bound parameters, in value-reference order,
        # each of its causality.
        bound = set(parameters(c))
        assert [(k.name, k.kind) for k in c.connectors] == [
            (v.name, v.causality) for v in md[n].modelVariables
            if (n, v.name) in ends or (v.causality == "parameter" and v.name in bound)], n
        fed = {y for _, _, b, y in conns if b == n}
        assert all(k.name in fed for k in c.connectors if k.kind == "input"), n
    declared = {k.name for k in comps["controller"].connectors}
    unfed = [v.name for v in md["controller"].modelVariables
             if v.causality == "input" and not v.name.startswith("sensor.")]
    assert {"x.x", "xdot.z", "push.fx"} <= set(unfed) and not declared & set(unfed)
    assert parameters(comps["controller"]) == {
        "plant": ("Integer", "3"), "scenario": ("String", "scenarios/step_over.yaml"),
        "K_xi": ("Real", "0.3")}
    assert parameters(comps["plant"]) == {
        "scenario": ("String", "scenarios/step_over.yaml"), "step": ("Real", "0.001")}
    # stopTime: the controller's defaultExperiment (step_over's plan + 1 s).
    text = zipfile.ZipFile(ssp_path).read("SystemStructure.ssd").decode()
    stop = md["controller"].defaultExperiment.stopTime
    assert f'<ssd:DefaultExperiment startTime="0.0" stopTime="{float(stop)!r}"/>' in text


def test_connector_types_are_the_variables_types(ssp_path, tmp_path):
    from fmpy import read_model_description
    from lxml import etree

    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    with zipfile.ZipFile(ssp_path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
        z.extractall(tmp_path)
    types = {}
    for comp in root.findall(".//ssd:Component", ns):
        md = read_model_description(str(tmp_path / comp.get("source")))
        var = {v.name: v.type for v in md.modelVariables}
        for c in comp.findall("ssd:Connectors/ssd:Connector", ns):
            (child,) = list(c)
            types[(comp.get("name"), c.get("name"))] = etree.QName(child).localname
            # The variable's type; an Enumeration is set by its value, as an Integer.
            want = {"Enumeration": "Integer"}.get(var[c.get("name")], var[c.get("name")])
            assert types[(comp.get("name"), c.get("name"))] == want, c.get("name")
    assert types[("controller", "plant")] == "Integer"  # the Enumeration, set by its value
    assert types[("controller", "scenario")] == "String"
    assert types[("controller", "sensor.base.q.w")] == "Real"
    assert types[("plant", "tau.foot_r.alpha")] == "Real"
    assert types[("plant", "step")] == "Real"


def test_a_broken_ssd_fails_the_schema_check(ssp_path, tmp_path):
    text = zipfile.ZipFile(ssp_path).read("SystemStructure.ssd").decode()
    for name, broken in [
        ("kind", text.replace('kind="input"', 'kind="sideways"', 1)),
        ("type", text.replace("<ssc:Real/>", "<ssc:Float/>", 1)),
        ("name", text.replace('<ssd:Connector name="scenario" ', "<ssd:Connector ", 1)),
    ]:
        assert broken != text, name
        path = tmp_path / f"{name}.ssp"
        with zipfile.ZipFile(path, "w") as z:
            z.writestr("SystemStructure.ssd", broken)
        with pytest.raises(Exception, match="Failed to validate"):
            read(path)


def test_the_packager_writes_the_wall_lean_system(tmp_path):
    exe = Path(os.environ.get("MCDCM_PACKAGER", target_dir() / "release" / "mcdcm-fmu-package"))
    assert exe.is_file(), f"{exe} is missing: run the packaging command (fmu/README.md)"
    out = tmp_path / "wall_lean.ssp"
    r = subprocess.run([str(exe), "--scenario", "scenarios/wall_lean.yaml", "--ssp-out", str(out)],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["wall_lean.ssp"], "only the SSP"
    ssd = read(out)
    comps = {e.name: e for e in ssd.system.elements}
    assert parameters(comps["controller"])["scenario"] == ("String", "scenarios/wall_lean.yaml")
    assert parameters(comps["plant"])["scenario"] == ("String", "scenarios/wall_lean.yaml")
    assert "system: scenario scenarios/wall_lean.yaml" in r.stderr
    bad = subprocess.run([str(exe), "--ssp-out"], cwd=REPO, capture_output=True, text=True)
    assert bad.returncode == 1 and "needs a value" in bad.stderr
