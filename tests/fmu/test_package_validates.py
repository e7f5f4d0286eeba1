"""The packaged FMU: fmpy's validation is clean, the archive is self-contained, the library
exports exactly the 34 FMI 2.0 common and co-simulation functions, and the modelDescription
says what FMI 2.0 requires (ModelStructure, DefaultExperiment from the default plan)."""

import subprocess
import zipfile

from fmpy.validation import validate_fmu

FMI2_CS_FUNCTIONS = sorted("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split())


def test_validate_fmu_finds_no_problem(fmu_path):
    problems = validate_fmu(str(fmu_path))
    print("validate_fmu:", problems)
    assert problems == []


def test_archive_holds_everything_the_fmu_needs(fmu_path):
    names = set(zipfile.ZipFile(fmu_path).namelist())
    for n in ["modelDescription.xml", "binaries/linux64/MultiContactDcm.so",
              "resources/scenarios/step_over.yaml", "resources/scenarios/wall_lean.yaml",
              "resources/scenarios/robots/toro.yaml"]:
        assert n in names, n


def test_library_exports_exactly_the_34_functions(unzipped):
    so = unzipped / "binaries" / "linux64" / "MultiContactDcm.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], check=True,
                         capture_output=True, text=True).stdout
    symbols = sorted(line.split()[-1] for line in out.splitlines()
                     if len(line.split()) == 3 and line.split()[1] in "TtDdBbRr")
    assert len(FMI2_CS_FUNCTIONS) == 34
    assert symbols == FMI2_CS_FUNCTIONS


def test_model_description_structure(model, cli_plan):
    assert model.fmiVersion == "2.0"
    assert model.coSimulation.modelIdentifier == "MultiContactDcm"
    assert model.coSimulation.canGetAndSetFMUstate and model.coSimulation.canSerializeFMUstate
    # DefaultExperiment: the default scenario's plan duration, as the CLI plans it, plus the
    # 1 s of settling that `mcdcm run` simulates after the plan.
    # The plan + 1 s rounded to whole 1 ms ticks, as `mcdcm run` counts them.
    ticks = round((cli_plan("step_over")["total"] + 1.0) / 1e-3)
    assert abs(float(model.defaultExperiment.stopTime) - ticks * 1e-3) < 1e-12
    assert float(model.defaultExperiment.stepSize) == 0.001
    outputs = [v for v in model.modelVariables if v.causality == "output"]
    assert {u.variable.name for u in model.outputs} == {v.name for v in outputs}
    assert {u.variable.name for u in model.initialUnknowns} == {v.name for v in outputs}
    by_name = {u.variable.name: u for u in model.outputs}
    # References do not depend on the inputs; the measured DCM of one axis depends on that
    # axis's CoM inputs (plant = com) and on every sensor.* input (plant = joints); the wrenches
    # on all 67 inputs.
    sensors = sorted(v.name for v in model.modelVariables if v.name.startswith("sensor."))
    assert len(sensors) == 3 + 4 + 3 + 3 + 24 + 24
    assert by_name["x_d.x"].dependencies == []
    assert sorted(d.name for d in by_name["xi.y"].dependencies) == sorted(["x.y", "xdot.y"] + sensors)
    assert len(by_name["foot_l.wrench.fz"].dependencies) == 6 + len(sensors)
    units = {u.name for u in model.unitDefinitions}
    assert {"m", "m/s", "m/s2", "N", "N.m", "s", "1/s", "rad", "rad/s"} <= units
    assert {c.name for c in model.logCategories} >= {"logEvents", "logPlanner", "logStatusError"}
    k = next(v for v in model.modelVariables if v.name == "K_xi")
    assert (k.causality, k.unit, float(k.start)) == ("parameter", "1/s", 0.3)
    # plant: an Enumeration of the type PlantInterface, 1 internal (default), 2 com, 3 joints.
    p = next(v for v in model.modelVariables if v.name == "plant")
    assert (p.causality, p.type, p.start) == ("parameter", "Enumeration", "1")
    assert p.declaredType.name == "PlantInterface"
    assert [(i.name, int(i.value)) for i in p.declaredType.items] == [
        ("internal", 1), ("com", 2), ("joints", 3)]
    assert not any(v.name == "useInternalPlant" for v in model.modelVariables)
    # The plant's outputs depend on the sensor.* inputs only (plant = joints), and carry units.
    assert sorted(d.name for d in by_name["plant.com.x"].dependencies) == sensors
    assert sorted(d.name for d in by_name["tau.foot_r.alpha"].dependencies) == sensors
    assert by_name["init.q.foot_r.d"].dependencies == [] and by_name["init.q.foot_r.d"].variable.unit == "m"
    assert by_name["init.base.q.w"].variable.unit is None
    assert by_name["q.foot_r.d"].variable.unit == "m" and by_name["q.foot_r.alpha"].variable.unit == "rad"
    assert by_name["tau.hand_l.d"].variable.unit == "N" and by_name["tau.hand_l.gamma1"].variable.unit == "N.m"
    assert by_name["torso.tilt"].variable.unit == "rad" and by_name["torso.q.w"].variable.unit is None
    assert by_name["fallen"].variable.type == "Boolean"


def test_raw_xml_follows_fmi2_attribute_rules(fmu_path):
    """What fmpy's parser hides by filling in defaults: inputs carry a start value but no
    `initial` (FMI 2.0 forbids it there), outputs carry `initial="calculated"` and no start."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(zipfile.ZipFile(fmu_path).read("modelDescription.xml"))
    for sv in root.iter("ScalarVariable"):
        typ = list(sv)[0]
        if sv.get("causality") == "input":
            assert "initial" not in sv.attrib and "start" in typ.attrib, sv.get("name")
        if sv.get("causality") == "output":
            assert sv.get("initial") == "calculated" and "start" not in typ.attrib, sv.get("name")
    assert root.get("generationDateAndTime") is None  # the GUID hashes the content: no clock in it
