"""plant = internal (the default): the FMU runs the plan closed loop on the built-in rapier TORO, the
loop `mcdcm run` runs. Issue 6 acceptance line: "The FMU closed loop driven by fmpy reproduces
mcdcm run's trajectory (same scenario, seed and step) within 1e-9". Stepped by FMU2Slave every
1 ms from 0 to the end of the CLI's run (plan total + 1 s), the outputs after each step are the
row `mcdcm run` writes in trajectory.csv for that tick: CoM, DCM, VRP (references and measured),
torso tilt, measured and commanded wrenches, normal forces, contact flags, joint angles and
torques, stance. The simulation is deterministic, so the difference is expected to be 0 (the CSV
holds shortest round-trip decimals)."""

import json
import subprocess
import time

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import fmi2LastSuccessfulTime

from conftest import REPO, cli_binary
from fmuhelp import AXES, LIMBS

H = 0.001
TOL = 1e-9
JOINTS = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"]
WRENCH = ["fx", "fy", "fz", "tx", "ty", "tz"]


def csv_to_fmu_names():
    """trajectory.csv column -> FMU output (Real), the Boolean ones apart."""
    m = {}
    for col, out in [("com_ref", "x_d"), ("com", "plant.com"), ("dcm_ref", "xi_d"), ("dcm", "xi"),
                     ("vrp_ref", "nu_d"), ("vrp", "plant.nu")]:
        for a in AXES:
            m[f"{col}_{a}"] = f"{out}.{a}"
    m["torso_tilt"] = "torso.tilt"
    for limb in LIMBS:
        for c in WRENCH:
            m[f"{limb}_{c}"] = f"{limb}.measured.{c}"
            m[f"{limb}_cmd_{c}"] = f"{limb}.wrench.{c}"
        m[f"{limb}_fn"] = f"{limb}.measured.fn"
        for j in JOINTS:
            m[f"tau_{limb}_{j}"] = f"tau.{limb}.{j}"
            m[f"q_{limb}_{j}"] = f"q.{limb}.{j}"
    bools = {f"{limb}_measured_contact": f"{limb}.measured_contact" for limb in LIMBS}
    return m, bools


def mcdcm_run(scenario, out):
    t0 = time.perf_counter()
    subprocess.run([str(cli_binary()), "run", str(REPO / "scenarios" / f"{scenario}.yaml"),
                    "--out", str(out), "-q"], cwd=REPO, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    path = out / "trajectory.csv"
    header = path.read_text().split("\n", 1)[0].split(",")
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    summary = json.loads((out / "summary.json").read_text())
    return header, rows, summary, wall


@pytest.mark.parametrize("scenario", ["step_over", "wall_lean"])
def test_fmu_closed_loop_reproduces_mcdcm_run(make_slave, tmp_path, scenario):
    header, rows, summary, cli_wall = mcdcm_run(scenario, tmp_path)
    col = {c: i for i, c in enumerate(header)}
    n = len(rows)
    assert n == summary["ticks"] and not summary["fallen"]
    assert np.array_equal(rows[:, col["t"]], np.arange(n) * H)

    reals, bools = csv_to_fmu_names()
    s = make_slave()
    # The end of the CLI's run: its last row is tick n - 1, plan total + 1 s rounded to the tick.
    stop = n * H
    assert abs(stop - (summary["plan_total_s"] + 1.0)) <= H / 2
    s.init(stop=stop, scenario=f"scenarios/{scenario}.yaml")  # plant = internal, K_xi: defaults
    assert s.integer("plant") == 1 and s.real("K_xi") == 0.3
    real_cols, real_vrs = list(reals), [s.vr[v] for v in reals.values()]
    bool_cols, bool_vrs = list(bools), [s.vr[v] for v in bools.values()]
    stance_vr, fallen_vr = [s.vr["stance"]], [s.vr["fallen"]]
    got = np.empty((n, len(real_cols)))
    got_b = np.empty((n, len(bool_cols)))
    stance = np.empty(n)
    fallen = np.empty(n, bool)
    step_wall = 0.0
    for k in range(n):
        if k > 0:
            t0 = time.perf_counter()
            s.fmu.doStep((k - 1) * H, H)
            step_wall += time.perf_counter() - t0
        got[k] = s.fmu.getReal(real_vrs)
        got_b[k] = s.fmu.getBoolean(bool_vrs)
        stance[k] = s.fmu.getInteger(stance_vr)[0]
        fallen[k] = s.fmu.getBoolean(fallen_vr)[0]
    s.fmu.doStep((n - 1) * H, H)  # to the stop time: the run's end
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(stop, abs=1e-12)
    s.fmu.terminate()

    want = rows[:, [col[c] for c in real_cols]]
    diff = np.abs(got - want)
    worst = diff.max()
    i, j = np.unravel_index(diff.argmax(), diff.shape)
    per_group = {g: diff[:, [k for k, c in enumerate(real_cols) if c.startswith(g)]].max()
                 for g in ["com_ref", "com_", "dcm_ref", "dcm_", "vrp_ref", "vrp_", "torso", "q_", "tau_"]}
    print(f"\n{scenario}: {n} ticks, max |FMU - mcdcm run| = {worst:.3e} (at t = {i * H:.3f} s, "
          f"{real_cols[j]}); by group {', '.join(f'{g} {v:.1e}' for g, v in per_group.items())}")
    print(f"{scenario}: fmpy doStep of 1 ms (one closed-loop tick) {step_wall / (n - 1) * 1e6:.1f} us; "
          f"mcdcm run {cli_wall:.2f} s wall (plan + simulation + CSV), its loop {summary['wall_s']:.2f} s")
    assert worst <= TOL, (real_cols[j], i)
    assert np.array_equal(got_b, rows[:, [col[c] for c in bool_cols]].astype(bool))
    assert np.array_equal(stance, rows[:, col["stance"]])
    assert not fallen.any()


def test_default_instance_runs_the_internal_plant_through_step_over(fmu_path, cli_plan):
    """No parameter set: the internal plant on step_over with K_xi = 0.3 1/s; the robot does not
    fall and its CoM stays within 5 cm of x_d through the plan and 1 s after."""
    total = cli_plan("step_over")["total"]
    names = ["fallen", "stance"] + [f"plant.com.{a}" for a in AXES] + [f"x_d.{a}" for a in AXES]
    result = simulate_fmu(str(fmu_path), stop_time=round(total + 1.0, 2), output_interval=0.01,
                          output=names)
    com = np.stack([result[f"plant.com.{a}"] for a in AXES], axis=1)
    ref = np.stack([result[f"x_d.{a}"] for a in AXES], axis=1)
    err = np.linalg.norm(com - ref, axis=1)
    print(f"\ndefault instance, step_over: max |plant CoM - x_d| = {err.max() * 1e3:.2f} mm over "
          f"{len(err)} communication points; fallen ever: {bool(result['fallen'].any())}")
    assert not result["fallen"].any()
    assert err.max() < 0.05
    assert com[0, 2] > 0.5, "the simulated robot stands"
    assert result["stance"][-1] == len(cli_plan("step_over")["stances"]) - 1
