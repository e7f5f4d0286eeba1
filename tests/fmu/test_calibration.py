"""The standing calibration through the FMU (`calibrate`, issue 23's vertical CoM offset): with
`calibrate = true` the internal plant, torso CoM 3 cm high and pushed forward at 4.15 s of run time
(0.15 s of plan time, double support), reproduces `mcdcm run --calibrate` on every shared trajectory.csv column with
difference 0 and its metrics; `estimate.comOffset.z` is 0 until the fit at 2.8 s and then the
whole-body shift (20.3 mm) to 1 mm; the plan's clock (`retiming.planTime`) stands at 0 for the 4 s
and then runs; `calibrate` is a Boolean parameter, false by default, and fixed after
initialization."""

import json
import math
import subprocess

import numpy as np
from fmpy.fmi1 import FMICallException
import pytest

from conftest import REPO, cli_binary
from test_internal_plant_matches_mcdcm_run import csv_to_fmu_names
from test_perturbations import METRICS, compare

H = 0.001
PUSH = (4.15, (60.0, 0.0, 0.0), 0.1)  # run time (s), force (N), duration (s): 6 N·s forward
OFFSET = (0.0, 0.0, 0.03)  # the torso's CoM, torso frame (m)
SHIFT = 0.0203  # its whole-body part, m_torso / m · 3 cm


def test_calibrated_fmu_reproduces_mcdcm_run_calibrate(make_slave, tmp_path):
    t, f, d = PUSH
    args = [str(cli_binary()), "run", str(REPO / "scenarios" / "step_over.yaml"), "--calibrate",
            "--out", str(tmp_path), "-q", "--no-mcap",
            "--push", ",".join(repr(float(v)) for v in [t, *f, d]),
            "--com-offset", ",".join(repr(v) for v in OFFSET)]
    done = subprocess.run(args, cwd=REPO, capture_output=True)
    assert done.returncode == 0, done.stderr.decode()
    summary = json.loads((tmp_path / "summary.json").read_text())
    path = tmp_path / "trajectory.csv"
    header = path.read_text().split("\n", 1)[0].split(",")
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    assert summary["calibration"]["plan_start_s"] == 4.0
    assert abs(summary["calibration"]["vertical_offset_m"] - SHIFT) < 1e-3, summary["calibration"]
    assert summary["com_rms_m"] <= 0.02 and not summary["fallen"], summary

    reals, _ = csv_to_fmu_names()
    real_cols = list(reals)
    extra = ["estimate.comOffset.z", "retiming.planTime", "metrics.fallTime"] + list(METRICS)
    names = [reals[c] for c in real_cols] + extra
    s = make_slave()
    s.init(**{"calibrate": True, **{f"plant.comOffset.{a}": c for a, c in zip("xyz", OFFSET)}})
    vrs = [s.vr[n] for n in names]
    push_vrs = [s.vr[f"push.f{a}"] for a in "xyz"]
    ticks = len(rows)
    got = np.empty((ticks, len(names)))
    got[0] = s.fmu.getReal(vrs)
    k_on, k_off = (math.ceil(x / H - 1e-6) for x in (t, t + d))
    for k in range(1, ticks):
        s.fmu.setReal(push_vrs, list(f) if k_on <= k < k_off else [0.0, 0.0, 0.0])
        s.fmu.doStep((k - 1) * H, H)
        got[k] = s.fmu.getReal(vrs)
    n = len(real_cols)
    worst, where, at = compare(header, rows, got[:, :n], real_cols)
    print(f"\n{ticks} ticks, max |FMU - mcdcm run --calibrate| = {worst:.3e} ({where} at {at:.3f} s)")
    assert worst == 0.0, (where, at)
    z, plan_time = got[:, n], got[:, n + 1]
    solve = round(2.8 / H)
    assert (z[:solve] == 0.0).all(), "δ̂_z is set by the fit, not before"
    assert abs(z[-1] - SHIFT) < 1e-3 and z[-1] == summary["calibration"]["vertical_offset_m"]
    start = round(4.0 / H)
    assert (plan_time[:start] == 0.0).all(), "the plan waits for the calibration"
    assert plan_time[start + 1000] == pytest.approx(1.0, abs=1e-9), "then it runs on time"
    m = dict(zip(names[n + 2:], got[-1, n + 2:]))
    assert m["metrics.fallTime"] == -1.0
    for out, (key, factor) in METRICS.items():
        assert m[out] == pytest.approx(summary[key] * factor, rel=1e-12, abs=0.0), out


def test_calibrate_is_a_fixed_boolean_parameter_off_by_default(make_slave):
    s = make_slave()
    v = s.var["calibrate"]
    assert (v.type, v.causality, v.variability, v.start) == ("Boolean", "parameter", "fixed", "false")
    s.init()
    assert s.fmu.getBoolean([s.vr["calibrate"]]) == [False]
    assert s.fmu.getReal([s.vr["retiming.planTime"]]) == [0.0]
    s.fmu.doStep(0.0, H)
    assert s.fmu.getReal([s.vr["retiming.planTime"]])[0] == pytest.approx(H, abs=1e-12)
    with pytest.raises(FMICallException, match="fmi2SetBoolean failed"):
        s.fmu.setBoolean([s.vr["calibrate"]], [True])
    assert s.fmu.getBoolean([s.vr["calibrate"]]) == [False]


def test_calibrate_with_plant_com_is_an_error_and_a_short_stop_time_a_warning(make_slave):
    """With `plant = com` there is no whole-body controller to bow the torso: fmi2Exit-
    InitializationMode is fmi2Error naming `calibrate`. With a stopTime before the calibrated
    plan's end (plan + 4 s) initialization succeeds and the log warns with both times."""
    s = make_slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(plant="com", calibrate=True)
    with pytest.raises(FMICallException, match="fmi2ExitInitializationMode failed"):
        s.fmu.exitInitializationMode()
    assert any("calibrate" in m and "plant = com" in m for _, _, m in s.log.messages), s.log.text()

    short = make_slave("short")
    short.init(stop=9.0, calibrate=True)
    total = short.fmu.getReal([short.vr["total"]])[0]
    warned = [m for _, _, m in short.log.messages if "stopTime 9 s" in m]
    assert warned and f"{total + 4.0:.3f} s" in warned[0], short.log.text()
    quiet = make_slave("long")
    quiet.init(stop=total + 5.0, calibrate=True)
    assert not any("stopTime" in m for _, _, m in quiet.log.messages), quiet.log.text()
