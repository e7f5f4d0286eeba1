"""The FMI 2.0 behaviours of item 5 of issue 4, each against the standard's rules: the state
machine, fmi2Instantiate's rejections, FreeInstance safety, Reset, FMU states, DoStep's checks,
the status functions, debug logging categories, resource URIs, SetString copies, independent
instances (also in two threads), steps that are not multiples of controlPeriod, and planner
errors reported as fmi2Error with the planner's message while the host survives."""

import shutil
import threading
from ctypes import byref, c_char_p, c_uint, create_string_buffer, POINTER, cast
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi2 import fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2PendingStatus, fmi2Terminated

import fmuhelp
from fmuhelp import AXES, DISCARD, ERROR, OK, output_names

REPO = Path(__file__).resolve().parents[2]


def errors(slave):
    return [m for s, _, m in slave.log.messages if s >= ERROR]


# -- state machine -----------------------------------------------------------------------------

def test_illegal_call_sequences_are_errors_with_a_log_line(make_slave):
    s = make_slave()
    assert s.status("doStep", 0.0, 0.001) == ERROR
    assert any("fmi2DoStep: illegal call sequence: expected StepComplete, got Instantiated" in m
               for m in errors(s)), s.log.text()
    # The error state admits no step and no initialization, only Reset (and getters, states).
    assert s.status("enterInitializationMode") == ERROR
    assert "got Error" in errors(s)[-1]
    assert s.status("reset") == OK
    s.log.clear()
    assert s.status("exitInitializationMode") == ERROR
    assert "expected InitializationMode, got Instantiated" in errors(s)[-1]
    s.fmu.reset()
    s.init(stop=1.0)
    assert s.status("setupExperiment", None, 0.0, None) == ERROR
    assert "fmi2SetupExperiment: illegal call sequence: expected Instantiated, got StepComplete" in errors(s)[-1]
    s.fmu.reset()
    s.init(stop=1.0)
    assert s.status("terminate") == OK
    assert s.status("doStep", 0.0, 0.001) == ERROR
    assert "got Terminated" in errors(s)[-1]
    # fmi2CancelStep: steps are synchronous, so it is never legal.
    s.fmu.reset()
    s.init(stop=1.0)
    assert s.status("cancelStep") == ERROR
    assert "fmi2CancelStep: illegal call sequence" in errors(s)[-1]


def test_parameters_are_fixed_after_initialization_and_outputs_never_settable(make_slave):
    s = make_slave()
    s.init(stop=1.0)
    assert s.status("setReal", [s.vr["K_xi"]], [1.0]) == ERROR
    assert "parameter 'K_xi' is fixed after initialization" in errors(s)[-1]
    s.fmu.reset()
    assert s.status("setReal", [s.vr["x_d.x"]], [1.0]) == ERROR
    assert "'x_d.x' is an output" in errors(s)[-1]
    s.fmu.reset()
    assert s.status("setReal", [s.vr["K_xi"]], [-1.0]) == ERROR
    assert "K_xi = -1" in errors(s)[-1]
    s.fmu.reset()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    assert s.status("getReal", [10_000]) == ERROR
    assert "unknown value reference 10000" in errors(s)[-1]
    s.fmu.reset()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    assert s.status("getInteger", [s.vr["x_d.x"]]) == ERROR
    assert "is a Real, not a Integer" in errors(s)[-1]


def test_outputs_are_available_in_initialization_mode(make_slave, cli_plan):
    s = make_slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(scenario="scenarios/wall_lean.yaml")
    assert s.real("total") == pytest.approx(cli_plan("wall_lean")["total"], abs=1e-12)
    s.set(scenario="scenarios/step_over.yaml")  # a new scenario plans again
    assert s.real("total") == pytest.approx(cli_plan("step_over")["total"], abs=1e-12)
    s.fmu.exitInitializationMode()


# -- instantiate / free ------------------------------------------------------------------------

def raw_instantiate(s, name=b"raw", kind=1, guid=None, uri=None, callbacks=True, logging=1):
    cb = byref(s.callbacks) if callbacks is True else callbacks
    return s.fmu.fmi2Instantiate(name, kind, (s.model.guid.encode() if guid is None else guid),
                                 uri, cb, 0, logging)


def test_instantiate_returns_null_on_bad_arguments(make_slave):
    s = make_slave(instantiate=False)
    uri = (Path(s.fmu.unzipDirectory) / "resources").as_uri().encode()
    assert raw_instantiate(s, guid=b"{00000000-0000-0000-0000-000000000000}", uri=uri) is None
    assert any("GUID {00000000-0000-0000-0000-000000000000} does not match" in m for m in errors(s))
    assert raw_instantiate(s, callbacks=None, uri=uri) is None
    cb = fmuhelp.fmi2CallbackFunctions()  # logger NULL
    assert raw_instantiate(s, callbacks=byref(cb), uri=uri) is None
    assert raw_instantiate(s, name=b"", uri=uri) is None
    assert raw_instantiate(s, name=None, uri=uri) is None
    assert raw_instantiate(s, kind=0, uri=uri) is None  # fmi2ModelExchange
    assert any("co-simulation FMU only" in m for m in errors(s))
    c = raw_instantiate(s, uri=uri)
    assert c is not None
    s.fmu.fmi2FreeInstance(c)


def test_free_instance_null_and_after_an_error_are_safe(make_slave):
    s = make_slave(instantiate=False)
    s.fmu.fmi2FreeInstance(None)  # a no-op
    t = make_slave()
    t.fmu.setupExperiment(startTime=0.0)
    t.fmu.enterInitializationMode()
    t.set(scenario="/nonexistent/scenario.yaml")
    assert t.status("exitInitializationMode") == ERROR
    t.free()  # after the error: no crash (the next test runs in this process)
    u = make_slave()
    u.init(stop=0.1, scenario="scenarios/wall_lean.yaml")
    assert u.status("doStep", 0.0, 0.001) == OK


# -- reset and FMU states ----------------------------------------------------------------------

def trace(s, steps, h=0.001, t0=None, inputs=None):
    """Output vectors after each of `steps` steps, with inputs set each step."""
    names = [n for n in output_names(s.model) if s.var[n].type == "Real"]
    t = s.fmu.getRealStatus(fmi2LastSuccessfulTime) if t0 is None else t0
    rows = []
    for k in range(steps):
        x = [0.03 + 0.001 * np.sin(t), 0.002 * np.cos(3 * t), 0.9] if inputs is None else inputs
        s.set_inputs(x, [0.01, -0.02, 0.0])
        rows.append(s.reals(names) + [s.integer("stance"), s.integer("status")])
        s.fmu.doStep(t, h)
        t += h
    return np.array(rows)


def test_reset_returns_to_the_start_values(make_slave):
    fresh = make_slave("fresh")
    fresh.init(stop=1.0)
    want = trace(fresh, 50)
    s = make_slave("used")
    s.init(stop=1.0, K_xi=0.9, controlPeriod=0.002, scenario="scenarios/wall_lean.yaml", seed=5,
           plant="com")
    trace(s, 30)
    s.fmu.reset()
    s.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    s.fmu.enterInitializationMode()
    # K_xi: the internal plant's closed-loop gain (mcdcm_sim::DEFAULT_K_XI), mcdcm run's default.
    assert s.real("K_xi") == 0.3 and s.real("controlPeriod") == 0.001
    assert s.integer("plant") == 1
    assert s.integer("seed") == -1
    assert s.fmu.getString([s.vr["scenario"]])[0] == b"scenarios/step_over.yaml"
    assert s.reals(["x.x", "x.y", "x.z", "xdot.x"]) == [0.03, 0.0, 0.9, 0.0]
    s.fmu.exitInitializationMode()
    assert np.array_equal(trace(s, 50), want)


def test_fmu_state_get_set_serialize_continue_identically(make_slave):
    """External plant; the internal plant's states: test_internal_plant_states.py."""
    s = make_slave("a")
    s.init(stop=8.0, plant="com")
    trace(s, 300)
    state = s.fmu.getFMUstate()
    t_saved = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    want = trace(s, 400)  # across the first transition (0.309 s)
    assert len(set(want[:, -2])) > 1, "the compared stretch crosses a stance transition"
    s.fmu.setFMUstate(state)
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == t_saved
    assert np.array_equal(trace(s, 400), want)
    # Overwrite the state in place, then serialize the original one into a fresh instance.
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.getFMUstate()  # a second state, freed below
    s.fmu.freeFMUstate(state)
    b = make_slave("b")  # fresh: Instantiated, no plan yet
    restored = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(restored)
    assert np.array_equal(trace(b, 400), want)
    b.fmu.freeFMUstate(restored)
    # Garbage is rejected, not crashed on.
    assert b.status("deSerializeFMUstate", b"not a state") == ERROR
    assert "not a serialized MultiContactDcm state" in errors(b)[-1]


# -- DoStep and the status functions -----------------------------------------------------------

@pytest.mark.parametrize("t,h,why", [
    (0.5, 0.001, "currentCommunicationPoint = 0.5 s, but the FMU is at 0 s"),
    (0.0, 0.0, "communication step size h = 0 s must be positive"),
    (0.0, -0.001, "communication step size h = -0.001 s must be positive"),
    (0.0, 1.5, "ends past stopTime = 1 s"),
])
def test_do_step_rejects_bad_steps(make_slave, t, h, why):
    s = make_slave()
    s.init(stop=1.0, scenario="scenarios/wall_lean.yaml")
    assert s.status("doStep", t, h) == ERROR
    assert why in errors(s)[-1], s.log.text()
    s.fmu.reset()
    s.init(stop=1.0, scenario="scenarios/wall_lean.yaml")
    assert s.status("doStep", 0.0, 1.0) == OK  # exactly to stopTime


def test_status_functions(make_slave):
    s = make_slave()
    s.init(stop=1.0, scenario="scenarios/wall_lean.yaml")
    for k in range(3):
        s.fmu.doStep(k * 0.01, 0.01)
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.03, abs=1e-15)
    assert s.fmu.getBooleanStatus(fmi2Terminated) is False
    assert s.status("getStatus", fmi2DoStepStatus) == DISCARD
    assert s.status("getStringStatus", fmi2PendingStatus) == DISCARD
    assert s.status("getIntegerStatus", fmi2DoStepStatus) == DISCARD
    assert s.status("doStep", 0.03, 0.01) == OK, "a discard is not an error"


def test_set_debug_logging_categories(make_slave):
    s = make_slave(logging=False)
    assert s.status("setDebugLogging", True, ["logEvents", "logPlanner"]) == OK
    assert s.status("setDebugLogging", True, []) == OK
    assert s.status("setDebugLogging", True, ["logNoSuchThing"]) == ERROR
    assert "unknown log category 'logNoSuchThing'" in errors(s)[-1]
    # With logPlanner on, the planner's time is logged at initialization.
    t = make_slave(logging=False)
    t.fmu.setDebugLogging(True, ["logPlanner"])
    t.init(stop=1.0)
    planner = [m for _, c, m in t.log.messages if c == "logPlanner"]
    assert planner and "planned scenario 'step_over'" in planner[0] and "the kept one: search " in planner[0]
    assert not [c for _, c, _ in t.log.messages if c == "logEvents"]
    t.fmu.doStep(0.0, 0.5)  # crosses two transitions, but logEvents is off
    assert not [c for _, c, _ in t.log.messages if c == "logEvents"]
    t.fmu.setDebugLogging(True, ["logEvents"])
    t.fmu.doStep(0.5, 0.5)
    assert any("stance 1 -> 2" in m for _, c, m in t.log.messages if c == "logEvents")


# -- resource locations, strings, instances ----------------------------------------------------

def init_ok(s, c, scenario="scenarios/wall_lean.yaml"):
    s.fmu.component = c
    s.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    s.fmu.enterInitializationMode()
    s.set(scenario=scenario)
    return s.status("exitInitializationMode")


def test_every_resource_uri_form(make_slave, fmu_path, tmp_path):
    from fmpy import extract

    spaced = Path(extract(str(fmu_path), unzipdir=str(tmp_path / "with space")))
    res = spaced / "resources"
    forms = [res.as_uri(), "file:" + str(res), res.as_uri() + "/", "file://localhost" + str(res),
             "file://" + str(res).replace(" ", "%20")]
    assert "%20" in res.as_uri()
    for uri in forms:
        s = make_slave(unzip=spaced, instantiate=False)
        c = raw_instantiate(s, uri=uri.encode())
        assert c is not None, uri
        assert init_ok(s, c) == OK, (uri, s.log.text())
        s.fmu.fmi2FreeInstance(c)
        s.fmu.component = None
    # NULL: relative scenarios cannot be found (a clear error), absolute ones can.
    s = make_slave(unzip=spaced, instantiate=False)
    c = raw_instantiate(s, uri=None)
    assert c is not None
    assert init_ok(s, c) == ERROR
    assert "no resource location" in errors(s)[-1]
    s.fmu.fmi2FreeInstance(c)
    c = raw_instantiate(s, uri=None)
    assert init_ok(s, c, str(REPO / "scenarios" / "wall_lean.yaml")) == OK
    s.fmu.fmi2FreeInstance(c)
    s.fmu.component = None


def test_set_string_copies_its_argument(make_slave):
    s = make_slave()
    s.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    s.fmu.enterInitializationMode()
    buf = create_string_buffer(b"scenarios/wall_lean.yaml", 64)
    arr = (c_char_p * 1)(cast(buf, c_char_p))
    vr = (c_uint * 1)(s.vr["scenario"])
    assert s.fmu.fmi2SetString(s.fmu.component, vr, 1, arr) == OK
    buf.value = b"garbage/that/does/not/exist.yaml"  # the caller reuses its buffer
    assert s.fmu.getString([s.vr["scenario"]])[0] == b"scenarios/wall_lean.yaml"
    s.fmu.exitInitializationMode()
    assert s.real("total") == pytest.approx(7.0, abs=1e-12)
    s.fmu.reset()
    assert s.status("setString", [s.vr["scenario"]], [None]) == ERROR
    assert "NULL string" in errors(s)[-1]


def test_two_instances_stay_independent_also_in_two_threads(make_slave):
    def setup(name, **p):
        s = make_slave(name)
        s.init(stop=3.0, plant="com", **p)
        return s

    alone = {}
    for name, p in [("a", {}), ("b", {"scenario": "scenarios/wall_lean.yaml", "K_xi": 0.7})]:
        alone[name] = trace(setup(name + "0", **p), 1000)
    assert not np.array_equal(alone["a"], alone["b"])
    # Each instance logs to its own importer environment (componentEnvironment passed back).
    a, b = setup("a_log"), setup("b_log")
    assert a.status("getReal", [99_999]) == ERROR
    assert any("unknown value reference 99999" in m for m in errors(a))
    assert not any("99999" in m for m in errors(b))
    # Interleaved in one thread.
    a, b = setup("a1"), setup("b1", scenario="scenarios/wall_lean.yaml", K_xi=0.7)
    ra, rb = [], []
    for _ in range(10):
        ra.append(trace(a, 100))
        rb.append(trace(b, 100))
    assert np.array_equal(np.vstack(ra), alone["a"]) and np.array_equal(np.vstack(rb), alone["b"])
    # Two threads at once (ctypes releases the GIL during each FMU call).
    a, b = setup("a2"), setup("b2", scenario="scenarios/wall_lean.yaml", K_xi=0.7)
    out = {}
    ts = [threading.Thread(target=lambda s=s, n=n: out.__setitem__(n, trace(s, 1000))) for s, n in [(a, "a"), (b, "b")]]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert np.array_equal(out["a"], alone["a"]) and np.array_equal(out["b"], alone["b"])


def test_steps_between_ticks_hold_the_last_tick(make_slave):
    """Declared: the controller ticks at t_k = k controlPeriod; a step ending between ticks
    keeps the outputs of the last tick (zero-order hold)."""
    fine = make_slave("fine")
    fine.init(stop=1.0, plant="com")
    ref = trace(fine, 10, inputs=[0.03, 0.0, 0.9])  # rows at t = 0, 1, ..., 9 ms
    s = make_slave("coarse")
    s.init(stop=1.0, plant="com")
    got = trace(s, 4, h=0.0025, inputs=[0.03, 0.0, 0.9])  # rows at t = 0, 2.5, 5, 7.5 ms
    for row, tick in zip(got, [0, 2, 5, 7]):
        assert np.array_equal(row, ref[tick])
    assert not np.array_equal(ref[2], ref[3])


# -- planner errors ----------------------------------------------------------------------------

def scenario_files(tmp_path):
    robots = tmp_path / "robots"
    robots.mkdir()
    shutil.copy(REPO / "scenarios" / "robots" / "toro.yaml", robots / "toro.yaml")
    yaml_error = tmp_path / "yaml_error.yaml"
    yaml_error.write_text("name: broken\nrobot: robots/toro.yaml\nstances: [\n  - {contacts: [a\n")
    text = (REPO / "scenarios" / "wall_lean.yaml").read_text()
    lean = "{contacts: [foot_r, foot_l, hand_r, hand_l], vrp: [0.16, 0.0, 0.90]}"
    assert lean in text
    infeasible = tmp_path / "infeasible.yaml"
    # Leaning 16 cm forward without the hands on the wall: beyond the toes (CoP x ≤ 0.11 m).
    infeasible.write_text(text.replace(lean, "{contacts: [foot_r, foot_l], vrp: [0.16, 0.0, 0.90]}"))
    return {"missing": tmp_path / "missing.yaml", "yaml_error": yaml_error, "infeasible": infeasible}


@pytest.mark.parametrize("case,expect", [
    ("missing", "missing.yaml"),
    ("yaml_error", "yaml_error.yaml:"),
    ("infeasible", "is infeasible: t = "),
])
def test_planner_errors_are_fmi2_errors_with_the_message(make_slave, tmp_path, case, expect):
    path = scenario_files(tmp_path)[case]
    s = make_slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(scenario=str(path))
    assert s.status("exitInitializationMode") == ERROR
    msg = errors(s)[-1]
    print(msg)
    assert msg.startswith("fmi2ExitInitializationMode: ") and expect in msg
    if case == "infeasible":
        # With the default 2 cm margin Algorithm 1 already finds no transition into σ2; at
        # margin 0 the wrench of σ2 fails (|w_div|). Either way the message names σ2.
        assert "σ2" in msg and ("w_div" in msg or "Algorithm 1" in msg)
    # The host survives and the instance recovers with a good scenario.
    assert s.status("reset") == OK
    s.init(stop=0.1, scenario="scenarios/wall_lean.yaml")
    assert s.status("doStep", 0.0, 0.1) == OK


def test_internal_plant_errors_are_fmi2_errors_with_the_message(make_slave):
    """A closed-loop option the simulation rejects (controlPeriod > 10 ms) is fmi2Error at
    fmi2ExitInitializationMode with the simulation's message; the external plant accepts it."""
    s = make_slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(controlPeriod=0.02)
    assert s.integer("plant") == 1  # the default
    assert s.status("exitInitializationMode") == ERROR
    msg = errors(s)[-1]
    print(msg)
    assert msg.startswith("fmi2ExitInitializationMode: internal plant: ") and "dt = 0.02" in msg
    assert s.status("reset") == OK
    s.init(stop=0.1, controlPeriod=0.02, plant="com")
    assert s.status("doStep", 0.0, 0.1) == OK
