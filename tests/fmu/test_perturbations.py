"""Issue 15's perturbations on the internal plant, checked against `mcdcm run`: the FMU driven by
fmpy with `push.*` set over exactly the ticks `mcdcm run --push` pushes, and the plant-only model
errors `plant.friction`, `plant.massScale`, `plant.comOffset.*` set as `--friction`,
`--mass-scale`, `--com-offset`, reproduces `mcdcm run`'s trajectory.csv with difference 0 on
every shared column, and its `metrics.*` are summary.json's (tilt converted from degrees).

Tick k runs at plan time k H: `mcdcm run --push T,FX,FY,FZ,D` applies the force on the ticks
k_on <= k < k_off, k_on = ceil(T / H - 1e-6), k_off = ceil((T + D) / H - 1e-6) (`Push::ticks`,
crates/sim/src/push.rs); an fmi2DoStep from (k - 1) H to k H runs tick k, so `push.*` is set to
the force before that doStep exactly when k_on <= k < k_off and to 0 otherwise. Also: a NaN push and massScale 3 are fmi2Error with the value
unchanged, and fmi2Reset keeps the plan (the log says it is reused; the outputs after Reset are
bit-identical to a fresh instance's)."""

import json
import math
import subprocess

import numpy as np
import pytest

from conftest import REPO, cli_binary
from fmuhelp import AXES
from test_internal_plant_matches_mcdcm_run import csv_to_fmu_names

H = 0.001
METRICS = {  # FMU output -> (summary.json key, factor to SI)
    "metrics.comRms": ("com_rms_m", 1.0),
    "metrics.comMax": ("com_max_m", 1.0),
    "metrics.finalComError": ("final_com_error_m", 1.0),
    "metrics.maxTilt": ("max_torso_tilt_deg", math.pi / 180.0),
    "metrics.footSlip": ("max_foot_slip_m", 1.0),
    "metrics.handSlip": ("max_hand_slip_m", 1.0),
}


def mcdcm_run(out, push, friction, mass_scale, com_offset):
    t, f, d = push
    args = [str(cli_binary()), "run", str(REPO / "scenarios" / "step_over.yaml"), "--out", str(out),
            "-q", "--no-mcap", "--push", ",".join(repr(float(v)) for v in [t, *f, d]),
            "--friction", repr(friction), "--mass-scale", repr(mass_scale),
            "--com-offset", ",".join(repr(float(v)) for v in com_offset)]
    done = subprocess.run(args, cwd=REPO, capture_output=True)
    assert done.returncode in (0, 3), done.stderr.decode()
    path = out / "trajectory.csv"
    header = path.read_text().split("\n", 1)[0].split(",")
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, rows, json.loads((out / "summary.json").read_text())


def run_fmu(s, ticks, push, friction, mass_scale, com_offset, names):
    """Runs ticks 0..ticks-1 (the outputs of each in a row of `names`); returns the rows."""
    t_push, force, d = push
    s.init(**{"plant.friction": friction, "plant.massScale": mass_scale,
              **{f"plant.comOffset.{a}": c for a, c in zip(AXES, com_offset)}})
    vrs = [s.vr[n] for n in names]
    push_vrs = [s.vr[f"push.f{a}"] for a in AXES]
    got = np.empty((ticks, len(names)))
    got[0] = s.fmu.getReal(vrs)
    k_on, k_off = (math.ceil(t / H - 1e-6) for t in (t_push, t_push + d))
    for k in range(1, ticks):
        on = k_on <= k < k_off
        s.fmu.setReal(push_vrs, list(force) if on else [0.0, 0.0, 0.0])
        s.fmu.doStep((k - 1) * H, H)
        got[k] = s.fmu.getReal(vrs)
    return got


def compare(header, rows, got, real_cols):
    col = {c: i for i, c in enumerate(header)}
    want = rows[: len(got), [col[c] for c in real_cols]]
    diff = np.abs(got - want)
    i, j = np.unravel_index(diff.argmax(), diff.shape)
    return diff.max(), real_cols[j], i * H


CASES = {
    # A 35 N·s push with a downward part in σ2 on a heavier, offset robot with more friction:
    # it falls, so `mcdcm run` stops at the fall and the metrics of both are of the same ticks.
    "fall": ((1.0, (350.0, 0.0, -60.0), 0.1), 0.6, 1.05, (0.01, -0.005, 0.02)),
    # A 7 N·s push on a lighter robot with less friction: recovered; compared 1.5 s past it.
    "recovered": ((1.0, (40.0, 50.0, -30.0), 0.1), 0.5, 0.95, (0.005, 0.0, -0.01)),
}


@pytest.mark.parametrize("case", list(CASES))
def test_perturbed_fmu_reproduces_mcdcm_run(make_slave, tmp_path, case):
    push, friction, mass_scale, com_offset = CASES[case]
    header, rows, summary = mcdcm_run(tmp_path, push, friction, mass_scale, com_offset)
    assert summary["friction"] == friction and summary["mass_scale"] == mass_scale
    assert summary["com_offset_m"] == list(com_offset)
    assert summary["push"] == {"start_s": push[0], "force_n": list(push[1]), "duration_s": push[2]}
    reals, _ = csv_to_fmu_names()
    real_cols = list(reals)
    fallen = summary["fallen"]
    assert fallen == (case == "fall"), summary
    ticks = len(rows) if fallen else round((push[0] + push[2] + 1.5) / H)
    assert ticks <= len(rows)
    names = [reals[c] for c in real_cols] + list(METRICS) + ["metrics.fallTime"]
    s = make_slave()
    got = run_fmu(s, ticks, push, friction, mass_scale, com_offset, names)
    n = len(real_cols)
    worst, where, at = compare(header, rows, got[:, :n], real_cols)
    print(f"\n{case}: {ticks} ticks, max |FMU - mcdcm run| = {worst:.3e} ({where} at {at:.3f} s)")
    assert worst == 0.0, (where, at)
    m = dict(zip(names[n:], got[-1, n:]))
    if fallen:
        for out, (key, factor) in METRICS.items():
            assert m[out] == pytest.approx(summary[key] * factor, rel=1e-12, abs=0.0), out
        assert m["metrics.fallTime"] == summary["fall_time_s"]
        assert got[0, -1] == -1.0, "fallTime is -1 before the fall"
    else:
        assert (got[:, -1] == -1.0).all()
        assert 0.0 < m["metrics.comMax"] < 0.3 and m["metrics.comRms"] <= m["metrics.comMax"]
    # Without the push and the model errors the run differs (the perturbations act).
    nominal = run_fmu(make_slave("nominal"), ticks, (0.0, (0.0, 0.0, 0.0), H), 0.4, 1.0,
                      (0.0, 0.0, 0.0), names[:n])
    assert np.abs(nominal - got[:, :n]).max() > 1e-3


def test_bad_push_and_mass_scale_are_errors(make_slave):
    s = make_slave()
    s.init()
    fx = s.vr["push.fx"]
    s.fmu.setReal([fx], [12.5])
    assert s.status("setReal", [fx], [float("nan")]) == 3  # fmi2Error
    assert "push.fx" in s.log.text()
    assert s.fmu.getReal([fx])[0] == 12.5, "the stored value is unchanged"
    s.fmu.reset()
    assert s.status("setReal", [s.vr["push.fz"]], [2e4]) == 3
    s.fmu.reset()
    s.log.clear()
    ms = s.vr["plant.massScale"]
    assert s.status("setReal", [ms], [3.0]) == 3
    assert "plant.massScale" in s.log.text() and "[0.5, 2]" in s.log.text()
    assert s.fmu.getReal([ms])[0] == 1.0
    s.fmu.reset()
    for name, bad in [("plant.friction", 0.0), ("plant.friction", 2.5),
                      ("plant.comOffset.y", 0.2), ("plant.massScale", 0.4)]:
        assert s.status("setReal", [s.vr[name]], [bad]) == 3, name
        s.fmu.reset()


def test_reset_keeps_the_plan_and_reproduces_a_fresh_instance(make_slave):
    params = {"plant.massScale": 1.1, "plant.friction": 0.7}
    names = ["plant.com.x", "plant.com.z", "torso.tilt", "metrics.comRms", "metrics.maxTilt"]
    push_vr = [make_slave("probe").vr["push.fy"]]

    def drive(s):
        vrs = [s.vr[n] for n in names]
        out = []
        for k in range(1, 400):
            s.fmu.setReal(push_vr, [80.0 if 0.1 <= k * H < 0.2 else 0.0])
            s.fmu.doStep((k - 1) * H, H)
            out.append(s.fmu.getReal(vrs))
        return np.array(out)

    fresh = make_slave("fresh")
    fresh.init(**params)
    want = drive(fresh)
    s = make_slave("reused")
    s.init()  # plans once
    drive(s)
    planned = [m for _, _, m in s.log.messages if "planning call took" in m]
    assert len(planned) == 1, s.log.text()
    s.fmu.reset()
    s.log.clear()
    s.init(**params)
    got = drive(s)
    assert not any("planning call took" in m for _, _, m in s.log.messages), s.log.text()
    assert any("reused the plan made before" in m for _, _, m in s.log.messages), s.log.text()
    assert np.array_equal(got, want), np.abs(got - want).max()
