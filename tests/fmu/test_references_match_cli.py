"""simulate_fmu runs with defaults (the internal plant) and with start values (the external
plant), and the FMU's reference outputs equal the CLI plan's samples (the plan file of `mcdcm
plan --json`) within 1e-9 at every sample."""

import numpy as np
from fmpy import simulate_fmu

from fmuhelp import AXES, LIMBS

TOL = 1e-9


def compare(result, plan):
    """Max |FMU − CLI| over the plan's samples; also checks stance and the limbs' flags."""
    times = result["time"]
    worst = 0.0
    fields = [("x_d", "com"), ("xdot_d", "com_vel"), ("xddot_d", "com_acc"), ("xi_d", "dcm"), ("nu_d", "vrp")]
    for s in plan["samples"]:
        i = int(np.argmin(np.abs(times - s["t"])))
        assert abs(times[i] - s["t"]) < 1e-9, (times[i], s["t"])
        row = result[i]
        for out, key in fields:
            for k, a in enumerate(AXES):
                worst = max(worst, abs(row[f"{out}.{a}"] - s[key][k]))
        assert row["stance"] == s["stance"], s["t"]
        for limb in LIMBS:
            ee = s["ee"][limb]
            assert bool(row[f"{limb}.hasReference"]) == (ee is not None), (s["t"], limb)
            if ee is not None:
                for k, a in enumerate(AXES):
                    worst = max(worst, abs(row[f"{limb}.p_d.{a}"] - ee[k]))
            active = any(c["limb"] == limb for c in plan["stances"][s["stance"]]["contacts"])
            assert bool(row[f"{limb}.active"]) == active
        assert abs(row["total"] - plan["total"]) < 1e-12
    return worst


def test_simulate_fmu_with_no_arguments_runs_the_default_plan(fmu_path, model, cli_plan):
    result = simulate_fmu(str(fmu_path))
    assert abs(result["time"][-1] - float(model.defaultExperiment.stopTime)) < 1e-12
    assert all(np.isfinite(result[n]).all() for n in result.dtype.names)
    assert result["stance"][-1] == len(cli_plan("step_over")["stances"]) - 1


def test_defaults_run_and_match_the_step_over_plan(fmu_path, model, cli_plan):
    plan = cli_plan("step_over")
    result = simulate_fmu(str(fmu_path), output_interval=0.001)
    assert abs(result["time"][-1] - float(model.defaultExperiment.stopTime)) < 1e-12
    worst = compare(result, plan)
    print(f"step_over: max |FMU - CLI| = {worst:.3e} over {len(plan['samples'])} samples")
    assert worst < TOL


def test_start_values_wall_lean_and_another_gain(fmu_path, cli_plan):
    plan = cli_plan("wall_lean")
    result = simulate_fmu(str(fmu_path), stop_time=plan["total"], output_interval=0.01,
                          start_values={"scenario": "scenarios/wall_lean.yaml", "K_xi": 0.6,
                                        "plant": 2})
    worst = compare(result, plan)
    print(f"wall_lean: max |FMU - CLI| = {worst:.3e} over {len(plan['samples'])} samples")
    assert worst < TOL
    # The gain reaches the controller: with the inputs at their start values (at rest at x_0)
    # f = K_c (x_d − x) + D_c (ẋ_d − ẋ) + m ẍ_d with K_c = m K/b, D_c = m (1 + b K)/b (14).
    m, b, K = plan["robot"]["mass"], plan["b"], 0.6
    for row in result[::50]:
        x = np.array([0.03, 0.0, 0.9])
        xd = np.array([row[f"x_d.{a}"] for a in AXES])
        vd = np.array([row[f"xdot_d.{a}"] for a in AXES])
        ad = np.array([row[f"xddot_d.{a}"] for a in AXES])
        f = m * K / b * (xd - x) + m * (1 + b * K) / b * vd + m * ad
        assert np.allclose([row[f"f.{a}"] for a in AXES], f, rtol=0, atol=1e-9)


def test_a_script_scenario_runs_and_matches_the_cli(fmu_path, cli_plan):
    """The `scenario` parameter accepts a Rhai script from resources/ (issue 5)."""
    plan = cli_plan("scripts/wall_lean.rhai")
    result = simulate_fmu(str(fmu_path), stop_time=plan["total"], output_interval=0.01,
                          start_values={"scenario": "scripts/wall_lean.rhai",
                                        "plant": 2, "K_xi": 0.3})
    worst = compare(result, plan)
    print(f"wall_lean.rhai: max |FMU - CLI| = {worst:.3e} over {len(plan['samples'])} samples")
    assert worst < TOL
