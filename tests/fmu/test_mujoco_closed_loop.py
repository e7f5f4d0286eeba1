"""Closed loop on MuJoCo: the FMU (`plant = joints`, default gains) as the whole-body controller of
the exported TORO stepped by MuJoCo at 1 kHz (fmu/examples/mujoco_closed_loop.py, the user
example, is the loop). The metrics come from MuJoCo's own data with summary.json's definitions;
the acceptance limits of issue 13: not fallen, CoM RMS ≤ 2 cm, max ≤ 5 cm, final ≤ 2 cm, torso
tilt ≤ 5°, foot slip ≤ 1 cm, contact timing ≤ 50 ms. The FMU's init.* posture is MuJoCo's
keyframe `init`."""

import importlib.util
import os

import pytest

from conftest import REPO

spec = importlib.util.spec_from_file_location(
    "mujoco_closed_loop", REPO / "fmu" / "examples" / "mujoco_closed_loop.py")
example = importlib.util.module_from_spec(spec)
spec.loader.exec_module(example)


@pytest.mark.parametrize("name", ["step_over", "wall_lean"])
def test_the_fmu_balances_the_robot_on_mujoco(fmu_path, tmp_path, name):
    os.environ.setdefault("MCDCM_CLI", str(example.cli_binary()))
    summary, _ = example.run(fmu_path, REPO / "scenarios" / f"{name}.yaml",
                             csv_path=tmp_path / "loop.csv", show_progress=False)
    print(name, summary)
    assert summary["init_max_difference"] < 1e-12, summary
    assert not summary["fallen"], summary
    assert summary["com_rms_m"] <= 0.02, summary
    assert summary["com_max_m"] <= 0.05, summary
    assert summary["final_com_error_m"] <= 0.02, summary
    assert summary["max_torso_tilt_deg"] <= 5.0, summary
    assert summary["max_foot_slip_m"] <= 0.01, summary
    assert summary["contact_events_missed"] == 0, summary
    timing = summary["contact_timing_error_s"]
    assert timing is not None and timing <= 0.05, summary
