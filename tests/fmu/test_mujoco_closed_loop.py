"""Closed loop on MuJoCo: the FMU (`plant = joints`, default gains) as the whole-body controller of
the exported TORO stepped by MuJoCo at 1 kHz (fmu/examples/mujoco_closed_loop.py, the user
example, is the loop). The metrics come from MuJoCo's own data with summary.json's definitions;
the acceptance limits of issue 13: not fallen, CoM RMS ≤ 2 cm, max ≤ 5 cm, final ≤ 2 cm, torso
tilt ≤ 5°, foot slip ≤ 1 cm, contact timing ≤ 50 ms, and issue 23's hand slip ≤ 1 cm. The
FMU's init.* posture is MuJoCo's keyframe `init`.

Run as a command with its output piped (a log, not a terminal), the example prints a progress
line at each tenth of the steps and no carriage return; it writes its CSV and summary before it
plots, and without matplotlib it says how to install it and exits 0 with those written."""

import importlib.util
import json
import os
import re
import subprocess
import sys

import pytest

from conftest import REPO

spec = importlib.util.spec_from_file_location(
    "mujoco_closed_loop", REPO / "fmu" / "examples" / "mujoco_closed_loop.py")
example = importlib.util.module_from_spec(spec)
spec.loader.exec_module(example)


def assert_tracked(summary):
    """The acceptance limits of issue 13 (module docs), but the contact timing."""
    assert not summary["fallen"], summary
    assert summary["com_rms_m"] <= 0.02, summary
    assert summary["com_max_m"] <= 0.05, summary
    assert summary["final_com_error_m"] <= 0.02, summary
    assert summary["max_torso_tilt_deg"] <= 5.0, summary
    assert summary["max_foot_slip_m"] <= 0.01, summary
    assert summary["max_hand_slip_m"] <= 0.01, summary


@pytest.mark.parametrize("name", ["step_over", "wall_lean"])
def test_the_fmu_balances_the_robot_on_mujoco(fmu_path, tmp_path, name):
    os.environ.setdefault("MCDCM_CLI", str(example.cli_binary()))
    summary, _ = example.run(fmu_path, REPO / "scenarios" / f"{name}.yaml",
                             csv_path=tmp_path / "loop.csv", show_progress=False)
    print(name, summary)
    assert summary["init_max_difference"] < 1e-12, summary
    assert_tracked(summary)
    assert summary["contact_events_missed"] == 0, summary
    timing = summary["contact_timing_error_s"]
    assert timing is not None and timing <= 0.05, summary


@pytest.mark.parametrize("name", ["step_over", "wall_lean"])
@pytest.mark.parametrize("mass_scale", [1.2, 0.85])
def test_a_heavier_or_lighter_mujoco_robot_is_balanced(fmu_path, tmp_path, name, mass_scale):
    """Issue 23: every MuJoCo body's mass and inertia × 1.2 and × 0.85, the controller not told
    (its observer's vertical channel carries the weight): the limits of the nominal MuJoCo test
    above, the hand slip among them (2–3 mm on step_over since the MJCF's stiffer contacts; 20 mm
    with MuJoCo's default `solref`)."""
    os.environ.setdefault("MCDCM_CLI", str(example.cli_binary()))
    summary, _ = example.run(fmu_path, REPO / "scenarios" / f"{name}.yaml",
                             show_progress=False, mass_scale=mass_scale)
    print(name, mass_scale, {k: summary[k] for k in ("fallen", "com_rms_m", "com_max_m",
                                                     "final_com_error_m", "max_torso_tilt_deg",
                                                     "max_foot_slip_m", "max_hand_slip_m")})
    assert summary["mujoco_mass_scale"] == mass_scale
    assert_tracked(summary)


@pytest.mark.parametrize("name", ["step_over", "wall_lean"])
def test_a_vertical_com_offset_on_mujoco_is_carried_with_the_calibration(fmu_path, name):
    """Issue 23's vertical CoM offset on a plant the controller does not know: MuJoCo's torso
    CoM 3 cm higher than the model's (about 2 cm of whole-body CoM), the FMU's `calibrate` on
    (4 s of torso bow before the plan; every metric counts them): within the limits of the
    nominal MuJoCo test, the 20 mm CoM RMS and final error among them."""
    os.environ.setdefault("MCDCM_CLI", str(example.cli_binary()))
    summary, _ = example.run(fmu_path, REPO / "scenarios" / f"{name}.yaml", show_progress=False,
                             com_offset=(0.0, 0.0, 0.03), calibrate=True)
    print(name, {k: summary[k] for k in ("fallen", "com_rms_m", "com_max_m", "final_com_error_m",
                                         "max_torso_tilt_deg", "max_foot_slip_m",
                                         "max_hand_slip_m", "simulated_s")})
    assert summary["calibrate"] and summary["mujoco_com_offset_m"] == [0.0, 0.0, 0.03]
    assert summary["simulated_s"] > 11.0, "the calibration's 4 s and the whole plan"
    assert_tracked(summary)
    assert summary["final_com_error_m"] <= 0.005, "the CoM ends on x_d, vertically too"


def test_without_the_calibration_the_vertical_offset_stays(fmu_path):
    """The check above can fail: without `calibrate` MuJoCo's CoM stays about 2 cm above x_d."""
    os.environ.setdefault("MCDCM_CLI", str(example.cli_binary()))
    summary, _ = example.run(fmu_path, REPO / "scenarios" / "wall_lean.yaml", show_progress=False,
                             com_offset=(0.0, 0.0, 0.03))
    print(summary["com_rms_m"], summary["final_com_error_m"])
    assert not summary["fallen"] and not summary["calibrate"]
    assert summary["final_com_error_m"] > 0.015, summary


EXAMPLE = REPO / "fmu" / "examples" / "mujoco_closed_loop.py"
STOP_S = 0.3  # s of step_over: 300 steps, a log line every 30
PROGRESS = re.compile(r"^simulate: \[[# ]{20}\] +(\d+\.\d)% (\d+)/300 steps \(t = [\d.]+ s\), [\d.]+ s, \d+ steps/s$")


def run_example(fmu_path, out, env=None):
    """The example as a command, stdout and stderr piped, writing into `out`."""
    env = {**os.environ, **(env or {})}
    env.setdefault("MCDCM_CLI", str(example.cli_binary()))
    return subprocess.run(
        [sys.executable, str(EXAMPLE), "--fmu", str(fmu_path), "--scenario", str(REPO / "scenarios" / "step_over.yaml"),
         "--stop", str(STOP_S), "--csv", str(out / "loop.csv"), "--summary", str(out / "summary.json"),
         "--plot", str(out / "loop.png")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600, cwd=out, env=env,
    )


def check_written(p, out):
    assert p.returncode == 0, p.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ticks"] == 300 and not summary["fallen"], summary
    assert json.loads(p.stdout) == summary
    lines = (out / "loop.csv").read_text().splitlines()
    assert lines[0].startswith("t,com_ref_x,") and len(lines) == 1 + 300
    # A log line at each tenth (steps done, elapsed, rate), no bar.
    assert "\r" not in p.stderr
    found = [m for m in map(PROGRESS.match, p.stderr.splitlines()) if m]
    assert [int(m.group(2)) for m in found] == list(range(30, 301, 30)), p.stderr
    assert found[-1].group(1) == "100.0"


def test_without_matplotlib_everything_but_the_plot_is_written(fmu_path, tmp_path):
    # A matplotlib package first on the path whose import fails as a missing one does.
    shim = tmp_path / "no_matplotlib" / "matplotlib"
    shim.mkdir(parents=True)
    (shim / "__init__.py").write_text(
        'raise ModuleNotFoundError("No module named \'matplotlib\'", name="matplotlib")\n')
    path = os.pathsep.join(filter(None, [str(shim.parent), os.environ.get("PYTHONPATH")]))
    probe = subprocess.run([sys.executable, "-c", "import matplotlib"], capture_output=True, text=True,
                           env={**os.environ, "PYTHONPATH": path})
    assert probe.returncode != 0 and "No module named 'matplotlib'" in probe.stderr
    out = tmp_path / "out"
    out.mkdir()
    p = run_example(fmu_path, out, env={"PYTHONPATH": path})
    check_written(p, out)
    assert "pip install matplotlib==3.11.2" in p.stderr, p.stderr
    assert not (out / "loop.png").exists()


def test_plots_by_default_with_matplotlib(fmu_path, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    p = run_example(fmu_path, out)
    check_written(p, out)
    assert "pip install" not in p.stderr, p.stderr
    assert (out / "loop.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
