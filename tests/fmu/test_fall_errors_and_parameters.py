"""Issue 11 through fmpy: a fall steps on to the stop time with finite outputs; `seed` set back
to -1 replans; the external plant starts the plan at startTime; getters after an error return
the last communication point's computed values; huge inputs are rejected with a message;
`scriptParams` reach the script; the README's fmpy example runs."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from fmuhelp import ERROR, OK, output_names

REPO = Path(__file__).resolve().parents[2]


def errors(slave):
    return [m for s, _, m in slave.log.messages if s >= ERROR]


def test_a_fall_steps_on_to_the_stop_time_with_finite_outputs(make_slave, model, tmp_path):
    """step_over without its table, sigma 3's VRP moved to y = 0.16 m where only the missing
    table could hold it, falls at about 1.8 s (step_over itself executes with every K_xi since
    the controller's force observer); every doStep to the DefaultExperiment's stop time
    (default step) is fmi2OK and every Real output finite at every point."""
    stop = float(model.defaultExperiment.stopTime)
    h = float(model.defaultExperiment.stepSize)
    text = (REPO / "scenarios" / "step_over.yaml").read_text(encoding="utf-8")
    lines = [l for l in text.splitlines() if "name: support" not in l]
    text = "\n".join(lines).replace(
        "robot: robots/toro.yaml", f"robot: {REPO / 'scenarios' / 'robots' / 'toro.yaml'}"
    ).replace("vrp: [0.04, 0.10, 0.90]}  # σ3", "vrp: [0.04, 0.16, 0.90]}  # σ3")
    scenario = tmp_path / "tableless_step_over.yaml"
    scenario.write_text(text, encoding="utf-8")
    s = make_slave(logging=False)
    s.init(start=0.0, stop=stop, scenario=str(scenario))
    reals = [n for n in output_names(model) if s.var[n].type == "Real"]
    vrs = [s.vr[n] for n in reals]
    n = int(np.floor(stop / h + 1e-9))
    steps = [(k * h, h) for k in range(n)]
    if stop - n * h > 1e-12:
        steps.append((n * h, stop - n * h))  # the last, shorter step ends at stopTime
    fell = None
    for t, h in steps:
        assert s.status("doStep", t, h) == OK, (t, s.log.text()[-2000:])
        values = np.array(s.fmu.getReal(vrs))
        bad = [reals[i] for i in np.flatnonzero(~np.isfinite(values))]
        assert not bad, (t + h, bad)
        if fell is None and s.boolean("fallen"):
            fell = t + h
    assert fell is not None and 1.0 < fell < 3.5, fell
    assert s.status("terminate") == OK


def test_seed_back_to_minus_one_plans_again(make_slave):
    fresh = make_slave("fresh")
    fresh.fmu.setupExperiment(startTime=0.0)
    fresh.fmu.enterInitializationMode()
    default_total = fresh.real("total")
    s = make_slave("seeded")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(seed=5)
    seed5 = s.real("total")
    assert seed5 != default_total
    s.set(seed=-1)
    s.fmu.exitInitializationMode()
    assert s.integer("seed") == -1
    assert s.real("total") == default_total


def test_external_plant_starts_the_plan_at_start_time(make_slave):
    a, b = make_slave("at0"), make_slave("at10")
    a.init(start=0.0, plant="com")
    b.init(start=10.0, plant="com")
    names = ["x_d.x", "x_d.z", "nu_d.x", "f.x", "foot_l.wrench.fz"]
    stances = set()
    for k in range(400):
        assert a.reals(names) == b.reals(names), k
        assert (a.integer("stance"), a.integer("status")) == (b.integer("stance"), b.integer("status"))
        if k == 0:
            assert b.integer("status") & 1 == 0
        stances.add(b.integer("stance"))
        a.fmu.doStep(k * 0.01, 0.01)
        b.fmu.doStep(10.0 + k * 0.01, 0.01)
    assert len(stances) > 2, stances


def test_getters_after_an_error_return_the_last_communication_point(make_slave):
    for internal in (True, False):
        s = make_slave(f"err{internal}")
        s.init(plant="internal" if internal else "com")
        s.fmu.doStep(0.0, 1e-3)
        assert s.status("setReal", [s.vr["x.x"]], [float("nan")]) == ERROR
        assert abs(s.real("x_d.x") - 0.030003) < 1e-5, internal
        assert s.real("foot_l.wrench.fz") > 200.0, internal  # 284 N internal, 318 N external


def test_huge_inputs_are_errors_with_a_message(make_slave):
    for x in (1e154, -1e308):
        s = make_slave(f"huge{x}")
        s.init(plant="com")
        before = s.reals(["x_d.x", "f.x", "w_div"])
        assert s.status("setReal", [s.vr["x.x"]], [x]) == ERROR
        assert any("beyond" in m and "x.x" in m for m in errors(s)), s.log.text()
        assert s.reals(["x_d.x", "f.x", "w_div"]) == before
    s = make_slave("large")
    s.init(plant="com")
    s.set_inputs([1e6, 0.0, 0.9], [0.0, 0.0, -1e6])
    values = s.reals([n for n in output_names(s.model) if s.var[n].type == "Real"])
    assert np.isfinite(values).all()


def test_script_params_reach_the_script(make_slave):
    totals = {}
    for params in ("", "steps=6"):
        s = make_slave(f"walk{params}")
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.set(scenario="scripts/walk.rhai", scriptParams=params)
        totals[params] = s.real("total")
    assert totals["steps=6"] > totals[""] + 0.5, totals
    s = make_slave("badparams")
    s.fmu.enterInitializationMode()
    assert s.status("setString", [s.vr["scriptParams"]], ["steps"]) == ERROR
    assert any("scriptParams" in m and "NAME=VALUE" in m for m in errors(s)), s.log.text()


def test_the_readme_fmpy_example_runs(fmu_path):
    example = REPO / "fmu" / "examples" / "fmpy_simulate.py"
    readme = (REPO / "fmu" / "README.md").read_text()
    # The README shows this file's code.
    body = example.read_text().split('"""', 2)[2].strip()
    assert body in readme
    out = subprocess.run([sys.executable, str(example)], env={**os.environ, "MCDCM_FMU": str(fmu_path)},
                         capture_output=True, text=True, timeout=600, cwd=REPO)
    assert out.returncode == 0, out.stderr
    assert "fallen False" in out.stdout, out.stdout
