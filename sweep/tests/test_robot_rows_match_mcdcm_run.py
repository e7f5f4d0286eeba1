"""A sweep row on a URDF robot's RobotDcm FMU is `mcdcm run --urdf-robot`: G1's step_over with
a push and model errors, and one that falls, give summary.json's metrics (relative difference
<= 1e-12, tilt converted from degrees; the fall time exactly), the same ticks and the same
stop time (the plan + 1 s, or 5 s after the push, longer by the clock's wait). The sweep file
names its robot, and a sweep refuses an FMU packed for another robot (or TORO's), naming the
file's line; the table's J_max is under that robot's own controller margins.

Needs the packager (MCDCM_PACKAGER), the CLI (MCDCM_CLI) and example-robot-data
(MCDCM_ROBOT_PATH), which tests/run gives; skips, saying so, without them."""

import math
import os
import subprocess
from pathlib import Path

import pytest

from mcdcm_sweep.capture import limits
from mcdcm_sweep.cases import make_case
from mcdcm_sweep.cli import main
from mcdcm_sweep.fmu_case import fmu_robot
from mcdcm_sweep.runner import run_serial
from mcdcm_sweep.table import read_table

from conftest import SWEEP_DIR
from test_rows_match_mcdcm_run import assert_row_is_summary, mcdcm_run

REPO = SWEEP_DIR.parent
H = 0.001
ROBOT = "scenarios/robots/g1.yaml"
SCENARIO = "scenarios/g1/step_over.yaml"

CASES = {
    # A 4 N·s push to the left at 1.0 s (G1 weighs 33 kg: 0.12 m/s), with model errors.
    "left push, model errors": dict(
        scenario=SCENARIO, push_impulse_Ns=4.0, push_direction_rad=math.pi / 2,
        push_onset_s=1.0, push_duration_s=0.1, friction=0.5, mass_scale=0.95,
        com_offset_x_m=0.003, com_offset_y_m=-0.002, com_offset_z_m=0.001),
    # 25 % heavier than its model: falls in σ5 (about 4.1 s).
    "mass x1.25": dict(scenario=SCENARIO, mass_scale=1.25),
}


def env_path(name: str) -> Path:
    p = os.environ.get(name)
    if not p:
        pytest.skip(f"{name} is not set (tests/run exports it)")
    assert Path(p).exists(), f"{name}={p} does not exist"
    return Path(p)


@pytest.fixture(scope="module")
def g1_fmu(tmp_path_factory) -> Path:
    packager = env_path("MCDCM_PACKAGER")
    env_path("MCDCM_ROBOT_PATH")
    out = tmp_path_factory.mktemp("robot_fmu") / "RobotDcm_g1.fmu"
    r = subprocess.run([str(packager), "--robot", ROBOT, "--robot-out", str(out)], cwd=REPO,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def test_a_robot_sweep_row_is_mcdcm_run_on_its_tree(g1_fmu, tmp_path):
    cli = env_path("MCDCM_CLI")
    assert fmu_robot(g1_fmu) == ROBOT
    cases = [make_case(i, **params) for i, params in enumerate(CASES.values())]
    # The push one tick late: the comparison below would see it (RobotDcm steps its tree in
    # the doStep from k h on, MultiContactDcm in the one into k h: the sweep sets the force
    # before the right one).
    late = make_case(len(cases), **{**CASES["left push, model errors"], "push_onset_s": 1.001})
    res = run_serial(cases + [late], g1_fmu)
    assert res.complete
    rows = {r["index"]: r for r in res.rows}
    fell = []
    robot = ["--urdf-robot", str(REPO / ROBOT), "--robot-path", os.environ["MCDCM_ROBOT_PATH"]]
    for i, (name, case) in enumerate(zip(CASES, cases)):
        row = rows[i]
        assert row["error"] == "", (name, row["error"])
        summary = mcdcm_run(cli, tmp_path / f"case{i}", case, robot)
        if assert_row_is_summary(name, row, summary):
            fell.append(name)
        else:
            # The run's stop: 5 s after the push's end beats the plan + 1 s.
            assert row["run_stop_time_s"] == pytest.approx(1.0 + 0.1 + 5.0, abs=1e-12), name
        print(f"\n{name}: {summary['ticks']} ticks, fallen {row['fallen']}, "
              f"com_rms {row['com_rms_m']:.6e} m")
    assert fell == ["mass x1.25"], "one case falls: its fall time is compared"
    on_time, one_late = rows[0]["com_rms_m"], rows[len(cases)]["com_rms_m"]
    assert abs(one_late - on_time) > 1e-9 * on_time, "a tick's shift changes the metrics"


def test_a_calibrated_robot_row_is_mcdcm_run_calibrate(g1_fmu, tmp_path):
    """`calibrate` on G1's RobotDcm (the base link bows for 4 s before the plan), the CoM 15 mm
    high and a push 0.2 s into the plan: the row is `mcdcm run --urdf-robot --calibrate`'s
    summary.json, and the run is 4 s longer."""
    cli = env_path("MCDCM_CLI")
    case = make_case(0, scenario=SCENARIO, push_impulse_Ns=3.0, push_direction_rad=0.0,
                     push_onset_s=4.2, push_duration_s=0.1, com_offset_z_m=0.015, calibrate=True)
    res = run_serial([case], g1_fmu)
    assert res.complete
    row = res.rows[0]
    assert row["error"] == "", row["error"]
    robot = ["--urdf-robot", str(REPO / ROBOT), "--robot-path", os.environ["MCDCM_ROBOT_PATH"],
             "--calibrate"]
    summary = mcdcm_run(cli, tmp_path / "calibrated", case, robot)
    assert abs(summary["calibration"]["vertical_offset_m"] - 0.015) < 1e-3, summary["calibration"]
    assert not assert_row_is_summary("calibrated", row, summary)
    assert row["run_stop_time_s"] == pytest.approx(summary["plan_total_s"] + 1.0 + 4.0, abs=1e-12)


def sweep_file(tmp_path: Path, robot_line: str) -> Path:
    p = tmp_path / "sweep.yaml"
    p.write_text(f"scenario: {SCENARIO}\n{robot_line}stop_time_s: 0.05\n")
    return p


def test_a_sweep_refuses_the_fmu_of_another_robot(g1_fmu, fmu, tmp_path, capsys):
    out = str(tmp_path / "out")
    # TORO's FMU for a G1 sweep: line 2 is `robot:`.
    g1 = sweep_file(tmp_path, f"robot: {ROBOT}\n")
    assert main(["run", str(g1), "--fmu", fmu, "--out", out, "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert f"{g1}:2: robot: the FMU {fmu} is MultiContactDcm (TORO), not {ROBOT}'s" in err
    # G1's FMU for a sweep that names no robot (TORO's).
    toro = sweep_file(tmp_path, "")
    assert main(["run", str(toro), "--fmu", str(g1_fmu), "--out", out, "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert f"robot: missing: the FMU {g1_fmu} is RobotDcm packed for {ROBOT}" in err
    # Another robot's description: refused too.
    talos = sweep_file(tmp_path, "robot: scenarios/robots/talos.yaml\n")
    assert main(["run", str(talos), "--fmu", str(g1_fmu), "--out", out, "--workers", "0"]) == 2
    assert "is RobotDcm packed for scenarios/robots/g1.yaml, not scenarios/robots/talos.yaml's" in capsys.readouterr().err
    assert not Path(out).exists(), "nothing written"
    # The right pair runs, and its J_max is under G1's own controller margins (CoP 5 mm in,
    # a tenth of its sole's width; TORO's controller keeps 10 mm).
    g1 = sweep_file(tmp_path, f"robot: ./{ROBOT}\npush: {{impulse_Ns: 1, direction_deg: 0, "
                              "onset_s: 0.01, duration_s: 0.01}\n")
    assert main(["run", str(g1), "--fmu", str(g1_fmu), "--out", out, "--workers", "0"]) == 0
    env_path("MCDCM_CLI")
    rows, meta = read_table(out)
    got = limits(rows, meta)
    assert len(got.values) == 1 and "CoP boxes 5 mm in" in got.note, got.note
