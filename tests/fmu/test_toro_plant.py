"""ToroPlant.fmu (the rapier TORO plant alone) through fmpy: it validates, its interface is
MultiContactDcm's joint-level interface mirrored, its initial outputs are the controller's
init.* posture at rest, state-machine misuse and bad torques are fmi2Error (never a crash, and a
rejected call changes nothing), a doStep must be a whole number of plant steps, Reset then the
same run gives the same outputs, and FMU states (in memory and serialized) restore bit for bit.

The FMU comes from MCDCM_PLANT_FMU (tests/run exports it) or $CARGO_TARGET_DIR/fmu/."""

import math
import os
from pathlib import Path

import pytest

from conftest import target_dir
import fmuhelp
from fmuhelp import ERROR, OK


@pytest.fixture(scope="session")
def plant_path() -> Path:
    p = Path(os.environ.get("MCDCM_PLANT_FMU", target_dir() / "fmu" / "ToroPlant.fmu"))
    assert p.is_file(), f"{p} is missing: build it with the packaging command (fmu/README.md)"
    return p


@pytest.fixture(scope="session")
def plant_unzipped(plant_path, tmp_path_factory) -> Path:
    from fmpy import extract

    return Path(extract(str(plant_path), unzipdir=str(tmp_path_factory.mktemp("plant"))))


@pytest.fixture(scope="session")
def plant_model(plant_unzipped):
    from fmpy import read_model_description

    return read_model_description(str(plant_unzipped))


class Plant(fmuhelp.Slave):
    """fmuhelp.Slave on ToroPlant (its own model identifier)."""

    def __init__(self, unzipped, model, name="plant", logging=True):
        from fmpy.fmi2 import FMU2Slave

        self.model = model
        self.vr = {v.name: v.valueReference for v in model.modelVariables}
        self.var = {v.name: v for v in model.modelVariables}
        self.log = fmuhelp.Log()
        self.callbacks = fmuhelp.make_callbacks(self.log)
        self.fmu = FMU2Slave(guid=model.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=model.coSimulation.modelIdentifier,
                             instanceName=name)
        self.freed = False
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging)


@pytest.fixture
def make_plant(plant_unzipped, plant_model):
    made = []

    def make(name="plant"):
        p = Plant(plant_unzipped, plant_model, name)
        made.append(p)
        return p

    yield make
    for p in made:
        p.free()


def names(model, prefix, causality):
    return [v.name for v in model.modelVariables
            if v.name.startswith(prefix) and v.causality == causality]


def outputs(model):
    return [v.name for v in model.modelVariables
            if v.causality == "output" and v.type == "Real"]


def torques(plant, k):
    """A deterministic torque pattern for step k (N.m / N), small enough to keep the run finite."""
    taus = names(plant.model, "tau.", "input")
    return taus, [5.0 * math.sin(0.01 * k + i) for i in range(len(taus))]


def run(plant, t0, n, h=0.001):
    """n doSteps from t0 under `torques`; the Real outputs after each."""
    out = outputs(plant.model)
    vrs = [plant.vr[o] for o in out]
    rows = []
    for k in range(n):
        taus, values = torques(plant, k + round(t0 / h))
        plant.fmu.setReal([plant.vr[t] for t in taus], values)
        plant.fmu.doStep(currentCommunicationPoint=t0 + k * h, communicationStepSize=h)
        rows.append(plant.fmu.getReal(vrs))
    return rows


def test_validate_fmu_finds_no_problem(plant_path):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(plant_path))
    print("validate_fmu:", problems)
    assert problems == []


def test_interface_mirrors_the_controllers_joint_interface(plant_model, model):
    """tau.* in with MultiContactDcm's output names, sensor.* out with its input names, in the
    same order; no output depends directly on an input."""
    assert names(plant_model, "tau.", "input") == names(model, "tau.", "output")
    assert names(plant_model, "sensor.", "output") == names(model, "sensor.", "input")
    assert len(names(plant_model, "sensor.", "output")) == 61
    assert {v.name for v in plant_model.modelVariables if v.causality == "parameter"} == {
        "scenario", "step"}
    for o in plant_model.outputs:
        assert o.dependencies == [], o.variable.name
    units = {v.name: v.unit for v in plant_model.modelVariables}
    assert units["step"] == "s" and units["com.z"] == "m" and units["tau.foot_r.d"] == "N"
    assert units["tau.foot_r.alpha"] == "N.m" and units["sensor.qd.hand_l.d"] == "m/s"


def test_initial_outputs_are_the_controllers_init_posture_at_rest(make_plant, make_slave):
    plant = make_plant()
    plant.fmu.setupExperiment(startTime=0.0)
    plant.fmu.enterInitializationMode()
    # Read in initialization mode: a master propagating values at initialization sees this.
    p = plant.reals([f"sensor.base.p.{a}" for a in "xyz"])
    q = plant.reals([f"sensor.base.q.{c}" for c in "wxyz"])
    joints = plant.reals(names(plant.model, "sensor.q.", "output"))
    rates = plant.reals(names(plant.model, "sensor.qd.", "output")
                        + [f"sensor.base.{g}.{a}" for g in ("v", "omega") for a in "xyz"])
    plant.fmu.exitInitializationMode()
    ctrl = make_slave("ctrl")
    ctrl.init(plant="joints")
    init = ctrl.reals([f"init.base.p.{a}" for a in "xyz"] + [f"init.base.q.{c}" for c in "wxyz"]
                      + [n.replace("sensor.", "init.") for n in names(plant.model, "sensor.q.", "output")])
    assert p + q + joints == init
    assert rates == [0.0] * len(rates)
    assert not plant.boolean("fallen")
    # The CoM is the plan's x0 (the posture is solved for it to 1e-10 m).
    com = plant.reals([f"com.{a}" for a in "xyz"])
    x0 = ctrl.reals([f"x_d.{a}" for a in "xyz"])
    assert max(abs(a - b) for a, b in zip(com, x0)) < 1e-9


def test_state_machine_misuse_is_fmi2_error_not_a_crash(make_plant):
    plant = make_plant()
    assert plant.status("doStep", 0.0, 0.001) == ERROR
    assert "illegal call sequence" in plant.log.text()
    plant = make_plant("b")
    assert plant.status("getReal", [plant.vr["com.z"]]) == ERROR  # Instantiated: no outputs
    plant = make_plant("c")
    plant.init()
    plant.log.clear()
    assert plant.status("setReal", [plant.vr["step"]], [0.002]) == ERROR
    assert "fixed after initialization" in plant.log.text()
    plant = make_plant("d")
    plant.init()
    assert plant.status("setReal", [plant.vr["com.z"]], [1.0]) == ERROR
    assert "is an output" in plant.log.text()
    # Error is left by Reset only (or SetFMUstate): a step now is an illegal sequence too.
    assert plant.status("doStep", 0.0, 0.001) == ERROR
    assert plant.status("reset") == OK
    plant.init()
    assert plant.status("doStep", 0.0, 0.001) == OK


def test_nan_or_infinite_torque_is_an_error_naming_it_and_changes_nothing(make_plant):
    plant = make_plant()
    plant.init()
    plant.fmu.setReal([plant.vr["tau.foot_r.alpha"]], [1.5])
    before = plant.fmu.getReal([plant.vr[o] for o in outputs(plant.model)])
    for bad in (float("nan"), float("inf")):
        plant.log.clear()
        vrs = [plant.vr["tau.foot_l.beta"], plant.vr["tau.hand_r.d"]]
        assert plant.status("setReal", vrs, [2.0, bad]) == ERROR
        assert "'tau.hand_r.d'" in plant.log.text() and "not finite" in plant.log.text()
        # Nothing changed: not even the finite value before the bad one.
        assert plant.reals(["tau.foot_l.beta", "tau.hand_r.d", "tau.foot_r.alpha"]) == [0.0, 0.0, 1.5]
        assert plant.fmu.getReal([plant.vr[o] for o in outputs(plant.model)]) == before
        assert plant.status("reset") == OK
        plant.init()
        plant.fmu.setReal([plant.vr["tau.foot_r.alpha"]], [1.5])


def test_a_step_is_a_whole_number_of_plant_steps(make_plant):
    a, b = make_plant("a"), make_plant("b")
    a.init()
    b.init()
    a.log.clear()
    assert a.status("doStep", 0.0, 0.0015) == ERROR
    assert "not a whole multiple of step = 0.001 s" in a.log.text()
    assert a.status("reset") == OK
    a.init()
    taus, values = torques(a, 0)
    for p in (a, b):
        p.fmu.setReal([p.vr[t] for t in taus], values)
    a.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.004)
    for k in range(4):
        b.fmu.doStep(currentCommunicationPoint=k * 0.001, communicationStepSize=0.001)
    out = [a.vr[o] for o in outputs(a.model)]
    assert a.fmu.getReal(out) == b.fmu.getReal(out)


def test_reset_then_the_same_run_gives_identical_outputs(make_plant):
    plant = make_plant()
    plant.init()
    first = run(plant, 0.0, 150)
    assert plant.status("reset") == OK
    plant.init()
    second = run(plant, 0.0, 150)
    assert first == second
    assert first[-1] != first[0], "the robot moved"


def test_fmu_states_restore_bit_for_bit_in_memory_and_serialized(make_plant):
    plant = make_plant()
    plant.init()
    run(plant, 0.0, 100)
    state = plant.fmu.getFMUstate()
    data = plant.fmu.serializeFMUstate(state)
    rest = run(plant, 0.1, 100)
    plant.fmu.setFMUstate(state)
    assert run(plant, 0.1, 100) == rest
    # Serialized, into a fresh instance (which rebuilds the plant and replays the torques).
    other = make_plant("other")
    other.init()
    restored = other.fmu.deSerializeFMUstate(data)
    other.fmu.setFMUstate(restored)
    assert run(other, 0.1, 100) == rest
    other.fmu.freeFMUstate(restored)
    plant.fmu.freeFMUstate(state)
    # A truncated state is an error naming what is missing, and changes nothing.
    other.log.clear()
    assert other.status("deSerializeFMUstate", data[:-8]) == ERROR
    assert "claims 100 plant steps but holds 19192 bytes" in other.log.text()
